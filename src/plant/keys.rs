//! The tables of `[plant]` keys: the payload's and the arm's ([`ARM_KEYS`]), and the fields of
//! one cable ([`CABLE_FIELDS`]), with units, valid ranges and the robot-file keys they set.

/// What a plant key does to the robot-file key(s) it names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantOp {
    /// The value replaces the robot-file value.
    Set,
    /// The value is added to the robot-file value (an exit-point tolerance).
    Offset,
}

/// One key of the `[plant]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlantKey {
    /// The key as written in `[plant]` (without `plant.`).
    pub name: &'static str,
    /// SI unit of the value.
    pub unit: &'static str,
    /// The valid range as the robot file checks it, in the notation of `docs/scenarios.md`.
    pub valid: &'static str,
    /// The robot-file key set (`with_scalar` spelling), `cables[*]` for both cables.
    pub robot_key: &'static str,
    pub op: PlantOp,
    /// What it is, for the documentation.
    pub meaning: &'static str,
}

pub(super) const fn set(
    name: &'static str,
    unit: &'static str,
    valid: &'static str,
    robot_key: &'static str,
    meaning: &'static str,
) -> PlantKey {
    PlantKey {
        name,
        unit,
        valid,
        robot_key,
        op: PlantOp::Set,
        meaning,
    }
}

pub(super) const ARM_KEYS: [PlantKey; 10] = [
    set(
        "payload_mass_kg",
        "kg",
        "finite > 0",
        "payload.mass_kg",
        "payload mass `M`",
    ),
    set(
        "link1_mass_kg",
        "kg",
        "finite > 0",
        "arm.link1_mass_kg",
        "link 1 mass `m1`",
    ),
    set(
        "link2_mass_kg",
        "kg",
        "finite > 0",
        "arm.link2_mass_kg",
        "link 2 mass `m2`",
    ),
    set(
        "link1_inertia_o_kgm2",
        "kg m^2",
        "finite > 0, ≥ m1 zG1^2",
        "arm.link1_inertia_o_kgm2",
        "link 1 inertia about O `I1_O`",
    ),
    set(
        "link2_inertia_g_kgm2",
        "kg m^2",
        "finite > 0",
        "arm.link2_inertia_g_kgm2",
        "link 2 inertia about its centre of gravity `I2_G2`",
    ),
    set(
        "link1_cog_m",
        "m",
        "finite ≥ 0, ≤ link1_length_m",
        "arm.link1_cog_m",
        "link 1 centre of gravity from O `zG1`",
    ),
    set(
        "link2_cog_m",
        "m",
        "finite ≥ 0, ≤ link2_length_m",
        "arm.link2_cog_m",
        "link 2 centre of gravity from the elbow `zG2`",
    ),
    set(
        "link1_length_m",
        "m",
        "finite > 0",
        "arm.link1_length_m",
        "link 1 length `z1`",
    ),
    set(
        "link2_length_m",
        "m",
        "finite > 0",
        "arm.link2_length_m",
        "link 2 length `z2`",
    ),
    set(
        "elbow_encoder_mass_kg",
        "kg",
        "finite ≥ 0",
        "arm.elbow_encoder_mass_kg",
        "point mass at the elbow `m_enc2`",
    ),
];

/// The keys of one cable: `cable_FIELD` in `[plant]` sets it on every cable, `cables.I.FIELD` on
/// cable `I` (the robot file's `cables[I]`), which wins over `cable_FIELD` for that cable.
pub const CABLE_FIELDS: [CableField; 10] = [
    CableField {
        field: "youngs_modulus_pa",
        unit: "Pa",
        valid: "finite > 0",
        robot_key: "youngs_modulus_pa",
        op: PlantOp::Set,
        meaning: "Young's modulus `E`",
    },
    CableField {
        field: "damping_ns_per_m",
        unit: "N s/m",
        valid: "finite ≥ 0",
        robot_key: "damping_ns_per_m",
        op: PlantOp::Set,
        meaning: "cable damping `c_i`",
    },
    CableField {
        field: "route_length_m",
        unit: "m",
        valid: "finite ≥ 0",
        robot_key: "route_length_m",
        op: PlantOp::Set,
        meaning: "fixed run from the drive pulley to the exit point",
    },
    CableField {
        field: "exit_offset_x_m",
        unit: "m",
        valid: "finite",
        robot_key: "exit_point_m[0]",
        op: PlantOp::Offset,
        meaning: "added to the exit point's x (a mounting tolerance)",
    },
    CableField {
        field: "exit_offset_y_m",
        unit: "m",
        valid: "finite",
        robot_key: "exit_point_m[1]",
        op: PlantOp::Offset,
        meaning: "added to the exit point's y (a mounting tolerance)",
    },
    CableField {
        field: "pulley_radius_m",
        unit: "m",
        valid: "finite > 0",
        robot_key: "pulley_radius_m",
        op: PlantOp::Set,
        meaning: "drive pulley radius `r_i`",
    },
    CableField {
        field: "pulley_inertia_kgm2",
        unit: "kg m^2",
        valid: "finite > 0",
        robot_key: "pulley_inertia_kgm2",
        op: PlantOp::Set,
        meaning: "drive pulley and rotor inertia `J_i`",
    },
    CableField {
        field: "drive_coulomb_friction_nm",
        unit: "N m",
        valid: "[0, 100]",
        robot_key: "drive_coulomb_friction_nm",
        op: PlantOp::Set,
        meaning: "dry (Coulomb) friction of the drive",
    },
    CableField {
        field: "drive_stiction_nm",
        unit: "N m",
        valid: "0 or [drive_coulomb_friction_nm, 100]",
        robot_key: "drive_stiction_nm",
        op: PlantOp::Set,
        meaning: "breakaway friction of the drive (0: at the Coulomb level)",
    },
    CableField {
        field: "guide_pulley_radius_m",
        unit: "m",
        valid: "[0, 0.1]",
        robot_key: "guide_pulley_radius_m",
        op: PlantOp::Set,
        meaning: "guide pulley radius at the exit point (0: a point exit)",
    },
];

/// One per-cable key of the `[plant]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CableField {
    /// The field name (`cable_` + it sets every cable, `cables.I.` + it cable `I`).
    pub field: &'static str,
    /// SI unit of the value.
    pub unit: &'static str,
    /// The valid range as the robot file checks it.
    pub valid: &'static str,
    /// The robot-file key within `cables[i]` (`with_scalar` spelling).
    pub robot_key: &'static str,
    pub op: PlantOp,
    /// What it is, for the documentation.
    pub meaning: &'static str,
}

/// The per-cable field `field`, if it is one.
pub fn cable_field(field: &str) -> Option<&'static CableField> {
    CABLE_FIELDS.iter().find(|f| f.field == field)
}

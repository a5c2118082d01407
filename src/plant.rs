//! The `[plant]` table: changes to the simulated machine only. The planner and the controller keep
//! the scenario's `robot` (with `[overrides]`); the world and the encoders are built from
//! `plant_robot` (default: the same file) with `[overrides]` and then `[plant]` applied.
//!
//! Every key is a scalar, so `taut sweep --vary plant.KEY=a..b:n` can vary it. [`PLANT_KEYS`] is
//! the one table of (plant key -> robot-file key(s)); every value is set and validated through
//! [`RobotParams::with_scalar`] under the plant key (`` `plant.payload_mass_kg` = -1: must be a
//! finite number > 0 ``). See `docs/scenarios.md`.

use std::collections::BTreeMap;
use taut_robot::params::RobotParams;
use taut_robot::FieldError;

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

const fn set(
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

const fn offset(name: &'static str, robot_key: &'static str, meaning: &'static str) -> PlantKey {
    PlantKey {
        name,
        unit: "m",
        valid: "finite",
        robot_key,
        op: PlantOp::Offset,
        meaning,
    }
}

/// Per-cable keys: `(suffix, unit, valid, robot-file cable key, meaning)`. Each gives three plant
/// keys: `cable_SUFFIX` (both cables), `cable1_SUFFIX` (`cables[0]`), `cable2_SUFFIX` (`cables[1]`).
macro_rules! cable_keys {
    ($( ($suffix:literal, $unit:literal, $valid:literal, $key:literal, $op:ident, $meaning:literal) ),* $(,)?) => {
        [$(
            cable_key!("cable_", $suffix, $unit, $valid, "cables[*].", $key, $op, $meaning),
            cable_key!("cable1_", $suffix, $unit, $valid, "cables[0].", $key, $op, $meaning),
            cable_key!("cable2_", $suffix, $unit, $valid, "cables[1].", $key, $op, $meaning),
        )*]
    };
}

macro_rules! cable_key {
    ($prefix:literal, $suffix:literal, $unit:literal, $valid:literal, $cable:literal, $key:literal, Set, $meaning:literal) => {
        set(
            concat!($prefix, $suffix),
            $unit,
            $valid,
            concat!($cable, $key),
            $meaning,
        )
    };
    ($prefix:literal, $suffix:literal, $unit:literal, $valid:literal, $cable:literal, $key:literal, Offset, $meaning:literal) => {
        offset(concat!($prefix, $suffix), concat!($cable, $key), $meaning)
    };
}

const ARM_KEYS: [PlantKey; 10] = [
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

const CABLE_PLANT_KEYS: [PlantKey; 30] = cable_keys![
    (
        "youngs_modulus_pa",
        "Pa",
        "finite > 0",
        "youngs_modulus_pa",
        Set,
        "Young's modulus `E`"
    ),
    (
        "damping_ns_per_m",
        "N s/m",
        "finite ≥ 0",
        "damping_ns_per_m",
        Set,
        "cable damping `c_i`"
    ),
    (
        "route_length_m",
        "m",
        "finite ≥ 0",
        "route_length_m",
        Set,
        "fixed run from the drive pulley to the exit point"
    ),
    (
        "exit_offset_x_m",
        "m",
        "finite",
        "exit_point_m[0]",
        Offset,
        "added to the exit point's x (a mounting tolerance)"
    ),
    (
        "exit_offset_y_m",
        "m",
        "finite",
        "exit_point_m[1]",
        Offset,
        "added to the exit point's y (a mounting tolerance)"
    ),
    (
        "pulley_radius_m",
        "m",
        "finite > 0",
        "pulley_radius_m",
        Set,
        "drive pulley radius `r_i`"
    ),
    (
        "pulley_inertia_kgm2",
        "kg m^2",
        "finite > 0",
        "pulley_inertia_kgm2",
        Set,
        "drive pulley and rotor inertia `J_i`"
    ),
    (
        "drive_coulomb_friction_nm",
        "N m",
        "[0, 100]",
        "drive_coulomb_friction_nm",
        Set,
        "dry (Coulomb) friction of the drive"
    ),
    (
        "drive_stiction_nm",
        "N m",
        "0 or [drive_coulomb_friction_nm, 100]",
        "drive_stiction_nm",
        Set,
        "breakaway friction of the drive (0: at the Coulomb level)"
    ),
    (
        "guide_pulley_radius_m",
        "m",
        "[0, 0.1]",
        "guide_pulley_radius_m",
        Set,
        "guide pulley radius at the exit point (0: a point exit)"
    ),
];

/// `drive_coulomb_friction_nm` without a cable prefix: both drives.
const BOTH_DRIVES: PlantKey = set(
    "drive_coulomb_friction_nm",
    "N m",
    "[0, 100]",
    "cables[*].drive_coulomb_friction_nm",
    "dry (Coulomb) friction of both drives (as `cable_drive_coulomb_friction_nm`)",
);

/// Every key of the `[plant]` table, in the order they are applied: the arm and payload, then per
/// cable (both-cable keys before the per-cable keys, which win over them).
pub fn plant_keys() -> &'static [PlantKey] {
    static KEYS: std::sync::OnceLock<Vec<PlantKey>> = std::sync::OnceLock::new();
    KEYS.get_or_init(|| {
        let mut v: Vec<PlantKey> = ARM_KEYS.to_vec();
        v.push(BOTH_DRIVES);
        // both-cable keys first, then cable 1, then cable 2
        for prefix in ["cable_", "cable1_", "cable2_"] {
            v.extend(CABLE_PLANT_KEYS.iter().filter(|k| k.name.starts_with(prefix)));
        }
        v
    })
}

/// The plant key `name`, if it is one.
pub fn plant_key(name: &str) -> Option<&'static PlantKey> {
    plant_keys().iter().find(|k| k.name == name)
}

/// Largest magnitude of a `[plant]` value, in its unit (far beyond any machine, yet far from
/// where `f64` arithmetic in the simulation overflows).
pub const MAX_MAGNITUDE: f64 = 1e12;
/// Smallest nonzero magnitude of a `[plant]` value, in its unit.
pub const MIN_MAGNITUDE: f64 = 1e-12;

/// The `[plant]` table as written: plant key -> value. Unknown keys are reported by
/// [`PlantSpec::apply`] with the list of valid ones.
#[derive(Debug, Clone, PartialEq, Default, serde::Deserialize)]
#[serde(transparent)]
pub struct PlantSpec(pub BTreeMap<String, f64>);

impl PlantSpec {
    /// Nothing set: the plant is the robot.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// `params` (the plant robot file with `[overrides]` applied) with every key of this table set,
    /// each through [`RobotParams::with_scalar`] with errors under `plant.KEY`.
    ///
    /// A per-cable key wins over a both-cable key for its cable. Keys whose validity depends on
    /// another key being set first (a centre of gravity on a link made shorter, a breakaway above a
    /// raised Coulomb level) are applied in whatever order makes them valid: every pending key is
    /// tried, the ones that fail are tried again once another one has gone in, and if none goes in
    /// the first failure (in [`plant_keys`] order) is the error.
    pub fn apply(&self, params: &RobotParams) -> Result<RobotParams, FieldError> {
        // unknown keys first, with the list of valid ones
        if let Some((name, v)) = self.0.iter().find(|(n, _)| plant_key(n).is_none()) {
            return Err(FieldError::new(
                format!("plant.{name}"),
                v,
                format!(
                    "not a [plant] key; valid: {}",
                    plant_keys().iter().map(|k| k.name).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        // one assignment per concrete robot-file key: (robot key, value, plant key, value written)
        let mut assign: Vec<(String, f64, String, f64)> = Vec::new();
        for key in plant_keys() {
            let Some(&v) = self.0.get(key.name) else {
                continue;
            };
            let user = format!("plant.{}", key.name);
            if !v.is_finite() {
                return Err(FieldError::new(user, v, "must be a finite number"));
            }
            if v.abs() > MAX_MAGNITUDE || (v != 0.0 && v.abs() < MIN_MAGNITUDE) {
                return Err(FieldError::new(
                    user,
                    short_number(v),
                    format!(
                        "is outside what taut simulates: magnitudes from {MIN_MAGNITUDE:e} to {MAX_MAGNITUDE:e} {} (or 0 where \
                         the key allows it); valid: {}",
                        key.unit, key.valid
                    ),
                ));
            }
            let cables: Vec<(Option<usize>, String)> = match key.robot_key.strip_prefix("cables[*].") {
                Some(field) => (0..2)
                    .map(|i| (Some(i), format!("cables[{i}].{field}")))
                    .collect(),
                None => {
                    let i = if key.robot_key.starts_with("cables[0].") {
                        Some(0)
                    } else if key.robot_key.starts_with("cables[1].") {
                        Some(1)
                    } else {
                        None
                    };
                    vec![(i, key.robot_key.to_string())]
                }
            };
            for (i, robot_key) in cables {
                let value = match key.op {
                    PlantOp::Set => v,
                    PlantOp::Offset => {
                        let c = &params.cables[i.expect("offsets are cable keys")];
                        let axis = if robot_key.ends_with("[0]") { 0 } else { 1 };
                        c.exit_point_m[axis] + v
                    }
                };
                // a later (more specific) key replaces an earlier assignment of the same field
                assign.retain(|(k, ..)| k != &robot_key);
                assign.push((robot_key, value, user.clone(), v));
            }
        }
        let mut p = params.clone();
        let mut pending = assign;
        while !pending.is_empty() {
            let before = pending.len();
            let mut failed = Vec::new();
            let mut first_err = None;
            for (key, value, user, written) in pending {
                match p.with_scalar(&key, value, &user) {
                    Ok(q) => p = q,
                    Err(e) => {
                        first_err.get_or_insert_with(|| under_plant_key(e, &user, written));
                        failed.push((key, value, user, written));
                    }
                }
            }
            if let Some(e) = first_err {
                if failed.len() == before {
                    // no key went in: none of the remaining ones can
                    return Err(e);
                }
            }
            pending = failed;
        }
        Ok(p)
    }
}

/// A number as a message shows it: shortest form, scientific when that is long (`1e300`, not
/// 301 digits).
pub fn short_number(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() > 16 || (v != 0.0 && !(1e-4..1e6).contains(&v.abs())) {
        format!("{v:e}")
    } else {
        plain
    }
}

/// An error from setting the plant key `user` to `written`, reported under that key with the
/// value as written: a rule that involves another robot-file key (an inertia below `m zG^2`, a
/// centre of gravity beyond a link, coincident exits) names that key as the rule it breaks.
fn under_plant_key(e: FieldError, user: &str, written: f64) -> FieldError {
    let value = short_number(written);
    if e.key == user {
        return FieldError::new(user, value, e.reason);
    }
    let shown = match e.value.parse::<f64>() {
        Ok(x) => short_number(x),
        Err(_) => e.value.chars().take(60).collect(),
    };
    FieldError::new(
        user,
        value,
        format!(
            "with it the simulated robot breaks a rule of its robot file: `{}` = {shown}: {}",
            e.key, e.reason
        ),
    )
}

//! Robot parameters as written in a robot TOML file (every key carries its unit), and their
//! validation. See `assets/robots/padova_2cable.toml` for the reference machine.

use crate::bounds::{RawBounds, TensionBounds};
use crate::error::{Result, RobotError};
use crate::field::FieldError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Which of the two inverse-kinematics solutions the passive arm takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ElbowBranch {
    /// `phi2r = phi2 - phi1 = +acos(...) > 0`: the elbow lies clockwise of the line O->P
    /// (on the -X side when P is below O).
    Positive,
    /// `phi2r < 0`: the mirror branch.
    Negative,
}

impl ElbowBranch {
    /// `+1` or `-1`, the sign of `phi2r`.
    pub fn sign(self) -> f64 {
        match self {
            ElbowBranch::Positive => 1.0,
            ElbowBranch::Negative => -1.0,
        }
    }
}

/// The rectangular base polygon, centred at the origin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseParams {
    /// `L_B`, extent along X, m.
    pub width_m: f64,
    /// `L_A`, extent along Y, m.
    pub height_m: f64,
}

/// The passive two-link arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmParams {
    /// Base joint O, m.
    pub base_joint_m: [f64; 2],
    pub elbow_branch: ElbowBranch,
    /// `z1`, m.
    pub link1_length_m: f64,
    /// `z2`, m.
    pub link2_length_m: f64,
    /// `zG1`, distance of link 1's centre of gravity from O, m.
    pub link1_cog_m: f64,
    /// `zG2`, distance of link 2's centre of gravity from the elbow E, m.
    pub link2_cog_m: f64,
    /// `m1`, kg.
    pub link1_mass_kg: f64,
    /// `m2`, kg.
    pub link2_mass_kg: f64,
    /// `m_enc2`, point mass at the elbow, kg.
    pub elbow_encoder_mass_kg: f64,
    /// `I1_O`, link 1 about O, kg m^2.
    pub link1_inertia_o_kgm2: f64,
    /// `I2_G2`, link 2 about its centre of gravity, kg m^2.
    pub link2_inertia_g_kgm2: f64,
    /// Counts per revolution of the link encoders (on `phi1` and on `phi2r`).
    pub link_encoder_counts_per_rev: u32,
}

/// The payload disk at the tool centre point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadParams {
    /// `M`, kg.
    pub mass_kg: f64,
    /// Disk radius, m (drawing and spin inertia only).
    pub disk_radius_m: f64,
}

/// One cable with its guide point, drive pulley and motor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableParams {
    pub name: String,
    /// `A_i`, the cable exit (guide pulley), m.
    pub exit_point_m: [f64; 2],
    /// `l_route_i`, fixed run from the drive pulley to `A_i`, m.
    pub route_length_m: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Cable diameter, m.
    pub diameter_m: f64,
    /// Cable damping `c_i` in `tau = k e + c ed`, N s/m.
    pub damping_ns_per_m: f64,
    /// `r_i`, m.
    pub pulley_radius_m: f64,
    /// `J_i`, kg m^2.
    pub pulley_inertia_kgm2: f64,
    /// `cv_i`, N m s.
    pub pulley_damping_nms: f64,
    /// `|u_i| <= motor_torque_max_nm`, N m.
    pub motor_torque_max_nm: f64,
    /// Rated (continuous) torque, N m, reported only.
    pub motor_rated_torque_nm: f64,
    /// Rated speed, rpm, reported only.
    pub motor_rated_speed_rpm: f64,
    /// Counts per revolution of the motor encoder.
    pub motor_encoder_counts_per_rev: u32,
    /// Dry (Coulomb) friction of the drive (pulley, motor, bearings), N m (default 0: none;
    /// valid [0, 100]). Simulated world only (taut-sim `friction.rs`); the controller never sees it.
    #[serde(default)]
    pub drive_coulomb_friction_nm: f64,
    /// Breakaway (static) friction of the drive, N m (default 0: breakaway at the Coulomb level;
    /// valid 0 or [drive_coulomb_friction_nm, 100]). World only.
    #[serde(default)]
    pub drive_stiction_nm: f64,
    /// Radius `rho` of the guide pulley centred at `exit_point_m`, m (default 0: today's point
    /// exit; valid [0, 0.1]). World only: the cable wraps it and leaves at the tangent point.
    #[serde(default)]
    pub guide_pulley_radius_m: f64,
    /// Direction in which the cable from the drive arrives onto the guide pulley, degrees from +X
    /// (default -90: straight down, from a drive above the guide; valid [-180, 180]). The cable
    /// turns around the guide towards the base centroid (the sense is derived, not a key).
    #[serde(default = "default_guide_arrival_deg")]
    pub guide_arrival_deg: f64,
    /// Tension ratio across the guide pulley, flipping with the direction of cable motion
    /// (default 1: lossless; valid (0, 1]). World only.
    #[serde(default = "one")]
    pub guide_pulley_efficiency: f64,
}

fn default_guide_arrival_deg() -> f64 {
    -90.0
}

fn one() -> f64 {
    1.0
}

impl CableParams {
    /// Cross-section `A = pi d^2 / 4`, m^2.
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m * self.diameter_m / 4.0
    }
    /// Axial rigidity `E A`, N.
    pub fn axial_rigidity_n(&self) -> f64 {
        self.youngs_modulus_pa * self.area_m2()
    }
    /// Stiffness `k = E A / l_free` of a free length, N/m.
    pub fn stiffness_npm(&self, free_length_m: f64) -> f64 {
        self.axial_rigidity_n() / free_length_m
    }
}

/// Every parameter of a robot file. `L` is the type of the `[limits]` table: the validated
/// [`TensionBounds`] (the default, and the only one outside this module) or, while a file is read,
/// the table as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotParams<L = TensionBounds> {
    pub name: String,
    /// g, m/s^2, along -Y.
    pub gravity_mps2: f64,
    pub base: BaseParams,
    pub arm: ArmParams,
    pub payload: PayloadParams,
    /// The admissible tensions (docs/model.md eq. 5).
    pub limits: L,
    /// Exactly two cables.
    pub cables: Vec<CableParams>,
}

fn bad(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> FieldError {
    FieldError::new(key, value, reason)
}

pub(crate) fn positive(key: &str, v: f64) -> std::result::Result<f64, FieldError> {
    FieldError::positive(key, v)
}

fn non_negative(key: &str, v: f64) -> std::result::Result<f64, FieldError> {
    FieldError::non_negative(key, v)
}

pub(crate) fn finite_point(key: &str, p: [f64; 2]) -> std::result::Result<(), FieldError> {
    if !p[0].is_finite() || !p[1].is_finite() {
        return Err(bad(
            key,
            format!("[{}, {}]", p[0], p[1]),
            "coordinates must be finite numbers",
        ));
    }
    Ok(())
}

/// The non-ideal drive and guide keys of one cable (units and ranges on [`CableParams`]).
fn check_plant_keys(c: &CableParams, k: &dyn Fn(&str) -> String) -> std::result::Result<(), FieldError> {
    let within = |key: &str, v: f64, lo: f64, hi: f64, open_lo: bool| {
        let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
        let l = if open_lo { "(" } else { "[" };
        if ok {
            Ok(())
        } else {
            Err(bad(&k(key), v, format!("must be in {l}{lo}, {hi}]")))
        }
    };
    within(
        "drive_coulomb_friction_nm",
        c.drive_coulomb_friction_nm,
        0.0,
        100.0,
        false,
    )?;
    within("drive_stiction_nm", c.drive_stiction_nm, 0.0, 100.0, false)?;
    if c.drive_stiction_nm != 0.0 && c.drive_stiction_nm < c.drive_coulomb_friction_nm {
        return Err(bad(
            &k("drive_stiction_nm"),
            c.drive_stiction_nm,
            format!(
                "the breakaway friction must be 0 (none above Coulomb) or >= drive_coulomb_friction_nm = {} N m",
                c.drive_coulomb_friction_nm
            ),
        ));
    }
    within("guide_pulley_radius_m", c.guide_pulley_radius_m, 0.0, 0.1, false)?;
    within("guide_arrival_deg", c.guide_arrival_deg, -180.0, 180.0, false)?;
    within(
        "guide_pulley_efficiency",
        c.guide_pulley_efficiency,
        0.0,
        1.0,
        true,
    )
}

/// A robot file's text and its name for messages. Only a regular file of at most 1 MiB is read
/// (a robot file is a few kilobytes): a device such as `/dev/zero`, a FIFO or a huge file is
/// refused before reading, never read until memory runs out or waited on.
pub(crate) fn read_robot_file(path: &Path) -> Result<(String, String)> {
    use std::io::Read;
    const MAX_BYTES: u64 = 1 << 20;
    let file = path.display().to_string();
    let io = |reason: String| RobotError::Io {
        file: file.clone(),
        reason,
    };
    let check = |m: &std::fs::Metadata| {
        if m.is_dir() {
            Err(io("it is a folder".into()))
        } else if !m.is_file() {
            Err(io("it is not a regular file (a device, FIFO or socket)".into()))
        } else if m.len() > MAX_BYTES {
            Err(io(format!(
                "it is {} bytes, more than the {MAX_BYTES} bytes a robot file may have",
                m.len()
            )))
        } else {
            Ok(())
        }
    };
    // the path's metadata first, so that a FIFO is never opened (which would wait for a writer)
    check(&std::fs::metadata(path).map_err(|e| io(e.to_string()))?)?;
    let f = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    check(&f.metadata().map_err(|e| io(e.to_string()))?)?;
    let mut bytes = Vec::new();
    f.take(MAX_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(io(format!("it grew beyond {MAX_BYTES} bytes while it was read")));
    }
    let text = String::from_utf8(bytes).map_err(|_| io("it is not UTF-8 text".into()))?;
    Ok((text, file))
}

/// Every key of the `i`-th `[[cables]]` table (shared by every robot kind of the family).
pub(crate) fn check_cable(i: usize, c: &CableParams) -> std::result::Result<(), FieldError> {
    let k = |s: &str| format!("cables[{i}].{s}");
    finite_point(&k("exit_point_m"), c.exit_point_m)?;
    non_negative(&k("route_length_m"), c.route_length_m)?;
    positive(&k("youngs_modulus_pa"), c.youngs_modulus_pa)?;
    positive(&k("diameter_m"), c.diameter_m)?;
    non_negative(&k("damping_ns_per_m"), c.damping_ns_per_m)?;
    positive(&k("pulley_radius_m"), c.pulley_radius_m)?;
    positive(&k("pulley_inertia_kgm2"), c.pulley_inertia_kgm2)?;
    non_negative(&k("pulley_damping_nms"), c.pulley_damping_nms)?;
    positive(&k("motor_torque_max_nm"), c.motor_torque_max_nm)?;
    positive(&k("motor_rated_torque_nm"), c.motor_rated_torque_nm)?;
    positive(&k("motor_rated_speed_rpm"), c.motor_rated_speed_rpm)?;
    if c.motor_encoder_counts_per_rev == 0 {
        return Err(bad(&k("motor_encoder_counts_per_rev"), 0, "must be >= 1"));
    }
    check_plant_keys(c, &k)
}

impl RobotParams<RawBounds> {
    /// The parameters with the `[limits]` table checked into [`TensionBounds`].
    fn checked(self) -> std::result::Result<RobotParams, FieldError> {
        let limits = self.limits.bounds()?;
        Ok(RobotParams {
            name: self.name,
            gravity_mps2: self.gravity_mps2,
            base: self.base,
            arm: self.arm,
            payload: self.payload,
            limits,
            cables: self.cables,
        })
    }
}

impl RobotParams {
    /// Parse a robot file's text; `file` names it in error messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        let raw: RobotParams<RawBounds> = toml::from_str(text).map_err(|e| RobotError::Syntax {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        let params = raw.checked().map_err(|field| RobotError::param(file, field))?;
        params.validate(file)?;
        Ok(params)
    }

    /// Read and validate a robot file.
    pub fn load(path: &Path) -> Result<Self> {
        let (text, file) = read_robot_file(path)?;
        Self::from_toml_str(&text, &file)
    }

    /// Check every physical constraint; the error names the file, the key, the value and what is
    /// valid. (The tension bounds are valid by construction.)
    pub fn validate(&self, file: &str) -> Result<()> {
        self.check().map_err(|field| RobotError::param(file, field))
    }

    /// Check every physical constraint but the tension bounds (valid by construction).
    pub fn check(&self) -> std::result::Result<(), FieldError> {
        positive("gravity_mps2", self.gravity_mps2)?;
        positive("base.width_m", self.base.width_m)?;
        positive("base.height_m", self.base.height_m)?;
        let a = &self.arm;
        finite_point("arm.base_joint_m", a.base_joint_m)?;
        positive("arm.link1_length_m", a.link1_length_m)?;
        positive("arm.link2_length_m", a.link2_length_m)?;
        non_negative("arm.link1_cog_m", a.link1_cog_m)?;
        non_negative("arm.link2_cog_m", a.link2_cog_m)?;
        for (n, cog, length) in [
            (1, a.link1_cog_m, a.link1_length_m),
            (2, a.link2_cog_m, a.link2_length_m),
        ] {
            if cog > length {
                return Err(bad(
                    &format!("arm.link{n}_cog_m"),
                    cog,
                    format!("must lie on link {n}: 0 <= link{n}_cog_m <= link{n}_length_m = {length}"),
                ));
            }
        }
        positive("arm.link1_mass_kg", a.link1_mass_kg)?;
        positive("arm.link2_mass_kg", a.link2_mass_kg)?;
        non_negative("arm.elbow_encoder_mass_kg", a.elbow_encoder_mass_kg)?;
        positive("arm.link1_inertia_o_kgm2", a.link1_inertia_o_kgm2)?;
        positive("arm.link2_inertia_g_kgm2", a.link2_inertia_g_kgm2)?;
        // Parallel-axis theorem: the inertia about O is at least m1 zG1^2.
        let i1_min = a.link1_mass_kg * a.link1_cog_m * a.link1_cog_m;
        if a.link1_inertia_o_kgm2 < i1_min {
            return Err(bad("arm.link1_inertia_o_kgm2",
                a.link1_inertia_o_kgm2,
                format!(
                    "the inertia about O cannot be below m1 zG1^2 = {i1_min:.5} kg m^2 (parallel-axis theorem)"
                ),
            ));
        }
        if a.link_encoder_counts_per_rev == 0 {
            return Err(bad("arm.link_encoder_counts_per_rev", 0, "must be >= 1"));
        }
        positive("payload.mass_kg", self.payload.mass_kg)?;
        positive("payload.disk_radius_m", self.payload.disk_radius_m)?;
        if self.cables.len() != 2 {
            return Err(bad(
                "cables",
                format!("{} entries", self.cables.len()),
                "this robot model needs exactly two [[cables]] tables",
            ));
        }
        let (hw, hh) = (self.base.width_m / 2.0, self.base.height_m / 2.0);
        let inside = |p: [f64; 2]| p[0].abs() <= hw * (1.0 + 1e-9) && p[1].abs() <= hh * (1.0 + 1e-9);
        if !inside(a.base_joint_m) {
            return Err(bad(
                "arm.base_joint_m",
                format!("[{}, {}]", a.base_joint_m[0], a.base_joint_m[1]),
                format!("the base joint must lie on or inside the base polygon |x| <= {hw}, |y| <= {hh}"),
            ));
        }
        // The arm must reach the polygon's centre region: at least the centroid.
        let reach = a.link1_length_m + a.link2_length_m;
        let dist = (a.base_joint_m[0].powi(2) + a.base_joint_m[1].powi(2)).sqrt();
        if dist >= reach {
            return Err(bad(
                "arm.base_joint_m",
                format!("[{}, {}]", a.base_joint_m[0], a.base_joint_m[1]),
                format!(
                    "the arm (reach {reach} m) cannot reach the base polygon's centroid, {dist:.4} m away"
                ),
            ));
        }
        for (i, c) in self.cables.iter().enumerate() {
            check_cable(i, c)?;
        }
        let (p1, p2) = (self.cables[0].exit_point_m, self.cables[1].exit_point_m);
        let sep = ((p1[0] - p2[0]).powi(2) + (p1[1] - p2[1]).powi(2)).sqrt();
        if sep < 1e-6 {
            return Err(bad(
                "cables[1].exit_point_m",
                format!("[{}, {}]", p2[0], p2[1]),
                "coincides with cables[0].exit_point_m: the two cable exits must be distinct points",
            ));
        }
        Ok(())
    }
}

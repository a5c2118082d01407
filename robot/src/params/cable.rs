//! One `[[cables]]` table: the cable's exit, its elastic properties, its drive pulley and motor,
//! and the non-ideal drive and guide keys of the simulated machine.

use crate::field::FieldError;
use serde::Serialize;

/// One cable with its guide point, drive pulley and motor (the keys, their defaults and the
/// `[cable_defaults]` they may come from: `read.rs`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CableParams {
    /// Its name in reports, legends and recordings (default `cable N`, N from 1).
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
    pub drive_coulomb_friction_nm: f64,
    /// Breakaway (static) friction of the drive, N m (default 0: breakaway at the Coulomb level;
    /// valid 0 or [drive_coulomb_friction_nm, 100]). World only.
    pub drive_stiction_nm: f64,
    /// Radius `rho` of the guide pulley centred at `exit_point_m`, m (default 0: today's point
    /// exit; valid [0, 0.1]). World only: the cable wraps it and leaves at the tangent point.
    pub guide_pulley_radius_m: f64,
    /// Direction in which the cable from the drive arrives onto the guide pulley, degrees from +X
    /// (default -90: straight down, from a drive above the guide; valid [-180, 180]). The cable
    /// turns around the guide towards the base centroid (the sense is derived, not a key).
    pub guide_arrival_deg: f64,
    /// Tension ratio across the guide pulley, flipping with the direction of cable motion
    /// (default 1: lossless; valid (0, 1]). World only.
    pub guide_pulley_efficiency: f64,
    /// `b_i`, where the cable is attached to a rigid-body payload, in the body frame, m (required
    /// for a body, refused for a point payload, where every cable meets).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attachment_body_m: Option<[f64; 2]>,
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

/// The non-ideal drive and guide keys of one cable (units and ranges on [`CableParams`]).
fn plant_problems(c: &CableParams, k: &dyn Fn(&str) -> String, out: &mut Vec<FieldError>) {
    let within = |key: &str, v: f64, lo: f64, hi: f64, open_lo: bool| {
        let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
        let l = if open_lo { "(" } else { "[" };
        (!ok).then(|| FieldError::new(k(key), v, format!("must be in {l}{lo}, {hi}]")))
    };
    let coulomb = within(
        "drive_coulomb_friction_nm",
        c.drive_coulomb_friction_nm,
        0.0,
        100.0,
        false,
    );
    let stiction = within("drive_stiction_nm", c.drive_stiction_nm, 0.0, 100.0, false);
    let both = coulomb.is_none() && stiction.is_none();
    out.extend(coulomb);
    out.extend(stiction);
    if both && c.drive_stiction_nm != 0.0 && c.drive_stiction_nm < c.drive_coulomb_friction_nm {
        out.push(FieldError::new(
            k("drive_stiction_nm"),
            c.drive_stiction_nm,
            format!(
                "the breakaway friction must be 0 (none above Coulomb) or >= drive_coulomb_friction_nm = {} N m",
                c.drive_coulomb_friction_nm
            ),
        ));
    }
    out.extend(within(
        "guide_pulley_radius_m",
        c.guide_pulley_radius_m,
        0.0,
        0.1,
        false,
    ));
    out.extend(within(
        "guide_arrival_deg",
        c.guide_arrival_deg,
        -180.0,
        180.0,
        false,
    ));
    out.extend(within(
        "guide_pulley_efficiency",
        c.guide_pulley_efficiency,
        0.0,
        1.0,
        true,
    ));
}

/// Every value of the `i`-th `[[cables]]` table that breaks its range, into `out`.
pub(crate) fn problems(i: usize, c: &CableParams, out: &mut Vec<FieldError>) {
    let k = |s: &str| format!("cables[{i}].{s}");
    out.extend(super::finite_point(&k("exit_point_m"), c.exit_point_m).err());
    let positive = |key: &str, v: f64| FieldError::positive(&k(key), v).err();
    let non_negative = |key: &str, v: f64| FieldError::non_negative(&k(key), v).err();
    out.extend(non_negative("route_length_m", c.route_length_m));
    out.extend(positive("youngs_modulus_pa", c.youngs_modulus_pa));
    out.extend(positive("diameter_m", c.diameter_m));
    out.extend(non_negative("damping_ns_per_m", c.damping_ns_per_m));
    out.extend(positive("pulley_radius_m", c.pulley_radius_m));
    out.extend(positive("pulley_inertia_kgm2", c.pulley_inertia_kgm2));
    out.extend(non_negative("pulley_damping_nms", c.pulley_damping_nms));
    out.extend(positive("motor_torque_max_nm", c.motor_torque_max_nm));
    out.extend(positive("motor_rated_torque_nm", c.motor_rated_torque_nm));
    out.extend(positive("motor_rated_speed_rpm", c.motor_rated_speed_rpm));
    if c.motor_encoder_counts_per_rev == 0 {
        out.push(FieldError::new(
            k("motor_encoder_counts_per_rev"),
            0,
            "must be >= 1",
        ));
    }
    plant_problems(c, &k, out);
}

//! `[controller]`: the control structure and its gains, observers and options.

use super::in_range;
use serde::{Deserialize, Serialize};
use taut_robot::FieldError;

/// How the controller closes the loop on the payload (`controller.structure`; the laws:
/// [`crate::controller`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlStructure {
    /// Computed torque on the payload estimate: the commanded tensions are the model's for the
    /// acceleration `xdd_d + K_D (xd_d - xd^) + K_P (x_d - x^)`.
    ComputedTorque,
    /// A collocated pulley-angle loop to the planned free lengths with the planned tensions fed
    /// forward, and a slow task-space loop that moves the pulley targets by the integrated
    /// payload error.
    #[default]
    Cascaded,
}

/// Controller settings (`[controller]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// The control structure (default `cascaded`).
    pub structure: ControlStructure,
    /// Use TCP feedback (default true). `false`: model feed-forward only: the tensions are the
    /// model's eq. 4 along the plan, the TCP is not looked at; the drives' local pulley-angle loop
    /// (below) stays on.
    pub feedback: bool,
    /// `K_P`, s^-2 (default 400; valid [0, 1e6]).
    pub kp_per_s2: f64,
    /// `K_D`, s^-1 (default 40; valid [0, 1e4]).
    pub kd_per_s: f64,
    /// Payload mass of the controller's model, kg (default: the robot file's).
    pub payload_mass_kg: Option<f64>,
    /// Pulley-angle stiffness of the drive loop, N m/rad (default 2; valid [0, 1e4]).
    pub pulley_kp_nm_per_rad: f64,
    /// Pulley-rate damping of the drive loop, N m s/rad (default 0.02; valid [0, 100]).
    pub pulley_kd_nms_per_rad: f64,
    /// Bandwidth of the TCP observer (double pole), rad/s (default 150; valid (0, 0.5 control rate)).
    pub observer_bandwidth_rad_per_s: f64,
    /// Bandwidth of the pulley-rate observers (double pole), rad/s (default 100; valid (0, 0.5 control rate)).
    pub pulley_observer_bandwidth_rad_per_s: f64,
    /// Lowest tension ever commanded, N (default 0; valid [0, 1e4]): cables cannot push.
    pub tension_floor_n: f64,
    /// Fuse the motor encoders into the TCP estimate (default true): the TCP from the cable lengths
    /// the pulleys pay out (with the stretch of the commanded tension), corrected towards the
    /// link-encoder TCP by a first-order low-pass of their difference. `false`: link encoders only.
    pub motor_encoder_fusion: bool,
    /// Time constant of that low-pass, s (default 0.05; valid (0, 100]).
    pub fusion_time_constant_s: f64,
    /// Nominal Coulomb friction of each drive fed forward, N m (default 0: off; valid [0, 10]):
    /// `+F sgn(betad_f)` added to the motor torque when the planned pulley speed `|betad_f|`
    /// exceeds `friction_deadband_radps`, nothing inside the band.
    pub friction_compensation_nm: f64,
    /// Dead band of the friction feed-forward on the planned pulley speed, rad/s (default 0.1;
    /// valid [0, 1e3]).
    pub friction_deadband_radps: f64,
    /// `K_I`, integral gain on the TCP position error, s^-3 (default 0: off; valid [0, 1e6]):
    /// `a += K_I z`, `z = sum T (x_d - x^)`.
    pub ki_per_s3: f64,
    /// Anti-windup clamp of the integral action, m/s^2 (default 1; valid [0, 100]): each
    /// component of `K_I z` is held within `+-integral_limit_mps2` (the integrator stops there).
    pub integral_limit_mps2: f64,
    /// Delay the controller compensates, s (default 0: off; valid [0, 0.1]): the control law is
    /// evaluated for the moment its torque takes effect, `t_k + L`: the reference (feed-forward,
    /// planned tensions, pulley angles) at `t_k + L`, and the TCP and pulley states predicted to it
    /// from the observers, `x_p = x^ + L v^ + L^2/2 a`, `v_p = v^ + L a`. What the controller
    /// believes; the plant's delay is `sim.actuation_delay_ticks` (one tick is `1 / control_rate_hz`).
    pub delay_compensation_s: f64,
    /// Composite damping on the cable stretch rate, N s/m (default 0: off; valid [0, 1e5]): each
    /// drive adds `r c_s (ed_f - ed^)`, the planned stretch rate `ed_f = -e(x_d) . xd_d + r betad_f`
    /// less the estimated `ed^ = -e(x^) . xd^ + r betad^` (the fast, singular-perturbation part of
    /// a composite controller: a damper on the drive-cable modes acting through the motor).
    pub stretch_damping_ns_per_m: f64,
    /// Integral rate of the cascaded structure's task-space loop, 1/s (default 2; valid
    /// [0, 1e3]): the pulley targets are those of `x_d + dx`, `dx += T w_i (x_d - x^)`.
    pub cascade_integral_rate_per_s: f64,
    /// Proportional part of that loop, dimensionless (default 0.5; valid [0, 10]): the targets are
    /// those of `x_d + dx + k_p (x_d - x^)`.
    pub cascade_proportional_gain: f64,
    /// Anti-windup clamp of the cascaded loop's correction, m (default 0.02; valid [0, 1]): each
    /// component of `dx` is held within `+-cascade_correction_limit_m`.
    pub cascade_correction_limit_m: f64,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            feedback: true,
            kp_per_s2: 400.0,
            kd_per_s: 40.0,
            payload_mass_kg: None,
            pulley_kp_nm_per_rad: 2.0,
            pulley_kd_nms_per_rad: 0.02,
            observer_bandwidth_rad_per_s: 150.0,
            pulley_observer_bandwidth_rad_per_s: 100.0,
            tension_floor_n: 0.0,
            motor_encoder_fusion: true,
            fusion_time_constant_s: 0.05,
            friction_compensation_nm: 0.0,
            friction_deadband_radps: 0.1,
            ki_per_s3: 0.0,
            integral_limit_mps2: 1.0,
            delay_compensation_s: 0.0,
            stretch_damping_ns_per_m: 0.0,
            structure: ControlStructure::Cascaded,
            cascade_integral_rate_per_s: 2.0,
            cascade_proportional_gain: 0.5,
            cascade_correction_limit_m: 0.02,
        }
    }
}

impl ControllerConfig {
    /// Check every key, with the observer bandwidths bounded by half the control rate `rate_hz`
    /// (`bandwidth <= control_rate_hz / 2`, i.e. `bandwidth T <= 0.5`).
    pub(super) fn check(&self, rate_hz: f64) -> Result<(), FieldError> {
        in_range("controller.kp_per_s2", self.kp_per_s2, 0.0, 1e6, false)?;
        in_range("controller.kd_per_s", self.kd_per_s, 0.0, 1e4, false)?;
        in_range(
            "controller.stretch_damping_ns_per_m",
            self.stretch_damping_ns_per_m,
            0.0,
            1e5,
            false,
        )?;
        if let Some(m) = self.payload_mass_kg {
            in_range("controller.payload_mass_kg", m, 0.0, 1e4, true)?;
        }
        in_range(
            "controller.pulley_kp_nm_per_rad",
            self.pulley_kp_nm_per_rad,
            0.0,
            1e4,
            false,
        )?;
        in_range(
            "controller.pulley_kd_nms_per_rad",
            self.pulley_kd_nms_per_rad,
            0.0,
            100.0,
            false,
        )?;
        let nyq = 0.5 * rate_hz;
        in_range(
            "controller.observer_bandwidth_rad_per_s",
            self.observer_bandwidth_rad_per_s,
            0.0,
            nyq,
            true,
        )?;
        in_range(
            "controller.pulley_observer_bandwidth_rad_per_s",
            self.pulley_observer_bandwidth_rad_per_s,
            0.0,
            nyq,
            true,
        )?;
        in_range(
            "controller.tension_floor_n",
            self.tension_floor_n,
            0.0,
            1e4,
            false,
        )?;
        in_range(
            "controller.fusion_time_constant_s",
            self.fusion_time_constant_s,
            0.0,
            100.0,
            true,
        )?;
        let c = "controller.";
        for (key, v, hi) in [
            ("friction_compensation_nm", self.friction_compensation_nm, 10.0),
            ("friction_deadband_radps", self.friction_deadband_radps, 1e3),
            ("ki_per_s3", self.ki_per_s3, 1e6),
            ("integral_limit_mps2", self.integral_limit_mps2, 100.0),
            ("delay_compensation_s", self.delay_compensation_s, 0.1),
            (
                "cascade_integral_rate_per_s",
                self.cascade_integral_rate_per_s,
                1e3,
            ),
            ("cascade_proportional_gain", self.cascade_proportional_gain, 10.0),
            ("cascade_correction_limit_m", self.cascade_correction_limit_m, 1.0),
        ] {
            in_range(&format!("{c}{key}"), v, 0.0, hi, false)?;
        }
        self.check_structure()
    }

    /// A key of the other structure set to anything but its default is an error (it would be
    /// ignored).
    fn check_structure(&self) -> Result<(), FieldError> {
        let d = ControllerConfig::default();
        let (keys, other, hint): (&[(&str, f64, f64)], _, _) = match self.structure {
            ControlStructure::Cascaded => (
                &[
                    ("kp_per_s2", self.kp_per_s2, d.kp_per_s2),
                    ("kd_per_s", self.kd_per_s, d.kd_per_s),
                    ("ki_per_s3", self.ki_per_s3, d.ki_per_s3),
                    (
                        "integral_limit_mps2",
                        self.integral_limit_mps2,
                        d.integral_limit_mps2,
                    ),
                ],
                "computed_torque",
                "the cascaded structure (the default) corrects its pulley targets with the \
                 cascade_* keys",
            ),
            ControlStructure::ComputedTorque => (
                &[
                    (
                        "cascade_integral_rate_per_s",
                        self.cascade_integral_rate_per_s,
                        d.cascade_integral_rate_per_s,
                    ),
                    (
                        "cascade_proportional_gain",
                        self.cascade_proportional_gain,
                        d.cascade_proportional_gain,
                    ),
                    (
                        "cascade_correction_limit_m",
                        self.cascade_correction_limit_m,
                        d.cascade_correction_limit_m,
                    ),
                ],
                "cascaded",
                "structure = \"computed_torque\" uses kp_per_s2, kd_per_s and ki_per_s3",
            ),
        };
        for &(key, v, default) in keys {
            if v != default {
                return Err(FieldError::new(
                    format!("controller.{key}"),
                    v,
                    format!(
                        "means something only with structure = \"{other}\" ({hint}): remove the key \
                         or set structure = \"{other}\""
                    ),
                ));
            }
        }
        Ok(())
    }
}

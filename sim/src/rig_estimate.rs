//! The cable tension a real rig reads from its drives: each drive knows the torque it applies
//! and its motor encoder, and inverts the pulley equation of the controller's model,
//! `J beta'' + c_v beta' = u - r T`, for `T`. What the model lacks (dry friction, stiction, guide
//! losses, a different inertia) lands in the estimate; the true tension is never used.
//!
//! At control tick `k` (period `T_c`) with the encoder reading `b_k` and the torques `u_{k-2}`,
//! `u_{k-1}` held over the two periods before it:
//!
//! * the raw estimate at the middle tick `t_{k-1}`:
//!   `T_raw = (ubar - J (b_k - 2 b_{k-1} + b_{k-2}) / T_c^2 - c_v (b_k - b_{k-2}) / (2 T_c)) / r`,
//!   `ubar = (u_{k-2} + u_{k-1}) / 2`. Backward differences at the control rate; pairing them
//!   with `ubar` is exact for a zero-order-held torque: integrating the pulley equation twice over
//!   `[t_{k-2}, t_k]` gives `J (b_k - 2 b_{k-1} + b_{k-2}) = T_c^2 (ubar - r Tbar - c_v betabar')`
//!   with `Tbar` (and `betabar'`) the mean of the tension (and speed) weighted by the hat function
//!   of height 1 at `t_{k-1}` and support `[t_{k-2}, t_k]`, divided by `T_c`. So on a plant that
//!   is the model, with exact encoders, `T_raw = Tbar` up to the `c_v` term's `O(T_c^2 beta''')`.
//! * the estimate: `T_raw` through two first-order low-pass sections in series,
//!   `y_k = y_{k-1} + g (x_k - y_{k-1})`, `g = 1 - exp(-2 pi f_c T_c)` with
//!   `f_c = sensors.estimate_filter_hz`. Filtering the raw estimate is filtering every term (the
//!   torque, the encoder's second and first differences) with the same filter, so the terms stay
//!   aligned in time; the filter delays the estimate by about `2 / (2 pi f_c)` at low frequency
//!   (6.4 ms at the default 50 Hz) on top of the `T_c` of the centred differences.
//!
//! Why two sections at 50 Hz: the encoder's quantisation error (uniform over one count `q` when
//! the pulley moves through many counts per period: standard deviation `q / sqrt 12`) enters the
//! second difference with `sqrt 6 q / sqrt 12 / T_c^2`; for the paper's drives (8192 counts,
//! `J = 6.84e-4 kg m^2`, `r = 38.25 mm`, 1 kHz) that is 9.7 N of raw noise, left at 1.7 N by one
//! section at 50 Hz and 0.34 N by two (0.13 N at 30 Hz, 1.2 N at 100 Hz), against a delay of
//! 6.4 ms (10.6 ms at 30 Hz).
//!
//! The estimate starts at rest: every history value is the first reading and the first applied
//! torque, the filter at `u_0 / r` (the static tension the held torque implies).

use crate::error::SimError;
use taut_robot::Robot;

/// One drive's model and history.
#[derive(Debug, Clone, Copy)]
struct Drive {
    inertia_kgm2: f64,
    damping_nms: f64,
    radius_m: f64,
    /// `b_{k-1}`, `b_{k-2}`, rad.
    angle: [f64; 2],
    /// `u_{k-1}`, `u_{k-2}`, N m.
    torque: [f64; 2],
    /// The two filter sections' states, N.
    filter: [f64; 2],
}

/// The per-cable drive-torque tension estimates of a run.
#[derive(Debug, Clone)]
pub struct TensionEstimator {
    drives: Vec<Drive>,
    period_s: f64,
    gain: f64,
    started: bool,
    out: Vec<f64>,
}

impl TensionEstimator {
    /// The estimator of the drives of `model` (the robot the controller believes: its
    /// `pulley_inertia_kgm2`, `pulley_damping_nms`, `pulley_radius_m`), updated every
    /// `1 / control_rate_hz` s, filtered at `filter_hz` (in `(0, control_rate_hz / 2]`, as
    /// `sensors.estimate_filter_hz` is validated).
    pub fn new(model: &Robot, control_rate_hz: f64, filter_hz: f64) -> Result<Self, SimError> {
        if !(control_rate_hz.is_finite() && control_rate_hz > 0.0) {
            return Err(SimError::config(
                "sim.control_rate_hz",
                control_rate_hz,
                "must be a finite number > 0",
            ));
        }
        if !(filter_hz.is_finite() && filter_hz > 0.0 && filter_hz <= 0.5 * control_rate_hz) {
            return Err(SimError::config(
                "sensors.estimate_filter_hz",
                filter_hz,
                format!(
                    "must be in (0, {}] (half the control rate)",
                    0.5 * control_rate_hz
                ),
            ));
        }
        let period_s = 1.0 / control_rate_hz;
        let drives = model
            .params
            .cables
            .iter()
            .map(|c| Drive {
                inertia_kgm2: c.pulley_inertia_kgm2,
                damping_nms: c.pulley_damping_nms,
                radius_m: c.pulley_radius_m,
                angle: [0.0; 2],
                torque: [0.0; 2],
                filter: [0.0; 2],
            })
            .collect::<Vec<_>>();
        Ok(TensionEstimator {
            out: vec![0.0; drives.len()],
            drives,
            period_s,
            gain: 1.0 - (-std::f64::consts::TAU * filter_hz * period_s).exp(),
            started: false,
        })
    }

    /// The estimates at a tick with the motor encoders reading `encoder_rad`, from the torques
    /// applied before it; then `applied_nm` (the torques held from this tick on) joins the
    /// history. One entry per cable in each slice, N.
    pub fn update(&mut self, encoder_rad: &[f64], applied_nm: &[f64]) -> &[f64] {
        let (t, g) = (self.period_s, self.gain);
        for (i, d) in self.drives.iter_mut().enumerate() {
            let (b, u) = (encoder_rad[i], applied_nm[i]);
            if !self.started {
                d.angle = [b; 2];
                d.torque = [u; 2];
                d.filter = [u / d.radius_m; 2];
            }
            let [b1, b2] = d.angle;
            let accel = (b - 2.0 * b1 + b2) / (t * t);
            let rate = (b - b2) / (2.0 * t);
            let ubar = 0.5 * (d.torque[0] + d.torque[1]);
            let raw = (ubar - d.inertia_kgm2 * accel - d.damping_nms * rate) / d.radius_m;
            d.filter[0] += g * (raw - d.filter[0]);
            d.filter[1] += g * (d.filter[0] - d.filter[1]);
            self.out[i] = d.filter[1];
            d.angle = [b, b1];
            d.torque = [u, d.torque[0]];
        }
        self.started = true;
        &self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> Robot {
        let file = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/robots/point_mass_3cable.toml"
        );
        Robot::load(std::path::Path::new(file)).unwrap()
    }

    #[test]
    fn a_pulley_at_rest_reads_the_held_torque_over_the_radius() {
        let r = robot();
        let mut e = TensionEstimator::new(&r, 1000.0, 50.0).unwrap();
        let u = [0.4, 0.5, 0.6];
        let b = [0.1, -0.2, 0.3];
        for _ in 0..50 {
            let out = e.update(&b, &u).to_vec();
            for (i, c) in r.params.cables.iter().enumerate() {
                assert!((out[i] - u[i] / c.pulley_radius_m).abs() < 1e-12);
            }
        }
    }

    /// A pulley turning at constant acceleration `a` under a constant torque: the raw estimate is
    /// `(u - J a - c_v betad(t_{k-1})) / r` exactly (the centred differences are exact on a
    /// parabola), and the filter's step response converges to it.
    #[test]
    fn a_parabola_is_differentiated_exactly() {
        let r = robot();
        let (rate, a, w0) = (1000.0, 30.0, 2.0);
        let mut e = TensionEstimator::new(&r, rate, 100.0).unwrap();
        let u = [0.4, 0.5, 0.6];
        let mut last = vec![];
        for k in 0..400 {
            let t = k as f64 / rate;
            let b = w0 * t + 0.5 * a * t * t;
            last = e.update(&[b; 3], &u).to_vec();
        }
        let t_mid = 398.0 / rate;
        for (i, c) in r.params.cables.iter().enumerate() {
            let want = (u[i] - c.pulley_inertia_kgm2 * a - c.pulley_damping_nms * (w0 + a * t_mid))
                / c.pulley_radius_m;
            // the filter lags a ramp (the c_v term) by 2 / (2 pi f_c): c_v a 3.2 ms / r
            let lag = c.pulley_damping_nms * a * 2.0 / (std::f64::consts::TAU * 100.0) / c.pulley_radius_m;
            assert!((last[i] - want).abs() < 1.5 * lag + 1e-9, "{} vs {want}", last[i]);
        }
    }

    #[test]
    fn a_cutoff_above_half_the_rate_is_refused() {
        let e = TensionEstimator::new(&robot(), 1000.0, 600.0).unwrap_err();
        assert!(e.to_string().contains("sensors.estimate_filter_hz"), "{e}");
    }
}

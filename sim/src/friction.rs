//! Drive friction on a pulley: Coulomb plus viscous, with stiction, in a stick-slip model that
//! really sticks (no smoothing: a stuck pulley stays at exactly zero speed).
//!
//! The pulley obeys `J betadd = u - f`, where `u` is the applied net torque without friction
//! (motor torque minus `r tau` minus anything else) and `f` the friction torque
//! `f = f_c + c betad`, with `f_c` the dry part. One step of length `dt` is the semi-implicit
//! (symplectic) Euler step `J (w' - w) = dt (u - f)`, `beta' = beta + dt w'`, with the friction
//! evaluated implicitly at the end-of-step speed `w'` (the discrete-time Coulomb model of Kikuuwe
//! et al., IEEE T-RO 21 (2005) 1184):
//!
//! * viscous part: `c w'`, so `(J + c dt) w' = J w + dt (u - f_c)`;
//! * dry part: `f_c in F sgn(w')` (set-valued at `w' = 0`). Its unique solution is the saturation
//!   of the *holding torque* `h = u + J w / dt` (the `f_c` that makes `w' = 0`):
//!   `f_c = clamp(h, -F, F)`. If `|h| <= F` the pulley stops (or stays) exactly, `w' = 0`;
//!   otherwise `f_c = F sgn(h)` and `w' = dt (h - f_c) / (J + c dt)` has the sign of `h`.
//! * stiction: the limit is `F = F_s` (breakaway, `drive_stiction_nm`) while the pulley sticks
//!   (the previous step ended at `w' = 0`), and `F = F_c` (Coulomb, `drive_coulomb_friction_nm`)
//!   while it slips. The breakaway step itself still carries `F_s`; from the next step on `F_c`.
//! * a reversal within a step: a slipping pulley whose step would end with the speed's sign
//!   flipped has passed through `w = 0` inside the step. The continuous law sticks there when the
//!   applied torque cannot break it away, `|u| <= F_s`, so the step then ends at rest, `w' = 0`,
//!   with the dry torque `h` (which lies between `u` and `F_c sgn(h)`, so `|h| <= F_s`); with
//!   `|u| > F_s` the pulley slips on through zero at `F_c`. Without this the pulley would pass
//!   through zero under `F_c < |u| < F_s` in a share of the reversals that does not shrink with
//!   `dt`.
//!
//! Energy: with `dtheta = dt (w + w') / 2` (the trapezoidal angle increment) the step satisfies
//! `J w'^2 / 2 - J w^2 / 2 = (u - f) dtheta` exactly, so over a spin-down with `u = 0` the kinetic
//! energy lost equals the friction work `sum f dtheta`.

use crate::error::SimError;

/// The friction law of one drive (validated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveFriction {
    coulomb_nm: f64,
    stiction_nm: f64,
    viscous_nms: f64,
}

/// Whether the pulley is held by static friction or sliding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FrictionState {
    /// The previous step ended at exactly zero speed: the limit is the stiction `F_s`.
    #[default]
    Stick,
    /// Sliding: the dry friction is the Coulomb level `F_c`.
    Slip,
}

/// The result of one friction step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionStep {
    /// `f = f_c + c w'`, N m, opposing the motion; apply `u - f` to the pulley.
    pub torque_nm: f64,
    /// The dry part `f_c`, N m.
    pub dry_nm: f64,
    /// `w'`, the end-of-step speed of `J (w' - w) = dt (u - f)`, rad/s (exactly 0 when stuck).
    pub speed_radps: f64,
    /// The state for the next step.
    pub state: FrictionState,
}

impl DriveFriction {
    /// `coulomb_nm = F_c >= 0`, `stiction_nm = F_s >= F_c`, `viscous_nms = c >= 0`, all finite.
    /// The error names the robot-file key.
    pub fn new(coulomb_nm: f64, stiction_nm: f64, viscous_nms: f64) -> Result<Self, SimError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !ok(coulomb_nm) {
            return Err(SimError::config(
                "drive_coulomb_friction_nm",
                coulomb_nm,
                "must be finite and >= 0 N m",
            ));
        }
        if !ok(stiction_nm) || stiction_nm < coulomb_nm {
            return Err(SimError::config(
                "drive_stiction_nm",
                stiction_nm,
                format!("must be finite and >= drive_coulomb_friction_nm = {coulomb_nm} N m"),
            ));
        }
        if !ok(viscous_nms) {
            return Err(SimError::config(
                "pulley_damping_nms",
                viscous_nms,
                "must be finite and >= 0 N m s",
            ));
        }
        Ok(DriveFriction {
            coulomb_nm,
            stiction_nm,
            viscous_nms,
        })
    }

    /// No friction at all (`f = 0` always).
    pub fn none() -> Self {
        DriveFriction {
            coulomb_nm: 0.0,
            stiction_nm: 0.0,
            viscous_nms: 0.0,
        }
    }

    /// `F_c`, N m.
    pub fn coulomb_nm(&self) -> f64 {
        self.coulomb_nm
    }

    /// `F_s`, N m.
    pub fn stiction_nm(&self) -> f64 {
        self.stiction_nm
    }

    /// `c`, N m s.
    pub fn viscous_nms(&self) -> f64 {
        self.viscous_nms
    }

    /// One implicit step (module doc): inertia `J > 0`, step `dt > 0`, applied net torque `u`
    /// without friction, speed `w` at the start of the step, and the state left by the previous step.
    pub fn step(
        &self,
        inertia_kgm2: f64,
        dt_s: f64,
        applied_nm: f64,
        speed_radps: f64,
        state: FrictionState,
    ) -> FrictionStep {
        let limit = match state {
            FrictionState::Stick => self.stiction_nm,
            FrictionState::Slip => self.coulomb_nm,
        };
        // h = u + J w / dt: the dry torque that ends the step at w' = 0
        let hold_nm = applied_nm + inertia_kgm2 * speed_radps / dt_s;
        if hold_nm.abs() <= limit {
            return FrictionStep {
                torque_nm: hold_nm,
                dry_nm: hold_nm,
                speed_radps: 0.0,
                state: FrictionState::Stick,
            };
        }
        let dry_nm = limit.copysign(hold_nm);
        let speed = dt_s * (hold_nm - dry_nm) / (inertia_kgm2 + self.viscous_nms * dt_s);
        let reversed = speed_radps != 0.0 && speed.signum() != speed_radps.signum();
        if state == FrictionState::Slip && reversed && applied_nm.abs() <= self.stiction_nm {
            // it reached w = 0 inside the step and sticks there (|h| < |u| <= F_s)
            return FrictionStep {
                torque_nm: hold_nm,
                dry_nm: hold_nm,
                speed_radps: 0.0,
                state: FrictionState::Stick,
            };
        }
        FrictionStep {
            torque_nm: dry_nm + self.viscous_nms * speed,
            dry_nm,
            speed_radps: speed,
            state: FrictionState::Slip,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const J: f64 = 6.8414e-4;
    const DT: f64 = 1e-4;

    /// Integrate `n` steps with the returned `w'`, checking it against the caller's own update
    /// `w + dt (u - f) / J`; returns (angle, speed, state, friction work by trapezoid, log).
    fn run(
        fr: &DriveFriction,
        u: impl Fn(usize) -> f64,
        w0: f64,
        s0: FrictionState,
        n: usize,
    ) -> (f64, f64, FrictionState, f64, Vec<FrictionStep>) {
        let (mut th, mut w, mut s, mut work) = (0.0, w0, s0, 0.0);
        let mut log = Vec::with_capacity(n);
        for k in 0..n {
            let st = fr.step(J, DT, u(k), w, s);
            let w1 = st.speed_radps;
            let caller = w + DT * (u(k) - st.torque_nm) / J;
            assert!((caller - w1).abs() <= 1e-12 * (1.0 + w.abs()), "{caller} vs {w1}");
            work += st.torque_nm * DT * (w + w1) / 2.0;
            th += DT * w1;
            w = w1;
            s = st.state;
            log.push(st);
        }
        (th, w, s, work, log)
    }

    #[test]
    fn stick_holds_exactly_below_breakaway() {
        let fr = DriveFriction::new(0.03, 0.05, 4e-5).unwrap();
        // an imbalance of 0.049 N m (< F_s, > F_c), alternating in sign, from rest
        let (th, w, s, _, log) = run(
            &fr,
            |k| if k % 2000 < 1000 { 0.049 } else { -0.049 },
            0.0,
            FrictionState::Stick,
            10_000,
        );
        assert_eq!((th, w, s), (0.0, 0.0, FrictionState::Stick));
        assert!(log.iter().all(|st| st.torque_nm.abs() == 0.049));
    }

    #[test]
    fn a_sliding_pulley_comes_to_rest_and_stays() {
        // u = 0.02 < F_c: a pulley spinning backwards decelerates, stops, and then sticks for good
        let fr = DriveFriction::new(0.03, 0.05, 0.0).unwrap();
        let (_, w, s, _, log) = run(&fr, |_| 0.02, -2.0, FrictionState::Slip, 20_000);
        assert_eq!((w, s), (0.0, FrictionState::Stick));
        // closed form: deceleration (u + F_c) / J, stop after J |w0| / (u + F_c) = 0.02736 s
        let t_stop = J * 2.0 / (0.02 + 0.03);
        let first_stuck = log.iter().position(|st| st.speed_radps == 0.0).unwrap();
        assert!(((first_stuck as f64 + 1.0) * DT - t_stop).abs() <= DT);
        assert!(log[first_stuck..].iter().all(|st| st.speed_radps == 0.0));
    }

    #[test]
    fn breakaway_at_the_stiction_level() {
        let (fc, fs) = (0.03, 0.05);
        let fr = DriveFriction::new(fc, fs, 4e-5).unwrap();
        // a slow ramp u = k * 1e-6 N m: the first step that moves is the first with u > F_s
        let ramp = |k: usize| k as f64 * 1e-6;
        let (_, _, _, _, log) = run(&fr, ramp, 0.0, FrictionState::Stick, 60_000);
        let first = log.iter().position(|st| st.speed_radps != 0.0).unwrap();
        assert!(
            ramp(first) > fs && ramp(first - 1) <= fs,
            "broke away at u = {}",
            ramp(first)
        );
        assert_eq!(log[first].dry_nm, fs); // the breakaway step carries F_s ...
        assert!(log[first + 1..].iter().all(|st| st.dry_nm == fc)); // ... then Coulomb
    }

    #[test]
    fn coulomb_during_slip_gives_the_closed_form_acceleration() {
        // c = 0, u = 0.08 > F_s: after breakaway, w(t) rises with slope (u - F_c) / J
        let (fc, fs, u) = (0.03, 0.05, 0.08);
        let fr = DriveFriction::new(fc, fs, 0.0).unwrap();
        let n = 5000;
        let (_, w, s, _, log) = run(&fr, |_| u, 0.0, FrictionState::Stick, n);
        assert_eq!(s, FrictionState::Slip);
        assert!(log[1..].iter().all(|st| st.torque_nm == fc));
        // first step at F_s, the other n - 1 at F_c
        let expect = DT * ((u - fs) + (n - 1) as f64 * (u - fc)) / J;
        assert!((w - expect).abs() < 1e-9 * expect, "{w} vs {expect}");
    }

    #[test]
    fn viscous_part_is_linear_in_speed() {
        // steady slip under constant u: u = F_c + c w_ss, so w_ss = (u - F_c) / c (force balance)
        let (fc, c) = (0.03, 2e-3);
        let fr = DriveFriction::new(fc, fc, c).unwrap();
        for u in [0.05, 0.07, 0.11] {
            let (_, w, _, _, log) = run(&fr, |_| u, 0.0, FrictionState::Stick, 100_000);
            let w_ss = (u - fc) / c;
            assert!((w - w_ss).abs() < 1e-9 * w_ss, "u {u}: {w} vs {w_ss}");
            let last = log.last().unwrap();
            assert!((last.torque_nm - last.dry_nm - c * last.speed_radps).abs() < 1e-15);
        }
        // pure viscous spin-down: the implicit step is w_n = w0 (J / (J + c dt))^n, and it
        // approaches the continuous w0 exp(-c t / J) to O(dt)
        let fr = DriveFriction::new(0.0, 0.0, c).unwrap();
        let (_, w, _, _, _) = run(&fr, |_| 0.0, 10.0, FrictionState::Slip, 3000);
        let discrete = 10.0 * (J / (J + c * DT)).powi(3000);
        let continuous = 10.0 * (-c * 3000.0 * DT / J).exp();
        assert!((w - discrete).abs() < 1e-12 * discrete);
        assert!((w - continuous).abs() < 0.02 * continuous);
    }

    #[test]
    fn spin_down_energy_lost_equals_friction_work() {
        let (fc, c, w0) = (0.03, 2e-3, 40.0);
        let fr = DriveFriction::new(fc, 0.05, c).unwrap();
        let (th, w, s, work, _) = run(&fr, |_| 0.0, w0, FrictionState::Slip, 20_000);
        assert_eq!((w, s), (0.0, FrictionState::Stick));
        let ke0 = 0.5 * J * w0 * w0;
        assert!((ke0 - work).abs() < 1e-12 * ke0, "KE {ke0} vs work {work}");
        // second route: the continuous spin-down J wd = -F_c - c w stops after
        // theta = (J / c) (w0 - (F_c / c) ln(1 + c w0 / F_c))
        let theta = J / c * (w0 - fc / c * (1.0 + c * w0 / fc).ln());
        assert!((th - theta).abs() < 1e-3 * theta, "{th} vs {theta}");
    }

    #[test]
    fn bad_values_name_the_key() {
        let e = DriveFriction::new(0.05, 0.03, 0.0).unwrap_err().to_string();
        assert!(e.starts_with("drive_stiction_nm = 0.03"), "{e}");
        let e = DriveFriction::new(f64::NAN, 0.03, 0.0).unwrap_err().to_string();
        assert!(e.starts_with("drive_coulomb_friction_nm = NaN"), "{e}");
        assert!(DriveFriction::new(0.0, 0.0, -1.0).is_err());
    }

    #[test]
    fn no_friction_is_the_identity() {
        let st = DriveFriction::none().step(J, DT, 0.123, 4.5, FrictionState::Stick);
        assert_eq!(st.torque_nm, 0.0);
        let expect = 4.5 + DT * 0.123 / J;
        assert!((st.speed_radps - expect).abs() < 1e-14 * expect);
    }
}

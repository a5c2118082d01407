//! The planner's own model pieces against the robot crate and finite differences: the fast
//! verification model (eq. 3 and the pulley model), the cable-length rates `l_i'`, `l_i''`, and the
//! motor-torque constraint used by the time-optimal timing.

mod common;
use common::*;
use nalgebra::Vector2;
use taut_planner::actuation::{cable_rates, Drive, TorqueCoefficients};
use taut_planner::fastmodel::FastModel;
use taut_planner::prelude::*;

/// A tiny deterministic generator in [-1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn paths() -> Vec<PathSpec> {
    vec![
        t1().path,
        t2().path,
        PathSpec::Spline(Spline::new(vec![[-0.1, -0.45], [0.05, -0.3], [0.2, -0.35], [0.25, -0.1]]).unwrap()),
    ]
}

#[test]
fn fast_model_agrees_with_robot_tensions() {
    let r = robot();
    let fm = FastModel::new(&r);
    let mut g = Rng(0x9e37_79b9_7f4a_7c15);
    let mut n = 0;
    while n < 5000 {
        let x = Vector2::new(0.3 * g.next(), -0.25 + 0.3 * g.next());
        let xd = Vector2::new(2.0 * g.next(), 2.0 * g.next());
        let xdd = Vector2::new(30.0 * g.next(), 30.0 * g.next());
        let Ok(tau) = r.tensions(x, xd, xdd) else {
            continue;
        };
        let l = fm.loads(x, xd, xdd).unwrap();
        let d = r.static_tensions(x).unwrap();
        for i in 0..2 {
            let scale = tau[i].abs().max(1.0);
            assert!(
                (l.tension_n[i] - tau[i]).abs() < 1e-9 * scale,
                "{x}: {} vs {}",
                l.tension_n[i],
                tau[i]
            );
            assert!((l.static_n[i] - d[i]).abs() < 1e-9 * d[i].abs().max(1.0));
        }
        n += 1;
    }
    // the same failures as the robot crate: unreachable and singular points
    for x in [Vector2::new(0.0, -0.9), Vector2::new(0.0, 0.554 - 1.244 + 1e-7)] {
        let a = r.tensions(x, Vector2::zeros(), Vector2::zeros());
        let b = fm.loads(x, Vector2::zeros(), Vector2::zeros());
        assert!(a.is_err() && b.is_err());
        assert_eq!(
            std::mem::discriminant(&a.unwrap_err()),
            std::mem::discriminant(&b.unwrap_err())
        );
    }
}

#[test]
fn cable_length_rates_match_finite_differences() {
    let r = robot();
    for path in paths() {
        let len = path.length();
        for k in 1..50 {
            let s = len * k as f64 / 50.0 + 1e-4;
            let pp = path.at(s);
            let rates = cable_rates(&r.cables(pp.x), pp.dx, pp.ddx);
            let h = 1e-4 * len.max(1.0);
            let l = |s: f64| r.cables(path.at(s).x).length_m;
            let (a, b, c) = (l(s - h), l(s), l(s + h));
            for i in 0..2 {
                let d1 = (c[i] - a[i]) / (2.0 * h);
                let d2 = (c[i] - 2.0 * b[i] + a[i]) / (h * h);
                assert!(
                    (rates.dl[i] - d1).abs() < 1e-6,
                    "{} l' {} vs {d1}",
                    path.kind(),
                    rates.dl[i]
                );
                assert!(
                    (rates.ddl[i] - d2).abs() < 1e-4 * d2.abs().max(1.0),
                    "{} l'' {} vs {d2}",
                    path.kind(),
                    rates.ddl[i]
                );
            }
        }
    }
}

#[test]
fn torque_constraint_matches_the_pulley_model_in_time() {
    // along s(t) = s0 + v t + a t^2 / 2, at t = 0: sd = v, sdd = a. The pulley model in time:
    // u_i = J_i betadd_i + cv_i betad_i + r_i tau_i with beta_i = -l_i(x(s(t))) / r_i by finite
    // differences and tau from Robot::tensions.
    let r = robot();
    let drives = Drive::of(&r);
    let mut g = Rng(12345);
    for path in paths() {
        let len = path.length();
        for _ in 0..40 {
            let s0 = len * (0.5 + 0.4 * g.next());
            let (v, a) = (1.5 * g.next(), 20.0 * g.next());
            let h = 1e-5;
            let beta = |t: f64| {
                let s = s0 + v * t + 0.5 * a * t * t;
                let l = r.cables(path.at(s).x).length_m;
                [-l[0] / drives[0].radius_m, -l[1] / drives[1].radius_m]
            };
            let (b0, b1, b2) = (beta(-h), beta(0.0), beta(h));
            let pp = path.at(s0);
            let tau = r.tensions(pp.x, pp.dx * v, pp.dx * a + pp.ddx * v * v).unwrap();
            let terms = r.dynamics(pp.x).unwrap();
            let coeff = terms.path_coefficients(pp.dx, pp.ddx);
            let rates = cable_rates(&terms.cables, pp.dx, pp.ddx);
            for (i, d) in drives.iter().enumerate() {
                let bd = (b2[i] - b0[i]) / (2.0 * h);
                let bdd = (b2[i] - 2.0 * b1[i] + b0[i]) / (h * h);
                let u_time = d.inertia_kgm2 * bdd + d.damping_nms * bd + d.radius_m * tau[i];
                // the viscous term is linear in sd (with its sign; the planner has sd >= 0)
                let tc = TorqueCoefficients::new(d, &coeff, &rates, i);
                let u_path = tc.a * a + tc.b * v * v + tc.c + tc.k * v;
                assert!(
                    (u_time - u_path).abs() < 1e-5 * u_time.abs().max(1.0),
                    "{}: {u_time} vs {u_path}",
                    path.kind()
                );
                // and the fast model's torque at the same state
                let l = FastModel::new(&r)
                    .loads(pp.x, pp.dx * v, pp.dx * a + pp.ddx * v * v)
                    .unwrap();
                assert!((l.torque_nm[i] - u_path).abs() < 1e-9 * u_path.abs().max(1.0));
            }
        }
    }
}

#[test]
fn viscous_envelope_brackets_the_square_root() {
    let r = robot();
    let drives = Drive::of(&r);
    let mut g = Rng(777);
    for path in paths() {
        let pp = path.at(0.3 * path.length());
        let terms = r.dynamics(pp.x).unwrap();
        let coeff = terms.path_coefficients(pp.dx, pp.ddx);
        let rates = cable_rates(&terms.cables, pp.dx, pp.ddx);
        for (i, d) in drives.iter().enumerate() {
            // exaggerate the damping so that the bracket is visible
            let d = Drive {
                damping_nms: 0.3,
                ..*d
            };
            let tc = TorqueCoefficients::new(&d, &coeff, &rates, i);
            assert!(tc.k != 0.0);
            let x_max = 4.0;
            let ((bl, cl), (bu, cu)) = tc.viscous_envelope(x_max).unwrap();
            for _ in 0..1000 {
                let x = x_max * 0.5 * (g.next() + 1.0);
                let exact = tc.k * x.sqrt();
                assert!(bl * x + cl <= exact + 1e-12 && exact <= bu * x + cu + 1e-12);
            }
            // tight at both ends of the range where it can be
            assert!(((bl * x_max + cl) - tc.k * x_max.sqrt()).abs() < 1e-12);
            assert!(((bu * x_max + cu) - tc.k * x_max.sqrt()).abs() < 1e-12);
            assert!(tc.viscous_envelope(f64::INFINITY).is_none());
        }
    }
}

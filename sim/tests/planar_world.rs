//! The planar point-mass world (issue 14) against closed forms: static hang (Lami for m = 2, the
//! force balance for m = 3, 4), free fall with every cable slack, energy conservation with zero
//! damping and locked drives.

use nalgebra::Vector2;
use std::path::Path;
use taut_robot::planar::PlanarRobot;
use taut_sim::planar::PlanarWorld;
use taut_sim::{RunConfig, RunTables};

fn robot(m: usize) -> PlanarRobot {
    let path = format!(
        "{}/../assets/robots/point_mass_{m}cable.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    PlanarRobot::load(Path::new(&path)).expect("robot file")
}

fn cfg(dt_s: f64, stiffness_scale: f64, cable_damping_scale: f64) -> RunConfig {
    let mut t = RunTables::default();
    t.sim.dt_s = dt_s;
    t.sim.control_rate_hz = 1000.0;
    t.sim.stiffness_scale = stiffness_scale;
    t.sim.cable_damping_scale = cable_damping_scale;
    t.validate().expect("config")
}

/// Released with pretensions that do not balance gravity, the payload settles (drives locked) at
/// some `x*`. There the tensions must balance gravity: for m = 2 they are unique and equal the
/// closed form `T = [u1 u2]^-1 (0, M g)` by Cramer's rule at `x*`; for m = 3, 4
/// `sum T_i u_i + M g = 0` at `x*`.
#[test]
fn static_hang_balances_gravity() {
    for (m, pre) in [
        (2, vec![30.0, 5.0]),
        (3, vec![60.0, 20.0, 40.0]),
        (4, vec![60.0, 20.0, 40.0, 50.0]),
    ] {
        let r = robot(m);
        let mut w = PlanarWorld::new(&r, &cfg(1e-4, 1.0, 1.0)).expect("world");
        let x0 = Vector2::new(0.1, -0.1);
        w.start_at_rest(x0).expect("start");
        w.set_rest_lengths_for_tensions(&pre);
        w.set_drives_locked(true);
        let zero = vec![0.0; m];
        for _ in 0..30_000 {
            w.step(&zero);
        }
        let s = w.state();
        assert!(s.xd_mps.norm() < 1e-9, "m = {m}: still moving {:?}", s.xd_mps);
        assert!(
            (s.x_m - x0).norm() > 1e-5,
            "m = {m}: the payload should have moved"
        );
        let mg = r.params.payload.mass_kg * r.params.gravity_mps2;
        let u: Vec<Vector2<f64>> = (0..m).map(|i| (r.exit_point(i) - s.x_m).normalize()).collect();
        let t: Vec<f64> = s.cables.iter().map(|c| c.tension_n).collect();
        if m == 2 {
            let det = u[0].x * u[1].y - u[1].x * u[0].y;
            let closed = [-u[1].x * mg / det, u[0].x * mg / det];
            for i in 0..2 {
                assert!(
                    (t[i] - closed[i]).abs() < 1e-7 * mg,
                    "m = 2 cable {i}: {} N simulated, {} N closed form",
                    t[i],
                    closed[i]
                );
            }
            println!("m = 2: x* = {:?}, T = {t:?}, closed form {closed:?}", s.x_m);
        }
        let mut residual = Vector2::new(0.0, -mg);
        for i in 0..m {
            residual += t[i] * u[i];
            assert!(t[i] > 0.0, "m = {m}: cable {i} slack at rest");
        }
        println!(
            "m = {m}: x* = {:?}, |sum T u + M g| = {:.3e} N",
            s.x_m,
            residual.norm()
        );
        assert!(residual.norm() < 1e-7 * mg, "m = {m}: residual {residual:?} N");
    }
}

/// Paying out fast from rest makes every cable slack from the first step on; the payload then
/// falls freely. rapier's semi-implicit Euler gives `y_n = y0 - g dt^2 n (n + 1) / 2`, i.e.
/// `y0 - g t^2 / 2 - g t dt / 2`: within the first-order bound `g t dt / 2` of the closed form.
#[test]
fn free_fall_with_slack_cables() {
    for m in [2, 3, 4] {
        let r = robot(m);
        let dt = 1e-4;
        let mut w = PlanarWorld::new(&r, &cfg(dt, 1.0, 1.0)).expect("world");
        let x0 = Vector2::new(-0.05, 0.0);
        w.start_at_rest(x0).expect("start");
        w.set_pulleys(&vec![0.0; m], &vec![-100.0; m]);
        let g = r.params.gravity_mps2;
        let zero = vec![0.0; m];
        let mut worst = 0.0f64;
        for n in 1..=3000 {
            let c = w.step(&zero);
            assert!(
                c.iter().all(|c| c.slack && c.tension_n == 0.0),
                "m = {m}: step {n} taut"
            );
            let t = n as f64 * dt;
            let (x, xd) = w.payload();
            let y = x0.y - 0.5 * g * t * t;
            let dev = (x.y - y).abs();
            assert!(
                dev <= 0.5 * g * t * dt * (1.0 + 1e-9) + 1e-12,
                "m = {m}: t = {t}: {dev} m"
            );
            assert!(
                (xd.y + g * t).abs() < 1e-9 && (x.x - x0.x).abs() < 1e-15,
                "m = {m}: t = {t}"
            );
            worst = worst.max(dev);
        }
        println!(
            "m = {m}: free fall 0.3 s, max |y - (y0 - g t^2/2)| = {worst:.3e} m (bound g t dt / 2 = {:.3e})",
            0.5 * g * 0.3 * dt
        );
    }
}

/// Zero cable damping, drives locked: the payload vibrates on two taut cables and
/// `1/2 M v^2 + M g y + sum 1/2 k e^2` is conserved up to the first-order error of the symplectic
/// step, which halves with dt (measured: 3.67e-5, 1.84e-5, 9.17e-6 J at dt = 0.2, 0.1, 0.05 ms,
/// kinetic energy at the start 5e-2 J). Soft cables (`stiffness_scale = 1e-3`) make it a real swing.
#[test]
fn energy_is_conserved_without_damping() {
    let r = robot(2);
    let mut drift = Vec::new();
    for dt in [2e-4, 1e-4, 5e-5] {
        let mut w = PlanarWorld::new(&r, &cfg(dt, 1e-3, 0.0)).expect("world");
        let x0 = Vector2::new(0.1, -0.2);
        w.start_at_rest(x0).expect("start");
        w.set_drives_locked(true);
        w.set_payload(x0, Vector2::new(0.2, 0.1));
        let e0 = w.energy_j();
        let steps = (2.0 / dt).round() as usize;
        let (mut dev, mut span) = (0.0f64, (f64::INFINITY, f64::NEG_INFINITY));
        for _ in 0..steps {
            let c = w.step(&[0.0, 0.0]);
            assert!(c.iter().all(|c| !c.slack), "dt = {dt}: a cable went slack");
            let (x, _) = w.payload();
            span = (span.0.min(x.x), span.1.max(x.x));
            dev = dev.max((w.energy_j() - e0).abs());
        }
        let kinetic = 0.5 * r.params.payload.mass_kg * (0.2f64 * 0.2 + 0.1 * 0.1);
        println!(
            "dt = {dt}: max |E - E0| = {dev:.3e} J (kinetic at start {kinetic:.3e} J), x in [{:.4}, {:.4}] m",
            span.0, span.1
        );
        assert!(
            span.1 - span.0 > 0.01,
            "the payload should swing, x span {span:?}"
        );
        // first order: |E - E0| <= C dt E_kin with C = 5 /s (measured 3.7 /s)
        assert!(dev < 5.0 * dt * kinetic, "dt = {dt}: {dev} J");
        drift.push(dev);
    }
    for k in 1..drift.len() {
        let ratio = drift[k - 1] / drift[k];
        assert!(
            (1.7..2.3).contains(&ratio),
            "halving dt divides the drift by {ratio}"
        );
    }
}

/// Small oscillations about the static equilibrium `x0` (zero damping, drives locked) run at the
/// closed-form eigenfrequencies of the linearised cable forces:
/// `K = sum_i [ (E A / l_free,i) u_i u_i^T + (tau_i / l_i) (I - u_i u_i^T) ]` (axial plus geometric
/// stiffness), `omega^2 = eig(K) / M`. Released 0.5 mm along each eigenvector, the period is read
/// from the zero crossings of `(x - x0) . v`. With pretension (m = 3, 4) the geometric term is ~10 %
/// of K, so a wrong force direction or magnitude would show. Measured: agreement within 4e-6.
#[test]
fn small_oscillations_match_the_stiffness_matrix() {
    for m in [2, 3, 4] {
        let r = robot(m);
        let dt = 1e-4;
        let mut w = PlanarWorld::new(&r, &cfg(dt, 1e-2, 0.0)).expect("world");
        let x0 = Vector2::new(0.1, -0.1);
        let (t0, _) = w.start_at_rest(x0).expect("start");
        w.set_drives_locked(true);
        let mut k = nalgebra::Matrix2::zeros();
        for (i, c) in w.cables().iter().enumerate() {
            let d = r.exit_point(i) - x0;
            let (l, u) = (d.norm(), d.normalize());
            let l_free = c.rest_length_m; // beta = 0
            let uu = u * u.transpose();
            k += c.axial_rigidity_n / l_free * uu + t0[i] / l * (nalgebra::Matrix2::identity() - uu);
        }
        let mass = r.params.payload.mass_kg;
        let eig = k.symmetric_eigen();
        for j in 0..2 {
            let omega = (eig.eigenvalues[j] / mass).sqrt();
            let v: Vector2<f64> = eig.eigenvectors.column(j).into();
            w.set_pulleys(&vec![0.0; m], &vec![0.0; m]);
            w.set_payload(x0 + 5e-4 * v, Vector2::zeros());
            let mut crossings = Vec::new();
            let mut q_prev = 5e-4;
            for n in 1..=20_000 {
                w.step(&vec![0.0; m]);
                let q = (w.payload().0 - x0).dot(&v);
                if q_prev > 0.0 && q <= 0.0 || q_prev < 0.0 && q >= 0.0 {
                    // linear interpolation of the crossing time
                    crossings.push((n as f64 - q / (q - q_prev)) * dt);
                }
                q_prev = q;
            }
            let half_periods = (crossings.len() - 1) as f64;
            let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / half_periods;
            let expected = std::f64::consts::TAU / omega;
            println!(
                "m = {m} mode {j}: period {period:.6} s simulated, {expected:.6} s closed form ({} crossings)",
                crossings.len()
            );
            assert!(crossings.len() > 10);
            assert!((period / expected - 1.0).abs() < 1e-4, "m = {m} mode {j}");
        }
    }
}

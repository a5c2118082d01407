//! The drives' tension estimate (`taut_sim::rig_estimate`) on every robot file, by routes of
//! its own: recomputed from the CSV's columns by a second implementation (velocities first, the
//! filter as one second-order recursion); on the ideal plant equal to the same filter applied to
//! the true tension, to the finite-difference error, which shrinks with the control period; on
//! the realistic plants off by what the model lacks, with the sign physics gives (Coulomb
//! friction and the guide's losses both make the drive pull harder while it winds in), and the
//! error measured.

mod common;

use taut_sim::prelude::*;

/// The CSV of a run as named columns.
struct Csv {
    head: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn of(rec: &MemoryRecorder) -> Csv {
        let mut out = Vec::new();
        rec.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        let head = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        Csv { head, rows }
    }

    fn col(&self, name: &str) -> Vec<f64> {
        let j = self
            .head
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[j]).collect()
    }
}

/// The critically damped second-order low-pass `H(z) = g^2 / (1 - a z^-1)^2`, `a = 1 - g`,
/// `g = 1 - exp(-2 pi f_c T)`, as the recursion `y_k = 2 a y_{k-1} - a^2 y_{k-2} + g^2 x_k`,
/// started at rest at `x_0`.
fn low_pass(x: &[f64], filter_hz: f64, period_s: f64) -> Vec<f64> {
    let g = 1.0 - (-std::f64::consts::TAU * filter_hz * period_s).exp();
    let a = 1.0 - g;
    let (mut y1, mut y2) = (x[0], x[0]);
    x.iter()
        .map(|&v| {
            let y = 2.0 * a * y1 - a * a * y2 + g * g * v;
            (y2, y1) = (y1, y);
            y
        })
        .collect()
}

/// The unfiltered estimate from the angle `b` and the applied torque `u` columns of one cable
/// with the pulley model `(J, c_v, r)`: velocities `w_k = (b_k - b_{k-1}) / T` first, then
/// `(u_{k-1} + u_{k-2}) / 2 - J (w_k - w_{k-1}) / T - c_v (w_k + w_{k-1}) / 2`, over `r`; the
/// history before the first row is the first row (at rest).
fn raw_estimate(b: &[f64], u: &[f64], period_s: f64, model: (f64, f64, f64)) -> Vec<f64> {
    let (j, cv, r) = model;
    let at = |v: &[f64], k: usize, back: usize| v[k.saturating_sub(back)];
    (0..b.len())
        .map(|k| {
            let w = (at(b, k, 0) - at(b, k, 1)) / period_s;
            let w1 = (at(b, k, 1) - at(b, k, 2)) / period_s;
            let ubar = 0.5 * (at(u, k, 1) + at(u, k, 2));
            (ubar - j * (w - w1) / period_s - cv * 0.5 * (w + w1)) / r
        })
        .collect()
}

fn pulley(robot: &Robot, i: usize) -> (f64, f64, f64) {
    let c = &robot.params.cables[i];
    (c.pulley_inertia_kgm2, c.pulley_damping_nms, c.pulley_radius_m)
}

/// A run of `line_for(model)` on `plant` with the controller of `model`; tables edited by `edit`.
fn run(
    plant: &Robot,
    model: &Robot,
    edit: impl Fn(&mut RunTables),
) -> (MemoryRecorder, RunResult, RunConfig) {
    let mut t = common::computed_torque();
    t.sim.settle_s = 0.3;
    edit(&mut t);
    let cfg = t.validate().unwrap();
    let mut rec = MemoryRecorder::new();
    let r = simulate_plant(plant, model, &common::line_for(model), &cfg, &mut rec).unwrap();
    (rec, r, cfg)
}

/// The controller settings the realistic scenarios run with (a slow TCP observer, friction
/// feed-forward, integral action, a tick of delay and a current loop, edge-counting encoders).
fn realistic(t: &mut RunTables) {
    t.sim.actuation_delay_ticks = 1;
    t.sim.torque_time_constant_s = 1e-4;
    t.controller.observer_bandwidth_rad_per_s = 30.0;
    t.controller.friction_compensation_nm = 0.03;
    t.controller.ki_per_s3 = 4000.0;
    t.controller.integral_limit_mps2 = 10.0;
    t.sensors.quantise = Quantise::Edges;
}

/// The model of a robot file's plant: the nominal file for `*_realistic` and `*_guided` files.
fn model_of(name: &str) -> Robot {
    common::load(&common::nominal_name(name))
}

#[test]
fn the_csv_estimate_is_recomputed_from_the_csvs_own_columns() {
    for (name, plant) in common::robots() {
        let model = model_of(&name);
        let (rec, result, cfg) = run(&plant, &model, |t| {
            realistic(t);
            t.sensors.motor_noise_counts = 0.3;
            t.sensors.estimate_filter_hz = 40.0;
        });
        let csv = Csv::of(&rec);
        let time = csv.col("time_s");
        let period = time[1] - time[0];
        assert!((period - 1.0 / cfg.sim().control_rate_hz).abs() < 1e-12);
        for i in 0..plant.cable_count() {
            let n = i + 1;
            let b = csv.col(&format!("motor_encoder{n}_rad"));
            let u = csv.col(&format!("motor_torque{n}_nm"));
            let want = low_pass(&raw_estimate(&b, &u, period, pulley(&model, i)), 40.0, period);
            let got = csv.col(&format!("estimated_tension{n}_n"));
            let worst = got
                .iter()
                .zip(&want)
                .map(|(g, w)| (g - w).abs() / w.abs().max(1.0))
                .fold(0.0, f64::max);
            assert!(worst < 1e-9, "{name} cable {n}: relative difference {worst:.2e}");
            // the run's summary is the column's
            let min = got.iter().copied().fold(f64::INFINITY, f64::min);
            assert_eq!(result.estimated_tension_min_n[i], min, "{name} cable {n}");
            let truth = csv.col(&format!("tension{n}_n"));
            let err = got
                .iter()
                .zip(&truth)
                .map(|(g, t)| (g - t).abs())
                .fold(0.0, f64::max);
            assert_eq!(result.estimated_tension_error_max_n[i], err, "{name} cable {n}");
        }
    }
}

/// Over the motion of a run at `rate_hz` on the ideal plant: the largest
/// `|estimate - H[T](t_{k-1})|` (`H` the estimate's filter, `T` the sampled true tension one tick
/// back: the raw estimate refers to the middle of its window) and the largest one-tick change of
/// the true tension, N, per cable.
fn ideal_gap(robot: &Robot, rate_hz: f64) -> Vec<(f64, f64)> {
    let filter_hz = 50.0;
    let (rec, _, _) = run(robot, robot, |t| {
        t.sim.control_rate_hz = rate_hz;
        t.sensors.quantise = Quantise::Off;
        t.sensors.estimate_filter_hz = filter_hz;
    });
    let period = 1.0 / rate_hz;
    let motion: Vec<bool> = rec.samples.iter().map(|s| s.time_s > 0.05).collect();
    (0..robot.cable_count())
        .map(|i| {
            let truth: Vec<f64> = rec.samples.iter().map(|s| s.tension_n[i]).collect();
            let mut back = vec![truth[0]];
            back.extend_from_slice(&truth[..truth.len() - 1]);
            let filtered = low_pass(&back, filter_hz, period);
            let max = |v: Vec<f64>| v.into_iter().fold(0.0, f64::max);
            let gap = max((0..truth.len())
                .filter(|&k| motion[k])
                .map(|k| (rec.samples[k].estimated_tension_n[i] - filtered[k]).abs())
                .collect());
            let step = max((1..truth.len())
                .filter(|&k| motion[k])
                .map(|k| (truth[k] - truth[k - 1]).abs())
                .collect());
            (gap, step)
        })
        .collect()
}

/// On the ideal plant (the model's pulleys, no friction, no guides, exact encoders) the raw
/// estimate is the hat-weighted mean of the tension over `[t_{k-2}, t_k]` (the pulley equation
/// integrated twice over a zero-order-held torque), so the filtered estimate differs from the
/// filtered sampled tension by at most the mean's largest distance from the sample at `t_{k-1}`
/// (the filter's impulse response is positive with unit gain): within the tension's largest
/// change over one tick (exact for a linear tension; `T_c^2 T'' / 12` for a smooth one), a bound
/// that shrinks with the control period.
#[test]
fn on_the_ideal_plant_the_estimate_is_the_filtered_tension() {
    for (name, robot) in common::nominal_robots() {
        let coarse = ideal_gap(&robot, 1000.0);
        let fine = ideal_gap(&robot, 2000.0);
        eprintln!(
            "{name}: (max |estimate - H[T]|, max one-tick change of T) {coarse:.5?} N at 1 kHz, {fine:.5?} N at 2 kHz"
        );
        for (i, (c, f)) in coarse.iter().zip(&fine).enumerate() {
            let n = i + 1;
            assert!(c.0 <= c.1, "{name} cable {n} at 1 kHz: {c:?}");
            assert!(f.0 <= f.1, "{name} cable {n} at 2 kHz: {f:?}");
            assert!(
                f.1 < 0.75 * c.1,
                "{name} cable {n}: the bound shrinks, {f:?} vs {c:?}"
            );
        }
    }
}

/// On a realistic plant the pulley equation has `- F_c sgn(beta')` (drive friction) and the
/// drive pulls `T / eta` through a guide while winding in (`eta T` paying out), neither in the
/// model: the raw estimate from the true pulley angle is then `T + (F_c / r + (1/eta - 1) T)`
/// winding in (`beta' > 0`) and `T - (F_c / r + (1 - eta) T)` paying out, plus the
/// finite-difference error. Asserted: while the pulley turns steadily one way the error has the
/// sign of its speed. Measured (printed): the error of the filtered estimate the rig logs.
#[test]
fn on_the_realistic_plants_the_error_follows_the_pulley_direction() {
    for (name, plant, _) in common::realistic_plants() {
        let model = model_of(&name);
        let (rec, result, cfg) = run(&plant, &model, realistic);
        let csv = Csv::of(&rec);
        let period = 1.0 / cfg.sim().control_rate_hz;
        for i in 0..plant.cable_count() {
            let n = i + 1;
            let c = &plant.params.cables[i];
            let beta = csv.col(&format!("pulley_angle{n}_rad"));
            let u = csv.col(&format!("motor_torque{n}_nm"));
            let truth = csv.col(&format!("tension{n}_n"));
            let raw = raw_estimate(&beta, &u, period, pulley(&model, i));
            let (mut agree, mut moving) = (0usize, 0usize);
            let mut worst_gap = f64::INFINITY;
            for k in 3..beta.len() {
                let w: Vec<f64> = (0..3).map(|j| (beta[k - j] - beta[k - j - 1]) / period).collect();
                // steadily one way: every speed of the window above 0.5 rad/s and of one sign
                if !(w.iter().all(|&v| v > 0.5) || w.iter().all(|&v| v < -0.5)) {
                    continue;
                }
                moving += 1;
                let err = raw[k] - truth[k - 1];
                let s = w[0].signum();
                // the model's loss at least: Coulomb friction over the radius
                let floor = c.drive_coulomb_friction_nm / c.pulley_radius_m;
                worst_gap = worst_gap.min(s * err / floor);
                agree += usize::from(s * err > 0.0);
            }
            let est = csv.col(&format!("estimated_tension{n}_n"));
            let (t_min, e_min) = (result.tension_min_n[i], result.estimated_tension_min_n[i]);
            eprintln!(
                "{name} cable {n}: moving ticks {moving}, error with the speed's sign at {agree} \
                 (lowest signed error / (F_c / r) {worst_gap:.2}); rig estimate: max |error| {:.3} N, \
                 min {e_min:.3} N vs true min {t_min:.3} N ({} ticks)",
                result.estimated_tension_error_max_n[i],
                est.len()
            );
            assert!(moving > 50, "{name} cable {n}: {moving} moving ticks");
            assert_eq!(
                agree, moving,
                "{name} cable {n}: the error's sign follows the speed's"
            );
            // and it is at least the Coulomb part, to the finite-difference error
            assert!(worst_gap > 0.9, "{name} cable {n}: {worst_gap} F_c / r");
        }
    }
}

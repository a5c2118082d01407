//! Identification on every robot file of `assets/robots/` (the feature matrix): each file is its
//! own plant and model, a star of rest-to-rest strokes out of the middle of its static workspace
//! and back (every stroke reverses every cable it is not perpendicular to) is run with noise-free,
//! unquantised encoders, and `taut_sim::identify` (40 ms half-window: no noise to average) must
//! give back the file's own parameters.
//!
//! The torques are taken as the simulated plant applies them: half a physics step earlier than a
//! continuous machine would ([`as_simulated`]; without that the viscous coefficients come back
//! 0.1-2.4e-5 N m s high, a bias proportional to `sim.dt_s`, tested below).
//!
//! Tolerance: `|estimate - truth| <= 4 SE + floor`, the standard error the fit reports (already
//! the conservative window-inflated one) and a floor for what the noise-free log still does not
//! hold exactly: the elastic cables' stretch (neglected in the location without an arm, 0.1 mm
//! at 20 N), the smoothing window's bias on the accelerations, the samples the reversals leave.
//! The floors: 0.5 % of the mass and of each inertia, 2e-3 N m on a Coulomb level or an offset
//! (0.05 N of tension), 1e-6 N m s on a viscous coefficient (2.5 % of the files' 4e-5; measured:
//! within 4 SE of the truth on every file with no floor at all). On a file with guide pulleys of
//! efficiency `eta < 1` the guide's loss acts as dry friction: the Coulomb level may exceed the
//! drive's by up to `(1 / eta - 1) r T_max`. The mass
//! and every inertia must come out identified; a drive's Coulomb level must be identified where
//! the file has dry friction and unidentified where it has none (the fit does not invent it);
//! stiction and cable damping are reported as not in the model. The rigid-body robot files have
//! their own matrix: tests/identify_bodies.rs. The robot files on a passive chain: each its own
//! plant and model on the excitation of `scenarios/identification_hybrid.toml` (its waypoints
//! near the library hybrid's home, unquantised motor encoders, the joint encoders' counts), the
//! payload's mass and a welded body's inertia within 4 SE plus 1 % and 5 %, each pulley inertia
//! within 4 SE plus 1 % (tests/identify_chain.rs checks the same fit on a heavier plant). A
//! one-link chain's end moves on its circle: its excitation is an arc of that circle. A body
//! pivoting at the chain's end is refused with the reason (its orientation has no encoder).

mod common;

use common::robots::{chain_robots, line_for, robots};
use nalgebra::Vector2;
use std::path::Path;
use taut::run::run_scenario;
use taut_robot::sew::{classify, SewClass};
use taut_robot::{Robot, TensionBounds};
use taut_sim::identify::{identify, Fit, Options, RigLog, RigLogWriter};
use taut_sim::{MemoryRecorder, Recorder, RunResult, SimEvent, TickSample};

/// The lower tension bound of the excitation: the file's, at least 2 N.
fn tension_min_n(r: &Robot) -> f64 {
    r.params.limits.min_n().max(2.0)
}

/// Out-and-back strokes of `reach` m (0.6 `reach` on every other one) from the start of
/// [`line_for`] in eight directions: the ones along which the payload can rest with every static
/// tension 1 N above [`tension_min_n`] (checked at ten points).
fn star(r: &Robot, reach: f64) -> Vec<[f64; 2]> {
    let lim = r.params.limits;
    let inner = r.with_bounds(TensionBounds::new(tension_min_n(r) + 1.0, lim.max_n()).unwrap());
    let (s, _) = line_for(r);
    let centre = Vector2::from(s);
    let mut points = vec![s];
    for k in 0..8 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4 + 0.3;
        let reach = reach * if k % 2 == 0 { 1.0 } else { 0.6 };
        let e = centre + reach * Vector2::new(a.cos(), a.sin());
        if (1..=10)
            .all(|j| classify(&inner, centre + (e - centre) * (0.1 * j as f64)).0 == SewClass::Feasible)
        {
            points.push([e.x, e.y]);
            points.push(s);
        }
    }
    assert!(points.len() >= 7, "{}: fewer than three strokes", r.params.name);
    points
}

/// The scenario text: the robot as its own plant, the star at 0.6 m/s, ideal encoders, the
/// computed-torque controller the excitation was designed with (as `identification_*.toml`).
fn scenario_text(file: &Path, r: &Robot) -> String {
    let points: Vec<String> = star(r, 0.15)
        .iter()
        .map(|p| format!("[{}, {}]", p[0], p[1]))
        .collect();
    let lim = &r.params.limits;
    format!(
        "name = \"identify_{}\"\nrobot = \"{}\"\n[path]\nkind = \"waypoints\"\npoints_m = [{}]\n\
         [limits]\nspeed_limit_mps = 0.6\ntension_min_n = {}\ntension_max_n = {}\n\
         [planner]\ngrid_points = 200\n[sim]\nsettle_s = 0.2\n\
         [controller]\nstructure = \"computed_torque\"\npulley_kp_nm_per_rad = 5.0\n\
         pulley_observer_bandwidth_rad_per_s = 300.0\nobserver_bandwidth_rad_per_s = 30.0\n\
         [sensors]\nquantise = false\n",
        r.params.name,
        file.display(),
        points.join(", "),
        tension_min_n(r),
        lim.max_n()
    )
}

/// The rig log of the run (physics step `dt_s`, or the default), the true tensions' maxima and
/// half the physics step as a share of the control period.
fn rig_log(file: &Path, r: &Robot, dt_s: Option<f64>) -> (RigLog, Vec<f64>, f64) {
    let mut text = scenario_text(file, r);
    if let Some(dt) = dt_s {
        text = text.replace(
            "[sim]\nsettle_s = 0.2\n",
            &format!("[sim]\nsettle_s = 0.2\ndt_s = {dt}\n"),
        );
    }
    let sc = taut::Scenario::load_text(&text, file).unwrap();
    let half_step = 0.5 * sc.run.sim().dt_s * sc.run.sim().control_rate_hz;
    struct Both<'a>(RigLogWriter<&'a mut Vec<u8>>, MemoryRecorder);
    impl Recorder for Both<'_> {
        fn tick(&mut self, s: &TickSample) {
            self.0.tick(s);
            self.1.tick(s);
        }
        fn event(&mut self, e: &SimEvent) {
            self.1.event(e);
        }
        fn finish(&mut self, r: &RunResult) {
            self.1.finish(r);
        }
    }
    let mut bytes = Vec::new();
    let mut rec = Both(RigLogWriter::new(&mut bytes, &sc.plant), MemoryRecorder::new());
    let outcome = run_scenario(&sc, &mut rec).unwrap();
    let result = rec.1.result.as_ref().unwrap();
    assert!(
        outcome.summary.passed,
        "{}: the excitation runs without slack",
        r.params.name
    );
    let t_max = result.tension_max_n.clone();
    rec.0.finish_file().unwrap();
    let log = RigLog::parse(
        &String::from_utf8(bytes).unwrap(),
        r.cable_count(),
        r.arm().is_some(),
    )
    .unwrap();
    (log, t_max, half_step)
}

/// The torques of `log` as they act on the simulated plant. Its semi-implicit Euler integrator
/// (velocity first, then the position with the new velocity) makes the positions' second
/// differences at the steps `n .. n + N - 1` of a control period carry that period's torque:
/// the torque acts centred half a physics step before the middle of its hold interval, where
/// the fit places it (right for a machine, whose motion is continuous). Each torque is replaced
/// by its linear interpolation `share` of a period later, which the fit then places
/// `share` periods early.
fn as_simulated(log: &mut RigLog, share: f64) {
    for u in &mut log.torque_nm {
        for k in 0..u.len().saturating_sub(1) {
            u[k] += share * (u[k + 1] - u[k]);
        }
    }
}

/// One parameter's check: the line of the report, and whether it failed.
/// `identified`: `Some(b)` if the parameter must (`true`) or must not (`false`) be identified.
fn check(f: &Fit, key: &str, truth: f64, floor: f64, extra: f64, identified: Option<bool>) -> (String, bool) {
    let e = f.get(key).unwrap();
    let mut line = format!(
        "{key}: truth {truth:.4e}, estimate {:.4e} +- {:.1e}{}",
        e.value,
        e.standard_error,
        if e.identified { "" } else { " (not identified)" }
    );
    let mut bad = identified.is_some_and(|i| i != e.identified);
    if e.value.is_finite() {
        let tol = 4.0 * e.standard_error + floor;
        let d = e.value - truth;
        if d < -tol || d > tol + extra {
            bad = true;
            line.push_str(&format!(" OUTSIDE {tol:.2e} (+ {extra:.2e})"));
        }
    } else {
        bad |= e.identified || e.why.is_empty();
    }
    if bad {
        line.push_str(&format!(" FAILED {}", e.why));
    }
    (line, bad)
}

/// The floor on a viscous coefficient, N m s.
const CV_FLOOR_NMS: f64 = 1e-6;

#[test]
fn every_robot_gets_its_own_parameters_back_from_a_noise_free_log() {
    let mut failed = Vec::new();
    for (name, file, r) in robots() {
        if r.body().is_some() {
            continue; // tests/identify_bodies.rs
        }
        let (mut log, t_max, half_step) = rig_log(&file, &r, None);
        as_simulated(&mut log, half_step);
        let opts = Options {
            half_window_s: 0.04,
            ..Options::default()
        };
        let f = identify(&r, &log, &opts).unwrap();
        let p = &r.params;
        let mut report = vec![check(
            &f,
            "payload.mass_kg",
            p.payload.mass_kg,
            0.005 * p.payload.mass_kg,
            0.0,
            Some(true),
        )];
        for (i, c) in p.cables.iter().enumerate() {
            let key = |k: &str| format!("cables[{i}].{k}");
            let guide_loss = if c.guide_pulley_radius_m > 0.0 {
                (1.0 / c.guide_pulley_efficiency - 1.0) * c.pulley_radius_m * t_max[i]
            } else {
                0.0
            };
            report.push(check(
                &f,
                &key("pulley_inertia_kgm2"),
                c.pulley_inertia_kgm2,
                0.005 * c.pulley_inertia_kgm2,
                0.0,
                Some(true),
            ));
            report.push(check(
                &f,
                &key("pulley_damping_nms"),
                c.pulley_damping_nms,
                CV_FLOOR_NMS,
                0.0,
                None,
            ));
            report.push(check(
                &f,
                &key("drive_coulomb_friction_nm"),
                c.drive_coulomb_friction_nm,
                2e-3,
                guide_loss,
                Some(c.drive_coulomb_friction_nm > 0.0),
            ));
            report.push(check(&f, &key("torque_offset_nm"), 0.0, 2e-3, 0.0, None));
            for k in ["drive_stiction_nm", "damping_ns_per_m"] {
                assert!(
                    f.not_in_model.iter().any(|(n, _)| *n == key(k)),
                    "{name}: {}",
                    key(k)
                );
            }
        }
        let text = format!(
            "{name}: {} of {} samples used, residual {:.3e} N\n  {}",
            f.samples_used,
            f.samples,
            f.residual_rms_n,
            report
                .iter()
                .map(|(l, _)| l.as_str())
                .collect::<Vec<_>>()
                .join("\n  ")
        );
        eprintln!("{text}");
        if report.iter().any(|(_, bad)| *bad) {
            failed.push(format!("{text}\n  the scenario:\n{}", scenario_text(&file, &r)));
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// The viscous coefficient's bias on a noise-free log is the simulator's half physics step
/// ([`as_simulated`]): proportional to `dt_s`, and gone when the torques are shifted by it.
#[test]
fn the_viscous_bias_of_a_simulated_log_is_the_integrators_half_step() {
    let (_, file, r) = robots()
        .into_iter()
        .find(|(n, _, _)| n == "padova_2cable")
        .unwrap();
    let opts = Options {
        half_window_s: 0.04,
        ..Options::default()
    };
    let cv = |dt: f64, shifted: bool| {
        let (mut log, _, half_step) = rig_log(&file, &r, Some(dt));
        if shifted {
            as_simulated(&mut log, half_step);
        }
        let f = identify(&r, &log, &opts).unwrap();
        let e = f.get("cables[0].pulley_damping_nms").unwrap().clone();
        (e.value - r.params.cables[0].pulley_damping_nms, e.standard_error)
    };
    let (b1, se1) = cv(1e-4, false);
    let (b2, se2) = cv(2e-4, false);
    // measured: +2.41e-5 +- 1.3e-6 at 1e-4 s, +4.82e-5 +- 2.6e-6 at 2e-4 s
    assert!(b1 > 10.0 * se1, "{b1:.3e} +- {se1:.1e}");
    assert!((b2 / b1 - 2.0).abs() < 0.1, "{b2:.3e} +- {se2:.1e} vs {b1:.3e}");
    for dt in [1e-4, 2e-4] {
        // measured: +5e-8 +- 1.2e-7 and +8e-8 +- 2.2e-7
        let (b, se) = cv(dt, true);
        assert!(
            b.abs() < 0.05 * b1 && b.abs() < 4.0 * se,
            "dt {dt}: {b:.3e} +- {se:.1e}"
        );
    }
}

/// The rest-to-rest segments of `scenarios/identification_padova.toml` on the chain robot `file`
/// (ideal encoders, the model's own plant).
fn pivot_excitation(file: &std::path::Path) -> String {
    format!(
        "name = \"pivot_excitation\"\nrobot = {:?}\n[path]\nkind = \"waypoints\"\npoints_m = [\
         [0, -0.5], [0.25, -0.2], [0, -0.35], [0.2, -0.05], [0.05, -0.45], [0.28, 0], [0.02, -0.2], \
         [0.15, -0.5], [0.05, -0.3], [0.3, -0.3], [0, -0.45], [0.12, -0.05], [0.08, -0.25], [0.25, -0.1], \
         [0.22, -0.45], [0.15, -0.15], [0.02, -0.52], [0, -0.5]]\n[limits]\nspeed_limit_mps = 1.0\n\
         tension_min_n = 2.0\ntension_max_n = 200.0\n[planner]\ntiming = \"quintic\"\ngrid_points = 400\n\
         [sensors]\nquantise = false\n[checks]\nslack = \"forbidden\"\n",
        file.display().to_string()
    )
}

/// An arc of 0.3 m on the circle a one-link chain's end moves on, through the point nearest
/// the library hybrid's home (0.1, -0.1) m, at orientation 0 where the pose takes one (ideal
/// encoders, the model's own plant).
fn circle_excitation(file: &std::path::Path, r: &Robot, given: bool) -> String {
    let c = r.params.chain.as_ref().unwrap();
    let ([ox, oy], l) = (c.base_joint_m, c.links[0].length_m);
    format!(
        "name = \"circle_excitation\"\nrobot = {:?}\n[path]\nkind = \"arc\"\ncenter_m = [{ox:?}, {oy:?}]\n\
         radius_m = {l:?}\nstart_angle_rad = {:?}\nsweep_rad = {:?}\n{}[limits]\nspeed_limit_mps = 1.0\n\
         [planner]\ntiming = \"quintic\"\ngrid_points = 400\n[sensors]\nquantise = false\n[checks]\nslack = \"forbidden\"\n",
        file.display().to_string(),
        (-0.1 - oy).atan2(0.1 - ox) - 0.15 / l,
        0.3 / l,
        if given { "orientation_rad = 0.0\n" } else { "" }
    )
}

#[test]
fn every_chain_robot_gets_its_payload_and_pulleys_back_from_a_noise_free_log() {
    let robots = chain_robots();
    assert!(!robots.is_empty(), "no chain robot file in assets/robots");
    let base = common::root().join("scenarios/identification_hybrid.toml");
    let text = std::fs::read_to_string(&base).unwrap();
    let mut failed = Vec::new();
    for (name, file, r) in robots {
        let given =
            r.chain().unwrap().unwrap().rest_orientation() == taut_robot::chain::RestOrientation::Given;
        let one = r.params.chain.as_ref().unwrap().links.len() == 1;
        let text = if one {
            circle_excitation(&file, &r, given)
        } else if given {
            text.replace(
                "robot = \"../assets/robots/hybrid_3link_welded_3cable.toml\"",
                &format!("robot = {:?}", file.display().to_string()),
            )
            .replace("[plant]\npayload_mass_kg = 0.5589\n", "")
            .replace("quantise = \"edges\"", "quantise = false")
        } else {
            // a payload without an orientation of its own: the paper's excitation
            // (scenarios/identification_padova.toml's rest-to-rest segments) on the chain
            pivot_excitation(&file)
        };
        assert!(!text.contains("[plant]") && text.contains("quantise = false"));
        let sc = taut::Scenario::load_text(&text, &base).unwrap();
        let mut bytes = Vec::new();
        let mut w = RigLogWriter::new(&mut bytes, &sc.plant);
        let outcome = taut::run_chain::run_chain(&sc, &mut w).unwrap();
        assert!(
            outcome.summary.passed,
            "{name}: the excitation runs without slack"
        );
        w.finish_file().unwrap();
        let log = RigLog::parse(&String::from_utf8(bytes).unwrap(), r.cable_count(), false).unwrap();
        if matches!(
            r.params.chain.as_ref().unwrap().payload,
            taut_robot::chain::ChainPayload::PivotBody(_)
        ) {
            let e = identify(&r, &log, &Options::default())
                .expect_err(&name)
                .to_string();
            assert!(
                e.contains("pivoting at its end") && e.contains("no joint encoder reads"),
                "{name}: {e}"
            );
            eprintln!("{name}: refused: {e}");
            continue;
        }
        let f = identify(&r, &log, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let p = &r.params;
        let mut report = vec![check(
            &f,
            "payload.mass_kg",
            p.payload.mass_kg,
            0.01 * p.payload.mass_kg,
            0.0,
            Some(true),
        )];
        if let Some(b) = p.chain.as_ref().unwrap().payload.body() {
            report.push(check(
                &f,
                "payload.inertia_kgm2",
                b.inertia_kgm2,
                0.05 * b.inertia_kgm2,
                0.0,
                Some(true),
            ));
        }
        for (i, c) in p.cables.iter().enumerate() {
            report.push(check(
                &f,
                &format!("cables[{i}].pulley_inertia_kgm2"),
                c.pulley_inertia_kgm2,
                0.01 * c.pulley_inertia_kgm2,
                0.0,
                Some(true),
            ));
            report.push(check(
                &f,
                &format!("cables[{i}].drive_coulomb_friction_nm"),
                c.drive_coulomb_friction_nm,
                2e-3,
                0.0,
                Some(c.drive_coulomb_friction_nm > 0.0),
            ));
        }
        let text = format!(
            "{name}: {} of {} samples used, residual {:.3e} N\n  {}",
            f.samples_used,
            f.samples,
            f.residual_rms_n,
            report
                .iter()
                .map(|(l, _)| l.as_str())
                .collect::<Vec<_>>()
                .join("\n  ")
        );
        eprintln!("{text}");
        if report.iter().any(|(_, bad)| *bad) {
            failed.push(text);
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

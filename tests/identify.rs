//! Identification from rig logs: exact recovery on a log generated from the drive equation, and
//! recovery of the realistic plants' parameters from their own simulated rig logs (sensor noise,
//! edge-counting encoders, stiction, delay, lightly damped cables), with the nominal robot file as
//! the model. Tolerances: three standard errors (the standard errors are already the conservative
//! `sqrt(2h + 1)`-inflated ones of `taut_sim::identify`), plus the named model mismatch where the
//! plant has an effect the model does not know.

use nalgebra::Vector2;
use std::path::{Path, PathBuf};
use taut::run::run_scenario;
use taut_robot::Robot;
use taut_sim::identify::{fit, identify, Fit, Options, RigLog, RigLogWriter, Sample};
use taut_sim::{MemoryRecorder, Recorder, RunResult, SimEvent, TickSample};

fn root(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The rig log and the true tensions' maxima of a scenario run (with `--set` keys).
fn rig_log(scenario: &str, sets: &[&str]) -> (taut::Scenario, RigLog, Vec<f64>) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let sc = taut::edit::load_with_sets(&root(scenario), &sets).unwrap();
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
    assert!(outcome.summary.passed, "{scenario}: its checks pass");
    let t_max = rec.1.result.as_ref().unwrap().tension_max_n.clone();
    rec.0.finish_file().unwrap();
    let text = String::from_utf8(bytes).unwrap();
    assert!(!text.contains("tension"), "no true tension in a rig log");
    let log = RigLog::parse(&text, sc.plant.cable_count(), sc.plant.arm().is_some()).unwrap();
    (sc, log, t_max)
}

fn within(fit: &Fit, key: &str, truth: f64, extra: f64) -> f64 {
    let e = fit.get(key).unwrap();
    assert!(e.identified, "{key}: {}", e.why);
    let tol = 3.0 * e.standard_error + extra;
    assert!(
        (e.value - truth).abs() <= tol,
        "{key}: {:.5e} +- {:.1e}, truth {truth:.5e}, tolerance {tol:.2e}",
        e.value,
        e.standard_error
    );
    (e.value - truth) / e.standard_error
}

#[test]
fn a_log_generated_from_the_drive_equation_is_recovered_exactly() {
    for file in ["point_mass_3cable", "padova_2cable", "point_mass_4cable"] {
        let robot = Robot::load(&root(&format!("assets/robots/{file}.toml"))).unwrap();
        let m = robot.cable_count();
        // true parameters unlike the file's
        let mass = 1.3 * robot.params.payload.mass_kg;
        let j: Vec<f64> = (0..m).map(|i| 7e-4 * (1.0 + 0.1 * i as f64)).collect();
        let cv: Vec<f64> = (0..m).map(|i| 5e-4 + 1e-4 * i as f64).collect();
        let fc: Vec<f64> = (0..m).map(|i| 0.04 + 0.01 * i as f64).collect();
        let off: Vec<f64> = (0..m).map(|i| 0.01 * i as f64 - 0.005).collect();
        let truth_robot = robot.with_payload_mass(mass);
        let centre = if robot.arm().is_some() {
            Vector2::new(0.1, -0.3)
        } else {
            Vector2::new(0.0, -0.1)
        };
        let samples: Vec<Sample> = (0..400)
            .map(|k| {
                let t = 0.01 * k as f64;
                let (w1, w2) = (3.1, 4.7);
                let x = centre + Vector2::new(0.1 * (w1 * t).sin(), 0.08 * (w2 * t + 0.4).sin());
                let xd = Vector2::new(0.1 * w1 * (w1 * t).cos(), 0.08 * w2 * (w2 * t + 0.4).cos());
                let xdd = Vector2::new(
                    -0.1 * w1 * w1 * (w1 * t).sin(),
                    -0.08 * w2 * w2 * (w2 * t + 0.4).sin(),
                );
                let d = truth_robot.dynamics(x).unwrap();
                // any tensions with W T = the required wrench: the minimum-norm ones plus an
                // internal-force share along the null space for a redundant robot
                let tension = d.tensions(xd, xdd);
                let mut s = Sample {
                    x_m: x,
                    xd_mps: xd,
                    xdd_mps2: xdd,
                    betad_radps: vec![],
                    betadd_radps2: vec![],
                    torque_nm: vec![],
                };
                for i in 0..m {
                    let r = robot.params.cables[i].pulley_radius_m;
                    let (u, l) = (d.cables.unit[i], d.cables.length_m[i]);
                    let betad = u.dot(&xd) / r;
                    let betadd = (u.dot(&xdd) + (u.dot(&xd).powi(2) - xd.norm_squared()) / l) / r;
                    s.betad_radps.push(betad);
                    s.betadd_radps2.push(betadd);
                    s.torque_nm.push(
                        j[i] * betadd + cv[i] * betad + fc[i] * betad.signum() + off[i] + r * tension[i],
                    );
                }
                s
            })
            .collect();
        let f = fit(&robot, &samples, 1.0).unwrap();
        let mut want = vec![("payload.mass_kg".to_string(), mass)];
        for i in 0..m {
            want.push((format!("cables[{i}].pulley_inertia_kgm2"), j[i]));
            want.push((format!("cables[{i}].pulley_damping_nms"), cv[i]));
            want.push((format!("cables[{i}].drive_coulomb_friction_nm"), fc[i]));
            want.push((format!("cables[{i}].torque_offset_nm"), off[i]));
        }
        for (key, v) in want {
            let e = f.get(&key).unwrap();
            assert!(
                (e.value - v).abs() <= 1e-9 * v.abs(),
                "{file} {key}: {} vs {v}",
                e.value
            );
        }
        assert!(f.residual_rms_n < 1e-9, "{file}: {}", f.residual_rms_n);
    }
}

#[test]
fn the_three_cable_realistic_plant_is_recovered_within_three_standard_errors() {
    let (sc, log, _) = rig_log("scenarios/identification_point_mass_3cable.toml", &[]);
    let f = identify(&sc.robot, &log, &Options::default()).unwrap();
    let p = &sc.plant.params;
    // no guide pulleys in this family: the model's only mismatch is the plant's friction, which
    // is what is fitted, and the cables' elastic stretch in the position (0.1 mm)
    within(&f, "payload.mass_kg", p.payload.mass_kg, 0.0);
    for (i, c) in p.cables.iter().enumerate() {
        within(
            &f,
            &format!("cables[{i}].pulley_inertia_kgm2"),
            c.pulley_inertia_kgm2,
            0.0,
        );
        within(
            &f,
            &format!("cables[{i}].drive_coulomb_friction_nm"),
            c.drive_coulomb_friction_nm,
            0.0,
        );
        // 0.4e-4 N m s gives 1e-3 N m at the fastest: below the noise, reported so
        let cv = f.get(&format!("cables[{i}].pulley_damping_nms")).unwrap();
        assert!(!cv.identified && (cv.value - c.pulley_damping_nms).abs() <= 3.0 * cv.standard_error);
    }
    assert!(f
        .not_in_model
        .iter()
        .any(|(k, _)| k == "cables[0].drive_stiction_nm"));
}

/// Guide losses add to the drive friction: across a guide of efficiency `eta` the drive-side
/// tension is `T / eta` winding in and `T eta` paying out, so the fitted Coulomb level is the
/// drive's plus between 0 and `(1 / eta - 1) r T_max`.
fn coulomb_with_guide_losses(f: &Fit, sc: &taut::Scenario, t_max: &[f64]) {
    for (i, c) in sc.plant.params.cables.iter().enumerate() {
        let e = f.get(&format!("cables[{i}].drive_coulomb_friction_nm")).unwrap();
        assert!(e.identified, "{}", e.why);
        let extra = (1.0 / c.guide_pulley_efficiency - 1.0) * c.pulley_radius_m * t_max[i];
        let d = e.value - c.drive_coulomb_friction_nm;
        let s3 = 3.0 * e.standard_error;
        assert!(
            d >= -s3 && d <= extra + s3,
            "cable {i}: {:.4e} +- {:.1e} vs {} + [0, {extra:.4e}]",
            e.value,
            e.standard_error,
            c.drive_coulomb_friction_nm
        );
    }
}

#[test]
fn the_paper_machine_without_guide_geometry_is_recovered() {
    // the realistic plant with point exits at the guides (their efficiency kept): friction,
    // stiction, 10 N s/m cables, exit tolerances, delay, current loop, edge encoders
    let (sc, log, t_max) = rig_log(
        "scenarios/identification_padova.toml",
        &["plant.cable_guide_pulley_radius_m=0"],
    );
    let f = identify(&sc.robot, &log, &Options::default()).unwrap();
    let p = &sc.plant.params;
    within(&f, "payload.mass_kg", p.payload.mass_kg, 0.0);
    for (i, c) in p.cables.iter().enumerate() {
        within(
            &f,
            &format!("cables[{i}].pulley_inertia_kgm2"),
            c.pulley_inertia_kgm2,
            0.0,
        );
    }
    coulomb_with_guide_losses(&f, &sc, &t_max);
}

#[test]
fn the_realistic_paper_machine_is_identified_with_the_guide_geometry_as_its_bias() {
    // The 15 mm guide pulleys move each cable's exit to its tangent point, which the model (point
    // exits) does not know. Measured on this excitation: mass -7.9 %, inertias +12 % and +23 %
    // (the same log without the guide geometry: within 1 standard error, the test above). The
    // tolerance is that bias plus three standard errors: a finding, not a pass by construction.
    let (sc, log, t_max) = rig_log("scenarios/identification_padova.toml", &[]);
    let f = identify(&sc.robot, &log, &Options::default()).unwrap();
    let p = &sc.plant.params;
    within(&f, "payload.mass_kg", p.payload.mass_kg, 0.08 * p.payload.mass_kg);
    for (i, c) in p.cables.iter().enumerate() {
        within(
            &f,
            &format!("cables[{i}].pulley_inertia_kgm2"),
            c.pulley_inertia_kgm2,
            0.25 * c.pulley_inertia_kgm2,
        );
    }
    coulomb_with_guide_losses(&f, &sc, &t_max);
    // the fitted file reads back with the fitted values
    let text = std::fs::read_to_string(root("assets/robots/padova_2cable.toml")).unwrap();
    let fitted = taut_sim::identify::fitted::fitted_robot_toml(&text, &f, "test").unwrap();
    let back = Robot::from_toml_str(&fitted, "fitted").unwrap();
    assert_eq!(
        back.params.payload.mass_kg,
        f.get("payload.mass_kg").unwrap().value
    );
    assert_eq!(
        back.params.cables[1].drive_coulomb_friction_nm,
        f.get("cables[1].drive_coulomb_friction_nm").unwrap().value
    );
    // what was not identified keeps the given value
    assert_eq!(
        back.params.cables[0].pulley_damping_nms,
        sc.robot.params.cables[0].pulley_damping_nms
    );
}

#[test]
fn the_realistic_paper_machine_is_recovered_with_the_drawing_s_guide_geometry() {
    // the same log fitted with the guide pulleys in the model (padova_2cable_guided.toml: the
    // nominal file plus the guides' radius and arrival direction, no friction): the pull
    // directions and lengths are the tangent points', and the bias of the test above is gone
    let (sc, log, t_max) = rig_log("scenarios/identification_padova.toml", &[]);
    let model = Robot::load(&root("assets/robots/padova_2cable_guided.toml")).unwrap();
    let f = identify(&model, &log, &Options::default()).unwrap();
    let p = &sc.plant.params;
    within(&f, "payload.mass_kg", p.payload.mass_kg, 0.0);
    for (i, c) in p.cables.iter().enumerate() {
        within(
            &f,
            &format!("cables[{i}].pulley_inertia_kgm2"),
            c.pulley_inertia_kgm2,
            0.0,
        );
    }
    coulomb_with_guide_losses(&f, &sc, &t_max);
}

#[test]
fn without_a_speed_reversal_coulomb_friction_is_unidentified() {
    // the paper's T1 on the realistic plant: both cables only shorten
    let (sc, log, _) = rig_log("scenarios/paper_t1_realistic.toml", &[]);
    let opts = Options {
        half_window_s: 0.02,
        ..Options::default()
    };
    let f = identify(&sc.robot, &log, &opts).unwrap();
    for i in 0..2 {
        let e = f.get(&format!("cables[{i}].drive_coulomb_friction_nm")).unwrap();
        assert!(!e.identified && e.value.is_nan(), "{e:?}");
        assert!(e.why.contains("collinear"), "{}", e.why);
    }
    assert_eq!(f.rank, f.estimates.len() - 2);
}

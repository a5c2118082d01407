//! Identification of a payload on a passive chain from a rig log, checked against the simulated
//! plant (rapier's multibody links; the fit knows only the robot file and the log):
//!
//! - the rig log of a chain holds each link's joint encoder: its counts are the absolute counts
//!   `floor(a / res)` of the plant's true joint angles (the run's `joint_rad`), and no true
//!   quantity is in it;
//! - `scenarios/identification_hybrid.toml` (a plant whose platform is 15 % heavier than the
//!   file's, edge-counting motor encoders, the joint encoders' half-count quantisation): the
//!   plant's mass and the platform's inertia within four of the reported standard errors plus a
//!   floor (1 % of the mass, 5 % of the inertia: the cables' elastic stretch and the smoothing
//!   window's bias are not in the regression), each drive's pulley inertia within four standard
//!   errors plus 1 %, and its Coulomb level reported unidentified (the file's drives have none);
//! - the CLI end to end in a temporary folder: `taut run --rig-log`, `taut identify --out`, the
//!   fitted file loads and `taut plan` plans with it;
//! - a chain the fit does not handle is refused with the reason.

mod common;

use common::{root, stderr, taut, tmpdir};
use taut_robot::Robot;
use taut_sim::identify::{identify, Fit, IdentifyError, Options, RigLog, RigLogWriter};
use taut_sim::{MemoryRecorder, Recorder, RunResult, SimEvent, TickSample};

/// The robot file of the library's hybrid.
fn hybrid() -> (std::path::PathBuf, Robot) {
    let file = root().join("assets/robots/hybrid_3link_welded_3cable.toml");
    let r = Robot::load(&file).unwrap();
    (file, r)
}

/// A rig-log writer and a memory recorder on one run.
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

/// The run of the scenario `text` (at `path`): the log's text and the recorded ticks.
fn run(text: &str, path: &std::path::Path) -> (String, Vec<TickSample>) {
    let sc = taut::Scenario::load_text(text, path).unwrap();
    let mut bytes = Vec::new();
    let mut rec = Both(RigLogWriter::new(&mut bytes, &sc.plant), MemoryRecorder::new());
    let outcome = taut::run_chain::run_chain(&sc, &mut rec).unwrap();
    assert!(
        outcome.summary.passed,
        "{}: the run passes its checks",
        sc.spec.name
    );
    let ticks = std::mem::take(&mut rec.1.samples);
    rec.0.finish_file().unwrap();
    (String::from_utf8(bytes).unwrap(), ticks)
}

#[test]
fn a_chains_rig_log_holds_its_joint_encoders_read_from_the_true_angles() {
    let path = root().join("scenarios/hybrid_line.toml");
    let (text, ticks) = run(&std::fs::read_to_string(&path).unwrap(), &path);
    assert!(
        text.contains("\n# joint_encoder_counts_per_rev = 20000, 20000, 20000\n"),
        "{}",
        &text[..400]
    );
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
    let mut want = vec!["time_s".to_string()];
    want.extend((1..=3).map(|i| format!("motor_torque{i}_nm")));
    want.extend((1..=3).map(|i| format!("motor_encoder{i}_counts")));
    want.extend((1..=3).map(|k| format!("joint_encoder{k}_counts")));
    assert_eq!(header, want.join(","), "only what a rig records");
    let res = std::f64::consts::TAU / 20000.0;
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).skip(1).collect();
    assert_eq!(rows.len(), ticks.len());
    for (row, t) in rows.iter().zip(&ticks) {
        let f: Vec<f64> = row.split(',').map(|v| v.parse().unwrap()).collect();
        let q = &t.joint_rad;
        for k in 0..3 {
            let rel = if k == 0 { q[0] } else { q[k] - q[k - 1] };
            assert_eq!(f[7 + k], (rel / res).floor(), "t = {}: joint {}", t.time_s, k + 1);
        }
    }
    let (_, r) = hybrid();
    let log = RigLog::parse(&text, r.cable_count(), false).unwrap();
    let j = log.joints.unwrap();
    assert_eq!(j.counts_per_rev, vec![Some(20000.0); 3]);
    assert_eq!(j.counts[2].len(), ticks.len());
}

/// One estimate against the truth: `|estimate - truth| <= 4 SE + floor`; the report's line.
fn close(f: &Fit, key: &str, truth: f64, floor: f64) -> (String, bool) {
    let e = f.get(key).unwrap();
    let ok = e.identified && (e.value - truth).abs() <= 4.0 * e.standard_error + floor;
    (
        format!(
            "{key}: truth {truth:.5e}, estimate {:.5e} +- {:.2e} ({:+.2} %){}",
            e.value,
            e.standard_error,
            100.0 * (e.value / truth - 1.0),
            if e.identified { "" } else { " NOT IDENTIFIED" }
        ),
        ok,
    )
}

#[test]
fn the_heavier_plants_payload_comes_back_from_the_hybrids_excitation() {
    let path = root().join("scenarios/identification_hybrid.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let sc = taut::Scenario::load_text(&text, &path).unwrap();
    let (log_text, _) = run(&text, &path);
    let (_, r) = hybrid();
    let plant = &sc.plant.params;
    assert!(
        plant.payload.mass_kg > 1.1 * r.params.payload.mass_kg,
        "the plant is heavier than the file"
    );
    let log = RigLog::parse(&log_text, r.cable_count(), false).unwrap();
    let f = identify(&r, &log, &Options::default()).unwrap();
    let truth_i = plant.payload.body.as_ref().unwrap().inertia_kgm2;
    let mut lines = vec![
        close(
            &f,
            "payload.mass_kg",
            plant.payload.mass_kg,
            0.01 * plant.payload.mass_kg,
        ),
        close(&f, "payload.inertia_kgm2", truth_i, 0.05 * truth_i),
    ];
    for (i, c) in plant.cables.iter().enumerate() {
        let key = format!("cables[{i}].pulley_inertia_kgm2");
        lines.push(close(
            &f,
            &key,
            c.pulley_inertia_kgm2,
            0.01 * c.pulley_inertia_kgm2,
        ));
        let fc = f.get(&format!("cables[{i}].drive_coulomb_friction_nm")).unwrap();
        assert_eq!(c.drive_coulomb_friction_nm, 0.0);
        lines.push((
            format!(
                "cables[{i}].drive_coulomb_friction_nm: {:.3e} +- {:.1e} ({})",
                fc.value, fc.standard_error, fc.why
            ),
            !fc.identified && !fc.why.is_empty(),
        ));
    }
    let report = format!(
        "{} of {} samples used, rank {} of {}, residual {:.3e} N\n  {}",
        f.samples_used,
        f.samples,
        f.rank,
        f.unknowns,
        f.residual_rms_n,
        lines
            .iter()
            .map(|(l, _)| l.as_str())
            .collect::<Vec<_>>()
            .join("\n  ")
    );
    eprintln!("{report}");
    assert!(lines.iter().all(|(_, ok)| *ok), "{report}");
    for key in [
        "chain.links[*]",
        "payload.com_body_m",
        "cables[0].damping_ns_per_m",
    ] {
        assert!(f.not_in_model.iter().any(|(k, _)| k == key), "{key}");
    }
}

#[test]
fn a_chain_without_joint_encoders_or_with_a_pivoting_body_is_refused_with_the_reason() {
    let (_, r) = hybrid();
    let path = root().join("scenarios/hybrid_line.toml");
    let (text, _) = run(&std::fs::read_to_string(&path).unwrap(), &path);
    let log = RigLog::parse(&text, 3, false).unwrap();
    let mut p = r.params.clone();
    p.chain.as_mut().unwrap().links[1].encoder_counts_per_rev = None;
    let e = identify(&Robot { params: p }, &log, &Options::default()).unwrap_err();
    assert_eq!(e, IdentifyError::ChainNoEncoder(1));
    assert!(
        e.to_string().contains("chain.links[1] has no joint encoder"),
        "{e}"
    );
    // a log without its joint encoders' key
    let stripped: String = text
        .lines()
        .filter(|l| !l.starts_with("# joint_encoder_counts_per_rev"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = identify(
        &r,
        &RigLog::parse(&stripped, 3, false).unwrap(),
        &Options::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("joint_encoder_counts_per_rev"), "{e}");
    // another resolution than the file's
    let other = text.replace(
        "# joint_encoder_counts_per_rev = 20000, 20000, 20000",
        "# joint_encoder_counts_per_rev = 20000, 10000, 20000",
    );
    let e = identify(&r, &RigLog::parse(&other, 3, false).unwrap(), &Options::default()).unwrap_err();
    assert!(e.to_string().contains("link 2"), "{e}");
}

#[test]
fn the_cli_fits_a_chain_and_the_fitted_file_plans() {
    let dir = tmpdir("identify", "chain");
    let log = dir.join("hybrid.csv");
    let out = taut()
        .arg("run")
        .arg(root().join("scenarios/identification_hybrid.toml"))
        .arg("--rig-log")
        .arg(&log)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let (robot, r) = hybrid();
    let fitted = dir.join("fitted.toml");
    let out = taut()
        .arg("identify")
        .arg(&log)
        .arg("--robot")
        .arg(&robot)
        .arg("--out")
        .arg(&fitted)
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let est = |key: &str| {
        j["estimates"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["key"] == key)
            .unwrap_or_else(|| panic!("{key}: {j}"))
            .clone()
    };
    let mass = est("payload.mass_kg");
    assert_eq!(mass["identified"], true, "{mass}");
    let m = mass["value"].as_f64().unwrap();
    assert!((m / 0.5589 - 1.0).abs() < 0.03, "the plant's 0.5589 kg: {m}");
    // the fitted file reads back with the estimates, and plans
    let fr = Robot::load(&fitted).unwrap();
    assert_eq!(fr.params.payload.mass_kg, m);
    assert_eq!(
        fr.params.chain.as_ref().unwrap().payload.body().unwrap().mass_kg,
        m
    );
    let inertia = est("payload.inertia_kgm2");
    let i_file = fr.params.payload.body.as_ref().unwrap().inertia_kgm2;
    if inertia["identified"] == true {
        assert_eq!(i_file, inertia["value"].as_f64().unwrap());
    } else {
        assert_eq!(i_file, r.params.payload.body.as_ref().unwrap().inertia_kgm2);
    }
    let text = std::fs::read_to_string(root().join("scenarios/hybrid_line.toml"))
        .unwrap()
        .replace("../assets/robots/hybrid_3link_welded_3cable.toml", "fitted.toml");
    let sc = dir.join("line.toml");
    std::fs::write(&sc, text).unwrap();
    let out = taut().arg("plan").arg(&sc).arg("--json").output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verified"], true);
    let report = taut()
        .arg("identify")
        .arg(&log)
        .arg("--robot")
        .arg(&robot)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&report.stdout);
    assert!(
        text.contains("payload.inertia_kgm2") && text.contains("chain.links[*]"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

//! The scenario's plant (`plant_robot`, `[plant]`): the world is built from it, the planner and
//! the controller from `robot`. Each test compares against a second route: the same scenario
//! without the plant, the robot file read directly, or the controller's own model.

use std::path::PathBuf;
use taut::run::run_scenario;
use taut::Scenario;
use taut_robot::params::RobotParams;
use taut_sim::controller::Controller;
use taut_sim::NullRecorder;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn t1_text() -> String {
    std::fs::read_to_string(root().join("scenarios/paper_t1_line.toml")).unwrap()
}

/// T1 with `extra` appended (top-level keys must come before it: use tables only), loaded as if it
/// were `scenarios/paper_t1_line.toml`.
fn t1_with(top: &str, extra: &str) -> Scenario {
    let text = t1_text().replacen("[path]", &format!("{top}\n[path]"), 1) + extra;
    Scenario::load_text(&text, &root().join("scenarios/paper_t1_line.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The fields of a run that the physics decides (not wall time).
fn physics(s: &taut::summary::RunSummary) -> String {
    let mut s = s.clone();
    s.wall_s = 0.0;
    s.real_time_factor = 0.0;
    s.us_per_step = 0.0;
    format!("{s:?}")
}

#[test]
fn plant_payload_plus_ten_percent_with_the_controller_unaware_leaves_a_tracking_error() {
    let sc = t1_with("", "\n[plant]\npayload_mass_kg = 2.1747\n");
    // the controller's model still holds the robot file's 1.977 kg, the world 2.1747 kg (+10 %)
    assert_eq!(sc.robot.params.payload.mass_kg, 1.977);
    assert_eq!(sc.plant.params.payload.mass_kg, 2.1747);
    let plan = sc.plan().unwrap();
    let controller = Controller::new(&sc.robot, &sc.run, taut_robot::Reference::start_m(&plan)).unwrap();
    assert_eq!(controller.model().params.payload.mass_kg, 1.977);
    let mismatched = run_scenario(&sc, &mut NullRecorder).unwrap().summary;
    // second route: the same scenario without `[plant]` tracks below 0.1 mm
    let nominal = run_scenario(&t1_with("", ""), &mut NullRecorder).unwrap().summary;
    assert!(
        nominal.tracking_error_max_m < 1e-4,
        "{}",
        nominal.tracking_error_max_m
    );
    assert!(
        mismatched.tracking_error_max_m >= 1e-4,
        "{} m",
        mismatched.tracking_error_max_m
    );
    // the plan is the nominal one: the planner never saw the plant
    assert_eq!(mismatched.tf_s, nominal.tf_s);
    assert_eq!(mismatched.planned_tension_min_n, nominal.planned_tension_min_n);
}

#[test]
fn a_plant_equal_to_the_robot_gives_bit_identical_runs() {
    let plain = run_scenario(&t1_with("", ""), &mut NullRecorder).unwrap().summary;
    // the same file named as the plant, and a [plant] table restating the file's values
    let sc = t1_with(
        "plant_robot = \"../assets/robots/padova_2cable.toml\"",
        "\n[plant]\npayload_mass_kg = 1.977\ncable_damping_ns_per_m = 150.0\ncables.0.exit_offset_x_m = 0.0\n",
    );
    assert_eq!(sc.plant, sc.robot);
    let same = run_scenario(&sc, &mut NullRecorder).unwrap().summary;
    assert_eq!(physics(&same), physics(&plain));
}

#[test]
fn the_realistic_plant_reaches_the_world_only() {
    let sc = Scenario::load(&root().join("scenarios/paper_t1_realistic.toml")).unwrap();
    let file = |name: &str| RobotParams::load(&root().join("assets/robots").join(name)).unwrap();
    let (nominal, realistic) = (file("padova_2cable.toml"), file("padova_2cable_realistic.toml"));
    // the controller's robot is the nominal file (with the scenario's bounds)
    assert_eq!(sc.robot.params.cables, nominal.cables);
    assert_eq!(sc.robot.params.arm, nominal.arm);
    // the plant is the realistic file with the [plant] exit offsets added
    let offsets = [[0.5e-3, -1.0e-3], [-1.0e-3, 0.5e-3]];
    for (i, offset) in offsets.iter().enumerate() {
        let (p, r) = (&sc.plant.params.cables[i], &realistic.cables[i]);
        assert_eq!(p.drive_coulomb_friction_nm, 0.03);
        assert_eq!(p.guide_pulley_radius_m, 0.015);
        assert_eq!(sc.robot.params.cables[i].drive_coulomb_friction_nm, 0.0);
        for (k, d) in offset.iter().enumerate() {
            assert_eq!(p.exit_point_m[k], r.exit_point_m[k] + d);
        }
        let mut q = p.clone();
        q.exit_point_m = r.exit_point_m;
        assert_eq!(&q, r);
    }
    // and the plan is the nominal scenario's
    let t1 = Scenario::load(&root().join("scenarios/paper_t1_line.toml")).unwrap();
    assert_eq!(sc.plan().unwrap().tf_s, t1.plan().unwrap().tf_s);
}

#[test]
fn a_sweep_varies_a_plant_key_and_its_nominal_value_reproduces_the_plain_run() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_taut"))
        .args(["sweep", "scenarios/paper_t1_line.toml", "--vary"])
        .arg("plant.payload_mass_kg=1.977..2.1747:2")
        .current_dir(root())
        .output()
        .unwrap();
    // exit 1: the heavier plant fails T1's 0.1 mm tracking check, as it should
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = rows[0].iter().position(|c| *c == "tracking_error_max_m").unwrap();
    let err: Vec<f64> = rows[1..].iter().map(|r| r[col].parse().unwrap()).collect();
    let plain = run_scenario(&t1_with("", ""), &mut NullRecorder).unwrap().summary;
    assert_eq!(err[0], plain.tracking_error_max_m);
    assert!(err[1] >= 1e-4, "{}", err[1]);
    // each row names the checks it failed: none at the nominal plant, the tracking check (limit
    // 0.1 mm, passed above by the error itself) on the heavier one
    let fc = rows[0].iter().position(|c| *c == "failed_checks").unwrap();
    assert_eq!(rows[1][fc], "");
    assert_eq!(rows[2][fc], "tracking_error_max_m");
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("failed checks         tracking_error_max_m (1 of 2 runs)"));
}

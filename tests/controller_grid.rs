//! The default controller over the stability study's grid (docs/results.md, "Controller
//! structure"), at a few of its points: the plant's cable damping at 0.02x, 0.1x and 1x the
//! nominal 150 N s/m (`plant.cable_damping_ns_per_m`: the plant only, the controller keeps its
//! robot file) and 0 or 3 ticks of actuation delay the controller does not compensate. At every
//! point the library scenarios' own settings otherwise, default controller: no slack event and a
//! tracking error below a bound set from the measured grid with margin. Computed torque, the
//! structure that was the default, fails the same grid at 0.1x: the grid discriminates.

use std::path::{Path, PathBuf};
use taut::edit::{Assignment, Editable};
use taut::run::run_plan;
use taut_sim::NullRecorder;

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"))
}

fn set(key: &str, value: f64) -> Assignment {
    Assignment {
        key: key.to_string(),
        value,
        origin: format!("{key}={value}"),
    }
}

/// `(max tracking error m, slack events, lowest tension N)` of `ed` at the plant damping and
/// actuation delay.
fn run(ed: &Editable, damping_ns_per_m: f64, delay_ticks: f64) -> (f64, usize, f64) {
    let sets = [
        set("plant.cable_damping_ns_per_m", damping_ns_per_m),
        set("sim.actuation_delay_ticks", delay_ticks),
    ];
    let sc = ed.scenario(&sets).expect("the copy loads");
    let plan = sc.plan().expect("plans");
    let s = run_plan(&sc, plan, &mut NullRecorder).expect("runs").summary;
    let lowest = s.tension_min_n.iter().cloned().fold(f64::INFINITY, f64::min);
    (s.tracking_error_max_m, s.slack_events.len(), lowest)
}

/// Measured maxima over the grid 3..150 N s/m x 0..3 ticks (docs/results.md): T1 0.56 mm (at 3
/// ticks; 0.04-0.06 mm at none), T2 0.09 mm, the realistic T1 6.18 mm (the guide pulleys the
/// model lacks), the three-cable point mass 0.78 mm. Each bound is about 1.5-3x its maximum: room
/// for other platforms' floating point, not for a loop that rings (an unstable cell is 15-900 mm
/// with tens of slack events).
#[test]
fn the_default_controller_stays_bounded_over_damping_and_delay() {
    let cases = [
        ("paper_t1_line", 1.0e-3),
        ("paper_t2_circle", 0.25e-3),
        ("paper_t1_realistic", 8.0e-3),
        ("point_mass_3cable_realistic", 1.5e-3),
    ];
    for (name, bound_m) in cases {
        let ed = Editable::load(&scenario(name)).unwrap();
        for damping in [3.0, 15.0, 150.0] {
            for delay in [0.0, 3.0] {
                let (err, slack, lowest) = run(&ed, damping, delay);
                let at = format!("{name} at {damping} N s/m, {delay} ticks");
                println!(
                    "{at}: {:.4} mm, {slack} slack events, lowest {lowest:.2} N",
                    err * 1e3
                );
                assert_eq!(slack, 0, "{at}");
                assert!(lowest > 0.5, "{at}: {lowest} N");
                assert!(err < bound_m, "{at}: {err} m (bound {bound_m} m)");
            }
        }
    }
}

#[test]
fn computed_torque_is_the_structure_that_fails_at_a_tenth_of_the_damping() {
    let path = scenario("paper_t1_line");
    let text = std::fs::read_to_string(&path).unwrap() + "\n[controller]\nstructure = \"computed_torque\"\n";
    let ed = Editable::from_text(&text, &path).unwrap();
    // at the nominal damping it tracks (0.04 mm measured)
    let (err, slack, _) = run(&ed, 150.0, 0.0);
    assert!(slack == 0 && err < 1e-4, "{err} m, {slack} slack events");
    // at 0.1x it rings into slack (220 mm, 35 slack events measured)
    let (err, slack, _) = run(&ed, 15.0, 0.0);
    assert!(slack > 0 && err > 1e-2, "{err} m, {slack} slack events");
}

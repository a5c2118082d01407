//! Shared fixtures: the reference robot and the paper's two plans, built as
//! planner/tests/common/mod.rs does; every robot file of `assets/robots/`; a quintic line.
#![allow(dead_code)]

use nalgebra::Vector2;
use std::path::Path;
use taut_planner::prelude::*;
use taut_robot::{Reference, ReferenceSample, Robot};

pub fn robot() -> Robot {
    load("padova_2cable")
}

/// The robot file `assets/robots/{name}.toml`.
pub fn load(name: &str) -> Robot {
    let path = format!("{}/../assets/robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Robot::load(Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Every point-payload robot file of `assets/robots/` (name without `.toml`, robot), sorted by
/// name; the rigid-body files are the body tests' robots (`robots_bodies.rs` checks that).
pub fn robots() -> Vec<(String, Robot)> {
    let dir = format!("{}/../assets/robots", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("assets/robots")
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_suffix(".toml").map(str::to_string)
        })
        .collect();
    names.sort();
    assert!(names.len() >= 10, "{names:?}");
    names
        .into_iter()
        .map(|n| (n.clone(), load(&n)))
        .filter(|(_, r)| r.body().is_none() && r.params.chain.is_none())
        .collect()
}

/// The nominal robot of a robot file: `*_realistic` and `*_guided` files describe a plant (or a
/// calibrated model) of the file without the suffix.
pub fn nominal_name(name: &str) -> String {
    name.trim_end_matches("_realistic")
        .trim_end_matches("_guided")
        .to_string()
}

/// The robot files that are nominal machines (no `_realistic` plant, no `_guided` model).
pub fn nominal_robots() -> Vec<(String, Robot)> {
    robots()
        .into_iter()
        .filter(|(n, _)| nominal_name(n) == *n)
        .collect()
}

/// The `*_realistic` plant files with the controller's model of each: the `*_guided` file where
/// there is one (the calibrated geometry), else the nominal file.
pub fn realistic_plants() -> Vec<(String, Robot, Robot)> {
    let all = robots();
    all.iter()
        .filter(|(n, _)| n.ends_with("_realistic"))
        .map(|(n, plant)| {
            let nominal = nominal_name(n);
            let guided = format!("{nominal}_guided");
            let model = all
                .iter()
                .find(|(m, _)| *m == guided)
                .or_else(|| all.iter().find(|(m, _)| *m == nominal))
                .expect("the nominal file of a realistic one")
                .1
                .clone();
            (n.clone(), plant.clone(), model)
        })
        .collect()
}

/// T1 (docs/model.md section 6, [`taut_planner::paper::t1_request`]) with `settings`.
pub fn t1_request(settings: PlannerSettings) -> PlanRequest {
    PlanRequest {
        settings,
        ..taut_planner::paper::t1_request()
    }
}

/// T2 (docs/model.md section 6, [`taut_planner::paper::t2_request`]) with `settings`.
pub fn t2_request(settings: PlannerSettings) -> PlanRequest {
    PlanRequest {
        settings,
        ..taut_planner::paper::t2_request()
    }
}

pub fn t1(robot: &Robot) -> Plan {
    plan(robot, &t1_request(PlannerSettings::default())).expect("T1 plans")
}

pub fn t2(robot: &Robot) -> Plan {
    plan(robot, &t2_request(PlannerSettings::default())).expect("T2 plans")
}

/// The model's tensions along a plan (eq. 4 at the planned state), N.
pub fn plan_tension(robot: &Robot, plan: &Plan, time_s: f64) -> [f64; 2] {
    let p = plan.sample(time_s);
    let tau = robot
        .tensions(p.x, p.xd, p.xdd)
        .expect("the plan stays in the model's domain");
    [tau[0], tau[1]]
}

/// The straight line from `a` to `b` in `duration_s` with the quintic time law
/// `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`, `tau = t / T` (at rest at both ends).
#[derive(Debug, Clone, Copy)]
pub struct QuinticLine {
    pub a: Vector2<f64>,
    pub b: Vector2<f64>,
    pub duration_s: f64,
}

impl QuinticLine {
    /// `(s, s', s'')` in `tau`.
    pub fn law(tau: f64) -> (f64, f64, f64) {
        let t = tau.clamp(0.0, 1.0);
        (
            t * t * t * (10.0 - 15.0 * t + 6.0 * t * t),
            30.0 * t * t * (1.0 - t) * (1.0 - t),
            60.0 * t * (1.0 - t) * (1.0 - 2.0 * t),
        )
    }
}

impl Reference for QuinticLine {
    fn duration_s(&self) -> f64 {
        self.duration_s
    }
    fn start_m(&self) -> Vector2<f64> {
        self.a
    }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let big_t = self.duration_s;
        let (s, sd, sdd) = Self::law(time_s / big_t);
        let d = self.b - self.a;
        ReferenceSample {
            x_m: self.a + s * d,
            xd_mps: sd / big_t * d,
            xdd_mps2: sdd / (big_t * big_t) * d,
            ..Default::default()
        }
    }
}

/// The 1 s quintic line of the tests on `robot`: `(-0.15, -0.1) -> (0.15, -0.25)` m for a free
/// payload, `(0.1, -0.25) -> (-0.1, -0.45)` m on the arm's robots (the first starts outside the
/// Padova machine's static equilibrium workspace); both inside the static workspace of every file,
/// their tensions inside the bounds.
pub fn line_for(robot: &Robot) -> QuinticLine {
    let (a, b) = if robot.arm().is_some() {
        (Vector2::new(0.1, -0.25), Vector2::new(-0.1, -0.45))
    } else {
        (Vector2::new(-0.15, -0.1), Vector2::new(0.15, -0.25))
    };
    QuinticLine {
        a,
        b,
        duration_s: 1.0,
    }
}

/// The line of the point-mass tests, `(-0.15, -0.1) -> (0.15, -0.25)` m in 1 s.
pub fn line() -> QuinticLine {
    QuinticLine {
        a: Vector2::new(-0.15, -0.1),
        b: Vector2::new(0.15, -0.25),
        duration_s: 1.0,
    }
}

/// A step of the reference: at `x0` until `at_s`, then at `x0 + jump` (velocity and
/// acceleration zero): a closed-loop step response.
pub struct Step {
    pub x0: Vector2<f64>,
    pub jump: Vector2<f64>,
    pub at_s: f64,
}

impl Reference for Step {
    fn duration_s(&self) -> f64 {
        self.at_s + 0.05
    }
    fn start_m(&self) -> Vector2<f64> {
        self.x0
    }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let x_m = if time_s >= self.at_s {
            self.x0 + self.jump
        } else {
            self.x0
        };
        ReferenceSample {
            x_m,
            ..Default::default()
        }
    }
}

/// `robot` with the scalar keys set (`cables[*].drive_stiction_nm`, ...).
pub fn with(robot: &Robot, keys: &[(&str, f64)]) -> Robot {
    keys.iter()
        .fold(robot.clone(), |r, &(k, v)| r.with_scalar(k, v, k).unwrap())
}

/// The computed-torque structure with the drive loop it was tuned with
/// (`pulley_kp_nm_per_rad = 5`, pulley observer 300 rad/s, the defaults before the cascaded
/// structure): for the tests of that law and the measurements made with it.
pub fn computed_torque() -> taut_sim::RunTables {
    let mut t = taut_sim::RunTables::default();
    t.controller.structure = taut_sim::ControlStructure::ComputedTorque;
    t.controller.pulley_kp_nm_per_rad = 5.0;
    t.controller.pulley_observer_bandwidth_rad_per_s = 300.0;
    t
}

//! `taut sew`: the static equilibrium workspace of a robot file, as text, JSON and CSV.

use crate::output::Csv;
use taut_robot::prelude::*;

/// Points of each class, in report order.
pub fn counts(map: &SewMap) -> [(&'static str, usize); 5] {
    [
        ("feasible", map.count(SewClass::Feasible)),
        ("slack", map.count(SewClass::Slack)),
        ("overload", map.count(SewClass::Overload)),
        ("unreachable", map.count(SewClass::Unreachable)),
        ("singular", map.count(SewClass::Singular)),
    ]
}

/// The class of a point as written in CSV and JSON (`feasible`, `slack`, ...).
fn class_name(class: SewClass) -> String {
    serde_json::to_value(class)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_else(|| "?".into())
}

/// One row per grid point: `x_m, y_m, class, tension1_n, tension2_n`.
pub fn csv(map: &SewMap) -> Csv {
    let mut out = Csv::new(&["x_m", "y_m", "class", "tension1_n", "tension2_n"]);
    for p in &map.points {
        out.raw(&format!(
            "{},{},{},{},{}",
            p.x_m,
            p.y_m,
            class_name(p.class),
            p.tension_n[0],
            p.tension_n[1]
        ));
    }
    out
}

/// The `taut sew --json` object.
pub fn json(robot: &Robot, map: &SewMap) -> serde_json::Value {
    let mut obj = serde_json::json!({
        "robot": robot.params.name,
        "nx": map.nx, "ny": map.ny,
        "fraction": map.fraction(),
        "fraction_within_tension_max": map.fraction_within_limits(),
    });
    for (k, v) in counts(map) {
        obj[k] = v.into();
    }
    obj
}

/// The readable report of `taut sew`, with a coarse picture of the map.
pub fn text(robot: &Robot, map: &SewMap) -> String {
    let mut s = format!("robot        {}\n", robot.params.name);
    s += &format!(
        "base polygon {} x {} m, grid {} x {}\n",
        robot.params.base.width_m, robot.params.base.height_m, map.nx, map.ny
    );
    s += &format!(
        "SEW fraction {:.1} % of the base polygon (static tensions > 0); {:.1} % also within tension_max\n",
        100.0 * map.fraction(),
        100.0 * map.fraction_within_limits()
    );
    for (k, v) in counts(map) {
        s += &format!("  {k:<12}{v:>7} points\n");
    }
    s + &ascii_map(map)
}

/// A coarse picture of the map, top row first: `#` feasible, `.` slack, `^` overload,
/// ` ` unreachable, `x` singular.
pub fn ascii_map(map: &SewMap) -> String {
    ascii_classes(map.nx, map.ny, &|k| map.points[k].class)
}

/// The picture of an `nx` x `ny` map whose cell `k` (row-major from the bottom-left) has class
/// `class(k)`: at most 36 x 28 characters, top row first.
fn ascii_classes(nx: usize, ny: usize, class: &dyn Fn(usize) -> SewClass) -> String {
    let step_x = (nx / 36).max(1);
    let step_y = (ny / 28).max(1);
    let mut s = String::new();
    for iy in (0..ny).rev().step_by(step_y) {
        s.push_str("  |");
        for ix in (0..nx).step_by(step_x) {
            s.push(match class(iy * nx + ix) {
                SewClass::Feasible => '#',
                SewClass::Slack => '.',
                SewClass::Overload => '^',
                SewClass::Unreachable => ' ',
                SewClass::Singular => 'x',
            });
        }
        s.push_str("|\n");
    }
    s
}

/// `taut sew` on a planar robot of the family: the wrench-feasible static workspace (tensions in
/// `[t_min, t_max]` hold the payload at rest; the exact distribution decides).
pub mod planar {
    use crate::output::Csv;
    use taut_robot::planar::{PlanarRobot, PlanarWorkspace};
    use taut_robot::prelude::SewClass;

    fn counts(map: &PlanarWorkspace) -> [(&'static str, usize); 4] {
        [
            ("feasible", map.count(SewClass::Feasible)),
            ("slack", map.count(SewClass::Slack)),
            ("overload", map.count(SewClass::Overload)),
            ("singular", map.count(SewClass::Singular)),
        ]
    }

    /// One row per grid point: `x_m, y_m, class, tension1_n, ..., tensionM_n` (empty where no
    /// tensions hold the payload).
    pub fn csv(robot: &PlanarRobot, map: &PlanarWorkspace) -> Csv {
        let m = robot.cable_count();
        let names: Vec<String> = ["x_m", "y_m", "class"]
            .iter()
            .map(|s| s.to_string())
            .chain((1..=m).map(|i| format!("tension{i}_n")))
            .collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let mut out = Csv::new(&refs);
        for p in &map.points {
            let t: Vec<String> = (0..m)
                .map(|i| p.tension_n.get(i).map(|v| v.to_string()).unwrap_or_default())
                .collect();
            out.raw(&format!(
                "{},{},{},{}",
                p.x_m,
                p.y_m,
                super::class_name(p.class),
                t.join(",")
            ));
        }
        out
    }

    /// The `taut sew --json` object.
    pub fn json(robot: &PlanarRobot, map: &PlanarWorkspace) -> serde_json::Value {
        let mut obj = serde_json::json!({
            "robot": robot.params.name,
            "kind": "point_mass",
            "cables": robot.cable_count(),
            "nx": map.nx, "ny": map.ny,
            "fraction": map.fraction(),
            "fraction_without_tension_max": map.fraction_without_max(),
        });
        for (k, v) in counts(map) {
            obj[k] = v.into();
        }
        obj
    }

    /// The readable report, with a coarse picture of the map.
    pub fn text(robot: &PlanarRobot, map: &PlanarWorkspace) -> String {
        let b = robot.params.limits;
        let mut s = format!(
            "robot        {} (point mass on {} cables)\n",
            robot.params.name,
            robot.cable_count()
        );
        s += &format!(
            "base         {} x {} m, grid {} x {}\n",
            robot.params.base.width_m, robot.params.base.height_m, map.nx, map.ny
        );
        s += &format!(
            "static workspace {:.1} % of the base (tensions in [{}, {}] N hold the payload); {:.1} % without tension_max\n",
            100.0 * map.fraction(),
            b.min_n(),
            b.max_n(),
            100.0 * map.fraction_without_max()
        );
        for (k, v) in counts(map) {
            s += &format!("  {k:<12}{v:>7} points\n");
        }
        s + &super::ascii_classes(map.nx, map.ny, &|k| map.points[k].class)
    }
}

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
pub fn class_name(class: SewClass) -> String {
    serde_json::to_value(class)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_else(|| "?".into())
}

/// One row per grid point: `x_m, y_m, class, tension1_n, ..., tensionM_n` (the static tensions:
/// see [`SewPoint::tension_n`]).
pub fn csv(map: &SewMap) -> Csv {
    let m = map.points.first().map_or(0, |p| p.tension_n.len());
    let names: Vec<String> = ["x_m", "y_m", "class"]
        .iter()
        .map(|s| s.to_string())
        .chain((1..=m).map(|i| format!("tension{i}_n")))
        .collect();
    let mut out = Csv::new(&names.iter().map(String::as_str).collect::<Vec<_>>());
    for p in &map.points {
        let mut line = format!("{},{},{}", p.x_m, p.y_m, class_name(p.class));
        for t in &p.tension_n {
            line.push_str(&format!(",{t}"));
        }
        out.raw(&line);
    }
    out
}

/// The `taut sew --json` object (`orientation_rad`: the orientation of a rigid body's map, `None` for a point payload;
/// `chain` is `null`: [`crate::sew_chain::json`] fills it).
pub fn json(robot: &Robot, map: &SewMap, orientation_rad: Option<f64>) -> serde_json::Value {
    let mut obj = serde_json::json!({
        "robot": robot.params.name,
        "nx": map.nx, "ny": map.ny,
        "fraction": map.fraction(),
        "fraction_within_tension_max": map.fraction_within_limits(),
        "orientation_rad": orientation_rad,
        "orientations": serde_json::Value::Null,
        "chain": serde_json::Value::Null,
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
    let lo = robot.params.limits.min_n();
    let held = if lo == 0.0 {
        "static tensions > 0".to_string()
    } else {
        format!("static tensions >= tension_min = {lo} N")
    };
    s += &format!(
        "SEW fraction {:.1} % of the base polygon ({held}); {:.1} % also within tension_max\n",
        100.0 * map.fraction(),
        100.0 * map.fraction_within_limits()
    );
    for (k, v) in counts(map) {
        s += &format!("  {k:<12}{v:>7} point{}\n", if v == 1 { "" } else { "s" });
    }
    s + &ascii_map(map) + LEGEND
}

/// The legend printed under the picture.
pub const LEGEND: &str =
    "  legend: # feasible (held at rest within the tension limits), . slack, ^ overload (above tension_max),\n          (blank) unreachable by the arm, x singular; top row = top of the base polygon (+Y up)\n";

/// A coarse picture of the map, top row first: `#` feasible, `.` slack, `^` overload,
/// ` ` unreachable, `x` singular.
pub fn ascii_map(map: &SewMap) -> String {
    ascii_classes(map.nx, map.ny, &|k| map.points[k].class)
}

/// The picture of an `nx` x `ny` map whose cell `k` (row-major from the bottom-left) has class
/// `class(k)`: at most 36 x 28 characters, top row first.
pub fn ascii_classes(nx: usize, ny: usize, class: &dyn Fn(usize) -> SewClass) -> String {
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

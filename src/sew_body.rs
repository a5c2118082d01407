//! `taut sew` of a rigid body: the orientation flags, and the total-orientation workspace as
//! text, JSON and CSV (the map at one orientation is reported as a point payload's, by
//! [`crate::sew`]).

use crate::output::Csv;
use taut_robot::body::OrientationMap;
use taut_robot::prelude::*;

/// Most orientations of `--orientation-range`.
pub const MAX_ORIENTATIONS: usize = 3600;
/// Most pose evaluations of one map (grid points times orientations).
pub const MAX_EVALUATIONS: usize = 50_000_000;

/// `--orientation-range A..B:N`: `N >= 2` orientations from `A` to `B > A` (rad, both included).
pub fn parse_range(text: &str) -> Result<(f64, f64, usize), String> {
    let bad = |why: &str| format!("--orientation-range {text}: {why}; write A..B:N, e.g. -0.5..0.5:21 (rad)");
    let (range, n) = text.rsplit_once(':').ok_or_else(|| bad("no :N"))?;
    let (a, b) = range.split_once("..").ok_or_else(|| bad("no A..B"))?;
    let num = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(a), Some(b)) = (num(a), num(b)) else {
        return Err(bad("A and B must be finite numbers (rad)"));
    };
    let max = crate::scenario_body::MAX_ORIENTATION_RAD;
    if a.abs() > max || b.abs() > max || a >= b {
        return Err(bad(&format!("needs -{max} <= A < B <= {max}")));
    }
    let n: usize = n
        .trim()
        .parse()
        .ok()
        .filter(|n| (2..=MAX_ORIENTATIONS).contains(n))
        .ok_or_else(|| bad(&format!("N must be a whole number from 2 to {MAX_ORIENTATIONS}")))?;
    Ok((a, b, n))
}

/// One row per grid point: `x_m, y_m, feasible_orientations, held_orientations, range_from_rad,
/// range_to_rad` (the longest run of consecutive feasible orientations; empty without one).
pub fn csv(map: &OrientationMap) -> Csv {
    let mut out = Csv::new(&[
        "x_m",
        "y_m",
        "feasible_orientations",
        "held_orientations",
        "range_from_rad",
        "range_to_rad",
    ]);
    for p in &map.points {
        let (a, b) = p.range_rad.map_or((String::new(), String::new()), |[a, b]| {
            (a.to_string(), b.to_string())
        });
        out.raw(&format!("{},{},{},{},{a},{b}", p.x_m, p.y_m, p.feasible, p.held));
    }
    out
}

/// The `taut sew --json` object of the total-orientation map: the keys of the map at one
/// orientation, over every orientation (`fraction`: held by tensions `>= t_min` at all of them,
/// `fraction_within_tension_max` and `feasible`: within the bounds at all of them; the other
/// classes `null`), and `orientations` (`chain`: `null`; a chain's map fills it).
pub fn json(robot: &Robot, map: &OrientationMap) -> serde_json::Value {
    let n = map.orientations_rad.len();
    serde_json::json!({
        "robot": robot.params.name,
        "nx": map.nx, "ny": map.ny,
        "fraction": map.fraction_all_held(),
        "fraction_within_tension_max": map.fraction_all(),
        "feasible": map.points.iter().filter(|p| p.feasible == n).count(),
        "slack": null, "overload": null, "unreachable": null, "singular": null,
        "orientation_rad": null,
        "orientations": {
            "from_rad": map.orientations_rad.first(),
            "to_rad": map.orientations_rad.last(),
            "n": n,
            "fraction_all": map.fraction_all(),
            "fraction_some": map.fraction_some(),
            "fraction_all_held": map.fraction_all_held(),
        },
        "chain": null,
    })
}

/// The legend of the total-orientation picture.
pub const LEGEND: &str = "  legend: # feasible at every orientation, + at some, . at none; top row = top of the base polygon (+Y up)\n";

/// The readable report of the total-orientation map, with a coarse picture.
pub fn text(robot: &Robot, map: &OrientationMap) -> String {
    let n = map.orientations_rad.len();
    let b = robot.params.limits;
    let kind = if robot.params.chain.is_some() {
        "a body on a passive chain"
    } else {
        "rigid body"
    };
    let mut s = format!("robot        {} ({kind})\n", robot.params.name);
    s += &format!(
        "base polygon {} x {} m, grid {} x {}\n",
        robot.params.base.width_m, robot.params.base.height_m, map.nx, map.ny
    );
    s += &format!(
        "orientations {n} from {:.4} to {:.4} rad\n",
        map.orientations_rad[0],
        map.orientations_rad[n - 1]
    );
    s += &format!(
        "total-orientation workspace {:.1} % of the base polygon (tensions in [{}, {}] N hold the body at rest at every orientation)\n",
        100.0 * map.fraction_all(),
        b.min_n(),
        b.max_n()
    );
    s += &format!(
        "  {:.1} % at some orientation; {:.1} % held by tensions >= {} N (no upper bound) at every orientation\n",
        100.0 * map.fraction_some(),
        100.0 * map.fraction_all_held(),
        b.min_n()
    );
    s += &crate::sew::ascii_classes(map.nx, map.ny, &|k| {
        let f = map.points[k].feasible;
        if f == n {
            SewClass::Feasible
        } else if f > 0 {
            SewClass::Overload
        } else {
            SewClass::Slack
        }
    })
    .replace('^', "+");
    s + LEGEND
}

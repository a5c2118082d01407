//! `taut sew` of a payload on a passive chain (`taut_robot::chain::workspace`): the map at one
//! orientation as text, JSON and CSV (with each point's joint angles), the orientation flags'
//! refusals where the pose has no orientation to take; the total-orientation map is reported as a
//! rigid body's ([`crate::sew_body`]).

use crate::output::Csv;
use taut_robot::chain::{Chain, ChainPayload, ChainSewMap, RestOrientation};
use taut_robot::prelude::*;

/// What the sew JSON's `chain` object holds (`null` without a chain).
pub fn chain_json(chain: &Chain) -> serde_json::Value {
    let f = chain.freedom();
    serde_json::json!({
        "links": chain.link_count(),
        "payload_joint": match chain.params.payload {
            ChainPayload::Welded { .. } => "welded",
            _ => "pivot",
        },
        "payload": if chain.params.payload.body().is_some() { "body" } else { "point" },
        "freedom": f,
        "cables": chain.cable_count(),
        "redundant": chain.cable_count() > f,
    })
}

/// One row per grid point: `x_m, y_m, class, joint1_rad, ..., jointf_rad, tension1_n, ...,
/// tensionm_n` (the coordinates of the inverse kinematics, a pivoted body's orientation last;
/// NaN where the chain cannot reach the point).
pub fn csv(map: &ChainSewMap) -> Csv {
    let f = map.q_rad.first().map_or(0, Vec::len);
    let m = map.map.points.first().map_or(0, |p| p.tension_n.len());
    let names: Vec<String> = ["x_m", "y_m", "class"]
        .iter()
        .map(|s| s.to_string())
        .chain((1..=f).map(|k| format!("joint{k}_rad")))
        .chain((1..=m).map(|i| format!("tension{i}_n")))
        .collect();
    let mut out = Csv::new(&names.iter().map(String::as_str).collect::<Vec<_>>());
    for (p, q) in map.map.points.iter().zip(&map.q_rad) {
        let mut line = format!("{},{},{}", p.x_m, p.y_m, crate::sew::class_name(p.class));
        for v in q.iter().chain(&p.tension_n) {
            line.push_str(&format!(",{v}"));
        }
        out.raw(&line);
    }
    out
}

/// The `taut sew --json` object of a chain's map at one orientation: a point payload's keys, and
/// `chain`.
pub fn json(robot: &Robot, chain: &Chain, map: &ChainSewMap) -> serde_json::Value {
    let mut obj = crate::sew::json(robot, &map.map, map.orientation_rad);
    obj["chain"] = chain_json(chain);
    obj
}

/// The chain's line of the report.
pub fn chain_line(chain: &Chain) -> String {
    let f = chain.freedom();
    let (m, n) = (chain.cable_count(), chain.link_count());
    format!(
        "chain        {n} link{}, {} payload, {f} degree{} of freedom on {m} cable{}{}\n",
        if n == 1 { "" } else { "s" },
        taut_robot::params::joint_word(&chain.params),
        if f == 1 { "" } else { "s" },
        if m == 1 { "" } else { "s" },
        if m > f {
            " (redundant: the exact distribution decides)"
        } else {
            " (the static tensions are unique)"
        }
    )
}

/// The legend printed under a chain's picture.
pub const LEGEND: &str = "  legend: # feasible (held at rest within the tension limits), . slack, ^ overload (above tension_max),\n          (blank) unreachable by the chain, x the cables cannot determine the chain's motion there;\n          top row = top of the base polygon (+Y up)\n";

/// The readable report of a chain's map, with a coarse picture.
pub fn text(robot: &Robot, chain: &Chain, map: &ChainSewMap) -> String {
    let mut s = format!("robot        {}\n", robot.params.name);
    s += &chain_line(chain);
    s += &match (chain.rest_orientation(), map.orientation_rad) {
        (RestOrientation::Given, Some(phi)) => {
            format!("orientation  {phi} rad (the payload's orientation of the map)\n")
        }
        (RestOrientation::FixedByJoints, _) => {
            "orientation  the joints fix the welded body's orientation at each point\n".to_string()
        }
        _ => String::new(),
    };
    let reach = 1.0 - map.map.count(SewClass::Unreachable) as f64 / map.map.points.len().max(1) as f64;
    s += &format!(
        "base polygon {} x {} m, grid {} x {}; the chain reaches {:.1} % of it\n",
        robot.params.base.width_m,
        robot.params.base.height_m,
        map.map.nx,
        map.map.ny,
        100.0 * reach
    );
    let lo = robot.params.limits.min_n();
    s += &format!(
        "SEW fraction {:.1} % of the base polygon (static tensions {} {lo} N); {:.1} % also within tension_max\n",
        100.0 * map.map.fraction(),
        if lo == 0.0 { ">" } else { ">= tension_min =" },
        100.0 * map.map.fraction_within_limits()
    );
    for (k, v) in crate::sew::counts(&map.map) {
        s += &format!("  {k:<12}{v:>7} point{}\n", if v == 1 { "" } else { "s" });
    }
    s + &crate::sew::ascii_map(&map.map) + LEGEND
}

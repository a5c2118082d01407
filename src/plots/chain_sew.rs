//! The static-equilibrium-workspace figure of a payload on a passive chain: the map's classes over
//! the base polygon, the cable exits and the chain's base joint.

use super::figures::{tension_limits_n, with_cable_name};
use super::sew::{workspace_svg, WorkspaceView};
use taut_robot::chain::{Chain, ChainSewMap};
use taut_robot::prelude::*;

/// `sew.svg` of a chain's map (at its orientation, where it has one).
pub fn chain_sew_figure(name: &str, robot: &Robot, chain: &Chain, map: &ChainSewMap) -> String {
    let (tmin, tmax) = tension_limits_n(robot);
    let m = robot.cable_count();
    let at = map
        .orientation_rad
        .map(|phi| format!(" at {phi} rad"))
        .unwrap_or_default();
    let (feasible_label, overload_label, slack_label) = if m > chain.freedom() {
        (
            format!("tensions in [{tmin}, {tmax}] N hold the chain at rest{at}"),
            format!("only with a tension > {tmax} N"),
            format!("not even with unbounded tensions >= {tmin} N"),
        )
    } else {
        (
            format!("SEW: static tensions in ({tmin}, {tmax}] N{at}"),
            format!("a static tension > {tmax} N"),
            format!("a static tension <= {tmin} N (slack)"),
        )
    };
    let view = WorkspaceView {
        width_m: robot.params.base.width_m,
        height_m: robot.params.base.height_m,
        nx: map.map.nx,
        ny: map.map.ny,
        cells: map.map.points.iter().map(|p| (p.x_m, p.y_m, p.class)).collect(),
        exits: chain.exits.clone(),
        exit_names: (0..m)
            .map(|i| with_cable_name(robot, i, format!("A{}", i + 1)))
            .collect(),
        arm_base: Some(chain.base_joint()),
        base_label: "chain base joint O (grey: out of reach, or the cables cannot determine the motion)"
            .into(),
        title: format!("{name}: static equilibrium workspace of the chain{at}"),
        exits_label: format!("cable exits A1..A{m}"),
        feasible_label,
        overload_label,
        slack_label,
        platforms: Vec::new(),
    };
    workspace_svg(name, &view, &[])
}

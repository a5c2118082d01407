//! `taut init`: commented starting files. A robot file for `m` cables (with or without the
//! paper's passive two-link arm) and a scenario for a given robot: a straight line through the
//! deepest part of the robot's static equilibrium workspace (a payload on a passive chain: the
//! chain's, at orientation 0 where its pose takes one; on one link, an arc of its circle,
//! `init_arc.rs`), verified by planning it before the file is written. What is written passes
//! `taut check` as it is.

use crate::init_arc::{arc_on_circle, CircleArc};
use crate::scenario::Scenario;
use anyhow::{bail, Result};
use std::fmt::Write;
use std::path::{Component, Path, PathBuf};
use taut_robot::prelude::*;

/// Most cables `taut init robot` places (the corners and the midpoints of the sides).
pub const MAX_CABLES: usize = 8;

/// The exits of `m` cables on a `w` x `h` rectangle, with a word for each: the top corners first
/// (they carry the weight), then the bottom, then the midpoints of the sides.
fn exits(m: usize, w: f64, h: f64) -> Vec<([f64; 2], &'static str)> {
    let (x, y) = (w / 2.0, h / 2.0);
    let mut all = vec![([-x, y], "top left"), ([x, y], "top right")];
    if m == 3 {
        all.push(([0.0, -y], "bottom middle"));
    } else {
        all.extend([
            ([x, -y], "bottom right"),
            ([-x, -y], "bottom left"),
            ([0.0, y], "top middle"),
            ([0.0, -y], "bottom middle"),
            ([-x, 0.0], "left middle"),
            ([x, 0.0], "right middle"),
        ]);
    }
    all.truncate(m);
    all
}

/// A robot file: `m` cables, a 2 kg point payload, optionally carried by the paper's arm.
pub fn robot_file(name: &str, m: usize, arm: bool) -> Result<String> {
    if !(2..=MAX_CABLES).contains(&m) {
        bail!("--cables {m}: must be from 2 (the payload's two degrees of freedom) to {MAX_CABLES}");
    }
    let (w, h) = if arm { (0.712, 1.108) } else { (1.0, 1.108) };
    // two cables are held taut by gravity alone; more cables pull against each other, and a floor
    // of 5 N keeps every one of them off slack
    let (t_min, t_max) = if m == 2 { (0.0, 200.0) } else { (5.0, 100.0) };
    let mut s = String::new();
    let kind = if arm {
        "carried by a passive two-link arm (the paper's machine)"
    } else {
        "free in the plane"
    };
    let _ = write!(
        s,
        r#"# {name}: a point payload on {m} cables, {kind}.
# Written by `taut init robot`; edit the numbers to your machine. Every key carries its unit (SI);
# the meaning and valid range of each: docs/scenarios.md, "Robot files". `taut sew THIS_FILE` maps
# where the payload can rest; `taut init scenario S.toml --robot THIS_FILE` writes a first scenario.
# Frame: origin at the centre of the base rectangle, X right, Y up.
name = "{name}"
gravity_mps2 = 9.81   # m/s^2 along -Y (a vertical robot); [0.0, 0.0] for a horizontal one

[base]                # the rectangle the workspace is mapped over, centred at the origin
width_m = {w}         # along X
height_m = {h}      # along Y
"#
    );
    if arm {
        s.push_str(
            r#"
[arm]                 # the passive arm from the base joint O through the elbow to the payload
base_joint_m = [0.0, 0.554]   # O, on or inside the base rectangle
elbow_branch = "positive"     # the elbow clockwise of the line O -> payload ("negative": mirrored)
link1_length_m = 0.622
link2_length_m = 0.622
link1_cog_m = 0.2741          # link 1's centre of gravity, from O
link2_cog_m = 0.3261          # link 2's, from the elbow
link1_mass_kg = 2.045
link2_mass_kg = 1.793
elbow_encoder_mass_kg = 0.330 # a point mass at the elbow
link1_inertia_o_kgm2 = 0.23434  # about O: at least link1_mass_kg * link1_cog_m^2
link2_inertia_g_kgm2 = 0.08005  # about its centre of gravity
link_encoder_counts_per_rev = 20000
"#,
        );
    }
    let _ = write!(
        s,
        r#"
[payload]
mass_kg = 2.0
disk_radius_m = 0.03  # drawing only

[limits]              # the admissible tension of every cable, N (a scenario may replace them)
tension_min_n = {t_min:.1}
tension_max_n = {t_max:.1}

[cable_defaults]      # every cable takes these unless its [[cables]] table sets the key itself
route_length_m = 0.5            # fixed run from the drive pulley to the exit, m
youngs_modulus_pa = 100e9       # E, Pa (Dyneema)
diameter_m = 1.5e-3             # m
damping_ns_per_m = 150.0        # c in tension = k e + c de/dt
pulley_radius_m = 3.8253e-2     # drive pulley radius, m
pulley_inertia_kgm2 = 6.8414e-4 # drive pulley + rotor + brake, kg m^2
pulley_damping_nms = 0.4e-4     # viscous friction of the drive, N m s
motor_torque_max_nm = 10.0      # peak torque: planned against, and the simulated motor saturates
motor_rated_torque_nm = 2.15    # reported only
motor_rated_speed_rpm = 3000.0  # reported only
motor_encoder_counts_per_rev = 8192
"#
    );
    for (i, (p, word)) in exits(m, w, h).into_iter().enumerate() {
        let _ = write!(
            s,
            "\n[[cables]]            # cables[{i}] in messages\nname = \"{word}\"\nexit_point_m = [{:?}, {:?}]   # where the cable leaves the frame, m\n",
            p[0], p[1]
        );
    }
    Ok(s)
}

/// `to` relative to the folder `from` (both absolute and canonical), with `/` separators.
fn relative(from: &Path, to: &Path) -> PathBuf {
    let a: Vec<Component> = from.components().collect();
    let b: Vec<Component> = to.components().collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..a.len() {
        out.push("..");
    }
    for c in &b[common..] {
        out.push(c);
    }
    out
}

/// Does the scenario give the payload an orientation (a rigid body; a body on a chain whose pose
/// takes one)? It is then 0 along the line.
fn has_orientation(robot: &Robot) -> bool {
    match robot.chain() {
        Some(Ok(c)) => c.rest_orientation() == taut_robot::chain::RestOrientation::Given,
        Some(Err(_)) => false,
        None => robot.body().is_some(),
    }
}

/// The robot's static equilibrium workspace on an `n` x `n` grid, at orientation 0 where the
/// payload has one (the scenario's); `None` for a chain that cannot be built.
fn workspace_map(robot: &Robot, n: usize) -> Option<SewMap> {
    let phi = has_orientation(robot).then_some(0.0);
    match taut_robot::chain::chain_sew_map(robot, phi, n, n) {
        Some(map) => map.ok().map(|m| m.map),
        None => {
            Some(taut_robot::body::body_sew_map(robot, 0.0, n, n).unwrap_or_else(|| sew_map(robot, n, n)))
        }
    }
}

/// A line through the deepest feasible point of the robot's static equilibrium workspace, along
/// the direction with the longest run of well-inside points (at most 0.6 of the base's smaller
/// side), ends rounded to the millimetre.
fn line_in_workspace(robot: &Robot) -> Option<([f64; 2], [f64; 2])> {
    let (n, (w, h)) = (41, (robot.params.base.width_m, robot.params.base.height_m));
    let map = workspace_map(robot, n)?;
    // the depth of each feasible point: its distance to the nearest other point or the border
    let bad: Vec<[f64; 2]> = map
        .points
        .iter()
        .filter(|p| p.class != SewClass::Feasible)
        .map(|p| [p.x_m, p.y_m])
        .collect();
    let depth = |x: f64, y: f64| {
        let edge = (w / 2.0 - x.abs()).min(h / 2.0 - y.abs());
        bad.iter()
            .map(|b| ((b[0] - x).powi(2) + (b[1] - y).powi(2)).sqrt())
            .fold(edge, f64::min)
    };
    let (c, dc) = map
        .points
        .iter()
        .filter(|p| p.class == SewClass::Feasible)
        .map(|p| ([p.x_m, p.y_m], depth(p.x_m, p.y_m)))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let step = w.min(h) / 200.0;
    let inside = |t: f64, u: [f64; 2]| depth(c[0] + t * u[0], c[1] + t * u[1]) >= 0.35 * dc;
    let reach = |u: [f64; 2]| {
        (1..400)
            .map(|k| k as f64 * step)
            .take_while(|&t| inside(t, u))
            .last()
    };
    let best = (0..12)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 12.0;
            let u = [a.cos(), a.sin()];
            let (p, q) = (reach(u).unwrap_or(0.0), reach([-u[0], -u[1]]).unwrap_or(0.0));
            (u, p, q)
        })
        .max_by(|a, b| (a.1 + a.2).total_cmp(&(b.1 + b.2)))?;
    let (u, mut p, mut q) = best;
    let cap = 0.6 * w.min(h);
    if p + q > cap {
        let s = cap / (p + q);
        (p, q) = (p * s, q * s);
    }
    if p + q < 10.0 * step {
        return None;
    }
    let mm = |v: f64| (v * 1000.0).round() / 1000.0;
    let end = |t: f64| [mm(c[0] + t * u[0]), mm(c[1] + t * u[1])];
    Some((end(-0.8 * q), end(0.8 * p)))
}

/// The path of a first scenario: a line, or an arc of a one-link chain's circle.
enum FirstPath {
    Line([f64; 2], [f64; 2]),
    Arc(CircleArc),
}

impl FirstPath {
    /// The comment's opening words, the description's and the `[path]` keys.
    fn texts(&self) -> (&'static str, String, String) {
        match self {
            FirstPath::Line(a, b) => (
                "A straight line",
                format!("line ({}, {}) -> ({}, {}) m", a[0], a[1], b[0], b[1]),
                format!(
                    "kind = \"line\"              # or \"arc\", \"waypoints\", \"spline\"\nstart_m = [{:?}, {:?}]    # m\nend_m = [{:?}, {:?}]      # m\n",
                    a[0], a[1], b[0], b[1]
                ),
            ),
            FirstPath::Arc(c) => (
                "An arc of the circle the one-link chain's end moves on (a line would leave it),\n#",
                format!(
                    "arc of {} rad about the base joint ({}, {}) m",
                    c.sweep_rad, c.center_m[0], c.center_m[1]
                ),
                format!(
                    "kind = \"arc\"               # the circle of the link's length about its base joint\n\
                     center_m = [{:?}, {:?}]   # m, the base joint\nradius_m = {:?}         # m, the link's length\n\
                     start_angle_rad = {:?}   # rad from +X\nsweep_rad = {:?}         # rad, counter-clockwise\n",
                    c.center_m[0], c.center_m[1], c.radius_m, c.start_angle_rad, c.sweep_rad
                ),
            ),
        }
    }
}

fn scenario_text(name: &str, robot_key: &str, robot: &Robot, path: &FirstPath, speed: &str) -> String {
    let (opening, described, keys) = path.texts();
    let t_max = robot.params.limits.max_n();
    let mut s = String::new();
    let _ = write!(
        s,
        r#"# {name}: a first scenario for the robot {robot_name}, written by `taut init scenario`.
# {opening} through the middle of the robot's static equilibrium workspace (SEW: where
# tensions within the robot's limits hold the payload at rest; `taut sew ROBOT` maps it),
# planned with the paper's quintic at its minimum time, simulated and checked.
# Try: `taut plan THIS_FILE`, `taut run THIS_FILE --plots figs/`. Every key: docs/scenarios.md.
name = "{name}"
description = "{robot_name}: {described}, quintic at minimum time"
robot = "{robot_key}"   # the robot file, relative to this file

[path]
{keys}{orientation}
[limits]
speed_limit_mps = {speed}    # m/s on the path speed (ld_lim), or "auto": as fast as the tensions allow
{floor}
[planner]
timing = "quintic"         # or "time-optimal", "smooth", "rate-limited"

[checks]                   # what `taut run` and `taut check` judge the simulated run by
slack = "forbidden"        # no cable may go slack
tension_max_n = {t_max:?}      # N, every simulated tension
tracking_error_max_m = 1.0e-3  # m, the true tool centre point (TCP) against the plan
"#,
        robot_name = robot.params.name,
        orientation = if has_orientation(robot) {
            "orientation_rad = 0.0        # rad: the rigid body's orientation along the path\n"
        } else {
            ""
        },
        floor = match robot.body() {
            // the shortest quintic touches the tension floor; a rigid body tracks it with 2 N
            Some(_) => format!(
                "tension_min_n = {:?}          # N: a floor above the robot file's, so no cable slacks in the run\n",
                robot.params.limits.min_n().max(2.0)
            ),
            None => String::new(),
        },
    );
    // the drives' own dry friction (in the robot file the controller keeps) fed forward
    let friction = robot
        .params
        .cables
        .iter()
        .map(|c| c.drive_coulomb_friction_nm)
        .fold(f64::INFINITY, f64::min);
    if friction > 0.0 {
        let _ = write!(
            s,
            r#"
[controller]
friction_compensation_nm = {friction:?}  # N m, the robot file's drive friction fed forward
"#
        );
    }
    s
}

/// A scenario file at `file` for the robot file `robot_path`: its text, planned once to be sure.
pub fn scenario_file(file: &Path, robot_path: &Path) -> Result<String> {
    let robot = Robot::load(robot_path)?;
    let folder = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let key = match (std::fs::canonicalize(&folder), std::fs::canonicalize(robot_path)) {
        (Ok(f), Ok(r)) => relative(&f, &r),
        _ => bail!("{}: the folder of the scenario does not exist", folder.display()),
    };
    let key = key.to_string_lossy().replace('\\', "/");
    anyhow::ensure!(
        !key.contains('"') && !key.contains('\n'),
        "--robot {}: a path with quotes or line breaks cannot be written into the file",
        robot_path.display()
    );
    let name = file
        .file_stem()
        .map(|s| s.to_string_lossy().replace(['"', '\\'], "_"))
        .unwrap_or_else(|| "scenario".into());
    let path = match arc_on_circle(&robot) {
        Some(arc) => Some(FirstPath::Arc(arc)),
        None => line_in_workspace(&robot).map(|(a, b)| FirstPath::Line(a, b)),
    };
    let Some(path) = path else {
        bail!(
            "{}: the robot's static equilibrium workspace has no room for a line (`taut sew {}` maps it): \
             check its cables' exits and its tension limits",
            robot_path.display(),
            robot_path.display()
        );
    };
    let mut last = None;
    for speed in ["0.5", "0.2", "\"auto\""] {
        let text = scenario_text(&name, &key, &robot, &path, speed);
        let planned = Scenario::from_text(&text, &file.display().to_string(), robot.clone())
            .map_err(anyhow::Error::from)
            .and_then(|sc| match (&sc.chain, &sc.body) {
                (Some(_), _) => sc.plan_chain().map(|_| ()).map_err(anyhow::Error::from),
                (None, Some(_)) => sc.plan_body().map(|_| ()).map_err(anyhow::Error::from),
                (None, None) => sc.plan().map(|_| ()).map_err(anyhow::Error::from),
            });
        match planned {
            Ok(_) => return Ok(text),
            Err(e) => last = Some(e),
        }
    }
    Err(last.expect("tried at least once").context(format!(
        "{}: no first scenario could be planned for this robot",
        robot_path.display()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_climb_and_descend() {
        assert_eq!(
            relative(Path::new("/a/b/c"), Path::new("/a/d/r.toml")),
            Path::new("../../d/r.toml")
        );
        assert_eq!(
            relative(Path::new("/a"), Path::new("/a/r.toml")),
            Path::new("r.toml")
        );
    }

    #[test]
    fn every_cable_count_gives_distinct_exits_with_the_top_corners_first() {
        for m in 2..=MAX_CABLES {
            let e = exits(m, 1.0, 1.0);
            assert_eq!(e.len(), m);
            assert_eq!((e[0].0, e[1].0), ([-0.5, 0.5], [0.5, 0.5]));
            for i in 0..m {
                for j in 0..i {
                    assert_ne!(e[i].0, e[j].0);
                }
            }
        }
        assert!(robot_file("r", 1, false).is_err());
        assert!(robot_file("r", MAX_CABLES + 1, false).is_err());
    }
}

//! The robot files of `assets/robots/` and a scenario for each: a short line through the middle
//! of its static workspace (at orientation 0 for a rigid body; the feature-matrix tests run every
//! command on them).

use std::path::{Path, PathBuf};
use taut_robot::body::body_sew_map;
use taut_robot::sew::{classify, sew_map, SewClass};
use taut_robot::Robot;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every robot file of `assets/robots/` but the ones on a passive `[chain]` ([`chain_robots`]),
/// sorted: its stem, path and model.
pub fn robots() -> Vec<(String, PathBuf, Robot)> {
    library()
        .into_iter()
        .filter(|(_, _, r)| r.params.chain.is_none())
        .collect()
}

/// The robot files of `assets/robots/` on a passive `[chain]`.
#[allow(dead_code)]
pub fn chain_robots() -> Vec<(String, PathBuf, Robot)> {
    library()
        .into_iter()
        .filter(|(_, _, r)| r.params.chain.is_some())
        .collect()
}

fn library() -> Vec<(String, PathBuf, Robot)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("assets/robots"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let r = Robot::load(&p).unwrap();
            (p.file_stem().unwrap().to_string_lossy().into_owned(), p, r)
        })
        .collect()
}

/// Is `x` in the static workspace of `r` (a rigid body's at orientation 0)?
fn rests_feasibly(r: &Robot, x: nalgebra::Vector2<f64>) -> bool {
    let class = match r.body() {
        Some(b) => b.classify_at_rest(nalgebra::Vector3::new(x.x, x.y, 0.0)).0,
        None => classify(r, x).0,
    };
    class == SewClass::Feasible
}

/// A line of 0.08 m from the feasible cell nearest the centroid of the static workspace (a
/// rigid body's at orientation 0).
pub fn line_for(r: &Robot) -> ([f64; 2], [f64; 2]) {
    // a rigid body's line lies in the workspace of the scenario's 2 N floor ([`scenario`])
    let floored;
    let r = match r.body() {
        Some(_) => {
            let b = r.params.limits;
            floored = r.with_bounds(taut_robot::TensionBounds::new(b.min_n().max(2.0), b.max_n()).unwrap());
            &floored
        }
        None => r,
    };
    let map = body_sew_map(r, 0.0, 40, 40).unwrap_or_else(|| sew_map(r, 40, 40));
    let feasible: Vec<_> = map
        .points
        .iter()
        .filter(|p| p.class == SewClass::Feasible)
        .collect();
    let n = feasible.len() as f64;
    let (cx, cy) = feasible
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x_m / n, y + p.y_m / n));
    let s = feasible
        .iter()
        .min_by(|a, b| {
            ((a.x_m - cx).powi(2) + (a.y_m - cy).powi(2))
                .total_cmp(&((b.x_m - cx).powi(2) + (b.y_m - cy).powi(2)))
        })
        .unwrap();
    for k in 0..8 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4 + 0.3;
        let e = [s.x_m + 0.08 * a.cos(), s.y_m + 0.08 * a.sin()];
        let mid = nalgebra::Vector2::new(0.5 * (s.x_m + e[0]), 0.5 * (s.y_m + e[1]));
        if rests_feasibly(r, nalgebra::Vector2::from(e)) && rests_feasibly(r, mid) {
            return ([s.x_m, s.y_m], e);
        }
    }
    panic!("{}: no line", r.params.name)
}

/// The scenario of `robot` in `dir` with `extra` tables appended (a rigid body's at orientation 0). The TCP observer runs at 30 rad/s
/// (as the library's realistic scenarios do): with the default 150 rad/s the loop is unstable on
/// the realistic robot files' lightly damped cables (10 N s/m), which are in `assets/robots/` too.
pub fn scenario(dir: &Path, name: &str, robot: &Path, r: &Robot, extra: &str) -> PathBuf {
    let (a, b) = line_for(r);
    // a rigid body at orientation 0 with a 2 N tension floor (its shortest quintic touches the
    // floor; at the suspended file's 0 N a cable slacks in the run)
    let (orientation, floor) = match r.body() {
        Some(_) => (
            "orientation_rad = 0.0\n",
            format!("tension_min_n = {:?}\n", r.params.limits.min_n().max(2.0)),
        ),
        None => ("", String::new()),
    };
    let text = format!(
        "name = \"{name}\"\nrobot = \"{}\"\n[path]\nkind = \"line\"\nstart_m = [{}, {}]\nend_m = [{}, {}]\n{orientation}\
         [limits]\nspeed_limit_mps = 0.5\n{floor}[planner]\ngrid_points = 300\n[sim]\nsettle_s = 0.2\n\
         [controller]\nobserver_bandwidth_rad_per_s = 30.0\n{extra}",
        robot.display(),
        a[0],
        a[1],
        b[0],
        b[1],
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// The actuator setpoints of a plan (`taut plan --actuators`): one column per cable and quantity;
/// at the end (at rest) each motor holds its cable's tension, `u_i = r_i T_i`; no torque beyond
/// the drive's limit (the planner's rows and verification keep it there).
pub fn actuators_hold_at_rest(name: &str, file: &Path, r: &taut_robot::Robot) {
    let m = r.cable_count();
    let text = std::fs::read_to_string(file).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 6 * m, "{name}: {header:?}");
    let col = |h: String| header.iter().position(|c| *c == h).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 10, "{name}");
    for (i, c) in r.params.cables.iter().enumerate() {
        let (u, t) = (
            col(format!("motor_torque{}_nm", i + 1)),
            col(format!("tension{}_n", i + 1)),
        );
        // the last tick's hold interval is past the end, where the body rests
        let last = &rows[rows.len() - 1];
        let rest = c.pulley_radius_m * last[t];
        assert!(
            (last[u] - rest).abs() <= 1e-6 * rest.abs().max(1e-3),
            "{name}: {} vs {rest}",
            last[u]
        );
        let peak = rows.iter().map(|row| row[u].abs()).fold(0.0, f64::max);
        assert!(
            peak <= c.motor_torque_max_nm * 1.01,
            "{name}: motor {} at {peak} N m",
            i + 1
        );
    }
}

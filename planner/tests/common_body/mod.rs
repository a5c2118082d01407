//! Helpers of the rigid-body planning tests: the test robot files of `assets/robots/`, an
//! LP by a second solver (clarabel's interior-point method), and an independent time-optimal
//! bang-bang motion along a coordinate with position-dependent acceleration bounds.
#![allow(dead_code)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT};
use nalgebra::{DMatrix, Vector3};
use std::path::PathBuf;
use taut_planner::profile::Profile;
use taut_robot::Robot;

pub fn load(name: &str) -> Robot {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml"));
    Robot::load(&p).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn settings() -> DefaultSettings<f64> {
    DefaultSettings::<f64> {
        verbose: false,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        tol_feas: 1e-10,
        ..DefaultSettings::default()
    }
}

/// The LP `min cost . (T, u)` over tensions `T in [lo, hi]^m` and a free extra variable `u`
/// with `W T - a u = rhs` (`a = 0` and `cost = 0`: the plain feasibility test `W T = rhs`).
/// Returns the status and the solution.
pub fn lp(
    wm: &DMatrix<f64>,
    a: Vector3<f64>,
    rhs: Vector3<f64>,
    lo: f64,
    hi: f64,
    cost: &[f64],
) -> (SolverStatus, Vec<f64>) {
    let m = wm.ncols();
    let nv = m + 1;
    let p = CscMatrix::<f64>::zeros((nv, nv));
    let mut rows: Vec<Vec<f64>> = (0..3)
        .map(|r| {
            let mut row: Vec<f64> = (0..m).map(|i| wm[(r, i)]).collect();
            row.push(-a[r]);
            row
        })
        .collect();
    for i in 0..m {
        let mut row = vec![0.0; nv];
        row[i] = 1.0;
        rows.push(row);
    }
    for i in 0..m {
        let mut row = vec![0.0; nv];
        row[i] = -1.0;
        rows.push(row);
    }
    let mut b = vec![rhs.x, rhs.y, rhs.z];
    b.extend(std::iter::repeat_n(hi, m));
    b.extend(std::iter::repeat_n(-lo, m));
    let cones = [ZeroConeT(3), NonnegativeConeT(2 * m)];
    let mut q = cost.to_vec();
    q.resize(nv, 0.0);
    let mut s = DefaultSolver::new(&p, &q, &CscMatrix::from(&rows), &b, &cones, settings()).unwrap();
    s.solve();
    (s.solution.status, s.solution.x.clone())
}

/// Is the wrench `w` feasible at `W` (tensions in `[lo, hi]`)?
pub fn feasible(wm: &DMatrix<f64>, w: Vector3<f64>, lo: f64, hi: f64) -> bool {
    let (st, _) = lp(wm, Vector3::zeros(), w, lo, hi, &[]);
    match st {
        SolverStatus::Solved | SolverStatus::AlmostSolved => true,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => false,
        other => panic!("clarabel: {other:?}"),
    }
}

/// The time-optimal rest-to-rest motion of `y'' in [acc_min(y), acc_max(y)]` from `y0` to
/// `y1 > y0` (accelerate at the upper bound, then brake at the lower one, which must be
/// negative): RK4 in time with step `dt`, the braking curve integrated backwards from the end.
/// Returns the duration and the switch coordinate.
pub fn bang_bang(
    y0: f64,
    y1: f64,
    acc_max: impl Fn(f64) -> f64,
    acc_min: impl Fn(f64) -> f64,
    dt: f64,
) -> (f64, f64) {
    let rk4 = |y: f64, v: f64, f: &dyn Fn(f64) -> f64, h: f64| {
        let (k1y, k1v) = (v, f(y));
        let (k2y, k2v) = (v + 0.5 * h * k1v, f(y + 0.5 * h * k1y));
        let (k3y, k3v) = (v + 0.5 * h * k2v, f(y + 0.5 * h * k2y));
        let (k4y, k4v) = (v + h * k3v, f(y + h * k3y));
        (
            y + h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y),
            v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
        )
    };
    // braking curve in reversed time: y_r'' = acc_min(y_r), from (y1, 0), y_r decreasing
    let mut back = vec![(y1, 0.0f64, 0.0f64)];
    let (mut y, mut v, mut tau) = (y1, 0.0, 0.0);
    while y > y0 {
        let (ny, nv) = rk4(y, v, &acc_min, dt);
        y = ny;
        v = nv;
        tau += dt;
        back.push((y, -v, tau));
    }
    // speed and time to go on the braking curve at y (linear interpolation)
    let brake = |yq: f64| -> (f64, f64) {
        let k = back.partition_point(|p| p.0 > yq).clamp(1, back.len() - 1);
        let (a, b) = (back[k - 1], back[k]);
        let f = (a.0 - yq) / (a.0 - b.0);
        (a.1 + f * (b.1 - a.1), a.2 + f * (b.2 - a.2))
    };
    let (mut y, mut v, mut t) = (y0, 0.0, 0.0);
    loop {
        let (ny, nv) = rk4(y, v, &acc_max, dt);
        let (vb, _) = brake(ny);
        if nv >= vb {
            // the crossing within this step, linearly
            let g0 = v - brake(y).0;
            let g1 = nv - vb;
            let f = g0 / (g0 - g1);
            let ys = y + f * (ny - y);
            return (t + f * dt + brake(ys).1, ys);
        }
        y = ny;
        v = nv;
        t += dt;
    }
}

/// `(s, sd, sdd)` at the grid points of a table profile (the acceleration of the interval that
/// starts there; the last point takes the last interval's).
pub fn table_points(profile: &Profile) -> Vec<(f64, f64, f64, f64)> {
    let Profile::Table(t) = profile else {
        panic!("a time-optimal single-piece plan has a table profile");
    };
    (0..t.l.len())
        .map(|k| {
            let before = if k > 0 { t.ldd[k - 1] } else { t.ldd[0] };
            let after = t.ldd.get(k).copied().unwrap_or(before);
            (t.l[k], t.ld[k], before, after)
        })
        .collect()
}

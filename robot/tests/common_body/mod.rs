//! Helpers of the rigid-body tests: the test robot files, a deterministic random source, and a
//! second solver (clarabel's interior-point method) for the tension distribution's QP and LP.
#![allow(dead_code)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT};
use nalgebra::DMatrix;
use std::path::PathBuf;
use taut_robot::Robot;

/// The rigid-body robot files of `assets/robots/`.
pub const BODY_ROBOTS: &[&str] = &[
    "kntu_planar_4cable_horizontal",
    "kntu_planar_4cable_vertical",
    "suspended_3cable_body",
];

pub fn path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml"))
}

pub fn load(name: &str) -> Robot {
    Robot::load(&path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A linear congruential generator: uniform numbers in `[a, b)`.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        a + (b - a) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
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

/// `min weight |T - T_mid|^2 s.t. W T = w, lo <= T <= hi` by clarabel (`weight = 0`: the
/// feasibility LP with a zero objective). Returns the status and `T`.
pub fn clarabel_qp(wm: &DMatrix<f64>, w: &[f64], lo: f64, hi: f64, weight: f64) -> (SolverStatus, Vec<f64>) {
    let (n, m) = wm.shape();
    let mid = 0.5 * (lo + hi);
    let p_rows: Vec<Vec<f64>> = (0..m)
        .map(|i| (0..m).map(|j| if i == j { 2.0 * weight } else { 0.0 }).collect())
        .collect();
    let q = vec![-2.0 * weight * mid; m];
    let mut a_rows: Vec<Vec<f64>> = (0..n).map(|r| (0..m).map(|i| wm[(r, i)]).collect()).collect();
    for i in 0..m {
        a_rows.push((0..m).map(|j| if i == j { 1.0 } else { 0.0 }).collect());
    }
    for i in 0..m {
        a_rows.push((0..m).map(|j| if i == j { -1.0 } else { 0.0 }).collect());
    }
    let mut rhs = w.to_vec();
    rhs.extend(std::iter::repeat_n(hi, m));
    rhs.extend(std::iter::repeat_n(-lo, m));
    let cones = [ZeroConeT(n), NonnegativeConeT(2 * m)];
    let mut s = DefaultSolver::new(
        &CscMatrix::from(&p_rows),
        &q,
        &CscMatrix::from(&a_rows),
        &rhs,
        &cones,
        settings(),
    )
    .unwrap();
    s.solve();
    (s.solution.status, s.solution.x.clone())
}

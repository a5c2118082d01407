#![allow(dead_code)]
//! Helpers of the point-payload tests: the library's robots at [0, 200] N, random robots, a
//! deterministic generator, the wrench rows of a free payload, the zonotope margin.

use nalgebra::{DMatrix, DVector, Vector2};
use std::path::Path;
use taut_robot::sew::SewClass;
use taut_robot::Robot;

/// The robot file with tension bounds [0, 200] N (the sampled wrenches below were chosen for
/// those; the library's 3- and 4-cable files use [5, 100] N).
pub fn load(name: &str) -> Robot {
    let r = Robot::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml")))
        .unwrap();
    let mut p = r.params.clone();
    p.limits = taut_robot::TensionBounds::new(0.0, 200.0).unwrap();
    Robot::new(p)
}

/// A small deterministic generator (xorshift64*), uniform in [0, 1).
pub struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// The four robot files' robots plus robots with `m` exits at random places (3, 4, 5 cables).
pub fn robots() -> Vec<Robot> {
    let mut out: Vec<Robot> = ["point_mass_2cable", "point_mass_3cable", "point_mass_4cable"]
        .iter()
        .map(|n| load(n))
        .collect();
    let mut rng = Rng(7);
    let base = load("point_mass_4cable");
    for m in [3usize, 4, 5] {
        let mut r = base.clone();
        r.params.cables.truncate(1);
        while r.params.cables.len() < m {
            let mut c = base.params.cables[0].clone();
            c.exit_point_m = [rng.range(-0.6, 0.6), rng.range(-0.6, 0.6)];
            r.params.cables.push(c);
        }
        r.params.cables[0].exit_point_m = [rng.range(-0.6, 0.6), 0.6];
        r.params.limits = taut_robot::TensionBounds::new(5.0, 150.0).unwrap();
        r.params.name = format!("random_{m}cable");
        out.push(r);
    }
    out
}

pub fn random_point(rng: &mut Rng) -> Vector2<f64> {
    Vector2::new(rng.range(-0.45, 0.45), rng.range(-0.5, 0.5))
}

pub fn check_solution(r: &Robot, x: Vector2<f64>, w: Vector2<f64>, t: &DVector<f64>) {
    let wm = r.structure_matrix(x);
    let res = &wm * t - DVector::from_column_slice(w.as_slice());
    assert!(
        res.norm() < 1e-9 * r.params.limits.max_n(),
        "W T - w = {res} at {x:?}"
    );
    let b = r.params.limits;
    assert!(
        t.iter().all(|&v| v >= b.min_n() && v <= b.max_n()),
        "{t} outside [{}, {}]",
        b.min_n(),
        b.max_n()
    );
}

/// The zonotope facet test written out here: `-h(-n) <= n . w <= h(n)` for `n = perp(u_j)`;
/// returns the signed margin (negative outside).
pub fn zonotope_margin(wm: &DMatrix<f64>, lo: f64, hi: f64, w: Vector2<f64>) -> f64 {
    let (mid, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let m = wm.ncols();
    let mut margin = f64::INFINITY;
    for j in 0..m {
        let n = Vector2::new(-wm[(1, j)], wm[(0, j)]);
        let (mut c, mut spread) = (0.0, 0.0);
        for i in 0..m {
            let d = n.x * wm[(0, i)] + n.y * wm[(1, i)];
            c += d * mid;
            spread += r * d.abs();
        }
        let v = n.dot(&w);
        margin = margin.min(spread - (v - c).abs());
    }
    margin
}

/// The wrench rows of a free point payload along a path with `x'`, `x''`: the required wrench
/// `w = M (x' sdd + x'' sd^2 - g)` written out here, not taken from the model's dynamics.
pub fn rows_of(
    r: &Robot,
    x: Vector2<f64>,
    dx: Vector2<f64>,
    ddx: Vector2<f64>,
) -> Vec<taut_robot::WrenchRow> {
    let m = r.params.payload.mass_kg;
    let pw = taut_robot::PathWrench {
        a: m * dx,
        b: m * ddx,
        c: -m * r.gravity(),
    };
    r.wrench_rows(x, &pw)
}

pub trait ClassifyPoint {
    fn classify_static_point(&self, x: Vector2<f64>) -> (SewClass, Vec<f64>);
}

impl ClassifyPoint for Robot {
    fn classify_static_point(&self, x: Vector2<f64>) -> (SewClass, Vec<f64>) {
        taut_robot::sew::classify(self, x)
    }
}

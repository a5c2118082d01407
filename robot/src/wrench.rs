//! The wrench-feasible set of a payload on `m` cables and its rows along a path.
//!
//! The wrenches the cables can supply at `x` with tensions in `[t_min, t_max]` form the zonotope
//! `Z(x) = { W T : T in [t_min, t_max]^m } = W T_mid + sum_i [-r, r] u_i`, `r = (t_max - t_min)/2`.
//! In the plane a zonotope is the intersection of the slabs between its parallel facets, whose
//! normals are `n_j = perp(u_j)`, with the support function
//!
//! `h(n) = n . W T_mid + r sum_i |n . u_i|`, so `w in Z(x)  <=>  -h(-n_j) <= n_j . w <= h(n_j)` for all `j`.
//!
//! (If all the `u_i` are parallel, `Z` is a segment along them and the slab along `u_1` is added.)
//! Along a path `x(s)`, with `u = sdd` and `v = sd^2`, the required wrench is
//! `w = a u + b v + c` ([`crate::model::PathWrench`]: for a free payload `a = M x'`, `b = M x''`,
//! `c = -M g`; with the arm its inertia, velocity terms and weight felt at the tip), so each slab
//! is one row linear in `(u, v)`:
//!
//! `lo_j <= (n_j . a) u + (n_j . b) v + n_j . c <= hi_j`,
//!
//! the form of the planner's TOPP-RA rows (`a u + b x + c` in `taut_planner::toppra`).

use crate::model::{perp, PathWrench, Robot};
use nalgebra::Vector2;

/// `|u_i x u_j|` below this for every pair: the cables are parallel (see [`Robot::is_degenerate`]).
const PARALLEL: f64 = 1e-6;

/// One slab of the wrench-feasible set along a path: `lo <= a sdd + b sd^2 + c <= hi`, the
/// component `n . w` of the required wrench `w = a sdd + b sd^2 + c` along `normal`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchRow {
    /// The facet normal `n_j = perp(u_j)` (unit).
    pub normal: Vector2<f64>,
    /// The cable `j` whose direction the facets are parallel to (`m` for the extra slab along
    /// `u_1` of a degenerate point).
    pub cable: usize,
    /// `n . a`, N per unit of `sdd`.
    pub a: f64,
    /// `n . b`, N per unit of `sd^2`.
    pub b: f64,
    /// `n . c`: the static part, N.
    pub c: f64,
    /// `-h(-n)` and `h(n)`, N.
    pub lo: f64,
    pub hi: f64,
}

impl WrenchRow {
    /// `a sdd + b sd^2 + c` (that is `n . w`), N.
    #[inline]
    pub fn value(&self, sdd: f64, sd2: f64) -> f64 {
        self.a * sdd + self.b * sd2 + self.c
    }

    /// By how much `n . w = value` leaves `[lo, hi]` (N; <= 0 inside).
    #[inline]
    pub fn excess(&self, value: f64) -> f64 {
        (self.lo - value).max(value - self.hi)
    }
}

impl Robot {
    /// The support function of the wrench zonotope, `h(n) = n . W T_mid + r sum_i |n . u_i|`, N
    /// (`u` the unit vectors at the point).
    pub fn support(&self, u: &[Vector2<f64>], n: Vector2<f64>) -> f64 {
        let b = self.params.limits;
        let (mid, r) = (0.5 * (b.min_n() + b.max_n()), 0.5 * b.span_n());
        u.iter().map(|ui| n.dot(ui) * mid + r * n.dot(ui).abs()).sum()
    }

    /// The facet normals of the zonotope at `x`: `perp(u_j)` for each cable, and `u_1` too if all
    /// the `u_j` are parallel. `(normal, cable)`.
    pub fn facet_normals(&self, x: Vector2<f64>) -> Vec<(Vector2<f64>, usize)> {
        let u = self.unit_vectors(x);
        let mut n: Vec<(Vector2<f64>, usize)> = u.iter().enumerate().map(|(j, v)| (perp(*v), j)).collect();
        if self.is_degenerate(x) {
            n.push((u[0], u.len()));
        }
        n
    }

    /// The slabs of the wrench-feasible set at `x` for a path whose required wrench is `pw`
    /// ([`crate::model::DynamicTerms::path_wrench`], see the module [`crate::wrench`]):
    /// `lo_j <= (n_j . a) sdd + (n_j . b) sd^2 + n_j . c <= hi_j`.
    pub fn wrench_rows(&self, x: Vector2<f64>, pw: &PathWrench) -> Vec<WrenchRow> {
        let mut out = Vec::with_capacity(self.cable_count() + 1);
        self.wrench_rows_into(x, pw, &mut out);
        out
    }

    /// [`Robot::wrench_rows`] into a reused buffer (cleared first; no allocation once the
    /// buffer has room for `m + 1` rows).
    pub fn wrench_rows_into(&self, x: Vector2<f64>, pw: &PathWrench, out: &mut Vec<WrenchRow>) {
        out.clear();
        let m = self.cable_count();
        let unit = |i: usize| (self.exit_point(i) - x).normalize();
        let b = self.params.limits;
        let (mid, r) = (0.5 * (b.min_n() + b.max_n()), 0.5 * b.span_n());
        let mut push = |n: Vector2<f64>, cable: usize| {
            // h(n) and -h(-n): centre n . W T_mid, half-width r sum |n . u_i|
            let (mut centre, mut half) = (0.0, 0.0);
            for i in 0..m {
                let d = n.dot(&unit(i));
                centre += d * mid;
                half += r * d.abs();
            }
            out.push(WrenchRow {
                normal: n,
                cable,
                a: n.dot(&pw.a),
                b: n.dot(&pw.b),
                c: n.dot(&pw.c),
                lo: centre - half,
                hi: centre + half,
            });
        };
        let mut spans = false;
        let u0 = unit(0);
        for j in 0..m {
            let uj = unit(j);
            spans |= (u0.x * uj.y - u0.y * uj.x).abs() > PARALLEL;
            push(perp(uj), j);
        }
        if !spans {
            push(u0, m);
        }
    }

    /// Is the wrench `w` in the zonotope at `x` (to `tol` N)? The facet test of the module
    /// [`crate::wrench`]; returns the most violated facet `(cable, excess in N)` if not.
    pub fn wrench_feasible(&self, x: Vector2<f64>, w: Vector2<f64>, tol: f64) -> Result<(), (usize, f64)> {
        let mut rows = Vec::with_capacity(self.cable_count() + 1);
        let zero = PathWrench {
            a: Vector2::zeros(),
            b: Vector2::zeros(),
            c: Vector2::zeros(),
        };
        self.wrench_rows_into(x, &zero, &mut rows);
        let mut worst: Option<(usize, f64)> = None;
        for row in &rows {
            let e = row.excess(row.normal.dot(&w));
            if e > tol && worst.is_none_or(|(_, we)| e > we) {
                worst = Some((row.cable, e));
            }
        }
        match worst {
            None => Ok(()),
            Some(w) => Err(w),
        }
    }
}

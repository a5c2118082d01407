//! Time-optimal path parameterisation by reachability analysis (TOPP-RA; Pham & Pham,
//! IEEE T-RO 34(3), 2018), for generic linear constraints on a grid.
//!
//! Along a path coordinate `s` with grid `s_0 < ... < s_N`, write `x = sd^2` and `u = sdd`. Every
//! constraint at a grid point is linear in `(u, x)`: `lo <= a u + b x + c <= hi`. With `u_k`
//! constant on `[s_k, s_{k+1}]`, `x_{k+1} = x_k + 2 delta_k u_k` (`delta_k = s_{k+1} - s_k`), which is
//! exact for constant path acceleration.
//!
//! * **Backward pass**: the controllable sets `K_N = {x_end}` and
//!   `K_k = { x in [0, x_max_k] : exists u, constraints of interval k hold, x + 2 delta_k u in K_{k+1} }`.
//!   Each `K_k` is an interval, the projection on `x` of a 2-D polygon in `(u, x)`; it is computed
//!   exactly by Fourier-Motzkin elimination of `u` (each pair of a lower and an upper bound on `u`
//!   gives one linear inequality in `x`), which is the exact 2-variable LP for both `min x` and `max x`.
//! * **Forward pass**: from `x_0 = x_start in K_0`, choose the largest `u_k` (an exact 1-D LP, an
//!   intersection of intervals) keeping `x_{k+1}` in `K_{k+1}`; greedy is optimal (Pham & Pham, Thm. 2).
//!
//! With [`Discretization::Interpolation`] (the default) interval `k` imposes the constraints at
//! both of its ends, at `(u_k, x_k)` on `s_k` and at `(u_k, x_k + 2 delta_k u_k)` on `s_{k+1}`, so the
//! constant-acceleration profile meets every bound at every grid point from both sides;
//! [`Discretization::Collocation`] imposes them at `s_k` only. Constraints of a whole interval, in
//! its `(u_k, x_k)`, can be added with [`Problem::push_interval_constraint`].
//!
//! The projections (`halfplanes.rs`) are warm-started Newton steps on the concave gap between
//! the upper and lower bounds on `u` (exact once the active pair repeats), with the full
//! enumeration as fallback.

use crate::halfplanes::{project, project_warm, push_next_set, u_max, Scratch};

/// One linear constraint at a grid point: `lo <= a u + b x + c <= hi` (either bound may be
/// infinite). `tag` is the caller's label, returned in diagnostics and active sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearConstraint {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub lo: f64,
    pub hi: f64,
    pub tag: u32,
}

impl LinearConstraint {
    /// `a u + b x + c`.
    #[inline]
    pub fn value(&self, u: f64, x: f64) -> f64 {
        self.a * u + self.b * x + self.c
    }

    /// The path acceleration bound `-limit <= u <= limit`.
    pub fn acceleration(limit: f64, tag: u32) -> Self {
        Self {
            a: 1.0,
            b: 0.0,
            c: 0.0,
            lo: -limit,
            hi: limit,
            tag,
        }
    }
}

/// Where the constraints of an interval are imposed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Discretization {
    /// At the interval's start only (TOPP-RA's collocation scheme).
    Collocation,
    /// At both ends, with the interval's constant acceleration.
    #[default]
    Interpolation,
}

/// A discretised problem: grid, speed bounds and constraints per grid point.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Problem {
    s: Vec<f64>,
    x_max: Vec<f64>,
    rows: Vec<LinearConstraint>,
    start: Vec<usize>,
    /// Constraints of whole intervals, in `(u_k, x_k)`: `(interval, constraint)`, sorted.
    interval_rows: Vec<(usize, LinearConstraint)>,
    pub discretization: Discretization,
}

/// Why no parameterisation exists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Infeasibility {
    /// The grid or a constraint is malformed (non-increasing `s`, NaN, `lo > hi`).
    Malformed { index: usize },
    /// The controllable set `K_index` is empty.
    Empty { index: usize },
    /// The required start `x_start` is outside `K_0 = [lo, hi]`.
    Start { x_start: f64, lo: f64, hi: f64 },
    /// The required end `x_end` is outside `[0, x_max_N]`.
    End { x_end: f64, x_max: f64 },
    /// Nothing bounds the path acceleration at grid point `index`.
    Unbounded { index: usize },
}

/// The time-optimal parameterisation on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// `x_k = sd_k^2` at every grid point.
    pub x: Vec<f64>,
    /// `u_k = (x_{k+1} - x_k) / (2 delta_k)` on every interval.
    pub u: Vec<f64>,
    /// The controllable sets `K_k = [lo, hi]`.
    pub controllable: Vec<[f64; 2]>,
}

impl Solution {
    /// Traversal time `sum 2 delta_k / (sd_k + sd_{k+1})`, s.
    pub fn duration(&self, s: &[f64]) -> f64 {
        (0..self.u.len())
            .map(|k| {
                let v = self.x[k].max(0.0).sqrt() + self.x[k + 1].max(0.0).sqrt();
                if v > 0.0 {
                    2.0 * (s[k + 1] - s[k]) / v
                } else {
                    f64::INFINITY
                }
            })
            .sum()
    }
}

impl Problem {
    /// An empty problem.
    pub fn new(discretization: Discretization) -> Self {
        Problem {
            discretization,
            ..Default::default()
        }
    }

    /// An empty problem with room for `points` grid points of `rows` constraints each.
    pub fn with_capacity(points: usize, rows: usize, discretization: Discretization) -> Self {
        Problem {
            s: Vec::with_capacity(points),
            x_max: Vec::with_capacity(points),
            rows: Vec::with_capacity(points * rows),
            start: Vec::with_capacity(points + 1),
            interval_rows: Vec::new(),
            discretization,
        }
    }

    /// Append a grid point at `s` with `x <= x_max` (`f64::INFINITY` for none); its constraints
    /// follow with [`Problem::push_constraint`].
    pub fn push_point(&mut self, s: f64, x_max: f64) {
        self.s.push(s);
        self.x_max.push(x_max);
        self.start.push(self.rows.len());
    }

    /// Append a constraint to the last grid point.
    pub fn push_constraint(&mut self, c: LinearConstraint) {
        self.rows.push(c);
    }

    /// Add a constraint of interval `k` (from grid point `k` to `k + 1`), in that interval's
    /// `(u_k, x_k)`: `lo <= a u_k + b x_k + c <= hi`.
    pub fn push_interval_constraint(&mut self, k: usize, c: LinearConstraint) {
        let at = self.interval_rows.partition_point(|(j, _)| *j <= k);
        self.interval_rows.insert(at, (k, c));
    }

    /// Number of interval constraints.
    pub fn interval_constraint_count(&self) -> usize {
        self.interval_rows.len()
    }

    /// The constraints of interval `k` of their own.
    pub fn interval_constraints(&self, k: usize) -> impl Iterator<Item = &LinearConstraint> {
        let a = self.interval_rows.partition_point(|(j, _)| *j < k);
        self.interval_rows[a..]
            .iter()
            .take_while(move |(j, _)| *j == k)
            .map(|(_, c)| c)
    }

    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// No grid points?
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// The grid.
    pub fn s(&self) -> &[f64] {
        &self.s
    }

    /// `x_max_k`.
    pub fn x_max(&self) -> &[f64] {
        &self.x_max
    }

    /// The constraints at grid point `k`.
    pub fn constraints(&self, k: usize) -> &[LinearConstraint] {
        let end = self.start.get(k + 1).copied().unwrap_or(self.rows.len());
        &self.rows[self.start[k]..end]
    }

    fn validate(&self) -> Result<(), Infeasibility> {
        if self.s.len() < 2 {
            return Err(Infeasibility::Malformed { index: 0 });
        }
        let bad = |r: &LinearConstraint| {
            !(r.a.is_finite() && r.b.is_finite() && r.c.is_finite())
                || r.lo.is_nan()
                || r.hi.is_nan()
                || r.lo > r.hi
        };
        for k in 0..self.s.len() {
            let bad_s = !self.s[k].is_finite() || (k > 0 && self.s[k] <= self.s[k - 1]);
            let bad_x = self.x_max[k].is_nan() || self.x_max[k] < 0.0;
            if bad_s || bad_x || self.constraints(k).iter().any(bad) {
                return Err(Infeasibility::Malformed { index: k });
            }
        }
        for (k, r) in &self.interval_rows {
            if *k + 1 >= self.s.len() || bad(r) {
                return Err(Infeasibility::Malformed { index: *k });
            }
        }
        Ok(())
    }

    /// Half-planes `alpha u + beta x <= gamma` of interval `k` (not including `K_{k+1}`).
    fn interval_halfplanes(&self, k: usize, out: &mut Vec<[f64; 3]>) {
        out.clear();
        // 0 <= x <= x_max_k
        out.push([0.0, -1.0, 0.0]);
        if self.x_max[k].is_finite() {
            out.push([0.0, 1.0, self.x_max[k]]);
        }
        let push_row = |out: &mut Vec<[f64; 3]>, a: f64, b: f64, r: &LinearConstraint| {
            if r.hi.is_finite() {
                out.push([a, b, r.hi - r.c]);
            }
            if r.lo.is_finite() {
                out.push([-a, -b, r.c - r.lo]);
            }
        };
        for r in self.constraints(k) {
            push_row(out, r.a, r.b, r);
        }
        if self.discretization == Discretization::Interpolation {
            // at s_{k+1}: a u + b (x + 2 delta u) + c
            let two_delta = 2.0 * (self.s[k + 1] - self.s[k]);
            for r in self.constraints(k + 1) {
                push_row(out, r.a + two_delta * r.b, r.b, r);
            }
        }
        if !self.interval_rows.is_empty() {
            for r in self.interval_constraints(k) {
                push_row(out, r.a, r.b, r);
            }
        }
    }
}

/// The controllable sets `K_0..K_N` for the end condition `x_N = x_end` (backward pass).
pub fn controllable_sets(problem: &Problem, x_end: f64) -> Result<Vec<[f64; 2]>, Infeasibility> {
    problem.validate()?;
    let n = problem.len();
    let xm = problem.x_max[n - 1];
    if !(x_end >= 0.0 && x_end <= xm) {
        return Err(Infeasibility::End { x_end, x_max: xm });
    }
    let mut sets = vec![[0.0, 0.0]; n];
    sets[n - 1] = [x_end, x_end];
    if n >= 2 {
        update_controllable_sets(problem, &mut sets, n - 2)?;
    }
    Ok(sets)
}

/// Recompute the controllable sets `K_from, ..., K_0` after constraints of intervals `<= from`
/// changed (the sets above `from` do not depend on them).
pub fn update_controllable_sets(
    problem: &Problem,
    sets: &mut [[f64; 2]],
    from: usize,
) -> Result<(), Infeasibility> {
    problem.validate()?;
    let n = problem.len();
    let mut sc = Scratch::default();
    for k in (0..=from.min(n.saturating_sub(2))).rev() {
        problem.interval_halfplanes(k, &mut sc.hp);
        let two_delta = 2.0 * (problem.s[k + 1] - problem.s[k]);
        push_next_set(&mut sc.hp, two_delta, sets[k + 1]);
        let start = if sets[k + 1][1].is_finite() {
            sets[k + 1][1]
        } else {
            1.0
        };
        match project_warm(&mut sc, start) {
            Some([lo, hi]) => sets[k] = [lo.max(0.0), hi],
            None => return Err(Infeasibility::Empty { index: k }),
        }
    }
    Ok(())
}

/// The greedy forward pass through given controllable sets from `x_0 = x_start`.
pub fn forward_pass(problem: &Problem, sets: &[[f64; 2]], x_start: f64) -> Result<Solution, Infeasibility> {
    let n = problem.len();
    let k0 = sets[0];
    let tol = 1e-10 * k0[1].abs().max(1.0);
    if !(x_start >= k0[0] - tol && x_start <= k0[1] + tol) {
        return Err(Infeasibility::Start {
            x_start,
            lo: k0[0],
            hi: k0[1],
        });
    }
    let mut x = Vec::with_capacity(n);
    let mut u = Vec::with_capacity(n - 1);
    x.push(x_start.clamp(k0[0], k0[1]));
    let mut sc = Scratch::default();
    for k in 0..n - 1 {
        problem.interval_halfplanes(k, &mut sc.hp);
        let two_delta = 2.0 * (problem.s[k + 1] - problem.s[k]);
        push_next_set(&mut sc.hp, two_delta, sets[k + 1]);
        let u_hi = u_max(&sc.hp, x[k]);
        if !u_hi.is_finite() {
            return Err(Infeasibility::Unbounded { index: k });
        }
        let next = sets[k + 1];
        let xn = (x[k] + two_delta * u_hi).clamp(next[0], next[1]).max(0.0);
        u.push((xn - x[k]) / two_delta);
        x.push(xn);
    }
    Ok(Solution {
        x,
        u,
        controllable: sets.to_vec(),
    })
}

/// Backward then forward pass: the time-optimal `x_k` from `x_start` to `x_end`.
pub fn solve(problem: &Problem, x_start: f64, x_end: f64) -> Result<Solution, Infeasibility> {
    let sets = controllable_sets(problem, x_end)?;
    forward_pass(problem, &sets, x_start)
}

/// Exact projection of one grid point's constraints on `x`, with reusable buffers.
#[derive(Default)]
pub struct Projector {
    sc: Scratch,
}

impl Projector {
    /// `{x in [0, x_max] : exists u with all rows satisfied}` as `[lo, hi]`, or `None` if empty.
    pub fn range(&mut self, rows: &[LinearConstraint], x_max: f64) -> Option<[f64; 2]> {
        let hp = &mut self.sc.hp;
        hp.clear();
        hp.push([0.0, -1.0, 0.0]);
        if x_max.is_finite() {
            hp.push([0.0, 1.0, x_max]);
        }
        for r in rows {
            if r.hi.is_finite() {
                hp.push([r.a, r.b, r.hi - r.c]);
            }
            if r.lo.is_finite() {
                hp.push([-r.a, -r.b, r.c - r.lo]);
            }
        }
        project(&mut self.sc)
    }

    /// The largest such `x` (the maximum velocity curve at that point, squared).
    pub fn max_x(&mut self, rows: &[LinearConstraint], x_max: f64) -> Option<f64> {
        self.range(rows, x_max).map(|r| r[1])
    }
}

/// The maximum velocity curve: at each grid point the largest `x` for which some `u` satisfies that
/// point's constraints alone (and `x <= x_max`), or `None` where none does.
pub fn max_velocity_curve(problem: &Problem) -> Vec<Option<f64>> {
    let mut p = Projector::default();
    (0..problem.len())
        .map(|k| p.max_x(problem.constraints(k), problem.x_max[k]))
        .collect()
}

/// Constraints of interval `k` that are active (within `rel_tol` of the bound's scale) for the
/// solution: `(tag, true if at hi)`, first at `s_k` then at `s_{k+1}`, appended to `out`.
pub fn active_constraints(
    problem: &Problem,
    sol: &Solution,
    k: usize,
    rel_tol: f64,
    out: &mut Vec<(u32, bool)>,
) {
    let u = sol.u[k];
    let mut check = |r: &LinearConstraint, x: f64| {
        let v = r.value(u, x);
        let scale = r.lo.abs().max(r.hi.abs()).max(r.c.abs()).max(1.0);
        let scale = if scale.is_finite() {
            scale
        } else {
            r.c.abs().max(1.0)
        };
        if r.hi.is_finite() && v >= r.hi - rel_tol * scale {
            out.push((r.tag, true));
        } else if r.lo.is_finite() && v <= r.lo + rel_tol * scale {
            out.push((r.tag, false));
        }
    };
    for r in problem.constraints(k) {
        check(r, sol.x[k]);
    }
    if problem.discretization == Discretization::Interpolation {
        for r in problem.constraints(k + 1) {
            check(r, sol.x[k + 1]);
        }
    }
    for r in problem.interval_constraints(k) {
        check(r, sol.x[k]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn accel_problem(n: usize, len: f64, acc: f64, vmax: f64) -> Problem {
        let mut p = Problem::new(Discretization::Collocation);
        for k in 0..n {
            p.push_point(len * k as f64 / (n - 1) as f64, vmax * vmax);
            p.push_constraint(LinearConstraint::acceleration(acc, 0));
        }
        p
    }

    #[test]
    fn bang_bang_on_a_grid_aligned_switch_is_exact() {
        // L = 1, A = 2, no speed limit reached: switch at s = 0.5, exactly on the grid (n odd)
        let p = accel_problem(101, 1.0, 2.0, 100.0);
        let sol = solve(&p, 0.0, 0.0).unwrap();
        let tf = sol.duration(p.s());
        assert!((tf - 2.0 * (0.5f64).sqrt()).abs() < 1e-12, "{tf}");
        for (k, &s) in p.s().iter().enumerate() {
            let exact = 2.0 * 2.0 * s.min(1.0 - s);
            assert!((sol.x[k] - exact).abs() < 1e-12);
        }
    }

    #[test]
    fn empty_and_start_errors() {
        let mut p = accel_problem(11, 1.0, 2.0, 1.0);
        assert!(matches!(solve(&p, 5.0, 0.0), Err(Infeasibility::Start { .. })));
        assert!(matches!(solve(&p, 0.0, 5.0), Err(Infeasibility::End { .. })));
        // a constraint that cannot hold at all at point 4: 1 <= 0 u + 0 x + 0
        p = accel_problem(11, 1.0, 2.0, 1.0);
        let mut q = Problem::new(Discretization::Collocation);
        for k in 0..p.len() {
            q.push_point(p.s()[k], 1.0);
            for r in p.constraints(k) {
                q.push_constraint(*r);
            }
            if k == 4 {
                q.push_constraint(LinearConstraint {
                    a: 0.0,
                    b: 0.0,
                    c: 0.0,
                    lo: 1.0,
                    hi: 2.0,
                    tag: 7,
                });
            }
        }
        assert_eq!(solve(&q, 0.0, 0.0), Err(Infeasibility::Empty { index: 4 }));
    }
}

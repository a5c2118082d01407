//! A passive chain's path in joint space and its tension rows: the payload's pose path
//! `x(s)` ([`PosePath`]: `(x, y)` of a point, `(x, y, phi)` of a body) through the chain's
//! inverse kinematics on its elbow branch into `q(s)`, `q'(s) = J^-1 x'`,
//! `q''(s) = J^-1 (x'' - Jd q')` ([`Chain::joint_path`]), and the generalised force the cables
//! must supply, `Q = a sdd + b sd^2 + c` ([`taut_robot::chain::JointPathForm`]).
//!
//! The tensions are `W T = Q` with the structure matrix `W(q)` (`f x m`). With as many cables as
//! degrees of freedom `T = W^-1 Q`: one row per cable, `lo <= (W^-1 a)_i sdd + (W^-1 b)_i sd^2 +
//! (W^-1 c)_i <= hi`. With more cables the admissible `Q` form the zonotope `{W T : lo <= T <=
//! hi}`, whose facets are normal to every `f - 1` of its generators `w_j` (the columns of `W`):
//! the normal `nu` is their generalised cross product (the cofactors of the `f x (f - 1)` matrix
//! of them), and the facet pair is `sum_i min(nu.w_i lo, nu.w_i hi) <= nu . Q <= sum_i max(...)`,
//! in any dimension `f`.

use crate::pose_path::PosePoint;
use crate::toppra::LinearConstraint;
use nalgebra::{DMatrix, DVector, Vector2};
use taut_robot::chain::{Chain, JointPathForm};

/// Below this ratio of the payload Jacobian's smallest to largest singular value the chain is
/// at a singularity (its joint rates would grow without bound along the path).
pub const SINGULAR_RATIO: f64 = 1e-3;

/// Most facet rows a redundant chain may have at one grid point (`C(m, f - 1)` subsets).
pub const MAX_FACETS: usize = 4096;

/// The joint path at one point: `q`, `q'`, `q''`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPoint {
    pub q: DVector<f64>,
    pub dq: DVector<f64>,
    pub ddq: DVector<f64>,
}

/// The number of task coordinates of the chain's payload ([`Chain::task_dim`]): 2 (its
/// position), or 3 where the pose takes the orientation (a body pivoting, or welded to three
/// links).
pub fn task_dim(chain: &Chain) -> usize {
    chain.task_dim()
}

/// Why a chain cannot be planned along a pose path (its pose does not fix its joints), if so.
/// One link with a point or a pivoting body has a pose of one coordinate more than its freedom:
/// its end moves on a circle, which the inverse kinematics checks at every point of the path
/// (`q' = J^+ x'` is then exact).
pub fn unplannable(chain: &Chain) -> Option<String> {
    let (d, f) = (task_dim(chain), chain.freedom());
    let on_circle = chain.link_count() == 1 && d == f + 1;
    (d != f && !on_circle).then(|| {
        format!(
            "the payload's pose has {d} coordinates and the chain {f} degrees of freedom: a path of the pose {}",
            if d > f {
                "leaves the set the chain's end can reach (its joints fix part of the pose)"
            } else {
                "does not fix the joints"
            }
        )
    })
}

/// `a` shifted by whole turns to lie within half a turn of `near`.
fn unwrap_to(a: f64, near: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - ((a - near) / tau).round() * tau
}

/// The joint path at the pose `p` of the path (the inverse kinematics on the chain's branch,
/// each angle within half a turn of `near` if given), or why not (out of reach, singular).
pub fn joint_point(chain: &Chain, p: &PosePoint, near: Option<&DVector<f64>>) -> Result<JointPoint, String> {
    let d = task_dim(chain);
    let pos = Vector2::new(p.q.x, p.q.y);
    let phi = (d == 3).then_some(p.q.z);
    let mut q = chain.ik(pos, phi).map_err(|e| e.to_string())?;
    if let Some(n) = near {
        for k in 0..q.len() {
            q[k] = unwrap_to(q[k], n[k]);
        }
    }
    let j = chain.payload_jacobian(&q);
    let s = j.clone().svd(false, false).singular_values;
    let (lo, hi) = (s.min(), s.max());
    if lo.is_nan() || lo <= SINGULAR_RATIO * hi {
        return Err(format!(
            "the chain is at a singularity at q = {:?} rad (the payload Jacobian's singular values {lo:.2e} and \
             {hi:.2e}: links in line)",
            q.iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>()
        ));
    }
    let dx = DVector::from_column_slice(&p.dq.as_slice()[..d]);
    let ddx = DVector::from_column_slice(&p.ddq.as_slice()[..d]);
    let (dq, ddq) = chain.joint_path(&q, &dx, &ddx).map_err(|e| e.to_string())?;
    Ok(JointPoint { q, dq, ddq })
}

/// The generalised force's path form at a joint point.
pub fn path_form(chain: &Chain, jp: &JointPoint) -> JointPathForm {
    chain.path_form(&jp.q, &jp.dq, &jp.ddq)
}

/// Every subset of `k` of `0..m`, in lexicographic order.
fn subsets(m: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur: Vec<usize> = (0..k).collect();
    if k > m {
        return out;
    }
    loop {
        out.push(cur.clone());
        // the rightmost index that can still move
        let Some(i) = (0..k).rev().find(|&i| cur[i] < m - k + i) else {
            return out;
        };
        cur[i] += 1;
        for j in i + 1..k {
            cur[j] = cur[j - 1] + 1;
        }
    }
}

/// The generalised cross product of the columns of `g` (`f x (f - 1)`): the vector of signed
/// cofactors, normal to every column.
fn normal_of(g: &DMatrix<f64>) -> DVector<f64> {
    let f = g.nrows();
    if f == 1 {
        return DVector::from_element(1, 1.0);
    }
    DVector::from_iterator(
        f,
        (0..f).map(|k| {
            let minor = g.clone().remove_row(k);
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            sign * minor.determinant()
        }),
    )
}

/// The rows that bound the path's `(sdd, sd^2)` at `q` by the tensions in `[lo, hi]`: one per
/// cable (tag `i`) when the cables equal the freedom, else one per facet pair of the wrench
/// zonotope (tag: the facet's index). Their values are the tensions (per cable) or `nu . Q`.
pub fn tension_rows(
    chain: &Chain,
    q: &DVector<f64>,
    form: &JointPathForm,
    lo: f64,
    hi: f64,
) -> Result<Vec<LinearConstraint>, String> {
    let w = chain.structure_matrix(q);
    let (f, m) = (w.nrows(), w.ncols());
    if m == f {
        let inv = w
            .clone()
            .try_inverse()
            .ok_or_else(|| format!("the structure matrix is singular at q = {:?} rad", q.as_slice()))?;
        let (a, b, c) = (&inv * &form.a, &inv * &form.b, &inv * &form.c);
        return Ok((0..m)
            .map(|i| LinearConstraint {
                a: a[i],
                b: b[i],
                c: c[i],
                lo,
                hi,
                tag: i as u32,
            })
            .collect());
    }
    let sets = subsets(m, f - 1);
    if sets.len() > MAX_FACETS {
        return Err(format!(
            "{m} cables on {f} degrees of freedom give {} facet candidates, more than {MAX_FACETS}",
            sets.len()
        ));
    }
    let scale: f64 = (0..m).map(|i| w.column(i).norm()).fold(0.0, f64::max).max(1e-300);
    let mut rows = Vec::with_capacity(sets.len());
    for (tag, set) in sets.iter().enumerate() {
        let g = DMatrix::from_fn(f, f - 1, |r, c| w[(r, set[c])]);
        let nu = normal_of(&g);
        let len = nu.norm();
        if len.is_nan() || len <= 1e-9 * scale.powi(f as i32 - 1) {
            continue;
        }
        let nu = nu / len;
        let (mut rlo, mut rhi) = (0.0, 0.0);
        for i in 0..m {
            let p = nu.dot(&w.column(i));
            rlo += (p * lo).min(p * hi);
            rhi += (p * lo).max(p * hi);
        }
        rows.push(LinearConstraint {
            a: nu.dot(&form.a),
            b: nu.dot(&form.b),
            c: nu.dot(&form.c),
            lo: rlo,
            hi: rhi,
            tag: tag as u32,
        });
    }
    if rows.is_empty() {
        return Err(format!(
            "the cables' generalised forces do not span the {f} degrees of freedom at q = {:?} rad",
            q.as_slice()
        ));
    }
    Ok(rows)
}

/// The cables of facet `tag` of a chain with `m` cables and `f` degrees of freedom.
pub fn facet_cables(m: usize, f: usize, tag: u32) -> Vec<usize> {
    subsets(m, f.saturating_sub(1))
        .into_iter()
        .nth(tag as usize)
        .unwrap_or_default()
}

//! Chains of every combination for the chain tests, and an independent geometry of them (links
//! summed joint by joint, bodies placed by their rotation), written apart from the library's.
#![allow(dead_code)]

use nalgebra::{DVector, Vector2};
use taut_robot::chain::{Chain, ChainBody, ChainParams, ChainPayload, LinkParams};
use taut_robot::params::ElbowBranch;

pub fn link(length: f64, mass: f64, com: [f64; 2], inertia: f64) -> LinkParams {
    LinkParams {
        length_m: length,
        mass_kg: mass,
        com_m: com,
        inertia_kgm2: inertia,
        encoder_counts_per_rev: Some(20000),
    }
}

pub fn links(n: usize) -> Vec<LinkParams> {
    [
        link(0.6, 2.0, [0.27, 0.03], 0.05),
        link(0.5, 1.5, [0.22, -0.02], 0.03),
        link(0.3, 0.8, [0.14, 0.01], 0.008),
    ][..n]
        .to_vec()
}

pub fn body(cables: usize) -> ChainBody {
    let at = [[0.15, 0.05], [-0.15, 0.05], [0.0, -0.12], [0.1, -0.1]];
    ChainBody {
        mass_kg: 3.0,
        inertia_kgm2: 0.04,
        com_m: [0.02, -0.03],
        attachments_m: at[..cables].to_vec(),
    }
}

pub fn exits(m: usize) -> Vec<Vector2<f64>> {
    [[-1.0, 0.8], [1.0, 0.8], [0.2, -1.5], [-1.1, -0.9], [1.2, -0.7]][..m]
        .iter()
        .map(|p| Vector2::new(p[0], p[1]))
        .collect()
}

pub fn params(n: usize, payload: ChainPayload) -> ChainParams {
    ChainParams {
        base_joint_m: [0.05, 0.4],
        links: links(n),
        elbow_branch: ElbowBranch::Positive,
        payload,
    }
}

pub fn point(n: usize, m: usize) -> Result<Chain, taut_robot::ChainError> {
    Chain::new(
        params(n, ChainPayload::PivotPoint { mass_kg: 1.9 }),
        Vector2::new(0.0, -9.81),
        exits(m),
    )
}

pub fn pivot_body(n: usize, m: usize) -> Result<Chain, taut_robot::ChainError> {
    Chain::new(
        params(n, ChainPayload::PivotBody(body(m))),
        Vector2::new(0.0, -9.81),
        exits(m),
    )
}

pub fn welded(n: usize, m: usize) -> Result<Chain, taut_robot::ChainError> {
    let payload = ChainPayload::Welded {
        body: body(m),
        angle_rad: 0.4,
    };
    Chain::new(params(n, payload), Vector2::new(0.3, -9.81), exits(m))
}

/// Every determinate combination: (name, chain).
pub fn every_chain() -> Vec<(&'static str, Chain)> {
    vec![
        ("1 link, point, 1 cable", point(1, 1).unwrap()),
        ("1 link, point, 2 cables", point(1, 2).unwrap()),
        ("2 links, point, 2 cables", point(2, 2).unwrap()),
        ("2 links, point, 3 cables", point(2, 3).unwrap()),
        ("1 link, pivoted body, 2 cables", pivot_body(1, 2).unwrap()),
        ("2 links, pivoted body, 3 cables", pivot_body(2, 3).unwrap()),
        ("1 link, welded body, 1 cable", welded(1, 1).unwrap()),
        ("2 links, welded body, 2 cables", welded(2, 2).unwrap()),
        ("3 links, welded body, 3 cables", welded(3, 3).unwrap()),
        ("3 links, welded body, 4 cables", welded(3, 4).unwrap()),
    ]
}

/// A small deterministic generator in [0, 1).
pub struct Lcg(pub u64);
impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    pub fn vector(&mut self, n: usize, lo: f64, hi: f64) -> DVector<f64> {
        DVector::from_fn(n, |_, _| self.range(lo, hi))
    }
}

fn u(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}
fn r(a: f64, v: [f64; 2]) -> Vector2<f64> {
    let (s, c) = a.sin_cos();
    Vector2::new(c * v[0] - s * v[1], s * v[0] + c * v[1])
}

/// The independent geometry: joints, each mass's centre and angle, the attachments.
pub struct Geometry {
    pub joints: Vec<Vector2<f64>>,
    /// (mass, inertia, centre, angle)
    pub masses: Vec<(f64, f64, Vector2<f64>, f64)>,
    pub attachments: Vec<Vector2<f64>>,
}

pub fn geometry(c: &Chain, q: &DVector<f64>) -> Geometry {
    let p = &c.params;
    let n = p.links.len();
    let mut joints = vec![Vector2::from(p.base_joint_m)];
    let mut masses = Vec::new();
    for (k, l) in p.links.iter().enumerate() {
        masses.push((l.mass_kg, l.inertia_kgm2, joints[k] + r(q[k], l.com_m), q[k]));
        joints.push(joints[k] + l.length_m * u(q[k]));
    }
    let end = joints[n];
    let m = c.exits.len();
    let attachments = match &p.payload {
        ChainPayload::PivotPoint { mass_kg } => {
            masses.push((*mass_kg, 0.0, end, 0.0));
            vec![end; m]
        }
        ChainPayload::PivotBody(b) | ChainPayload::Welded { body: b, .. } => {
            let phi = match &p.payload {
                ChainPayload::Welded { angle_rad, .. } => q[n - 1] + angle_rad,
                _ => q[n],
            };
            masses.push((b.mass_kg, b.inertia_kgm2, end + r(phi, b.com_m), phi));
            b.attachments_m.iter().map(|&a| end + r(phi, a)).collect()
        }
    };
    Geometry {
        joints,
        masses,
        attachments,
    }
}

/// The cable lengths of the independent geometry.
pub fn lengths(c: &Chain, q: &DVector<f64>) -> Vec<f64> {
    let g = geometry(c, q);
    c.exits
        .iter()
        .zip(&g.attachments)
        .map(|(e, a)| (e - a).norm())
        .collect()
}

/// The energy `T + V` of the independent geometry on the trajectory `q(t)`, the velocities by
/// fourth-order central differences in `t` with step `e`.
pub fn energy(c: &Chain, traj: &dyn Fn(f64) -> DVector<f64>, t: f64, e: f64) -> f64 {
    let at = |s: f64| geometry(c, &traj(s));
    let (m2, m1, p1, p2) = (at(t - 2.0 * e), at(t - e), at(t + e), at(t + 2.0 * e));
    let now = at(t);
    let mut energy = 0.0;
    for (b, &(mass, inertia, x, _)) in now.masses.iter().enumerate() {
        let d = |k: usize| {
            let f = |g: &Geometry| (g.masses[b].2, g.masses[b].3);
            let (a, b2, c2, d2) = (f(&m2), f(&m1), f(&p1), f(&p2));
            if k == 0 {
                ((a.0 - 8.0 * b2.0 + 8.0 * c2.0 - d2.0) / (12.0 * e), 0.0)
            } else {
                (
                    Vector2::zeros(),
                    (a.1 - 8.0 * b2.1 + 8.0 * c2.1 - d2.1) / (12.0 * e),
                )
            }
        };
        let v = d(0).0;
        let w = d(1).1;
        energy += 0.5 * mass * v.norm_squared() + 0.5 * inertia * w * w - mass * c.gravity.dot(&x);
    }
    energy
}

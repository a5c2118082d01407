//! A passive chain in the world (docs/model.md section "Passive chains"): links 1..n as rapier
//! dynamic bodies on reduced-coordinate multibody revolute joints (ground-O-link 1, link k-joint
//! k+1-link k+1), each with the link's mass, its inertia about the centre of mass and the centre
//! of mass in the link frame (origin at the proximal joint, +x along the link). The payload:
//!
//! * a point pivoting at the end: a point mass `M` at `(l_n, 0)` of the last link, folded into its
//!   mass properties (a point has no inertia of its own, so its free pivot changes nothing);
//! * a body pivoting at the end: one more dynamic body on one more revolute joint at `(l_n, 0)`;
//! * a welded body: folded into the last link, its points `(l_n, 0) + R(angle) b` in the link
//!   frame (mass-weighted centre of mass, the parallel-axis theorem for the inertia,
//!   [`fold_mass`]).
//!
//! Each elastic cable (guide pulleys included) pulls at its attachment point on the body it
//! belongs to: the force `tau_i e_i` at the part's centre of mass and the moment
//! `(p_i - c) x tau_i e_i` about it. The state is read in the model's coordinates, the absolute
//! angles `q_k` (the sums of rapier's relative joint coordinates) and their rates; points move at
//! `v = v_o + w perp(p - o)` from the part's origin `o`, whose velocity follows from the base
//! joint (at rest) link by link.

use super::engine::{dynamic_body, revolute, world_err, Engine};
use super::{BodyState, Carrier, Dof, World};
use crate::convert::{to_na, to_rapier};
use crate::error::SimError;
use ::nalgebra::{DMatrix, DVector, Vector2};
use rapier2d_f64::prelude::{RigidBodyHandle, Vector};
use taut_robot::body::{cross, rotation};
use taut_robot::chain::{Chain, ChainParams, ChainPayload};
use taut_robot::model::perp;

/// A chain's configuration in the model's coordinates.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ChainState {
    /// `q_k`: every link's angle from +X, then a pivoted body's orientation, rad (continuous).
    pub q_rad: Vec<f64>,
    /// `qd_k`, rad/s.
    pub qd_radps: Vec<f64>,
}

/// Mass, centre of mass (in a part's frame) and inertia about it.
type MassProps = (f64, Vector2<f64>, f64);

/// Two masses as one: `m = m_a + m_b`, `c = (m_a c_a + m_b c_b) / m`,
/// `I = I_a + m_a |c_a - c|^2 + I_b + m_b |c_b - c|^2` (parallel-axis theorem).
pub fn fold_mass(a: MassProps, b: MassProps) -> MassProps {
    let m = a.0 + b.0;
    let c = (a.0 * a.1 + b.0 * b.1) / m;
    let i = a.2 + a.0 * (a.1 - c).norm_squared() + b.2 + b.0 * (b.1 - c).norm_squared();
    (m, c, i)
}

/// One rapier body of the chain: a link, or a pivoted body.
pub(crate) struct Part {
    handle: RigidBodyHandle,
    dof: Dof,
    /// The centre of mass in the part's frame, m.
    com_m: Vector2<f64>,
}

/// The chain's bodies and joints.
pub(crate) struct ChainBodies {
    parts: Vec<Part>,
    /// Per cable: the part it pulls on and the attachment in that part's frame, m.
    attachments: Vec<(usize, Vector2<f64>)>,
    /// The chain's end in the last link's frame, `(l_n, 0)`.
    end_m: Vector2<f64>,
    /// The payload's orientation: the part whose angle it is and the offset (welded), or none.
    phi: Option<(usize, f64)>,
    links: usize,
}

/// The chain's bodies before their dofs are known.
pub(crate) struct ChainHandles {
    parts: Vec<(RigidBodyHandle, Vector2<f64>)>,
    attachments: Vec<(usize, Vector2<f64>)>,
    end_m: Vector2<f64>,
    phi: Option<(usize, f64)>,
    links: usize,
}

impl ChainHandles {
    /// The first link (the multibody's root link).
    pub(crate) fn root(&self) -> RigidBodyHandle {
        self.parts[0].0
    }

    /// With the dofs resolved (after the world's zero-dt step).
    pub(crate) fn into_bodies(self, e: &Engine) -> Result<ChainBodies, SimError> {
        let parts = self
            .parts
            .into_iter()
            .map(|(handle, com_m)| {
                Ok(Part {
                    handle,
                    dof: e.dof(handle)?,
                    com_m,
                })
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        Ok(ChainBodies {
            parts,
            attachments: self.attachments,
            end_m: self.end_m,
            phi: self.phi,
            links: self.links,
        })
    }
}

/// Insert the chain's bodies and joints on the fixed `ground` (at the base joint), for `cables`
/// cables.
pub(crate) fn insert_chain(
    e: &mut Engine,
    c: &ChainParams,
    ground: RigidBodyHandle,
    cables: usize,
) -> Result<ChainHandles, SimError> {
    let n = c.links.len();
    let last = n - 1;
    let end_m = Vector2::new(c.links[last].length_m, 0.0);
    let mut props: Vec<MassProps> = c
        .links
        .iter()
        .map(|l| (l.mass_kg, Vector2::from(l.com_m), l.inertia_kgm2))
        .collect();
    let (attachments, phi, body) = match &c.payload {
        ChainPayload::PivotPoint { mass_kg } => {
            props[last] = fold_mass(props[last], (*mass_kg, end_m, 0.0));
            (vec![(last, end_m); cables], None, None)
        }
        ChainPayload::Welded { body, angle_rad } => {
            let at = |b: [f64; 2]| end_m + rotation(*angle_rad) * Vector2::from(b);
            props[last] = fold_mass(props[last], (body.mass_kg, at(body.com_m), body.inertia_kgm2));
            let att = body.attachments_m.iter().map(|&b| (last, at(b))).collect();
            (att, Some((last, *angle_rad)), None)
        }
        ChainPayload::PivotBody(body) => {
            let att = body
                .attachments_m
                .iter()
                .map(|&b| (n, Vector2::from(b)))
                .collect();
            let p = (body.mass_kg, Vector2::from(body.com_m), body.inertia_kgm2);
            (att, Some((n, 0.0)), Some(p))
        }
    };
    let mut parts = Vec::with_capacity(n + 1);
    let mut parent = ground;
    let mut anchor = Vector::ZERO;
    let base = to_rapier(Vector2::from(c.base_joint_m));
    for (k, p) in props.into_iter().chain(body).enumerate() {
        let h = e
            .bodies
            .insert(dynamic_body(to_rapier(p.1), p.0, p.2).translation(base));
        e.multibody_joints
            .insert(parent, h, revolute(anchor), true)
            .ok_or_else(|| world_err("chain joint"))?;
        parts.push((h, p.1));
        parent = h;
        if k < n {
            anchor = Vector::new(c.links[k].length_m, 0.0);
        }
    }
    Ok(ChainHandles {
        parts,
        attachments,
        end_m,
        phi,
        links: n,
    })
}

/// The chain as rapier has it now: per part its origin, its absolute angle and rate, the
/// origin's velocity.
struct Kinematics {
    origin: Vec<Vector2<f64>>,
    q: Vec<f64>,
    w: Vec<f64>,
    v: Vec<Vector2<f64>>,
}

impl World {
    /// Does the world carry a passive chain?
    pub fn has_chain(&self) -> bool {
        matches!(self.carrier, Carrier::Chain(_))
    }

    /// The chain model of the world's (true) robot.
    pub(super) fn true_chain(&self) -> Result<Chain, SimError> {
        match self.robot.chain() {
            Some(Ok(c)) => Ok(c),
            Some(Err(e)) => Err(SimError::World(e.to_string())),
            None => Err(SimError::World(format!(
                "robot {:?} has no [chain]",
                self.robot.params.name
            ))),
        }
    }

    /// The configuration that puts the chain's end at `x` (its inverse kinematics; a chain whose
    /// end does not fix its coordinates is placed with [`World::set_chain_state`]).
    pub(super) fn chain_configuration(&self, x: Vector2<f64>) -> Result<Vec<f64>, SimError> {
        let q = self.true_chain()?.ik(x, None).map_err(|e| {
            SimError::World(format!(
                "{e}; place this chain by its coordinates (set_chain_state, start_chain_at_rest)"
            ))
        })?;
        Ok(q.iter().copied().collect())
    }

    fn chain_bodies(&self) -> Result<&ChainBodies, SimError> {
        match &self.carrier {
            Carrier::Chain(c) => Ok(c),
            _ => Err(SimError::World(format!(
                "robot {:?} has no [chain]",
                self.robot.params.name
            ))),
        }
    }

    fn chain_kinematics(&self, c: &ChainBodies) -> Kinematics {
        let b = &self.engine.bodies;
        let n = c.parts.len();
        let mut k = Kinematics {
            origin: Vec::with_capacity(n),
            q: Vec::with_capacity(n),
            w: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
        };
        let (mut q, mut w) = (0.0, 0.0);
        for (j, p) in c.parts.iter().enumerate() {
            let (rel, rate) = self.coord(p.dof);
            q += rel;
            w += rate;
            let o = to_na(b[p.handle].translation());
            let v = if j == 0 {
                Vector2::zeros()
            } else {
                k.v[j - 1] + k.w[j - 1] * perp(o - k.origin[j - 1])
            };
            k.origin.push(o);
            k.q.push(q);
            k.w.push(w);
            k.v.push(v);
        }
        k
    }

    /// Where the point `local` of part `j` is, m.
    fn part_point(&self, c: &ChainBodies, j: usize, local: Vector2<f64>) -> Vector2<f64> {
        to_na(*self.engine.bodies[c.parts[j].handle].position() * to_rapier(local))
    }

    /// Where cable `i` pulls on the chain now, m.
    pub(super) fn chain_attachment(&self, i: usize) -> Option<Vector2<f64>> {
        let Carrier::Chain(c) = &self.carrier else {
            return None;
        };
        let (j, local) = c.attachments[i];
        Some(self.part_point(c, j, local))
    }

    /// Read the chain's state and evaluate every cable at its attachment; false for a world
    /// without a chain.
    pub(super) fn refresh_chain(&mut self) -> bool {
        let Carrier::Chain(c) = &self.carrier else {
            return false;
        };
        let k = self.chain_kinematics(c);
        let last = c.links - 1;
        let end = self.part_point(c, last, c.end_m);
        let end_v = k.v[last] + k.w[last] * perp(end - k.origin[last]);
        let body = c.phi.map(|(j, offset)| BodyState {
            phi_rad: k.q[j] + offset,
            phid_radps: k.w[j],
        });
        let points: Vec<(Vector2<f64>, Vector2<f64>)> = c
            .attachments
            .iter()
            .map(|&(j, local)| {
                let p = self.part_point(c, j, local);
                (p, k.v[j] + k.w[j] * perp(p - k.origin[j]))
            })
            .collect();
        self.read_pulleys();
        let s = &mut self.state;
        s.time_s = self.time_s;
        s.arm = None;
        s.body = body;
        s.x_m = end;
        s.xd_mps = end_v;
        let chain = s.chain.get_or_insert_with(Default::default);
        chain.q_rad.clone_from(&k.q);
        chain.qd_radps.clone_from(&k.w);
        if let Some(cables) = &self.cables {
            let rows = s
                .cables
                .iter_mut()
                .zip(s.pulley_angle_rad.iter().zip(&s.pulley_rate_radps));
            for ((cable, &(p, pd)), (out, (&b, &bd))) in cables.iter().zip(&points).zip(rows) {
                *out = cable.evaluate(p, pd, b, bd);
            }
        }
        true
    }

    /// Each cable's force at its attachment on its part: the resultant at the part's centre of
    /// mass and the moment about it (module docs).
    pub(super) fn apply_chain_cable_forces(&mut self) {
        let Carrier::Chain(c) = &self.carrier else {
            return;
        };
        let mut wrench = vec![(Vector2::zeros(), 0.0); c.parts.len()];
        if self.cables.is_some() {
            for (r, &(j, local)) in self.state.cables.iter().zip(&c.attachments) {
                let f = r.tension_n * r.unit;
                let p = self.part_point(c, j, local);
                let com = self.part_point(c, j, c.parts[j].com_m);
                wrench[j].0 += f;
                wrench[j].1 += cross(p - com, f);
            }
        }
        for (p, (f, m)) in c.parts.iter().zip(wrench) {
            let rb = &mut self.engine.bodies[p.handle];
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(to_rapier(f), false);
            rb.add_torque(m, false);
        }
    }

    /// Place the chain at the configuration `q_rad` (the model's absolute angles) with the rates
    /// `qd_radps`.
    pub fn set_chain_state(&mut self, q_rad: &[f64], qd_radps: &[f64]) -> Result<(), SimError> {
        let c = self.chain_bodies()?;
        let f = c.parts.len();
        if q_rad.len() != f || qd_radps.len() != f {
            return Err(SimError::World(format!(
                "the chain has {f} coordinates: got {} angles and {} rates",
                q_rad.len(),
                qd_radps.len()
            )));
        }
        let dofs: Vec<Dof> = c.parts.iter().map(|p| p.dof).collect();
        let targets: Vec<(f64, f64)> = (0..f)
            .map(|k| {
                if k == 0 {
                    (q_rad[0], qd_radps[0])
                } else {
                    (q_rad[k] - q_rad[k - 1], qd_radps[k] - qd_radps[k - 1])
                }
            })
            .collect();
        self.set_dofs(&dofs, &targets);
        self.placed();
        Ok(())
    }

    /// The generalised force of a unit tension in each cable at the current configuration, with
    /// the pull directions the cables really have (`f x m`): column `i` is
    /// `Q_j = (n_j - o_j) x e_i` for the coordinates `j` up to the cable's part, `n_j` the next
    /// joint (the attachment itself on its own part).
    pub fn chain_structure_matrix(&self) -> Result<DMatrix<f64>, SimError> {
        let c = self.chain_bodies()?;
        let k = self.chain_kinematics(c);
        let m = self.cable_count();
        let mut w = DMatrix::zeros(c.parts.len(), m);
        for (i, &(part, local)) in c.attachments.iter().enumerate() {
            let e = self.state.cables[i].unit;
            let p = self.part_point(c, part, local);
            for j in 0..=part {
                let next = if j == part { p } else { k.origin[j + 1] };
                w[(j, i)] = cross(next - k.origin[j], e);
            }
        }
        Ok(w)
    }

    /// Static equilibrium at the configuration `q0`: the chain there at rest, the pulleys at
    /// `beta = 0` at rest, the rest lengths set so that the cables carry the model's static
    /// tensions `W^-1 g(q0)` (the exact distribution within the tension bounds for a redundant
    /// chain) corrected by the least change to balance `g(q0)` on the pull directions the
    /// cables really have (guide pulleys). Returns the motor torques that hold it, `r_i T0_i`.
    pub fn start_chain_at_rest(&mut self, q0: &[f64]) -> Result<Vec<f64>, SimError> {
        let m = self.cable_count();
        let chain = self.true_chain()?;
        let q = DVector::from_column_slice(q0);
        let zero = vec![0.0; q0.len()];
        self.set_chain_state(q0, &zero)?;
        let t0 = if self.cables.is_some() {
            let outside = |why: String| {
                SimError::Reference(format!(
                    "start configuration {q0:?} rad is outside the chain's static workspace: {why}"
                ))
            };
            let lim = &self.robot.params.limits;
            let g = chain.gravity_terms(&q);
            let t = chain
                .tensions_for(&q, &g, lim.min_n(), lim.max_n())
                .map_err(|e| outside(e.to_string()))?;
            if let Some((i, v)) = t.iter().enumerate().find(|(_, v)| **v < 0.0) {
                return Err(outside(format!(
                    "cable {i} would have to push ({v:.3} N) to hold the chain at rest"
                )));
            }
            least_change(&t, &self.chain_structure_matrix()?, &g)
        } else {
            vec![0.0; m]
        };
        let zero_m = vec![0.0; m];
        self.set_pulleys(&zero_m, &zero_m);
        for d in &mut self.drives {
            d.friction_state = Default::default();
        }
        self.set_rest_lengths_for_tensions(&t0);
        Ok((0..m)
            .map(|i| self.robot.params.cables[i].pulley_radius_m * t0[i])
            .collect())
    }

    /// The chain's parts for [`World::body_energy_j`]: (body, angular rate, origin, origin's
    /// velocity).
    pub(super) fn chain_energy_parts(&self) -> Vec<(RigidBodyHandle, f64, Vector2<f64>, Vector2<f64>)> {
        let Carrier::Chain(c) = &self.carrier else {
            return Vec::new();
        };
        let k = self.chain_kinematics(c);
        (0..c.parts.len())
            .map(|j| (c.parts[j].handle, k.w[j], k.origin[j], k.v[j]))
            .collect()
    }
}

/// The tensions nearest `t` (least change) with `W T = g` for the `f x m` matrix `w`:
/// `t + W^T (W W^T)^-1 (g - W t)`; `t` unchanged where `W W^T` is singular or the correction is
/// not finite.
fn least_change(t: &DVector<f64>, w: &DMatrix<f64>, g: &DVector<f64>) -> Vec<f64> {
    let r = g - w * t;
    let out = (w * w.transpose())
        .try_inverse()
        .map(|inv| t + w.transpose() * (inv * r));
    match out {
        Some(v) if v.iter().all(|x| x.is_finite()) => v.iter().copied().collect(),
        _ => t.iter().copied().collect(),
    }
}

//! Placing the world: static equilibrium, payload, joint and pulley states, and reading the
//! state back from rapier (the locked pulleys' angles kept continuous by their rotors).

use super::engine::Engine;
use super::rotor::Pulley;
use super::{ArmState, Carrier, Dof, World};
use crate::convert::{to_na, to_rapier};
use crate::error::SimError;
use crate::tension::{required_wrench, static_tensions};
use ::nalgebra::{Vector2, Vector3};

impl World {
    /// Static equilibrium at `x0`: the payload there at rest (the arm at the inverse kinematics of
    /// `x0`); pulleys at `beta = 0` at rest; each cable's rest length `l0_i` chosen so that
    /// `beta = 0` pre-stretches it to its static tension `T0_i`:
    /// `l0_i = (l_i + l_route_i) / (1 + T0_i / (E A))`. `T0` starts from `d` of eq. 4 for a robot
    /// with as many cables as degrees of freedom, the exact distribution of the static wrench for a
    /// redundant one ([`static_tensions`]), both on the point exits; where the cables wrap guide
    /// pulleys their real pull directions `e_i` (from the tangent points) differ, and `T0` is
    /// corrected to balance the static wrench `w` on them, `sum T0_i e_i = w`
    /// ([`on_the_pull_directions`]). Returns the motor torques that hold it, `r_i T0_i`, N m.
    /// A rigid-body payload starts at the pose `(x0, 0)` ([`World::start_pose_at_rest`]).
    pub fn start_at_rest(&mut self, x0: Vector2<f64>) -> Result<Vec<f64>, SimError> {
        if self.has_body() {
            return self.start_pose_at_rest(Vector3::new(x0.x, x0.y, 0.0));
        }
        if self.has_chain() {
            let q0 = self.chain_configuration(x0)?;
            return self.start_chain_at_rest(&q0);
        }
        let m = self.cable_count();
        let t0 = if let Some(cables) = &self.cables {
            let t = static_tensions(&self.robot, x0)?;
            let w = required_wrench(&self.robot, x0, Vector2::zeros(), Vector2::zeros())?;
            let units: Vec<Vector2<f64>> = cables.iter().map(|c| c.geometry(x0).1).collect();
            on_the_pull_directions(&t, &units, w)
        } else {
            // the arm must still reach x0
            self.robot.configuration(x0)?;
            vec![0.0; m]
        };
        self.set_payload(x0, Vector2::zeros())?;
        let zero = vec![0.0; m];
        self.set_pulleys(&zero, &zero);
        for d in &mut self.drives {
            d.friction_state = Default::default();
        }
        self.set_rest_lengths_for_tensions(&t0);
        Ok((0..m)
            .map(|i| self.robot.params.cables[i].pulley_radius_m * t0[i])
            .collect())
    }

    /// Choose every `l0_i` so that at the current payload position (a rigid body's attachment
    /// points) and pulley angles the cables carry `tension_n` statically (one entry per cable):
    /// `l0_i = (l_i + l_route,i) / (1 + tau_i / (E A)) + r_i beta_i`.
    pub fn set_rest_lengths_for_tensions(&mut self, tension_n: &[f64]) {
        let points: Vec<Vector2<f64>> = (0..self.cable_count())
            .map(|i| self.attachment_point(i))
            .collect();
        if let Some(cables) = self.cables.as_mut() {
            for (i, c) in cables.iter_mut().enumerate() {
                let l = c.geometry(points[i]).0;
                c.rest_length_m =
                    c.free_length_for(l, tension_n[i]) + c.radius_m * self.state.pulley_angle_rad[i];
            }
        }
        self.placed();
    }

    /// Place the payload at `x_m` with velocity `xd_mps`: the free body there, or the arm at the
    /// inverse kinematics of `x_m` with the joint rates `J^-1 xd` (the disk without spin relative
    /// to link 2), a rigid body's origin there with its orientation kept and no spin
    /// ([`World::set_pose`]). An error where the arm cannot reach `x_m` or is singular.
    pub fn set_payload(&mut self, x_m: Vector2<f64>, xd_mps: Vector2<f64>) -> Result<(), SimError> {
        match &self.carrier {
            Carrier::Chain(_) => {
                let q = self.chain_configuration(x_m)?;
                let chain = self.true_chain()?;
                let qd = if xd_mps == Vector2::zeros() {
                    vec![0.0; q.len()]
                } else {
                    let dx = ::nalgebra::DVector::from_column_slice(xd_mps.as_slice());
                    let (dq, _) = chain
                        .joint_path(&::nalgebra::DVector::from_column_slice(&q), &dx, &dx)
                        .map_err(|e| SimError::World(e.to_string()))?;
                    dq.iter().copied().collect()
                };
                self.set_chain_state(&q, &qd)
            }
            Carrier::Body(_) => {
                let phi = self.state.body.map_or(0.0, |b| b.phi_rad);
                self.set_pose(
                    Vector3::new(x_m.x, x_m.y, phi),
                    Vector3::new(xd_mps.x, xd_mps.y, 0.0),
                )
            }
            Carrier::Free(h) => {
                let b = &mut self.engine.bodies[*h];
                b.set_translation(to_rapier(x_m), false);
                b.set_linvel(to_rapier(xd_mps), false);
                b.set_angvel(0.0, false);
                self.placed();
                Ok(())
            }
            Carrier::Arm(_) => {
                let q = self.robot.configuration(x_m)?;
                let qd = if xd_mps == Vector2::zeros() {
                    Vector2::zeros()
                } else {
                    let arm = self
                        .robot
                        .arm()
                        .expect("a world with an arm has a robot with one");
                    let j_inv = arm.jacobian(q).try_inverse().ok_or_else(|| {
                        SimError::World(format!("the arm is singular at ({:.4}, {:.4}) m", x_m.x, x_m.y))
                    })?;
                    j_inv * xd_mps
                };
                self.set_arm_state(ArmState {
                    phi1_rad: q.x,
                    phi2r_rad: q.y - q.x,
                    phi1d_radps: qd.x,
                    phi2rd_radps: qd.y - qd.x,
                })
            }
        }
    }

    /// Set the arm's joint state (the disk gets zero spin relative to link 2). An error for a
    /// robot without an arm.
    pub fn set_arm_state(&mut self, s: ArmState) -> Result<(), SimError> {
        let Carrier::Arm(arm) = &mut self.carrier else {
            return Err(SimError::World(format!(
                "robot {:?} has no arm: place its payload with set_payload",
                self.robot.params.name
            )));
        };
        let targets = [
            (s.phi1_rad, s.phi1d_radps),
            (s.phi2r_rad, s.phi2rd_radps),
            (0.0, 0.0),
        ];
        // the disk gets zero spin relative to link 2 at this instant
        arm.disk_spin_radps = s.phi1d_radps + s.phi2rd_radps;
        let dofs = arm.dofs;
        match arm.disk {
            Some((_, spin)) => self.set_dofs(&[dofs[0], dofs[1], spin], &targets),
            None => self.set_dofs(&dofs, &targets[..2]),
        }
        self.placed();
        Ok(())
    }

    /// Set every pulley angle, rad, and rate, rad/s (one entry per cable).
    pub fn set_pulleys(&mut self, angle_rad: &[f64], rate_radps: &[f64]) {
        for i in 0..self.pulleys.len() {
            match &mut self.pulleys[i] {
                Pulley::Body { dof, .. } => {
                    let dof = *dof;
                    self.set_dofs(&[dof], &[(angle_rad[i], rate_radps[i])]);
                }
                Pulley::Rotor(r) => r.set(angle_rad[i], rate_radps[i]),
            }
        }
        self.placed();
    }

    /// After placing: the state read again, and the last cables are the current ones.
    pub(super) fn placed(&mut self) {
        self.refresh();
        self.last_cables.clone_from(&self.state.cables);
    }

    pub(super) fn set_dofs(&mut self, dofs: &[Dof], targets: &[(f64, f64)]) {
        let e = &mut self.engine;
        for (dof, &(q, qd)) in dofs.iter().zip(targets) {
            let Some(mb) = e.multibody_joints.get_multibody_mut(dof.mb) else {
                continue;
            };
            let q0 = mb.link(dof.link).map_or(0.0, |l| l.joint().coords().z);
            let mut disp = vec![0.0; mb.ndofs()];
            disp[dof.index] = q - q0;
            mb.apply_displacements(&disp);
            mb.generalized_velocity_mut()[dof.index] = qd;
            mb.forward_kinematics(&e.bodies, true);
            mb.update_rigid_bodies(&mut e.bodies, true);
        }
    }

    #[inline]
    pub(super) fn coord(&self, d: Dof) -> (f64, f64) {
        coord(&self.engine, d)
    }

    /// Set the rate of pulley `i` alone, rad/s (its angle unchanged; the state is not refreshed).
    pub(super) fn set_pulley_rate(&mut self, i: usize, rate_radps: f64) {
        set_rate(&mut self.engine, &mut self.pulleys[i], rate_radps);
    }

    /// Read the state from rapier and the rotors, and evaluate every cable there.
    #[inline]
    pub(super) fn refresh(&mut self) {
        if self.refresh_chain() {
            return;
        }
        if let Some((x, xd, body)) = self.read_body() {
            self.read_pulleys();
            let s = &mut self.state;
            s.time_s = self.time_s;
            s.arm = None;
            s.body = Some(body);
            s.x_m = x;
            s.xd_mps = xd;
            self.evaluate_body_cables();
            return;
        }
        let (x, xd, arm) = match &self.carrier {
            Carrier::Body(_) | Carrier::Chain(_) => return,
            Carrier::Free(h) => {
                let b = &self.engine.bodies[*h];
                (to_na(b.translation()), to_na(b.linvel()), None)
            }
            Carrier::Arm(a) => {
                let (q1, w1) = self.coord(a.dofs[0]);
                let (q2, w2) = self.coord(a.dofs[1]);
                let (s1, c1) = q1.sin_cos();
                let (s2, c2) = (q1 + q2).sin_cos();
                let x = a.base + Vector2::new(a.z1 * c1 + a.z2 * c2, a.z1 * s1 + a.z2 * s2);
                let w2a = w1 + w2;
                let xd = Vector2::new(
                    -a.z1 * w1 * s1 - a.z2 * w2a * s2,
                    a.z1 * w1 * c1 + a.z2 * w2a * c2,
                );
                let arm = ArmState {
                    phi1_rad: q1,
                    phi2r_rad: q2,
                    phi1d_radps: w1,
                    phi2rd_radps: w2,
                };
                (x, xd, Some(arm))
            }
        };
        self.read_pulleys();
        let s = &mut self.state;
        s.time_s = self.time_s;
        s.arm = arm;
        s.x_m = x;
        s.xd_mps = xd;
        if let Some(cables) = &self.cables {
            let rows = s
                .cables
                .iter_mut()
                .zip(s.pulley_angle_rad.iter().zip(&s.pulley_rate_radps));
            for (c, (out, (&b, &bd))) in cables.iter().zip(rows) {
                *out = c.evaluate(x, xd, b, bd);
            }
        }
    }
}

impl World {
    /// Every pulley's angle and rate into the state.
    #[inline]
    pub(super) fn read_pulleys(&mut self) {
        let s = &mut self.state;
        let rows = self
            .pulleys
            .iter()
            .zip(s.pulley_angle_rad.iter_mut().zip(&mut s.pulley_rate_radps));
        for (p, (angle, rate)) in rows {
            (*angle, *rate) = match p {
                Pulley::Body { dof, .. } => coord(&self.engine, *dof),
                Pulley::Rotor(r) => r.state(),
            };
        }
    }
}

/// Set the rate of one pulley alone, rad/s (its angle unchanged).
pub(super) fn set_rate(engine: &mut Engine, pulley: &mut Pulley, rate_radps: f64) {
    match pulley {
        Pulley::Body { dof, .. } => {
            let e = engine;
            if let Some(mb) = e.multibody_joints.get_multibody_mut(dof.mb) {
                mb.generalized_velocity_mut()[dof.index] = rate_radps;
                mb.update_rigid_bodies(&mut e.bodies, true);
            }
        }
        Pulley::Rotor(r) => r.set_rate(rate_radps),
    }
}

/// The coordinate and rate of a multibody dof.
#[inline]
fn coord(e: &Engine, d: Dof) -> (f64, f64) {
    let mb = e
        .multibody_joints
        .get_multibody(d.mb)
        .expect("the multibodies live as long as the world");
    let q = mb.link(d.link).map_or(0.0, |l| l.joint().coords().z);
    (q, mb.generalized_velocity()[d.index])
}

/// The tensions nearest `t` (least change) that balance the wrench `w` on the pull directions
/// `units`: `t + E^T (E E^T)^-1 (w - E t)` with `E = [e_1 .. e_m]` (for `m = 2` the unique solution
/// of `E T = w`); `t` unchanged where `E E^T` is singular or the correction is not finite.
pub(crate) fn on_the_pull_directions(t: &[f64], units: &[Vector2<f64>], w: Vector2<f64>) -> Vec<f64> {
    let mut wt = Vector2::zeros();
    let mut gram = ::nalgebra::Matrix2::zeros();
    for (ti, e) in t.iter().zip(units) {
        wt += *ti * e;
        gram += e * e.transpose();
    }
    let Some(y) = gram.try_inverse().map(|inv| inv * (w - wt)) else {
        return t.to_vec();
    };
    let out: Vec<f64> = t.iter().zip(units).map(|(ti, e)| ti + e.dot(&y)).collect();
    if out.iter().all(|v| v.is_finite()) {
        out
    } else {
        t.to_vec()
    }
}

//! A rigid-body payload in the world (docs/model.md section "Rigid-body payloads"): one rapier
//! dynamic body whose frame is the payload's body frame (its translation the body origin `x`, its
//! rotation `phi`), with the payload's mass `M`, its inertia `I_G` about the centre of mass and
//! the centre of mass `c_b` in the body frame as rapier mass properties.
//!
//! Cable `i` runs from its exit (or guide pulley) to the attachment `p_i = x + R(phi) b_i`, which
//! moves at `pd_i = xd + phid perp(R(phi) b_i)`; each step its force `tau_i e_i` acts AT `p_i`:
//! rapier gets the resultant `F = sum tau_i e_i` at the centre of mass `x_G = x + R(phi) c_b`
//! and the moment `sum (p_i - x_G) x tau_i e_i` about it. rapier's linear velocity is the centre
//! of mass's; the origin's is `xd = v_G - phid perp(R(phi) c_b)`. The orientation is kept
//! continuous across the +-pi wrap of rapier's rotation.

use super::{Carrier, World};
use crate::convert::{to_na, to_rapier};
use crate::error::SimError;
use ::nalgebra::{DMatrix, DVector, Matrix3, Vector2, Vector3};
use rapier2d_f64::prelude::{RigidBodyHandle, Rotation};
use std::f64::consts::{PI, TAU};
use taut_robot::body::{cross, rotation};
use taut_robot::model::perp;

/// The orientation of a rigid-body payload and its rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyState {
    /// `phi`, rad (continuous, multi-turn).
    pub phi_rad: f64,
    /// `phid`, rad/s.
    pub phid_radps: f64,
}

/// The payload body in the world.
pub(crate) struct BodyPayload {
    pub(crate) handle: RigidBodyHandle,
    /// `b_i`, the attachments in the body frame, m.
    pub(crate) attachment_m: Vec<Vector2<f64>>,
    /// `c_b`, the centre of mass in the body frame, m.
    pub(crate) com_m: Vector2<f64>,
    /// rapier's last (wrapped) angle and the continuous one, rad.
    wrapped_rad: f64,
    angle_rad: f64,
}

impl BodyPayload {
    pub(crate) fn new(handle: RigidBodyHandle, attachment_m: Vec<Vector2<f64>>, com_m: Vector2<f64>) -> Self {
        BodyPayload {
            handle,
            attachment_m,
            com_m,
            wrapped_rad: 0.0,
            angle_rad: 0.0,
        }
    }

    /// The continuous angle for rapier's wrapped angle `wrapped` (the step from the last one
    /// taken modulo 2 pi into (-pi, pi]).
    fn unwrap(&mut self, wrapped: f64) -> f64 {
        let mut d = wrapped - self.wrapped_rad;
        if d > PI {
            d -= TAU;
        } else if d < -PI {
            d += TAU;
        }
        self.wrapped_rad = wrapped;
        self.angle_rad += d;
        self.angle_rad
    }
}

impl World {
    /// Does the world carry a rigid-body payload?
    pub fn has_body(&self) -> bool {
        matches!(self.carrier, Carrier::Body(_))
    }

    /// Place a rigid-body payload at the pose `q = (x, y, phi)` with the rate `qd` (the origin's
    /// velocity and `phid`). An error for a robot without one.
    pub fn set_pose(&mut self, q: Vector3<f64>, qd: Vector3<f64>) -> Result<(), SimError> {
        let Carrier::Body(b) = &mut self.carrier else {
            return Err(SimError::World(format!(
                "robot {:?} has no rigid-body payload: place it with set_payload",
                self.robot.params.name
            )));
        };
        let (s, c) = q.z.sin_cos();
        let rot = Rotation::from_cos_sin_unchecked(c, s);
        let com = rotation(q.z) * b.com_m;
        let v_com = qd.xy() + qd.z * perp(com);
        b.wrapped_rad = rot.angle();
        b.angle_rad = q.z;
        let rb = &mut self.engine.bodies[b.handle];
        rb.set_rotation(rot, false);
        rb.set_translation(to_rapier(q.xy()), false);
        rb.set_linvel(to_rapier(v_com), false);
        rb.set_angvel(qd.z, false);
        self.placed();
        Ok(())
    }

    /// Static equilibrium of a rigid-body payload at the pose `q0`: the body there at rest, the
    /// pulleys at `beta = 0` at rest, each rest length chosen so that `beta = 0` stretches its
    /// cable to the static tension `T0_i` of the model (`W^-1 (-g)` for three cables, the exact
    /// distribution within the tension bounds for more), corrected to balance the static wrench
    /// on the pull directions the cables really have (guide pulleys) by the least change
    /// ([`on_the_wrench`]). Returns the motor torques that hold it, `r_i T0_i`, N m.
    pub fn start_pose_at_rest(&mut self, q0: Vector3<f64>) -> Result<Vec<f64>, SimError> {
        let m = self.cable_count();
        let body = self.robot.body().ok_or_else(|| {
            SimError::World(format!(
                "robot {:?} has no rigid-body payload: start it with start_at_rest",
                self.robot.params.name
            ))
        })?;
        let outside = |why: String| {
            SimError::Reference(format!(
                "start pose ({:.4} m, {:.4} m, {:.4} rad) is outside the static equilibrium workspace: {why}",
                q0.x, q0.y, q0.z
            ))
        };
        let t0 = if self.cables.is_some() {
            let t = body.static_tensions(q0).map_err(|e| outside(e.to_string()))?;
            if let Some((i, v)) = t.iter().enumerate().find(|(_, v)| **v < 0.0) {
                return Err(outside(format!(
                    "cable {i} would have to push ({v:.3} N) to hold the body at rest"
                )));
            }
            let w = body.required_wrench(q0, Vector3::zeros(), Vector3::zeros());
            self.set_pose(q0, Vector3::zeros())?;
            let wm = self.cable_structure_matrix();
            on_the_wrench(t.as_slice(), &wm, w)
        } else {
            vec![0.0; m]
        };
        self.set_pose(q0, Vector3::zeros())?;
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

    /// The structure matrix of the world's cables at the body's current pose: column `i` is the
    /// pull direction `e_i` at the attachment (from the guide's tangent point where the cable
    /// wraps one) and its moment arm `r_i x e_i` about the body origin.
    fn cable_structure_matrix(&self) -> DMatrix<f64> {
        let m = self.cable_count();
        let s = &self.state;
        DMatrix::from_fn(3, m, |r, i| {
            let e = s.cables[i].unit;
            let arm = self.attachment_point(i) - s.x_m;
            match r {
                0 => e.x,
                1 => e.y,
                _ => cross(arm, e),
            }
        })
    }

    /// Where cable `i` pulls on the payload now: the attachment `x + R(phi) b_i` of a rigid body,
    /// else the payload point, m.
    #[inline]
    pub(super) fn attachment_point(&self, i: usize) -> Vector2<f64> {
        if let Some(p) = self.chain_attachment(i) {
            return p;
        }
        match (&self.carrier, self.state.body) {
            (Carrier::Body(b), Some(st)) => self.state.x_m + rotation(st.phi_rad) * b.attachment_m[i],
            _ => self.state.x_m,
        }
    }

    /// The cables' resultant force at the centre of mass and their moment about it, applied to
    /// the payload body (module docs).
    pub(super) fn apply_body_cable_wrench(&mut self) {
        let Carrier::Body(b) = &self.carrier else {
            return;
        };
        let phi = self.state.body.map_or(0.0, |s| s.phi_rad);
        let rot = rotation(phi);
        let com = rot * b.com_m;
        let (mut force, mut moment) = (Vector2::zeros(), 0.0);
        if self.cables.is_some() {
            for (c, a) in self.state.cables.iter().zip(&b.attachment_m) {
                let f = c.tension_n * c.unit;
                force += f;
                moment += cross(rot * a - com, f);
            }
        }
        let rb = &mut self.engine.bodies[b.handle];
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(to_rapier(force), false);
        rb.add_torque(moment, false);
    }

    /// The body's origin, its velocity and its orientation from rapier (module docs).
    pub(super) fn read_body(&mut self) -> Option<(Vector2<f64>, Vector2<f64>, BodyState)> {
        let Carrier::Body(b) = &mut self.carrier else {
            return None;
        };
        let rb = &self.engine.bodies[b.handle];
        let (x, v_com, w, wrapped) = (
            to_na(rb.translation()),
            to_na(rb.linvel()),
            rb.angvel(),
            rb.rotation().angle(),
        );
        let phi = b.unwrap(wrapped);
        let com = rotation(phi) * b.com_m;
        let xd = v_com - w * perp(com);
        Some((
            x,
            xd,
            BodyState {
                phi_rad: phi,
                phid_radps: w,
            },
        ))
    }

    /// Every cable evaluated at its attachment `p_i` moving at `pd_i` (module docs).
    pub(super) fn evaluate_body_cables(&mut self) {
        let (Carrier::Body(b), Some(cables), Some(st)) = (&self.carrier, &self.cables, self.state.body)
        else {
            return;
        };
        let s = &mut self.state;
        let rot = rotation(st.phi_rad);
        let rows = s
            .cables
            .iter_mut()
            .zip(s.pulley_angle_rad.iter().zip(&s.pulley_rate_radps));
        for ((c, a), (out, (&beta, &betad))) in cables.iter().zip(&b.attachment_m).zip(rows) {
            let r = rot * a;
            *out = c.evaluate(s.x_m + r, s.xd_mps + st.phid_radps * perp(r), beta, betad);
        }
    }
}

/// The tensions nearest `t` (least change) with `W T = w` for the `3 x m` matrix `wm`:
/// `t + W^T (W W^T)^-1 (w - W t)`; `t` unchanged where `W W^T` is singular or the correction is
/// not finite.
pub(crate) fn on_the_wrench(t: &[f64], wm: &DMatrix<f64>, w: Vector3<f64>) -> Vec<f64> {
    let tv = DVector::from_column_slice(t);
    let r = DVector::from_column_slice(w.as_slice()) - wm * &tv;
    let gram: Matrix3<f64> = Matrix3::from_fn(|i, j| wm.row(i).dot(&wm.row(j)));
    let Some(inv) = gram.try_inverse() else {
        return t.to_vec();
    };
    let y = inv * Vector3::new(r[0], r[1], r[2]);
    let out: Vec<f64> = (0..t.len())
        .map(|i| t[i] + wm[(0, i)] * y.x + wm[(1, i)] * y.y + wm[(2, i)] * y.z)
        .collect();
    if out.iter().all(|v| v.is_finite()) {
        out
    } else {
        t.to_vec()
    }
}

//! The body controller's model along the plan and from the encoders: tensions for a pose
//! wrench, the planned tensions, attachment lengths and pulley angles at one time, and the pose
//! from the motor encoders.

use super::feedforward::DriveModel;
use crate::error::SimError;
use nalgebra::{DMatrix, DVector, Vector3};
use taut_robot::body::{Body, BodyError};
use taut_robot::{Reference, ReferenceSample};

/// Tensions for the wrench `w` at the pose `q`, written to `out`: `W^-1 w` when the cables
/// equal the freedom (three: unique, unfloored), else the exact distribution within the tension
/// bounds floored at `floor`; where no tensions within the bounds give `w` (a reference too fast
/// for the cables), the minimum-norm `T_mid + W^+ (w - W T_mid)` clamped to
/// `[max(t_min, floor), t_max]`. Returns whether that fallback was used. An error where `W` does
/// not span the three degrees of freedom.
pub(crate) fn body_tensions(
    body: &Body,
    q: Vector3<f64>,
    w: Vector3<f64>,
    floor: f64,
    out: &mut [f64],
) -> Result<bool, SimError> {
    let singular = |e: BodyError| SimError::Reference(format!("the controller's body model: {e}"));
    let wm = body.spanning_structure_matrix(q).map_err(singular)?;
    let target = DVector::from_column_slice(w.as_slice());
    if body.cable_count() == 3 {
        let t = wm.lu().solve(&target).ok_or_else(|| {
            singular(BodyError::Singular {
                pose: q,
                sigma_min: 0.0,
            })
        })?;
        out.copy_from_slice(t.as_slice());
        return Ok(false);
    }
    let b = body.robot.limits;
    match body.distribute(q, w, b.min_n(), b.max_n()) {
        Ok(t) => {
            for (o, v) in out.iter_mut().zip(t.iter()) {
                *o = v.max(floor);
            }
            Ok(false)
        }
        Err(_) => {
            let (lo, hi) = (b.min_n().max(floor), b.max_n());
            let mid = 0.5 * (b.min_n() + b.max_n());
            let tm = DVector::from_element(wm.ncols(), mid);
            let gram: DMatrix<f64> = &wm * wm.transpose();
            let t = match gram.try_inverse() {
                Some(inv) => &tm + wm.transpose() * (inv * (target - &wm * &tm)),
                None => tm,
            };
            for (o, v) in out.iter_mut().zip(t.iter()) {
                *o = v.clamp(lo, hi.max(lo));
            }
            Ok(true)
        }
    }
}

/// The model along the plan at one time (one entry per cable).
#[derive(Debug, Clone, Default)]
pub(crate) struct BodyFeedforward {
    pub(crate) time_s: f64,
    pub(crate) sample: ReferenceSample,
    /// The planned tensions `T_d`, N (unfloored for three cables).
    pub(crate) tension_n: Vec<f64>,
    /// Cable lengths to the attachments at the planned pose, m.
    pub(crate) length_m: Vec<f64>,
    /// The planned pulley angles `beta_f`, rad.
    pub(crate) beta_rad: Vec<f64>,
}

impl BodyFeedforward {
    /// The model along `reference` at `time_s`.
    pub(crate) fn compute(
        &mut self,
        body: &Body,
        drives: &[DriveModel],
        reference: &dyn Reference,
        time_s: f64,
    ) -> Result<(), SimError> {
        let m = drives.len();
        self.time_s = time_s;
        self.sample = reference.reference_at(time_s);
        let [q, qd, qdd] = self.sample.pose();
        self.tension_n.resize(m, 0.0);
        self.length_m.resize(m, 0.0);
        self.beta_rad.resize(m, 0.0);
        let w = body.required_wrench(q, qd, qdd);
        body_tensions(body, q, w, 0.0, &mut self.tension_n)?;
        for (i, d) in drives.iter().enumerate() {
            self.length_m[i] = d.length_m(body.attachment_world(q, i));
            self.beta_rad[i] = d.beta_for(self.length_m[i], self.tension_n[i]);
        }
        Ok(())
    }
}

/// Forward kinematics is accepted when the motor encoders' lengths match to this rms, m (the
/// lengths of more than three cables disagree by their quantisation and stretch errors).
pub(crate) const FK_TOLERANCE_M: f64 = 1e-3;

/// The pose from the motor encoders: the cable lengths `l_i = l0_i - r_i beta_i - l_route_i +
/// e_i` (stretch `e_i = T_i l_free_i / (E A)` of the planned tensions, as for a point payload),
/// then the least-squares forward kinematics of the body warm-started at `guess`; `guess` itself
/// where it does not converge.
pub(crate) fn locate_pose(
    body: &Body,
    drives: &[DriveModel],
    pulley_angle_rad: &[f64],
    stretch_tension_n: &[f64],
    guess: Vector3<f64>,
    lengths: &mut Vec<f64>,
) -> Vector3<f64> {
    lengths.clear();
    for (i, d) in drives.iter().enumerate() {
        let c = &d.cable;
        let free = c.rest_length_m - c.radius_m * pulley_angle_rad[i];
        let l = free - c.route_m + stretch_tension_n[i].max(0.0) * free / c.axial_rigidity_n;
        lengths.push(if c.guide.is_some() {
            let p = body.attachment_world(guess, i);
            l - (c.geometry(p).0 - (c.exit_m - p).norm())
        } else {
            l
        });
    }
    body.forward_kinematics(lengths, guess, FK_TOLERANCE_M)
        .map_or(guess, |s| s.pose)
}

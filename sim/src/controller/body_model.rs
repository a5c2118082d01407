//! The body controller's model along the plan and from the encoders: tensions for a pose
//! wrench, the planned tensions, attachment lengths and pulley angles at one time, and the pose
//! from the motor encoders; the parts the chain controller shares (the lengths the motor
//! encoders imply, the fallback tensions, the drives' torques).

use super::feedforward::DriveModel;
use crate::config::ControllerConfig;
use crate::error::SimError;
use crate::observer::Observer;
use nalgebra::{DMatrix, DVector, Vector2, Vector3};
use taut_robot::body::{Body, BodyError};
use taut_robot::{Reference, ReferenceSample};

/// Tensions for the wrench `w` at the pose `q`, written to `out`: `W^-1 w` when the cables
/// equal the freedom (three: unique, unfloored), else the exact distribution within the tension
/// bounds floored at `floor`; where no tensions within the bounds give `w` (a reference too fast
/// for the cables, or the feedback's correction of a plan that rides a bound), the tensions in
/// `[max(t_min, floor), t_max]` whose wrench is nearest to `w` ([`nearest_wrench_tensions`]:
/// continuous across the edge of the feasible wrenches, where the distribution's choice shrinks
/// to the same point). Returns whether that fallback was used. An error where `W` does not span
/// the three degrees of freedom.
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
            nearest_wrench_tensions(&wm, &target, b.min_n().max(floor), b.max_n(), out);
            Ok(true)
        }
    }
}

/// How many times the smallest reflected drive inertia `J_i / r_i^2` the feedback's cable-space
/// mass may reach ([`feedback_mass_bound_kg`]).
pub(crate) const FEEDBACK_MASS_RATIO: f64 = 20.0;

/// The bound on the feedback's cable-space mass, kg: [`FEEDBACK_MASS_RATIO`] times the smallest
/// `J_i / r_i^2` of the drives.
pub(crate) fn feedback_mass_bound_kg(drives: &[DriveModel]) -> f64 {
    FEEDBACK_MASS_RATIO
        * drives
            .iter()
            .map(|d| d.inertia_kgm2 / (d.cable.radius_m * d.cable.radius_m))
            .fold(f64::INFINITY, f64::min)
}

/// The feedback's share of the wrench, `M(q) a_fb` for the pose-space feedback acceleration
/// `a_fb`, bounded in cable space: with `W^+` the pseudo-inverse of the structure matrix (`W^-1`
/// for three cables), `M_c = W^+ M W^+T` is the tension the feedback asks per unit acceleration of
/// the cable lengths `W^T a_fb`; its eigenvalues are clipped at `mass_max_kg` and the wrench is
/// `W min(M_c, mass_max_kg) W^T a_fb`. `None` where no eigenvalue exceeds the bound (the wrench
/// is then `M a_fb`, the law unchanged).
pub(crate) fn bounded_feedback_wrench(
    body: &Body,
    q: Vector3<f64>,
    a_fb: Vector3<f64>,
    mass_max_kg: f64,
) -> Result<Option<Vector3<f64>>, SimError> {
    if !mass_max_kg.is_finite() {
        return Ok(None);
    }
    let singular = |e: BodyError| SimError::Reference(format!("the controller's body model: {e}"));
    let wm = body.spanning_structure_matrix(q).map_err(singular)?;
    let Some(inv) = (&wm * wm.transpose()).try_inverse() else {
        return Ok(None);
    };
    let pinv = wm.transpose() * inv;
    let mass = DMatrix::from_column_slice(3, 3, body.mass_matrix(q.z).as_slice());
    let eig = (&pinv * mass * pinv.transpose()).symmetric_eigen();
    if eig.eigenvalues.iter().all(|&v| v <= mass_max_kg) {
        return Ok(None);
    }
    let clipped = eig.eigenvalues.map(|v| v.min(mass_max_kg));
    let bounded = &eig.eigenvectors * DMatrix::from_diagonal(&clipped) * eig.eigenvectors.transpose();
    let w = &wm * (bounded * (wm.transpose() * DVector::from_column_slice(a_fb.as_slice())));
    Ok(Some(Vector3::new(w[0], w[1], w[2])))
}

/// Weight of the tie-break `|T - T_mid|^2` against the wrench residual in
/// [`nearest_wrench_tensions`] (it makes the minimiser unique).
const TIE_BREAK: f64 = 1e-9;

/// The tensions within `[lo, hi]` whose generalised force through `wm` is nearest to `target`:
/// the minimiser of `|W T - target|^2 + eps |T - T_mid|^2` over the box (`eps` =
/// [`TIE_BREAK`]), written to `out`, by its active sets (every cable free, at `lo` or at `hi`:
/// the best of the `3^m` candidates whose free tensions fall within the bounds). Unlike clamping
/// the minimum-norm tensions it is continuous in `target`, and it gives `target` wherever that is
/// reachable.
pub(crate) fn nearest_wrench_tensions(
    wm: &DMatrix<f64>,
    target: &DVector<f64>,
    lo: f64,
    hi: f64,
    out: &mut [f64],
) {
    let m = wm.ncols();
    let hi = hi.max(lo);
    let mid = 0.5 * (lo + hi);
    let tol = 1e-9 * hi.abs().max(1.0);
    let cost =
        |t: &DVector<f64>| (wm * t - target).norm_squared() + TIE_BREAK * t.add_scalar(-mid).norm_squared();
    let mut best = (f64::INFINITY, DVector::from_element(m, mid));
    let mut t = DVector::zeros(m);
    for code in 0..3usize.pow(m as u32) {
        let (mut c, mut free) = (code, Vec::with_capacity(m));
        for i in 0..m {
            match c % 3 {
                0 => free.push(i),
                1 => t[i] = lo,
                _ => t[i] = hi,
            }
            c /= 3;
        }
        if !free.is_empty() {
            for &i in &free {
                t[i] = 0.0;
            }
            let wf = wm.select_columns(&free);
            let rest = target - wm * &t;
            let lhs = wf.transpose() * &wf + DMatrix::identity(free.len(), free.len()) * TIE_BREAK;
            let rhs = wf.transpose() * rest + DVector::from_element(free.len(), TIE_BREAK * mid);
            let Some(x) = lhs.cholesky().map(|ch| ch.solve(&rhs)) else {
                continue;
            };
            if x.iter().any(|v| !(lo - tol..=hi + tol).contains(v)) {
                continue;
            }
            for (k, &i) in free.iter().enumerate() {
                t[i] = x[k].clamp(lo, hi);
            }
        }
        let f = cost(&t);
        if f < best.0 {
            best = (f, t.clone());
        }
    }
    out.copy_from_slice(best.1.as_slice());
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

super::feedforward::cable_plan!(BodyFeedforward);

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
    encoder_lengths(
        drives,
        pulley_angle_rad,
        stretch_tension_n,
        |i| body.attachment_world(guess, i),
        lengths,
    );
    body.forward_kinematics(lengths, guess, FK_TOLERANCE_M)
        .map_or(guess, |s| s.pose)
}

/// The point-exit cable lengths the motor encoders imply, into `lengths`:
/// `l_i = l0_i - r_i beta_i - l_route_i + e_i` (stretch `e_i = T_i l_free_i / (E A)` of the
/// tensions `stretch_tension_n`), less a guide's wrap excess `rho theta + |P - T| - |A - P|` at
/// the attachment `attachment(i)` of the current estimate.
pub(crate) fn encoder_lengths(
    drives: &[DriveModel],
    pulley_angle_rad: &[f64],
    stretch_tension_n: &[f64],
    attachment: impl Fn(usize) -> Vector2<f64>,
    lengths: &mut Vec<f64>,
) {
    lengths.clear();
    for (i, d) in drives.iter().enumerate() {
        let c = &d.cable;
        let free = c.rest_length_m - c.radius_m * pulley_angle_rad[i];
        let l = free - c.route_m + stretch_tension_n[i].max(0.0) * free / c.axial_rigidity_n;
        lengths.push(if c.guide.is_some() {
            let p = attachment(i);
            l - (c.geometry(p).0 - (c.exit_m - p).norm())
        } else {
            l
        });
    }
}

/// The drives' motor torques of the pose- and joint-space laws (`body.rs`, step 3), into `out`:
/// per drive the pulley-angle target `beta_r` for the commanded tension over the planned length,
/// `u = r (tau_c + tau_d(t_m) - tau_d(t_k)) + J betadd_f + cv betad_f + K_pb (beta_r - beta) +
/// K_db (betad_f - betad^)` (tensions floored at `tension_floor_n` in the lead), plus the
/// nominal friction feed-forward outside its dead band.
#[allow(clippy::too_many_arguments)]
pub(crate) fn drive_torques(
    cfg: &ControllerConfig,
    drives: &[DriveModel],
    planned: (&[f64], &[f64]),
    mid_tension_n: &[f64],
    rates: (&[f64], &[f64]),
    commanded_n: &[f64],
    pulley_angle_rad: &[f64],
    pulleys: &[Observer<1>],
    out: &mut [f64],
) {
    let floor = cfg.tension_floor_n;
    let fc = cfg.friction_compensation_nm;
    let (length_m, tension_n) = planned;
    for (i, d) in drives.iter().enumerate() {
        let tension_c = commanded_n[i];
        let r = d.cable.radius_m;
        let beta_r = d.beta_for(length_m[i], tension_c);
        let lead = mid_tension_n[i].max(floor) - tension_n[i].max(floor);
        let (betad_f, betadd_f) = (rates.0[i], rates.1[i]);
        let mut u = r * (tension_c + lead)
            + d.inertia_kgm2 * betadd_f
            + d.damping_nms * betad_f
            + cfg.pulley_kp_nm_per_rad * (beta_r - pulley_angle_rad[i])
            + cfg.pulley_kd_nms_per_rad * (betad_f - pulleys[i].rate[0]);
        if fc > 0.0 && betad_f.abs() > cfg.friction_deadband_radps {
            u += fc.copysign(betad_f);
        }
        out[i] = u;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use taut_robot::Robot;

    /// The commanded tensions on either side of the edge of the feasible wrenches (a feedback
    /// wrench just outside what the bounds allow, as when the plan rides a bound) differ by as
    /// little as the wrenches: the fallback continues the exact distribution. The clamped
    /// minimum-norm tensions jumped by up to 15.2 N there.
    #[test]
    fn the_fallback_continues_the_distribution_at_the_edge() {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots/kntu_planar_4cable_vertical.toml");
        let robot = Robot::load(&path).unwrap();
        let body = robot.body().unwrap();
        let (lo, hi) = (robot.params.limits.min_n(), robot.params.limits.max_n());
        let q = Vector3::new(0.05, -0.05, 0.1);
        let w0 = body.required_wrench(q, Vector3::zeros(), Vector3::zeros());
        let mut worst: f64 = 0.0;
        for d in [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.3, -1.0, 0.05),
            Vector3::new(0.0, 0.0, 1.0),
        ] {
            // bisect the largest scale of `d` the bounds still give
            let fits = |s: f64| body.distribute(q, w0 + d * s, lo, hi).is_ok();
            let (mut a, mut b) = (0.0, 1.0);
            while fits(b) {
                b *= 2.0;
            }
            for _ in 0..60 {
                let c = 0.5 * (a + b);
                if fits(c) {
                    a = c;
                } else {
                    b = c;
                }
            }
            let (mut inside, mut outside) = (vec![0.0; 4], vec![0.0; 4]);
            assert!(!body_tensions(&body, q, w0 + d * a, 0.0, &mut inside).unwrap());
            assert!(body_tensions(&body, q, w0 + d * (b + 1e-6 * b), 0.0, &mut outside).unwrap());
            let jump = inside
                .iter()
                .zip(&outside)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            println!(
                "direction {d:?}: edge at {a:.4}, tensions {inside:.3?} -> {outside:.3?}, jump {jump:.3e} N"
            );
            worst = worst.max(jump);
        }
        assert!(worst < 1e-2, "the fallback jumps {worst:.3} N at the edge");
    }
}

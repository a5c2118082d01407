//! A pose path's plan (a rigid body's, a chain's) is what the simulator's controller tracks:
//! [`taut_robot::Reference`] for [`PosePlan`], the planned payload pose `q(s(t))` with
//! `qd = q' sd` and `qdd = q' sdd + q'' sd^2` (for a chain the controller maps them to joint space
//! with its model's inverse kinematics).

use crate::pose_plan::PosePlan;
use nalgebra::Vector2;
use taut_robot::{Reference, ReferenceSample};

impl<L> PosePlan<L> {
    /// The payload pose, its rate and its acceleration at `time_s` (at rest at the start before
    /// 0 and at the end after the duration, like the profile).
    pub fn sample_pose(&self, time_s: f64) -> ReferenceSample {
        let e = self.profile.eval_piece(time_s);
        let p = self.path.at_piece(e.piece, e.local_l, e.l);
        let qd = p.dq * e.ld;
        let qdd = p.dq * e.ldd + p.ddq * (e.ld * e.ld);
        ReferenceSample {
            x_m: p.q.xy(),
            xd_mps: qd.xy(),
            xdd_mps2: qdd.xy(),
            phi_rad: p.q.z,
            phid_radps: qd.z,
            phidd_radps2: qdd.z,
        }
    }
}

impl<L> Reference for PosePlan<L> {
    fn duration_s(&self) -> f64 {
        self.duration_s
    }
    fn start_m(&self) -> Vector2<f64> {
        self.sample_pose(0.0).x_m
    }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        self.sample_pose(time_s)
    }
}

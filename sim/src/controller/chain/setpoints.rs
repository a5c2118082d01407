//! The actuator-space setpoints of a passive chain's reference: the point payload's export
//! ([`crate::controller::ActuatorSetpoints`]) computed with the chain controller's own model (the
//! joint path by inverse kinematics, the tensions of the equations of motion, the cable lengths to
//! the attachments, the drives), so that the export is what the simulated chain controller feeds
//! forward when it tracks without error.

use super::ChainController;
use crate::controller::setpoints::assemble;
use crate::controller::ActuatorSetpoints;
use crate::error::SimError;
use taut_robot::Reference;

impl ChainController {
    /// The setpoints of `reference` at `rate_hz` (each held for `T = 1 / rate_hz`), from 0 to
    /// the reference's end inclusive, as [`crate::controller::Controller::actuator_setpoints`]
    /// gives a point payload's, with the chain's tensions `W(q_d) T = Q(q_d, qd_d, qdd_d)` and the
    /// cable lengths to its attachments. The controller's state is not touched beyond its
    /// feed-forward scratch.
    pub fn actuator_setpoints(
        &mut self,
        reference: &dyn Reference,
        rate_hz: f64,
    ) -> Result<ActuatorSetpoints, SimError> {
        let (chain, model, drives) = (&self.chain, &self.model, &self.drives);
        let out = assemble(
            drives,
            &self.cfg,
            reference.duration_s(),
            rate_hz,
            &mut self.ff,
            |f, t| f.compute(chain, model, drives, reference, t),
        );
        // the scratch now holds other times: the next control tick recomputes its feed-forward
        self.next_valid = false;
        out
    }
}

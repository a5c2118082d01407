//! The actuator-space setpoints of a rigid body's reference: the point payload's export
//! ([`crate::controller::ActuatorSetpoints`]) computed with the body controller's own model (its
//! tension distribution, cable lengths to the attachments, drives), so that the export is what
//! the simulated body controller feeds forward when it tracks without error.

use super::BodyController;
use crate::controller::setpoints::assemble;
use crate::controller::ActuatorSetpoints;
use crate::error::SimError;
use taut_robot::Reference;

impl BodyController {
    /// The setpoints of `reference` at `rate_hz` (each held for `T = 1 / rate_hz`), from 0 to
    /// the reference's end inclusive, as [`crate::controller::Controller::actuator_setpoints`]
    /// gives a point payload's, with the body's tensions and the cable lengths to its attachments.
    /// The controller's state is not touched beyond its feed-forward scratch.
    pub fn actuator_setpoints(
        &mut self,
        reference: &dyn Reference,
        rate_hz: f64,
    ) -> Result<ActuatorSetpoints, SimError> {
        let body = self.model.body().expect("checked in new");
        let drives = &self.drives;
        let out = assemble(
            drives,
            &self.cfg,
            reference.duration_s(),
            rate_hz,
            &mut self.ff,
            |f, t| f.compute(&body, drives, reference, t),
        );
        // the scratch now holds other times: the next control tick recomputes its feed-forward
        self.next_valid = false;
        out
    }
}

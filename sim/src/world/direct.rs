//! Stepping the multibodies without `PhysicsPipeline::step`.
//!
//! The world has no collider, no impulse joint, no soft body and no multibody limit or motor, so
//! of rapier's pipeline only the multibodies' own dynamics changes the state. rapier2d-f64 0.36.1
//! (vendored, `vendor/rapier2d-f64/VENDORED.md`) advances a multibody, per step of `dt` in `n`
//! substeps of `h = dt / n`, as follows (`pipeline/physics_pipeline/`, the staged solver's
//! `init_solver_buffers_and_multibodies`, `run_worker` and `integrate_multibody_positions`):
//!
//! 1. every active (dynamic) body: `force = user_force + m g`, `torque = user_torque`
//!    (`RigidBodyForces::compute_effective_force_and_torque`);
//! 2. `update_velocities`, `update_mass_matrix(h)`, `update_acceleration(h)` (the forward dynamics
//!    `(M + h C) a = f - C v`, linearly implicit in the Coriolis term), `incr = h a`;
//! 3. per substep: `v += incr`; `integrate(h)` (`q += h v`); `forward_kinematics`; the link poses
//!    and world mass properties written to the bodies; except after the last substep, step 2
//!    again without the forces;
//! 4. each body's pose set to the integrated one, its world mass properties updated.
//!
//! Before all this the pipeline re-runs the forward kinematics from the joint coordinates and
//! writes the poses to the bodies again; nothing moves between two steps (the world sets joint
//! states through `forward_kinematics` + `update_rigid_bodies`), so that recomputes the same
//! values and is skipped. [`Engine::step_direct`] makes the calls of 1-4 in the same order with
//! the same arithmetic, so both paths give bit-identical states (tests/stepper.rs).

use super::build::Engine;

pub use crate::config::Stepper;

impl Engine {
    /// Can the direct step replace the pipeline? Only for a world without colliders and impulse
    /// joints (nothing to detect or solve but the multibodies).
    pub(crate) fn can_step_direct(&self) -> bool {
        self.colliders.is_empty() && self.impulse_joints.is_empty()
    }

    /// One step of every multibody in [`Engine::multibodies`], exactly as `PhysicsPipeline::step`
    /// performs it (module docs, steps 1-4).
    pub(crate) fn step_direct(&mut self) {
        let n = self.params.num_solver_iterations;
        let mut sub = self.params;
        // the pipeline's substep length: `params.dt /= num_solver_iterations as Real`
        sub.dt /= n as f64;
        let h = sub.dt;
        let bodies = &mut self.bodies;
        for &index in &self.multibodies {
            let Some(mb) = self.multibody_joints.get_multibody_mut_internal(index) else {
                continue;
            };
            // 1. effective forces of the dynamic links (the fixed root keeps none)
            for link in mb.links() {
                if let Some(rb) = bodies.get_mut_internal(link.rigid_body_handle()) {
                    if rb.is_dynamic() {
                        let mass = rb.mass_properties().effective_mass();
                        rb.forces.compute_effective_force_and_torque(self.gravity, mass);
                    }
                }
            }
            // 2.
            mb.update_velocities(bodies);
            mb.update_mass_matrix(h, bodies);
            mb.update_acceleration(h, bodies);
            for substep in 0..n {
                // 3. `incr = h a` (nalgebra's `axpy(h, a, 0)`: `h a 1`), then `v += incr`
                let ndofs = mb.ndofs();
                let mut incr = [0.0; MAX_DOFS];
                for (i, a) in mb.generalized_acceleration().iter().enumerate().take(MAX_DOFS) {
                    incr[i] = h * *a;
                }
                let mut v = mb.generalized_velocity_mut();
                for i in 0..ndofs.min(MAX_DOFS) {
                    v[i] += incr[i];
                }
                mb.integrate(h);
                mb.forward_kinematics(bodies, false);
                // 3 and 4: poses, next poses and world mass properties (the pipeline writes the
                // next poses and mass properties here, the poses at the end of the step: the
                // same values)
                mb.update_rigid_bodies_internal(bodies, true, false, false);
                if substep + 1 < n {
                    mb.update_velocities(bodies);
                    mb.update_mass_matrix(h, bodies);
                    mb.update_acceleration(h, bodies);
                }
            }
        }
    }
}

/// Most degrees of freedom of one of the world's multibodies (the arm 3, with both pulleys 5).
const MAX_DOFS: usize = 8;

//! Stepping the bodies without `PhysicsPipeline::step`.
//!
//! The world has no collider, no impulse joint, no soft body and no multibody limit or motor, so
//! of rapier's pipeline only the bodies' own dynamics changes the state: the multibodies' (the
//! arm, the jointed pulleys) and the free payload body's. rapier2d-f64 0.36.1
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
//! values and is skipped.
//!
//! A free dynamic body (the payload of a robot without an arm) is advanced by the staged solver's
//! own stages (`dynamics/solver/staged_island_solver/worker.rs`, `solver_body.rs`,
//! `pipeline/physics_pipeline/substep.rs`), per step:
//!
//! 5. `force = user_force + m g`; the solver body at the centre of mass,
//!    `pose = position.prepend_translation(local_com)`, with the increments
//!    `dv = force inv_mass h`, `dw = inv_inertia torque h`;
//! 6. per substep: `v += dv`, `w += dw`; `v` capped at `max_linear_velocity` and `w` at
//!    `(pi / 4) / dt` (unless the body may rotate fast); `integrate_linearized(h)`: the rotation
//!    `z <- normalize(z (1 + i w h))` of the unit complex `z`, then `t += v h`;
//! 7. the velocities damped, `v / (1 + dt c_lin)`, `w / (1 + dt c_ang)`, and the pose set to
//!    `pose.prepend_translation(-local_com)` with its world mass properties.
//!
//! [`Engine::step_direct`] makes the calls of 1-4 and the arithmetic of 5-7 in the same order, so
//! both paths give bit-identical states (tests/stepper.rs).

use super::engine::Engine;
use rapier2d_f64::prelude::{Pose, Rotation};

pub use crate::config::Stepper;

/// Dofs of a multibody whose velocity increment lives on the stack (the arm 3, with two shared
/// pulleys 5; more use the engine's scratch vector).
const SMALL_DOFS: usize = 8;

/// The staged solver's cap on the rotation per step, rad (`MAX_ROTATION` of rapier's
/// `staged_island_solver/worker.rs`).
const MAX_ROTATION: f64 = std::f64::consts::FRAC_PI_4;

impl Engine {
    /// Can the direct step replace the pipeline? Only for a world without colliders and impulse
    /// joints (nothing to detect or solve but the multibodies).
    pub(crate) fn can_step_direct(&self) -> bool {
        self.colliders.is_empty() && self.impulse_joints.is_empty()
    }

    /// One step of every multibody in [`Engine::multibodies`] and every body of
    /// [`Engine::free_bodies`], exactly as `PhysicsPipeline::step` performs it (module docs, steps
    /// 1-7).
    pub(crate) fn step_direct(&mut self) {
        self.step_multibodies();
        self.step_free_bodies();
    }

    /// Steps 1-4 of the module docs.
    fn step_multibodies(&mut self) {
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
                let mut small = [0.0; SMALL_DOFS];
                let incr = if ndofs <= SMALL_DOFS {
                    &mut small[..ndofs]
                } else {
                    &mut self.increment[..ndofs]
                };
                for (i, a) in mb.generalized_acceleration().iter().enumerate() {
                    incr[i] = h * *a;
                }
                let mut v = mb.generalized_velocity_mut();
                for i in 0..ndofs {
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

impl Engine {
    /// Steps 5-7 of the module docs for every free body.
    fn step_free_bodies(&mut self) {
        if self.free_bodies.is_empty() {
            return;
        }
        let n = self.params.num_solver_iterations;
        let dt = self.params.dt;
        // the substep length of the solver's group, `base_dt / num_substeps`
        let h = dt / n as f64;
        let max_lin = self.params.max_linear_velocity();
        let max_ang = MAX_ROTATION * self.params.inv_dt();
        for &handle in &self.free_bodies {
            let Some(rb) = self.bodies.get_mut_internal(handle) else {
                continue;
            };
            // 5.
            let mass = rb.mass_properties().effective_mass();
            rb.forces.compute_effective_force_and_torque(self.gravity, mass);
            let mp = rb.mass_properties();
            let incr_ang = mp.effective_world_inv_inertia * rb.forces.torque * h;
            let incr_lin = rb.forces.force * mp.effective_inv_mass * h;
            let local_com = mp.local_mprops.local_com;
            let pose = rb.position().prepend_translation(local_com);
            let (mut t, mut z) = (pose.translation, pose.rotation);
            let (mut v, mut w) = (rb.linvel(), rb.angvel());
            let fast = rb.is_fast_rotation_allowed();
            // 6.
            for _ in 0..n {
                v += incr_lin;
                w += incr_ang;
                if max_lin != f64::MAX {
                    let len = v.length();
                    if len > max_lin {
                        v *= max_lin / len;
                    }
                }
                if !fast && w.abs() > max_ang {
                    w = w.signum() * max_ang;
                }
                let dang = w * h;
                z = Rotation::from_cos_sin_unchecked(z.re - dang * z.im, z.im + dang * z.re);
                z.normalize_mut();
                t += v * h;
            }
            // 7.
            let v = v * (1.0 / (1.0 + dt * rb.linear_damping()));
            let w = w * (1.0 / (1.0 + dt * rb.angular_damping()));
            rb.set_position(Pose::from_parts(t, z).prepend_translation(-local_com), false);
            rb.set_linvel(v, false);
            rb.set_angvel(w, false);
        }
    }
}

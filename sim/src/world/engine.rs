//! The rapier side of the world: the sets that `PhysicsPipeline::step` needs (most stay empty),
//! how one step advances them, where a body's joint lives among the multibodies' degrees of
//! freedom, and the pieces every carrier is built of (a dynamic body that never sleeps with its
//! mass properties, a revolute joint at an anchor of its parent).

use super::{Dof, Stepper};
use crate::config::SimConfig;
use crate::convert::to_rapier;
use crate::error::SimError;
use nalgebra::Vector2;
use rapier2d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager,
    MassProperties, MultibodyIndex, MultibodyJointSet, NarrowPhase, PhysicsPipeline, RevoluteJointBuilder,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet, Vector,
};

/// The rapier sets (all required by `PhysicsPipeline::step`, most stay empty).
pub(crate) struct Engine {
    pub(crate) pipeline: PhysicsPipeline,
    pub(crate) params: IntegrationParameters,
    pub(crate) gravity: Vector,
    pub(crate) islands: IslandManager,
    pub(crate) broad_phase: BroadPhaseBvh,
    pub(crate) narrow_phase: NarrowPhase,
    pub(crate) bodies: RigidBodySet,
    pub(crate) colliders: ColliderSet,
    pub(crate) impulse_joints: ImpulseJointSet,
    pub(crate) multibody_joints: MultibodyJointSet,
    pub(crate) soft_bodies: SoftBodySet,
    pub(crate) ccd: CCDSolver,
    /// The world's multibodies (the arm's, and the pulleys' own in the Separate layout).
    pub(crate) multibodies: Vec<MultibodyIndex>,
    /// The dynamic bodies on no joint (the free payload).
    pub(crate) free_bodies: Vec<RigidBodyHandle>,
    /// Scratch of the direct multibody step, one entry per dof of the largest multibody.
    pub(crate) increment: Vec<f64>,
    /// How [`Engine::step`] advances them.
    pub(crate) stepper: Stepper,
}

impl Engine {
    /// An empty world of `[sim]`'s step and substeps under gravity `g`: nothing can collide (no
    /// colliders) and no constraint needs stabilising, so CCD and the (empty) stabilization and
    /// PGS passes are off; rapier's full pipeline until a stepper is chosen.
    pub(crate) fn new(sim: &SimConfig, gravity_mps2: Vector2<f64>) -> Engine {
        let params = IntegrationParameters {
            dt: sim.dt_s,
            // the number of substeps per step
            num_solver_iterations: sim.substeps,
            max_ccd_substeps: 0,
            num_internal_stabilization_iterations: 0,
            num_internal_pgs_iterations: 0,
            ..IntegrationParameters::default()
        };
        let mut pipeline = PhysicsPipeline::new();
        pipeline.counters.disable();
        Engine {
            pipeline,
            params,
            gravity: to_rapier(gravity_mps2),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            multibodies: Vec::new(),
            free_bodies: Vec::new(),
            increment: Vec::new(),
            stepper: Stepper::Pipeline,
        }
    }

    /// One step: [`Engine::step_direct`] or rapier's full pipeline, as [`Engine::stepper`] says.
    #[inline]
    pub(crate) fn step(&mut self) {
        match self.stepper {
            Stepper::Direct => self.step_direct(),
            Stepper::Pipeline => self.step_pipeline(),
        }
    }

    /// One `PhysicsPipeline::step`.
    pub(crate) fn step_pipeline(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }

    pub(crate) fn dof(&self, h: RigidBodyHandle) -> Result<Dof, SimError> {
        let id = *self
            .multibody_joints
            .rigid_body_link(h)
            .ok_or_else(|| world_err("link"))?;
        let mb = self
            .multibody_joints
            .get_multibody(id.multibody)
            .ok_or_else(|| world_err("multibody"))?;
        let link = mb.link(id.id).ok_or_else(|| world_err("link id"))?;
        Ok(Dof {
            mb: id.multibody,
            link: id.id,
            index: link.assembly_id(),
        })
    }
}

/// A dynamic body with the mass `mass`, its centre of mass at `com` (body frame) and the inertia
/// `inertia` about it; it never sleeps.
pub(super) fn dynamic_body(com: Vector, mass: f64, inertia: f64) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .additional_mass_properties(MassProperties::new(com, mass, inertia))
        .can_sleep(false)
}

/// A revolute joint at `anchor1` of the parent, at the child's origin.
pub(super) fn revolute(anchor1: Vector) -> RevoluteJointBuilder {
    RevoluteJointBuilder::new()
        .local_anchor1(anchor1)
        .local_anchor2(Vector::ZERO)
}

/// An error of the world's construction or state: `what` went missing.
pub(super) fn world_err(what: &str) -> SimError {
    SimError::World(what.to_string())
}

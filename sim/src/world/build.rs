//! Building the world: the rapier sets, bodies with the arm's mass properties, the multibody
//! joints of the arm and the pulleys, their degrees of freedom.

use super::{Dof, Drive, Rotor, Stepper, World};
use crate::cable::{Cable, CableReading};
use crate::config::{PayloadJoint, PulleyLayout, RunConfig, SimConfig};
use crate::convert::to_rapier;
use crate::error::SimError;
use crate::friction::{DriveFriction, FrictionState};
use rapier2d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager,
    MassProperties, MultibodyIndex, MultibodyJointSet, NarrowPhase, PhysicsPipeline, RevoluteJointBuilder,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet, Vector,
};
use taut_robot::Robot;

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
    /// How [`Engine::step`] advances them.
    pub(crate) stepper: Stepper,
}

impl Engine {
    /// An empty world of `[sim]`'s step and substeps under gravity `g` (along -Y): nothing can
    /// collide (no colliders) and no constraint needs stabilising, so CCD and the (empty)
    /// stabilization and PGS passes are off; rapier's full pipeline until a stepper is chosen.
    pub(crate) fn new(sim: &SimConfig, gravity_mps2: f64) -> Engine {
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
            gravity: Vector::new(0.0, -gravity_mps2),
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
}

/// `MassProperties` of link 1 with the elbow point mass folded in: `(com along the link, mass, inertia about com)`.
pub fn link1_mass_properties(robot: &Robot) -> (f64, f64, f64) {
    let a = &robot.params.arm;
    let m = a.link1_mass_kg + a.elbow_encoder_mass_kg;
    let c = (a.link1_mass_kg * a.link1_cog_m + a.elbow_encoder_mass_kg * a.link1_length_m) / m;
    let i_o = a.link1_inertia_o_kgm2 + a.elbow_encoder_mass_kg * a.link1_length_m.powi(2);
    (c, m, i_o - m * c * c)
}

/// `MassProperties` of link 2 with the payload folded in as a point mass `M` at P
/// ([`PayloadJoint::Folded`]: the disk spins freely about P, its own inertia never enters the arm's equations):
/// `(com along the link, mass, inertia about com)`, `c = (m2 zG2 + M z2) / (m2 + M)`,
/// `I = I2_G2 + m2 (zG2 - c)^2 + M (z2 - c)^2` (parallel-axis theorem).
pub fn link2_mass_properties(robot: &Robot) -> (f64, f64, f64) {
    let a = &robot.params.arm;
    let mp = robot.params.payload.mass_kg;
    let m = a.link2_mass_kg + mp;
    let c = (a.link2_mass_kg * a.link2_cog_m + mp * a.link2_length_m) / m;
    let i = a.link2_inertia_g_kgm2
        + a.link2_mass_kg * (a.link2_cog_m - c).powi(2)
        + mp * (a.link2_length_m - c).powi(2);
    (c, m, i)
}

/// Nominal translational mass of a pulley body, kg (it sits on a fixed axis: irrelevant to the dynamics).
const PULLEY_BODY_MASS_KG: f64 = 1.0;

fn dynamic_body(com: Vector, mass: f64, inertia: f64) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .additional_mass_properties(MassProperties::new(com, mass, inertia))
        .can_sleep(false)
}

fn revolute(anchor1: Vector) -> RevoluteJointBuilder {
    RevoluteJointBuilder::new()
        .local_anchor1(anchor1)
        .local_anchor2(Vector::ZERO)
}

fn world_err(what: &str) -> SimError {
    SimError::World(what.to_string())
}

impl World {
    /// Build the world for `robot` (the *true* robot) with the physics settings of `cfg.sim()`; without
    /// cables (`with_cables = false`) the arm is passive and the pulleys free. The arm starts at
    /// `phi1 = phi2r = 0` at rest; the cables (if any) are just taut with zero tension there.
    pub fn new(robot: &Robot, cfg: &RunConfig, with_cables: bool) -> Result<World, SimError> {
        let sim = cfg.sim();
        let p = &robot.params;
        let a = &p.arm;
        let base = robot.base_joint();
        let mut engine = Engine::new(sim, p.gravity_mps2);
        let e = &mut engine;
        let ground = e
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(to_rapier(base)));
        let (c1, m1, i1) = link1_mass_properties(robot);
        let link1 = e
            .bodies
            .insert(dynamic_body(Vector::new(c1, 0.0), m1, i1).translation(to_rapier(base)));
        let folded = sim.payload_joint == PayloadJoint::Folded;
        let (c2, m2, i2) = if folded {
            link2_mass_properties(robot)
        } else {
            (a.link2_cog_m, a.link2_mass_kg, a.link2_inertia_g_kgm2)
        };
        let link2 = e.bodies.insert(dynamic_body(Vector::new(c2, 0.0), m2, i2));
        let m = p.payload.mass_kg;
        let disk_inertia = 0.5 * m * p.payload.disk_radius_m.powi(2);
        let disk = (!folded).then(|| e.bodies.insert(dynamic_body(Vector::ZERO, m, disk_inertia)));
        let mbs = &mut e.multibody_joints;
        mbs.insert(ground, link1, revolute(Vector::ZERO), true)
            .ok_or_else(|| world_err("joint O"))?;
        mbs.insert(link1, link2, revolute(Vector::new(a.link1_length_m, 0.0)), true)
            .ok_or_else(|| world_err("joint E"))?;
        if let Some(disk) = disk {
            mbs.insert(link2, disk, revolute(Vector::new(a.link2_length_m, 0.0)), true)
                .ok_or_else(|| world_err("joint P"))?;
        }
        let mut pulleys = [link1; 2];
        for (i, c) in p.cables.iter().enumerate() {
            let at = Vector::new(c.exit_point_m[0], c.exit_point_m[1]);
            let body = dynamic_body(Vector::ZERO, PULLEY_BODY_MASS_KG, c.pulley_inertia_kgm2).translation(at);
            pulleys[i] = match sim.pulley_layout {
                // a rotor integrated by the world, no rapier body (the handle is a placeholder)
                PulleyLayout::Locked => link1,
                PulleyLayout::Shared | PulleyLayout::Separate => {
                    let pulley = e.bodies.insert(body);
                    let (parent, anchor1) = if sim.pulley_layout == PulleyLayout::Shared {
                        (ground, at - to_rapier(base))
                    } else {
                        (
                            e.bodies.insert(RigidBodyBuilder::fixed().translation(at)),
                            Vector::ZERO,
                        )
                    };
                    e.multibody_joints
                        .insert(parent, pulley, revolute(anchor1), true)
                        .ok_or_else(|| world_err("pulley joint"))?;
                    pulley
                }
            };
        }
        // A zero-dt step applies the user changes (mass properties) and resolves the fixed
        // multibody roots without simulating anything; then the dof indices are final.
        let dt = e.params.dt;
        e.params.dt = 0.0;
        e.step_pipeline();
        e.params.dt = dt;
        let mut indices = Vec::new();
        for h in [link1, pulleys[0], pulleys[1]] {
            if let Some(id) = e.multibody_joints.rigid_body_link(h) {
                if !indices.contains(&id.multibody) {
                    indices.push(id.multibody);
                }
            }
        }
        for &mb_index in &indices {
            let mb = e
                .multibody_joints
                .get_multibody_mut(mb_index)
                .ok_or_else(|| world_err("multibody"))?;
            mb.forward_kinematics(&e.bodies, true);
            mb.damping_mut().fill(0.0); // the default is 0.1 N m s/rad per dof
        }
        e.multibodies = indices;
        // the direct step where nothing can collide (`sim.stepper` may ask for the pipeline)
        e.stepper = if e.can_step_direct() {
            sim.stepper
        } else {
            Stepper::Pipeline
        };
        let dof = |e: &Engine, h: RigidBodyHandle| -> Result<Dof, SimError> {
            let id = *e
                .multibody_joints
                .rigid_body_link(h)
                .ok_or_else(|| world_err("link"))?;
            let mb = e
                .multibody_joints
                .get_multibody(id.multibody)
                .ok_or_else(|| world_err("multibody"))?;
            let link = mb.link(id.id).ok_or_else(|| world_err("link id"))?;
            Ok(Dof {
                mb: id.multibody,
                link: id.id,
                index: link.assembly_id(),
            })
        };
        let arm_dofs = [dof(e, link1)?, dof(e, link2)?];
        let disk = disk.map(|h| dof(e, h).map(|d| (h, d))).transpose()?;
        let pulley_dofs = match sim.pulley_layout {
            PulleyLayout::Locked => [None, None],
            _ => [Some(dof(e, pulleys[0])?), Some(dof(e, pulleys[1])?)],
        };
        let mut drives = [Drive::default(); 2];
        for (d, c) in drives.iter_mut().zip(&p.cables) {
            *d = Drive {
                damping_nms: c.pulley_damping_nms,
                torque_max_nm: c.motor_torque_max_nm,
                inertia_kgm2: c.pulley_inertia_kgm2,
                // stiction 0: breakaway at the Coulomb level
                friction: (c.drive_coulomb_friction_nm > 0.0 || c.drive_stiction_nm > 0.0)
                    .then(|| {
                        let fs = c.drive_stiction_nm.max(c.drive_coulomb_friction_nm);
                        DriveFriction::new(c.drive_coulomb_friction_nm, fs, c.pulley_damping_nms)
                    })
                    .transpose()?,
                guide_efficiency: c.guide_pulley_efficiency,
            };
        }
        let cables = with_cables.then(|| {
            [0, 1].map(|i| {
                Cable::from_params(&p.cables[i], sim.stiffness_scale, sim.cable_damping_scale, 0.0)
                    .with_guide(&p.cables[i])
            })
        });
        let mut world = World {
            engine,
            robot: robot.clone(),
            base,
            z1: a.link1_length_m,
            z2: a.link2_length_m,
            c2,
            link1,
            link2,
            disk,
            disk_inertia_kgm2: disk_inertia,
            disk_spin_radps: 0.0,
            pulleys,
            rotors: [0, 1].map(|i| Rotor::new(p.cables[i].pulley_inertia_kgm2)),
            arm_dofs,
            pulley_dofs,
            pulley_unwrap: [(0.0, 0.0); 2],
            cables,
            drives,
            time_s: 0.0,
            steps: 0,
            last_cables: [CableReading::default(); 2],
            last_torque_nm: [0.0; 2],
            friction_state: [FrictionState::Stick; 2],
            last_friction_nm: [0.0; 2],
        };
        let x = world.state().x_m;
        world.set_rest_lengths_for_tensions(x, [0.0; 2]);
        Ok(world)
    }
}

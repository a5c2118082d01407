//! Building the world: the payload (the arm's bodies with their mass properties
//! and multibody joints, or one free body), the pulleys, their degrees of freedom.

use super::body::BodyPayload;
use super::chain::insert_chain;
use super::engine::{dynamic_body, revolute, world_err, Engine};
use super::rotor::{Pulley, Rotor};
use super::{ArmBodies, Carrier, Drive, Stepper, TrueState, World};
use crate::cable::{Cable, CableReading};
use crate::config::{PayloadJoint, PulleyLayout, RunConfig};
use crate::convert::to_rapier;
use crate::error::SimError;
use crate::friction::{DriveFriction, FrictionState};
use nalgebra::Vector2;
use rapier2d_f64::prelude::{RigidBodyBuilder, RigidBodyHandle, Vector};
use taut_robot::params::ArmParams;
use taut_robot::Robot;

/// `MassProperties` of link 1 with the elbow point mass folded in: `(com along the link, mass, inertia about com)`.
pub fn link1_mass_properties(a: &ArmParams) -> (f64, f64, f64) {
    let m = a.link1_mass_kg + a.elbow_encoder_mass_kg;
    let c = (a.link1_mass_kg * a.link1_cog_m + a.elbow_encoder_mass_kg * a.link1_length_m) / m;
    let i_o = a.link1_inertia_o_kgm2 + a.elbow_encoder_mass_kg * a.link1_length_m.powi(2);
    (c, m, i_o - m * c * c)
}

/// `MassProperties` of link 2 with a payload of `payload_kg` folded in as a point mass at P
/// ([`PayloadJoint::Folded`]: the disk spins freely about P, its own inertia never enters the arm's
/// equations): `(com along the link, mass, inertia about com)`, `c = (m2 zG2 + M z2) / (m2 + M)`,
/// `I = I2_G2 + m2 (zG2 - c)^2 + M (z2 - c)^2` (parallel-axis theorem).
pub fn link2_mass_properties(a: &ArmParams, payload_kg: f64) -> (f64, f64, f64) {
    let mp = payload_kg;
    let m = a.link2_mass_kg + mp;
    let c = (a.link2_mass_kg * a.link2_cog_m + mp * a.link2_length_m) / m;
    let i = a.link2_inertia_g_kgm2
        + a.link2_mass_kg * (a.link2_cog_m - c).powi(2)
        + mp * (a.link2_length_m - c).powi(2);
    (c, m, i)
}

/// Nominal translational mass of a pulley body, kg (it sits on a fixed axis: irrelevant to the dynamics).
const PULLEY_BODY_MASS_KG: f64 = 1.0;

/// The arm's bodies before their dofs are known: (link 1, link 2, disk, link 2's com, disk inertia).
type ArmHandles = (
    RigidBodyHandle,
    RigidBodyHandle,
    Option<RigidBodyHandle>,
    f64,
    f64,
);

/// The arm's bodies and joints on the fixed `ground` at O.
fn insert_arm(
    e: &mut Engine,
    robot: &Robot,
    a: &ArmParams,
    ground: RigidBodyHandle,
    folded: bool,
) -> Result<ArmHandles, SimError> {
    let p = &robot.params;
    let base = to_rapier(Vector2::from(a.base_joint_m));
    let (c1, m1, i1) = link1_mass_properties(a);
    let link1 = e
        .bodies
        .insert(dynamic_body(Vector::new(c1, 0.0), m1, i1).translation(base));
    let (c2, m2, i2) = if folded {
        link2_mass_properties(a, p.payload.mass_kg)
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
    Ok((link1, link2, disk, c2, disk_inertia))
}

impl World {
    /// Build the world for `robot` (the *true* robot) with the physics settings of `cfg.sim()`;
    /// without cables (`with_cables = false`) the payload is passive (the arm a double pendulum,
    /// a free payload falls) and the pulleys free. The arm starts at `phi1 = phi2r = 0`, a free
    /// payload at the origin, at rest; the cables (if any) are just taut with zero tension there.
    /// The keys of `cfg` must mean something for the robot ([`crate::config::check_for_robot`]).
    pub fn new(robot: &Robot, cfg: &RunConfig, with_cables: bool) -> Result<World, SimError> {
        crate::config::check_for_robot(cfg, robot)?;
        let sim = cfg.sim();
        let p = &robot.params;
        let mut engine = Engine::new(sim, robot.gravity());
        let e = &mut engine;
        // the ground: the arm's or the chain's base joint O (the origin without either)
        let origin = match (&p.arm, &p.chain) {
            (Some(a), _) => Vector2::from(a.base_joint_m),
            (None, Some(c)) => Vector2::from(c.base_joint_m),
            (None, None) => Vector2::zeros(),
        };
        let ground = e
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(to_rapier(origin)));
        let folded = sim.payload_joint == PayloadJoint::Folded;
        let arm = match &p.arm {
            Some(a) => Some((a, insert_arm(e, robot, a, ground, folded)?)),
            None => None,
        };
        let chain = match (&arm, &p.chain) {
            (None, Some(c)) => {
                if let Some(Err(err)) = robot.chain() {
                    return Err(SimError::World(err.to_string()));
                }
                Some(insert_chain(e, c, ground, p.cables.len())?)
            }
            _ => None,
        };
        let m = p.payload.mass_kg;
        let rigid = p.payload.body.as_ref();
        let free = (arm.is_none() && chain.is_none()).then(|| match rigid {
            // the body frame's origin is the rapier body's, the centre of mass offset from it
            Some(b) => e.bodies.insert(dynamic_body(
                Vector::new(b.com_body_m[0], b.com_body_m[1]),
                m,
                b.inertia_kgm2,
            )),
            None => {
                let inertia = 0.5 * m * p.payload.disk_radius_m.powi(2);
                e.bodies.insert(dynamic_body(Vector::ZERO, m, inertia))
            }
        });
        let mut pulley_bodies = Vec::with_capacity(p.cables.len());
        for c in &p.cables {
            let at = Vector::new(c.exit_point_m[0], c.exit_point_m[1]);
            let body = dynamic_body(Vector::ZERO, PULLEY_BODY_MASS_KG, c.pulley_inertia_kgm2).translation(at);
            pulley_bodies.push(match sim.pulley_layout {
                // a rotor integrated by the world, no rapier body
                PulleyLayout::Locked => None,
                PulleyLayout::Shared | PulleyLayout::Separate => {
                    let pulley = e.bodies.insert(body);
                    let (parent, anchor1) = if sim.pulley_layout == PulleyLayout::Shared {
                        (ground, at - to_rapier(origin))
                    } else {
                        (
                            e.bodies.insert(RigidBodyBuilder::fixed().translation(at)),
                            Vector::ZERO,
                        )
                    };
                    e.multibody_joints
                        .insert(parent, pulley, revolute(anchor1), true)
                        .ok_or_else(|| world_err("pulley joint"))?;
                    Some(pulley)
                }
            });
        }
        // A zero-dt step applies the user changes (mass properties) and resolves the fixed
        // multibody roots without simulating anything; then the dof indices are final.
        let dt = e.params.dt;
        e.params.dt = 0.0;
        e.step_pipeline();
        e.params.dt = dt;
        let mut indices = Vec::new();
        let roots = arm
            .iter()
            .map(|(_, h)| h.0)
            .chain(chain.as_ref().map(|c| c.root()))
            .chain(pulley_bodies.iter().flatten().copied());
        for h in roots {
            if let Some(id) = e.multibody_joints.rigid_body_link(h) {
                if !indices.contains(&id.multibody) {
                    indices.push(id.multibody);
                }
            }
        }
        let mut max_dofs = 0;
        for &mb_index in &indices {
            let mb = e
                .multibody_joints
                .get_multibody_mut(mb_index)
                .ok_or_else(|| world_err("multibody"))?;
            mb.forward_kinematics(&e.bodies, true);
            mb.damping_mut().fill(0.0); // the default is 0.1 N m s/rad per dof
            max_dofs = max_dofs.max(mb.ndofs());
        }
        e.multibodies = indices;
        e.free_bodies = free.into_iter().collect();
        e.increment = vec![0.0; max_dofs];
        // the direct step where nothing can collide (`sim.stepper` may ask for the pipeline)
        e.stepper = if e.can_step_direct() {
            sim.stepper
        } else {
            Stepper::Pipeline
        };
        let carrier = match (arm, free) {
            (None, None) if chain.is_some() => {
                Carrier::Chain(chain.ok_or_else(|| world_err("chain"))?.into_bodies(e)?)
            }
            (Some((a, (link1, link2, disk, c2, disk_inertia))), _) => Carrier::Arm(ArmBodies {
                base: Vector2::from(a.base_joint_m),
                z1: a.link1_length_m,
                z2: a.link2_length_m,
                c2,
                link1,
                link2,
                disk: disk.map(|h| e.dof(h).map(|d| (h, d))).transpose()?,
                disk_inertia_kgm2: disk_inertia,
                disk_spin_radps: 0.0,
                dofs: [e.dof(link1)?, e.dof(link2)?],
            }),
            (None, Some(h)) => match rigid {
                Some(b) => Carrier::Body(BodyPayload::new(
                    h,
                    p.cables
                        .iter()
                        .map(|c| Vector2::from(c.attachment_body_m.unwrap_or([0.0, 0.0])))
                        .collect(),
                    Vector2::from(b.com_body_m),
                )),
                None => Carrier::Free(h),
            },
            (None, None) => return Err(world_err("payload")),
        };
        let pulleys = pulley_bodies
            .iter()
            .zip(&p.cables)
            .map(|(b, c)| match b {
                Some(body) => Ok(Pulley::Body {
                    body: *body,
                    dof: e.dof(*body)?,
                }),
                None => Ok(Pulley::Rotor(Rotor::new(c.pulley_inertia_kgm2))),
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        let drives = p
            .cables
            .iter()
            .enumerate()
            .map(|(i, c)| {
                // stiction 0: breakaway at the Coulomb level
                let friction = (c.drive_coulomb_friction_nm > 0.0 || c.drive_stiction_nm > 0.0)
                    .then(|| {
                        let fs = c.drive_stiction_nm.max(c.drive_coulomb_friction_nm);
                        DriveFriction::new(c.drive_coulomb_friction_nm, fs, c.pulley_damping_nms)
                    })
                    .transpose()
                    .map_err(|e| match e {
                        SimError::Config(mut f) => {
                            f.key = format!("cables[{i}].{}", f.key);
                            SimError::Config(f)
                        }
                        other => other,
                    })?;
                Ok(Drive {
                    damping_nms: c.pulley_damping_nms,
                    torque_max_nm: c.motor_torque_max_nm,
                    inertia_kgm2: c.pulley_inertia_kgm2,
                    friction,
                    friction_state: FrictionState::Stick,
                    guide_efficiency: c.guide_pulley_efficiency,
                })
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        let cables = with_cables.then(|| {
            p.cables
                .iter()
                .map(|c| {
                    Cable::from_params(c, sim.stiffness_scale, sim.cable_damping_scale, 0.0).with_guide(c)
                })
                .collect()
        });
        let m = p.cables.len();
        let mut world = World {
            engine,
            robot: robot.clone(),
            carrier,
            pulleys,
            cables,
            drives,
            drives_locked: false,
            time_s: 0.0,
            steps: 0,
            state: TrueState {
                pulley_angle_rad: vec![0.0; m],
                pulley_rate_radps: vec![0.0; m],
                cables: vec![CableReading::default(); m],
                ..TrueState::default()
            },
            last_cables: vec![CableReading::default(); m],
            last_torque_nm: vec![0.0; m],
            last_friction_nm: vec![0.0; m],
        };
        world.placed();
        world.set_rest_lengths_for_tensions(&vec![0.0; m]);
        Ok(world)
    }
}

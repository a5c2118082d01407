//! The physical testbed: a rapier2d-f64 world with the passive arm, the payload disk, two drive
//! pulleys and two elastic cables computed here every physics step.
//!
//! * Link 1: origin at O, +x along the link. Mass `m1 + m_enc2` (the elbow encoder is a point mass at
//!   E riding on link 1, folded in exactly), centre of gravity `(m1 zG1 + m_enc2 z1) / (m1 + m_enc2)`,
//!   inertia about it `I1_O + m_enc2 z1^2 - (m1 + m_enc2) c1^2` (parallel-axis theorem).
//! * Link 2: origin at E, centre of gravity `zG2`, inertia `I2_G2`.
//! * Payload disk: at P, mass `M`, inertia `M r^2 / 2`, on a free revolute joint (its spin carries
//!   no torque to the arm).
//! * Reduced-coordinate multibody revolute joints ground-O-link 1, link 1-E-link 2, link 2-P-disk;
//!   joint 1 coordinate = `phi1`, joint 2 = `phi2r`; multibody damping zeroed; nothing sleeps.
//! * Pulleys: bodies of inertia `J_i` turning about a fixed axis (see [`PulleyLayout`]: translations
//!   locked, or a multibody revolute joint to the ground); viscous torque `-cv_i betad_i` added each
//!   step; their (continuous, multi-turn) angle is `beta_i`.
//!
//! Each [`World::step`]: read the joint coordinates and generalized velocities, evaluate both
//! cables ([`Cable::evaluate`], explicit in the step), apply `sum tau_i e_i` at the disk centre and
//! `sat(u_i) - r_i tau_i - cv_i betad_i` on pulley i, then one rapier step.

use crate::cable::{Cable, CableReading};
use crate::config::{PulleyLayout, SimConfig};
use crate::convert::{to_na, to_rapier};
use crate::error::SimError;
use ::nalgebra::Vector2;
use rapier2d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager, LockedAxes,
    MassProperties, MultibodyIndex, MultibodyJointSet, NarrowPhase, PhysicsPipeline, RevoluteJointBuilder,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, Rotation, SoftBodySet, Vector,
};
use std::f64::consts::{PI, TAU};
use taut_robot::Robot;

/// Arm joint state: `phi1` (absolute) and `phi2r = phi2 - phi1` (relative elbow angle).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArmState {
    pub phi1_rad: f64,
    pub phi2r_rad: f64,
    pub phi1d_radps: f64,
    pub phi2rd_radps: f64,
}

/// The true state of the testbed at one instant (what no controller may see).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrueState {
    pub time_s: f64,
    pub arm: ArmState,
    /// TCP P, m, and its velocity, m/s (from the joint coordinates and generalized velocities).
    pub x_m: Vector2<f64>,
    pub xd_mps: Vector2<f64>,
    /// `beta_i`, rad (continuous), and `betad_i`, rad/s.
    pub pulley_angle_rad: [f64; 2],
    pub pulley_rate_radps: [f64; 2],
    /// Both cables (all zero when the world has no cables).
    pub cables: [CableReading; 2],
}

/// Where a body's joint lives: multibody, link id, index of its dof in the generalized vectors.
#[derive(Debug, Clone, Copy)]
struct Dof {
    mb: MultibodyIndex,
    link: usize,
    index: usize,
}

/// The rapier sets (all required by `PhysicsPipeline::step`, most stay empty).
struct Engine {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    gravity: Vector,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl Engine {
    fn step(&mut self) {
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

/// Drive pulley and motor constants.
#[derive(Debug, Clone, Copy)]
struct Drive {
    damping_nms: f64,
    torque_max_nm: f64,
}

/// The testbed world. Build it with [`World::new`], place it with [`World::start_at_rest`] or
/// [`World::set_arm_state`], advance it with [`World::step`].
pub struct World {
    engine: Engine,
    robot: Robot,
    base: Vector2<f64>,
    z1: f64,
    z2: f64,
    link1: RigidBodyHandle,
    link2: RigidBodyHandle,
    disk: RigidBodyHandle,
    pulleys: [RigidBodyHandle; 2],
    /// phi1, phi2r, disk spin.
    arm_dofs: [Dof; 3],
    /// Multibody pulley joints (`None`: translation-locked bodies, see `pulley_unwrap`).
    pulley_dofs: [Option<Dof>; 2],
    /// For locked pulley bodies: `(last wrapped body angle, continuous angle)`; the body angle is
    /// wrapped to (-pi, pi], the continuous one is updated after every change of the body.
    pulley_unwrap: [(f64, f64); 2],
    cables: Option<[Cable; 2]>,
    drives: [Drive; 2],
    time_s: f64,
    steps: u64,
    last_cables: [CableReading; 2],
    last_torque_nm: [f64; 2],
}

/// `MassProperties` of link 1 with the elbow point mass folded in: `(com along the link, mass, inertia about com)`.
pub fn link1_mass_properties(robot: &Robot) -> (f64, f64, f64) {
    let a = &robot.params.arm;
    let m = a.link1_mass_kg + a.elbow_encoder_mass_kg;
    let c = (a.link1_mass_kg * a.link1_cog_m + a.elbow_encoder_mass_kg * a.link1_length_m) / m;
    let i_o = a.link1_inertia_o_kgm2 + a.elbow_encoder_mass_kg * a.link1_length_m.powi(2);
    (c, m, i_o - m * c * c)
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
    /// Build the world for `robot` (the *true* robot) with the physics settings of `sim`; without
    /// cables (`with_cables = false`) the arm is passive and the pulleys free. The arm starts at
    /// `phi1 = phi2r = 0` at rest; the cables (if any) are just taut with zero tension there.
    pub fn new(robot: &Robot, sim: &SimConfig, with_cables: bool) -> Result<World, SimError> {
        sim.validate()?;
        let p = &robot.params;
        let a = &p.arm;
        let base = robot.base_joint();
        let params = IntegrationParameters {
            dt: sim.dt_s,
            // the number of substeps per step
            num_solver_iterations: sim.substeps,
            ..IntegrationParameters::default()
        };
        let mut pipeline = PhysicsPipeline::new();
        pipeline.counters.disable();
        let mut engine = Engine {
            pipeline,
            params,
            gravity: Vector::new(0.0, -p.gravity_mps2),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        };
        let e = &mut engine;
        let ground = e
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(to_rapier(base)));
        let (c1, m1, i1) = link1_mass_properties(robot);
        let link1 = e
            .bodies
            .insert(dynamic_body(Vector::new(c1, 0.0), m1, i1).translation(to_rapier(base)));
        let link2 = e.bodies.insert(dynamic_body(
            Vector::new(a.link2_cog_m, 0.0),
            a.link2_mass_kg,
            a.link2_inertia_g_kgm2,
        ));
        let m = p.payload.mass_kg;
        let disk = e.bodies.insert(dynamic_body(
            Vector::ZERO,
            m,
            0.5 * m * p.payload.disk_radius_m.powi(2),
        ));
        let mbs = &mut e.multibody_joints;
        mbs.insert(ground, link1, revolute(Vector::ZERO), true)
            .ok_or_else(|| world_err("joint O"))?;
        mbs.insert(link1, link2, revolute(Vector::new(a.link1_length_m, 0.0)), true)
            .ok_or_else(|| world_err("joint E"))?;
        mbs.insert(link2, disk, revolute(Vector::new(a.link2_length_m, 0.0)), true)
            .ok_or_else(|| world_err("joint P"))?;
        let mut pulleys = [link1; 2];
        for (i, c) in p.cables.iter().enumerate() {
            let at = Vector::new(c.exit_point_m[0], c.exit_point_m[1]);
            let body = dynamic_body(Vector::ZERO, PULLEY_BODY_MASS_KG, c.pulley_inertia_kgm2).translation(at);
            pulleys[i] = match sim.pulley_layout {
                PulleyLayout::Locked => e.bodies.insert(
                    body.locked_axes(LockedAxes::TRANSLATION_LOCKED)
                        .allow_fast_rotation(true),
                ),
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
        e.step();
        e.params.dt = dt;
        let mut indices = Vec::new();
        for h in [link1, pulleys[0], pulleys[1]] {
            if let Some(id) = e.multibody_joints.rigid_body_link(h) {
                if !indices.contains(&id.multibody) {
                    indices.push(id.multibody);
                }
            }
        }
        for mb_index in indices {
            let mb = e
                .multibody_joints
                .get_multibody_mut(mb_index)
                .ok_or_else(|| world_err("multibody"))?;
            mb.forward_kinematics(&e.bodies, true);
            mb.damping_mut().fill(0.0); // the default is 0.1 N m s/rad per dof
        }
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
        let arm_dofs = [dof(e, link1)?, dof(e, link2)?, dof(e, disk)?];
        let pulley_dofs = match sim.pulley_layout {
            PulleyLayout::Locked => [None, None],
            _ => [Some(dof(e, pulleys[0])?), Some(dof(e, pulleys[1])?)],
        };
        let drives = [0, 1].map(|i| Drive {
            damping_nms: p.cables[i].pulley_damping_nms,
            torque_max_nm: p.cables[i].motor_torque_max_nm,
        });
        let cables = with_cables.then(|| {
            [0, 1]
                .map(|i| Cable::from_params(&p.cables[i], sim.stiffness_scale, sim.cable_damping_scale, 0.0))
        });
        let mut world = World {
            engine,
            robot: robot.clone(),
            base,
            z1: a.link1_length_m,
            z2: a.link2_length_m,
            link1,
            link2,
            disk,
            pulleys,
            arm_dofs,
            pulley_dofs,
            pulley_unwrap: [(0.0, 0.0); 2],
            cables,
            drives,
            time_s: 0.0,
            steps: 0,
            last_cables: [CableReading::default(); 2],
            last_torque_nm: [0.0; 2],
        };
        let x = world.state().x_m;
        world.set_rest_lengths_for_tensions(x, [0.0; 2]);
        Ok(world)
    }

    /// The true robot the world was built from.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// Does the world have cables?
    pub fn has_cables(&self) -> bool {
        self.cables.is_some()
    }

    /// The cables (with their rest lengths), if any.
    pub fn cables(&self) -> Option<&[Cable; 2]> {
        self.cables.as_ref()
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Physics steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Physics step, s.
    pub fn dt_s(&self) -> f64 {
        self.engine.params.dt
    }

    /// Both cables as evaluated at the start of the last step (the force that acted during it).
    pub fn last_cables(&self) -> &[CableReading; 2] {
        &self.last_cables
    }

    /// The (saturated) motor torques applied during the last step, N m.
    pub fn last_motor_torque_nm(&self) -> [f64; 2] {
        self.last_torque_nm
    }

    /// Static equilibrium at `x0`: the arm at the inverse kinematics of `x0`, at rest; pulleys at
    /// `beta = 0` at rest; each cable's rest length `l0_i` chosen so that `beta = 0` pre-stretches
    /// it to its static tension `d_i` (eq. 4): `l0_i = (l_i + l_route_i) / (1 + d_i / (E A))`.
    /// Returns the motor torques that hold it, `r_i d_i`, N m.
    pub fn start_at_rest(&mut self, x0: Vector2<f64>) -> Result<[f64; 2], SimError> {
        let q = self.robot.ik(x0)?;
        let d = if self.cables.is_some() {
            self.robot.static_tensions(x0)?
        } else {
            Vector2::zeros()
        };
        if d.x < 0.0 || d.y < 0.0 {
            return Err(SimError::Reference(format!(
                "start point ({:.4}, {:.4}) m is outside the static equilibrium workspace: static tensions \
                 ({:.3}, {:.3}) N, so no taut cables can hold it at rest",
                x0.x, x0.y, d.x, d.y
            )));
        }
        self.set_arm_state(ArmState {
            phi1_rad: q.x,
            phi2r_rad: q.y - q.x,
            phi1d_radps: 0.0,
            phi2rd_radps: 0.0,
        });
        self.set_pulleys([0.0; 2], [0.0; 2]);
        let x = self.state().x_m;
        self.set_rest_lengths_for_tensions(x, [d.x, d.y]);
        let r = [0, 1].map(|i| self.robot.params.cables[i].pulley_radius_m);
        Ok([r[0] * d.x, r[1] * d.y])
    }

    /// Choose `l0_i` so that at TCP `x` with the current pulley angles the cables carry `tension_n` statically.
    fn set_rest_lengths_for_tensions(&mut self, x: Vector2<f64>, tension_n: [f64; 2]) {
        let beta = self.pulley_angles();
        if let Some(cables) = self.cables.as_mut() {
            for (i, c) in cables.iter_mut().enumerate() {
                let l = (c.exit_m - x).norm();
                c.rest_length_m = c.free_length_for(l, tension_n[i]) + c.radius_m * beta[i];
            }
        }
        self.refresh_cables();
    }

    fn refresh_cables(&mut self) {
        let s = self.state();
        self.last_cables = s.cables;
    }

    /// Set the arm's joint state (the disk keeps zero spin relative to link 2).
    pub fn set_arm_state(&mut self, s: ArmState) {
        let targets = [
            (s.phi1_rad, s.phi1d_radps),
            (s.phi2r_rad, s.phi2rd_radps),
            (0.0, 0.0),
        ];
        let dofs = self.arm_dofs;
        self.set_dofs(&dofs, &targets);
        self.refresh_cables();
    }

    /// Set both pulley angles, rad, and rates, rad/s.
    pub fn set_pulleys(&mut self, angle_rad: [f64; 2], rate_radps: [f64; 2]) {
        for i in 0..2 {
            match self.pulley_dofs[i] {
                Some(dof) => self.set_dofs(&[dof], &[(angle_rad[i], rate_radps[i])]),
                None => {
                    let rb = &mut self.engine.bodies[self.pulleys[i]];
                    rb.set_rotation(Rotation::new(angle_rad[i]), true);
                    rb.set_angvel(rate_radps[i], true);
                    self.pulley_unwrap[i] = (rb.rotation().angle(), angle_rad[i]);
                }
            }
        }
        self.refresh_cables();
    }

    fn set_dofs(&mut self, dofs: &[Dof], targets: &[(f64, f64)]) {
        let e = &mut self.engine;
        for (dof, &(q, qd)) in dofs.iter().zip(targets) {
            let Some(mb) = e.multibody_joints.get_multibody_mut(dof.mb) else {
                continue;
            };
            let q0 = mb.link(dof.link).map_or(0.0, |l| l.joint().coords().z);
            let mut disp = vec![0.0; mb.ndofs()];
            disp[dof.index] = q - q0;
            mb.apply_displacements(&disp);
            mb.generalized_velocity_mut()[dof.index] = qd;
            mb.forward_kinematics(&e.bodies, true);
            mb.update_rigid_bodies(&mut e.bodies, true);
        }
    }

    #[inline]
    fn coord(&self, d: Dof) -> (f64, f64) {
        let mb = self
            .engine
            .multibody_joints
            .get_multibody(d.mb)
            .expect("the multibodies live as long as the world");
        let q = mb.link(d.link).map_or(0.0, |l| l.joint().coords().z);
        (q, mb.generalized_velocity()[d.index])
    }

    /// Continuous angle and rate of pulley `i`.
    #[inline]
    fn pulley(&self, i: usize) -> (f64, f64) {
        match self.pulley_dofs[i] {
            Some(d) => self.coord(d),
            None => (
                self.pulley_unwrap[i].1,
                self.engine.bodies[self.pulleys[i]].angvel(),
            ),
        }
    }

    fn pulley_angles(&self) -> [f64; 2] {
        [self.pulley(0).0, self.pulley(1).0]
    }

    /// Keep the locked pulley bodies' angles continuous across the +-pi wrap: add the wrapped
    /// change of the body angle (the rotation per step stays far below pi).
    fn unwrap_pulleys(&mut self) {
        for i in 0..2 {
            if self.pulley_dofs[i].is_none() {
                let raw = self.engine.bodies[self.pulleys[i]].rotation().angle();
                let (last, angle) = self.pulley_unwrap[i];
                let mut change = raw - last;
                if change > PI {
                    change -= TAU;
                } else if change < -PI {
                    change += TAU;
                }
                self.pulley_unwrap[i] = (raw, angle + change);
            }
        }
    }

    /// The true state, from rapier's joint coordinates and generalized velocities:
    /// `P = O + z1 u(phi1) + z2 u(phi1 + phi2r)`,
    /// `Pd = z1 phi1d perp(u(phi1)) + z2 (phi1d + phi2rd) perp(u(phi1 + phi2r))`.
    #[inline]
    pub fn state(&self) -> TrueState {
        let (q1, w1) = self.coord(self.arm_dofs[0]);
        let (q2, w2) = self.coord(self.arm_dofs[1]);
        let (b1, bd1) = self.pulley(0);
        let (b2, bd2) = self.pulley(1);
        let (s1, c1) = q1.sin_cos();
        let (s2, c2) = (q1 + q2).sin_cos();
        let x = self.base + Vector2::new(self.z1 * c1 + self.z2 * c2, self.z1 * s1 + self.z2 * s2);
        let w2a = w1 + w2;
        let xd = Vector2::new(
            -self.z1 * w1 * s1 - self.z2 * w2a * s2,
            self.z1 * w1 * c1 + self.z2 * w2a * c2,
        );
        let beta = [b1, b2];
        let betad = [bd1, bd2];
        let cables = match &self.cables {
            Some(c) => [
                c[0].evaluate(x, xd, beta[0], betad[0]),
                c[1].evaluate(x, xd, beta[1], betad[1]),
            ],
            None => [CableReading::default(); 2],
        };
        TrueState {
            time_s: self.time_s,
            arm: ArmState {
                phi1_rad: q1,
                phi2r_rad: q2,
                phi1d_radps: w1,
                phi2rd_radps: w2,
            },
            x_m: x,
            xd_mps: xd,
            pulley_angle_rad: beta,
            pulley_rate_radps: betad,
            cables,
        }
    }

    /// One physics step with motor torques `u_i` (saturated here at `motor_torque_max_nm`):
    /// cable forces from the state at the start of the step, `J_i betadd_i = sat(u_i) - r_i tau_i - cv_i betad_i`.
    /// Returns the cables as evaluated for this step.
    #[inline]
    pub fn step(&mut self, motor_torque_nm: [f64; 2]) -> &[CableReading; 2] {
        let s = self.state();
        let mut force = Vector2::zeros();
        if self.cables.is_some() {
            for c in &s.cables {
                force += c.tension_n * c.unit;
            }
        }
        let disk = &mut self.engine.bodies[self.disk];
        disk.reset_forces(false);
        disk.add_force(to_rapier(force), false);
        for i in 0..2 {
            let d = self.drives[i];
            let u = motor_torque_nm[i].clamp(-d.torque_max_nm, d.torque_max_nm);
            let r = self.cables.as_ref().map_or(0.0, |c| c[i].radius_m);
            let torque = u - r * s.cables[i].tension_n - d.damping_nms * s.pulley_rate_radps[i];
            let pulley = &mut self.engine.bodies[self.pulleys[i]];
            pulley.reset_torques(false);
            pulley.add_torque(torque, false);
            self.last_torque_nm[i] = u;
        }
        self.last_cables = s.cables;
        self.engine.step();
        self.unwrap_pulleys();
        self.steps += 1;
        self.time_s = self.steps as f64 * self.engine.params.dt;
        &self.last_cables
    }

    /// Mechanical energy of the arm (links, encoder mass, disk), J, computed from rapier's body
    /// poses, masses and inertias and the generalized velocities (not from the robot crate):
    /// `sum 1/2 m |v_c|^2 + 1/2 I w^2 + m g y_c`, with `w1 = phi1d`, `w2 = w1 + phi2rd`,
    /// `w3 = w2 + spin`, `v_c` by rigid-body kinematics from O through E and P.
    pub fn arm_energy_j(&self) -> f64 {
        let b = &self.engine.bodies;
        let w1 = self.coord(self.arm_dofs[0]).1;
        let w2 = w1 + self.coord(self.arm_dofs[1]).1;
        let w3 = w2 + self.coord(self.arm_dofs[2]).1;
        let g = -self.engine.gravity.y;
        let cross = |w: f64, r: Vector2<f64>| Vector2::new(-w * r.y, w * r.x);
        let o = to_na(b[self.link1].translation());
        let e = to_na(b[self.link2].translation());
        let p = to_na(b[self.disk].translation());
        let v_e = cross(w1, e - o);
        let v_p = v_e + cross(w2, p - e);
        let mut energy = 0.0;
        for (h, w, origin, v_origin) in [
            (self.link1, w1, o, Vector2::zeros()),
            (self.link2, w2, e, v_e),
            (self.disk, w3, p, v_p),
        ] {
            let rb = &b[h];
            let c = to_na(rb.center_of_mass());
            let v = v_origin + cross(w, c - origin);
            let mp = &rb.mass_properties().local_mprops;
            energy += 0.5 * rb.mass() * v.norm_squared()
                + 0.5 * mp.principal_inertia() * w * w
                + rb.mass() * g * c.y;
        }
        energy
    }

    /// The TCP as rapier places the disk body, m (for cross-checks of [`World::state`]).
    pub fn disk_position_m(&self) -> Vector2<f64> {
        to_na(self.engine.bodies[self.disk].translation())
    }

    /// The link-1 and link-2 body angles as rapier poses them (absolute, wrapped), rad.
    pub fn link_body_angles_rad(&self) -> [f64; 2] {
        let b = &self.engine.bodies;
        [b[self.link1].rotation().angle(), b[self.link2].rotation().angle()]
    }
}

//! The physical testbed, one world for every robot: a rapier2d-f64 world with the payload (carried
//! by the passive two-link arm where the robot has one, else a free body), `m` drive pulleys and
//! `m` elastic cables computed here every physics step.
//!
//! * With an arm ([`taut_robot::Arm`]): link 1 with origin at O, +x along the link, mass
//!   `m1 + m_enc2` (the elbow encoder is a point mass at E riding on link 1, folded in exactly),
//!   centre of gravity `(m1 zG1 + m_enc2 z1) / (m1 + m_enc2)`, inertia about it
//!   `I1_O + m_enc2 z1^2 - (m1 + m_enc2) c1^2` (parallel-axis theorem); link 2 with origin at E,
//!   centre of gravity `zG2`, inertia `I2_G2`; the payload disk at P, mass `M`, inertia `M r^2 / 2`,
//!   on a free revolute joint (its spin carries no torque to the arm); or, with
//!   `sim.payload_joint = "folded"`, folded into link 2 as the point mass `M` at P
//!   ([`link2_mass_properties`]; its constant absolute spin then only enters
//!   [`World::body_energy_j`]). Reduced-coordinate multibody revolute joints ground-O-link 1,
//!   link 1-E-link 2 (and link 2-P-disk); joint 1 coordinate = `phi1`, joint 2 = `phi2r`;
//!   multibody damping zeroed; nothing sleeps.
//! * Without an arm: the payload is one dynamic body (mass `M`, inertia `M r^2 / 2`) at P, all
//!   forces acting at its centre.
//! * A rigid-body payload ([`taut_robot::Body`]): one dynamic body with the payload's mass, its
//!   inertia about the centre of mass and the centre of mass offset, each cable pulling at its
//!   attachment point (a force and a moment, `world/body.rs`).
//! * A passive chain ([`taut_robot::Chain`]): links 1..n on multibody revolute joints, the
//!   payload pivoting at the end (a point folded into the last link, or a body on one more
//!   revolute joint) or welded (folded into the last link), each cable pulling at its attachment
//!   on the body it belongs to (`world/chain.rs`).
//! * Pulleys: inertias `J_i` turning about a fixed axis (see
//!   [`PulleyLayout`](crate::config::PulleyLayout): Locked, 1-dof rotors integrated here exactly
//!   as rapier integrates a body with locked translations, or rapier bodies on multibody revolute
//!   joints to the ground); viscous torque `-cv_i betad_i` added each step, or with
//!   `drive_coulomb_friction_nm` / `drive_stiction_nm` the implicit stick-slip friction of
//!   [`crate::friction`] (viscous part inside); their (continuous, multi-turn) angle is `beta_i`.
//! * Guide pulleys (`guide_pulley_radius_m > 0`): the cable wraps them ([`Cable::with_guide`]);
//!   their efficiency scales the drive-side tension with the direction of cable motion.
//!
//! Each [`World::step`]: with the state at the start of the step (held in the world, [`World::state`]),
//! evaluate every cable ([`Cable::evaluate`], explicit in the step), apply `sum tau_i e_i` at P
//! and `sat(u_i) - r_i tau_i - f_i` on pulley i, then one rapier step: by default the bodies'
//! own dynamics alone, exactly as rapier's pipeline computes them ([`Stepper::Direct`],
//! `world/direct.rs`: the multibodies and the free payload body), or the full
//! `PhysicsPipeline::step` ([`Stepper::Pipeline`]); then the state of the end of the step.

mod body;
pub(crate) mod build;
mod chain;
mod direct;
mod energy;
mod engine;
mod pose;
mod rotor;

pub use body::BodyState;
pub use build::{link1_mass_properties, link2_mass_properties};
pub use chain::{fold_mass, ChainState};
pub use direct::Stepper;

use crate::cable::{Cable, CableReading};
use crate::convert::to_rapier;
use crate::friction::{DriveFriction, FrictionState};
use crate::guide::guide_drive_side_tension;
use ::nalgebra::Vector2;
use body::BodyPayload;
use engine::Engine;
use pose::set_rate;
use rapier2d_f64::prelude::{MultibodyIndex, RigidBodyHandle};
use rotor::Pulley;
use taut_robot::Robot;

/// Arm joint state: `phi1` (absolute) and `phi2r = phi2 - phi1` (relative elbow angle).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArmState {
    pub phi1_rad: f64,
    pub phi2r_rad: f64,
    pub phi1d_radps: f64,
    pub phi2rd_radps: f64,
}

/// The true state of the testbed at one instant (what no controller may see). Its per-cable
/// fields have one entry per cable.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrueState {
    pub time_s: f64,
    /// The arm's joints (`None`: the robot has no arm).
    pub arm: Option<ArmState>,
    /// A rigid-body payload's orientation (`None`: a point payload), a chain's body's included.
    pub body: Option<BodyState>,
    /// A passive chain's coordinates (`None`: the robot has no chain).
    pub chain: Option<ChainState>,
    /// Payload P (a rigid body's origin), m, and its velocity, m/s (from the joint coordinates
    /// and generalized velocities with an arm, from the payload body without).
    pub x_m: Vector2<f64>,
    pub xd_mps: Vector2<f64>,
    /// `beta_i`, rad (continuous), and `betad_i`, rad/s.
    pub pulley_angle_rad: Vec<f64>,
    pub pulley_rate_radps: Vec<f64>,
    /// Every cable (all zero when the world has no cables).
    pub cables: Vec<CableReading>,
}

impl TrueState {
    /// Every coordinate and rate finite?
    pub fn is_finite(&self) -> bool {
        let arm = self.arm.is_none_or(|a| {
            [a.phi1_rad, a.phi2r_rad, a.phi1d_radps, a.phi2rd_radps]
                .iter()
                .all(|v| v.is_finite())
        });
        let body = self
            .body
            .is_none_or(|b| b.phi_rad.is_finite() && b.phid_radps.is_finite());
        let chain = self
            .chain
            .as_ref()
            .is_none_or(|c| c.q_rad.iter().chain(&c.qd_radps).all(|v| v.is_finite()));
        arm && body
            && chain
            && self.x_m.iter().chain(&self.xd_mps).all(|v| v.is_finite())
            && self
                .pulley_angle_rad
                .iter()
                .chain(&self.pulley_rate_radps)
                .all(|v| v.is_finite())
    }
}

/// Where a body's joint lives: multibody, link id, index of its dof in the generalized vectors.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dof {
    mb: MultibodyIndex,
    link: usize,
    index: usize,
}

/// Drive pulley and motor constants, and the friction state.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Drive {
    damping_nms: f64,
    torque_max_nm: f64,
    inertia_kgm2: f64,
    /// Stick-slip friction (with the viscous term inside); `None`: viscous only, explicit.
    friction: Option<DriveFriction>,
    friction_state: FrictionState,
    /// Guide-pulley efficiency `eta` (1: lossless).
    guide_efficiency: f64,
}

/// The passive arm's bodies and joints.
pub(crate) struct ArmBodies {
    base: Vector2<f64>,
    z1: f64,
    z2: f64,
    /// Link 2's centre of mass along the link (with the payload when folded), m.
    c2: f64,
    link1: RigidBodyHandle,
    link2: RigidBodyHandle,
    /// [`PayloadJoint::Free`](crate::config::PayloadJoint): the disk body and its spin dof;
    /// `None`: the payload folded into link 2.
    disk: Option<(RigidBodyHandle, Dof)>,
    /// Folded payload: the disk's own inertia `M r^2 / 2` and its absolute spin rate (constant:
    /// it turns freely about P, no torque acts on it), for the energy only.
    disk_inertia_kgm2: f64,
    disk_spin_radps: f64,
    /// phi1, phi2r.
    dofs: [Dof; 2],
}

/// What carries the payload.
pub(crate) enum Carrier {
    Arm(ArmBodies),
    /// The payload as one free dynamic body.
    Free(RigidBodyHandle),
    /// A rigid-body payload: one free dynamic body, the cables at its attachments.
    Body(BodyPayload),
    /// A passive chain: its links (and a pivoted body) on multibody joints.
    Chain(chain::ChainBodies),
}

/// The testbed world. Build it with [`World::new`], place it with [`World::start_at_rest`],
/// [`World::set_payload`] or [`World::set_arm_state`], advance it with [`World::step`].
pub struct World {
    engine: Engine,
    robot: Robot,
    carrier: Carrier,
    pulleys: Vec<Pulley>,
    cables: Option<Vec<Cable>>,
    drives: Vec<Drive>,
    drives_locked: bool,
    time_s: f64,
    steps: u64,
    /// The state now (the start of the next step).
    state: TrueState,
    last_cables: Vec<CableReading>,
    last_torque_nm: Vec<f64>,
    last_friction_nm: Vec<f64>,
}

impl World {
    /// The true robot the world was built from.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The number of cables (and drives) `m`.
    pub fn cable_count(&self) -> usize {
        self.drives.len()
    }

    /// Is the payload carried by the passive arm?
    pub fn has_arm(&self) -> bool {
        matches!(self.carrier, Carrier::Arm(_))
    }

    /// Does the world have cables?
    pub fn has_cables(&self) -> bool {
        self.cables.is_some()
    }

    /// The cables (with their rest lengths), if any.
    pub fn cables(&self) -> Option<&[Cable]> {
        self.cables.as_deref()
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Physics steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// How the world advances rapier (`sim.stepper`, default [`Stepper::Direct`]).
    pub fn stepper(&self) -> Stepper {
        self.engine.stepper
    }

    /// Choose how the world advances rapier; [`Stepper::Direct`] only if nothing can collide
    /// (always so today: the world has no colliders). Returns the stepper in force.
    pub fn set_stepper(&mut self, stepper: Stepper) -> Stepper {
        if stepper == Stepper::Pipeline || self.engine.can_step_direct() {
            self.engine.stepper = stepper;
        }
        self.engine.stepper
    }

    /// Physics step, s.
    pub fn dt_s(&self) -> f64 {
        self.engine.params.dt
    }

    /// Every cable as evaluated at the start of the last step (the force that acted during it).
    pub fn last_cables(&self) -> &[CableReading] {
        &self.last_cables
    }

    /// The (saturated) motor torques applied during the last step, N m.
    pub fn last_motor_torque_nm(&self) -> &[f64] {
        &self.last_torque_nm
    }

    /// The drive friction torque of the last step, N m (`f` of `J betadd = u - r tau - f`,
    /// the viscous part included; `cv betad` alone for a drive without dry friction).
    pub fn last_friction_nm(&self) -> &[f64] {
        &self.last_friction_nm
    }

    /// Hold every pulley still (`true`: an ideal brake; the motor torques, cable reactions and
    /// friction then act on nothing) or release them.
    pub fn set_drives_locked(&mut self, locked: bool) {
        self.drives_locked = locked;
        if locked {
            for i in 0..self.pulleys.len() {
                self.set_pulley_rate(i, 0.0);
            }
            self.placed();
        }
    }

    /// The true state now: with an arm from rapier's joint coordinates and generalized velocities,
    /// `P = O + z1 u(phi1) + z2 u(phi1 + phi2r)`,
    /// `Pd = z1 phi1d perp(u(phi1)) + z2 (phi1d + phi2rd) perp(u(phi1 + phi2r))`; without one
    /// from the payload body; every cable evaluated there.
    #[inline]
    pub fn state(&self) -> &TrueState {
        &self.state
    }

    /// One physics step with motor torques `u_i` (one per cable, saturated here at
    /// `motor_torque_max_nm`): cable forces from the state at the start of the step,
    /// `J_i betadd_i = sat(u_i) - r_i tau_d,i - f_i`, where `tau_d,i` is the drive-side tension
    /// (`tau_i`, or `tau_i / eta` hauling in and `tau_i eta` paying out over a guide pulley of
    /// efficiency `eta`, [`guide_drive_side_tension`]) and `f_i` the drive friction: `cv_i betad_i`
    /// (explicit) without dry friction, else the implicit stick-slip step of
    /// [`crate::friction`]; a drive it holds gets exactly zero speed (its angle does not move).
    /// Returns the cables as evaluated for this step. Panics if `motor_torque_nm` does not have
    /// one entry per cable.
    #[inline]
    pub fn step(&mut self, motor_torque_nm: &[f64]) -> &[CableReading] {
        let m = self.drives.len();
        assert_eq!(motor_torque_nm.len(), m, "one motor torque per cable");
        if self.has_body() {
            self.apply_body_cable_wrench();
        } else if self.has_chain() {
            self.apply_chain_cable_forces();
        } else {
            let mut force = Vector2::zeros();
            if self.cables.is_some() {
                for c in &self.state.cables {
                    force += c.tension_n * c.unit;
                }
            }
            self.apply_payload_force(force);
        }
        let dt = self.engine.params.dt;
        let radius = |i: usize| self.cables.as_ref().map_or(0.0, |c| c[i].radius_m);
        let drives = self
            .drives
            .iter_mut()
            .zip(&mut self.pulleys)
            .zip(self.last_friction_nm.iter_mut().zip(&mut self.last_torque_nm))
            .zip(self.state.cables.iter().zip(&self.state.pulley_rate_radps))
            .zip(motor_torque_nm)
            .enumerate();
        for (i, ((((d, pulley), (friction_out, torque_out)), (cable, &rate)), &command)) in drives {
            let u = command.clamp(-d.torque_max_nm, d.torque_max_nm);
            let r = radius(i);
            let mut tension = cable.tension_n;
            if d.guide_efficiency != 1.0 {
                tension = guide_drive_side_tension(tension, d.guide_efficiency, r * rate);
            }
            let torque = if self.drives_locked {
                // braked: no speed, no net torque
                set_rate(&mut self.engine, pulley, 0.0);
                *friction_out = 0.0;
                0.0
            } else {
                match d.friction {
                    None => {
                        let f = d.damping_nms * rate;
                        *friction_out = f;
                        u - r * tension - f
                    }
                    Some(fr) => {
                        let st = fr.step(d.inertia_kgm2, dt, u - r * tension, rate, d.friction_state);
                        d.friction_state = st.state;
                        *friction_out = st.torque_nm;
                        if st.speed_radps == 0.0 {
                            // held: zero speed and zero net torque, so the step moves nothing
                            set_rate(&mut self.engine, pulley, 0.0);
                            0.0
                        } else {
                            u - r * tension - st.torque_nm
                        }
                    }
                }
            };
            match pulley {
                Pulley::Body { body, .. } => {
                    let b = &mut self.engine.bodies[*body];
                    b.reset_torques(false);
                    b.add_torque(torque, false);
                }
                Pulley::Rotor(rotor) => rotor.torque_nm = torque,
            }
            *torque_out = u;
        }
        // the cables of this step become the last ones; the state is refreshed below
        std::mem::swap(&mut self.last_cables, &mut self.state.cables);
        self.engine.step();
        let substeps = self.engine.params.num_solver_iterations;
        for p in &mut self.pulleys {
            if let Pulley::Rotor(rotor) = p {
                rotor.step(dt, substeps);
            }
        }
        self.steps += 1;
        self.time_s = self.steps as f64 * dt;
        self.refresh();
        &self.last_cables
    }

    /// The cable force at P on the payload: on the disk or free body, or (payload folded into
    /// link 2, which carries its mass there) the force at link 2's centre of mass and the moment
    /// `(P - G2) x F`, `P - G2 = (z2 - c2) u(phi1 + phi2r)`.
    #[inline]
    fn apply_payload_force(&mut self, force: Vector2<f64>) {
        let body = match &self.carrier {
            Carrier::Free(h) => *h,
            Carrier::Body(b) => b.handle,
            Carrier::Chain(_) => return,
            Carrier::Arm(arm) => match arm.disk {
                Some((disk, _)) => disk,
                None => {
                    let a = self.state.arm.unwrap_or_default();
                    let (sn, cs) = (a.phi1_rad + a.phi2r_rad).sin_cos();
                    let moment = (arm.z2 - arm.c2) * (cs * force.y - sn * force.x);
                    let link2 = &mut self.engine.bodies[arm.link2];
                    link2.reset_forces(false);
                    link2.reset_torques(false);
                    link2.add_force(to_rapier(force), false);
                    link2.add_torque(moment, false);
                    return;
                }
            },
        };
        let b = &mut self.engine.bodies[body];
        b.reset_forces(false);
        b.add_force(to_rapier(force), false);
    }
}

//! The physical testbed: a rapier2d-f64 world with the passive arm, the payload disk, two drive
//! pulleys and two elastic cables computed here every physics step.
//!
//! * Link 1: origin at O, +x along the link. Mass `m1 + m_enc2` (the elbow encoder is a point mass at
//!   E riding on link 1, folded in exactly), centre of gravity `(m1 zG1 + m_enc2 z1) / (m1 + m_enc2)`,
//!   inertia about it `I1_O + m_enc2 z1^2 - (m1 + m_enc2) c1^2` (parallel-axis theorem).
//! * Link 2: origin at E, centre of gravity `zG2`, inertia `I2_G2`.
//! * Payload disk: at P, mass `M`, inertia `M r^2 / 2`, on a free revolute joint (its spin carries
//!   no torque to the arm); or, with `sim.payload_joint = "folded"`, folded into link 2 as the
//!   point mass `M` at P ([`link2_mass_properties`]; its constant absolute spin then only enters
//!   [`World::arm_energy_j`]).
//! * Reduced-coordinate multibody revolute joints ground-O-link 1, link 1-E-link 2 (and link 2-P-disk);
//!   joint 1 coordinate = `phi1`, joint 2 = `phi2r`; multibody damping zeroed; nothing sleeps.
//! * Pulleys: inertias `J_i` turning about a fixed axis (see [`PulleyLayout`](crate::config::PulleyLayout): Locked, 1-dof
//!   rotors integrated here exactly as rapier integrates a body with locked translations
//!   ([`Rotor`]), or rapier bodies on a multibody revolute joint to the ground); viscous torque `-cv_i betad_i` added each
//!   step, or with `drive_coulomb_friction_nm` / `drive_stiction_nm` the implicit stick-slip
//!   friction of [`crate::friction`] (viscous part inside); their (continuous, multi-turn) angle is
//!   `beta_i`.
//! * Guide pulleys (`guide_pulley_radius_m > 0`): the cable wraps them ([`Cable::with_guide`]);
//!   their efficiency scales the drive-side tension with the direction of cable motion.
//!
//! Each [`World::step`]: read the joint coordinates and generalized velocities, evaluate both
//! cables ([`Cable::evaluate`], explicit in the step), apply `sum tau_i e_i` at P (the disk centre) and
//! `sat(u_i) - r_i tau_i - cv_i betad_i` on pulley i, then one rapier step: by default the
//! multibodies' own dynamics alone, exactly as rapier's pipeline computes it ([`Stepper::Direct`],
//! `world/direct.rs`), or the full `PhysicsPipeline::step` ([`Stepper::Pipeline`]).

pub(crate) mod build;
mod direct;
mod pose;

pub use build::{link1_mass_properties, link2_mass_properties};
pub use direct::Stepper;

use crate::cable::{Cable, CableReading};
use crate::convert::{to_na, to_rapier};
use crate::friction::{DriveFriction, FrictionState};
use crate::guide::guide_drive_side_tension;
use ::nalgebra::Vector2;
use build::Engine;
use rapier2d_f64::prelude::{MassProperties, MultibodyIndex, RigidBodyHandle, Rotation, Vector};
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
pub(crate) struct Dof {
    mb: MultibodyIndex,
    link: usize,
    index: usize,
}

/// Drive pulley and motor constants.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Drive {
    damping_nms: f64,
    torque_max_nm: f64,
    inertia_kgm2: f64,
    /// Stick-slip friction (with the viscous term inside); `None`: viscous only, explicit.
    friction: Option<DriveFriction>,
    /// Guide-pulley efficiency `eta` (1: lossless).
    guide_efficiency: f64,
}

/// A drive pulley on a fixed axis (Locked layout), integrated in taut exactly as rapier
/// integrates a free body whose translations are locked (rapier 0.36 staged solver, one
/// island body): per step `dw = (1/J) u h` with the substep `h = dt / n`; per substep
/// `w += dw`, then the linearised rotation `z <- normalize(z (1 + i w h))` of the unit complex
/// `z = (cos, sin)`. The angle is `atan2` of `z` (unwrapped by the world).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rotor {
    rotation: Rotation,
    rate_radps: f64,
    inv_inertia: f64,
    torque_nm: f64,
}

impl Rotor {
    fn new(inertia_kgm2: f64) -> Self {
        Rotor {
            rotation: Rotation::IDENTITY,
            rate_radps: 0.0,
            // the same inverse as rapier's mass properties
            inv_inertia: MassProperties::new(Vector::ZERO, 1.0, inertia_kgm2).inv_principal_inertia,
            torque_nm: 0.0,
        }
    }

    /// One step of `J betadd = torque` in `substeps` substeps of `dt / substeps` (semi-implicit Euler).
    #[inline]
    fn step(&mut self, dt: f64, substeps: usize) {
        let h = dt / substeps as f64;
        let incr = self.inv_inertia * self.torque_nm * h;
        for _ in 0..substeps {
            self.rate_radps += incr;
            let dang = self.rate_radps * h;
            let z = self.rotation;
            self.rotation = Rotation::from_cos_sin_unchecked(z.re - dang * z.im, z.im + dang * z.re);
            self.rotation.normalize_mut();
        }
    }
}

/// The testbed world. Build it with [`World::new`], place it with [`World::start_at_rest`] or
/// [`World::set_arm_state`], advance it with [`World::step`].
pub struct World {
    engine: Engine,
    robot: Robot,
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
    /// Multibody pulley bodies (Shared / Separate layouts; unused for Locked).
    pulleys: [RigidBodyHandle; 2],
    /// Locked layout: the pulleys as 1-dof rotors integrated here ([`Rotor`]), not rapier bodies.
    rotors: [Rotor; 2],
    /// phi1, phi2r.
    arm_dofs: [Dof; 2],
    /// Multibody pulley joints (`None`: Locked layout, a [`Rotor`], see `pulley_unwrap`).
    pulley_dofs: [Option<Dof>; 2],
    /// For locked pulleys: `(last wrapped rotor angle, continuous angle)`; the rotor angle is
    /// wrapped to (-pi, pi], the continuous one is updated after every change of the body.
    pulley_unwrap: [(f64, f64); 2],
    cables: Option<[Cable; 2]>,
    drives: [Drive; 2],
    time_s: f64,
    steps: u64,
    last_cables: [CableReading; 2],
    last_torque_nm: [f64; 2],
    friction_state: [FrictionState; 2],
    last_friction_nm: [f64; 2],
}

impl World {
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

    /// Both cables as evaluated at the start of the last step (the force that acted during it).
    pub fn last_cables(&self) -> &[CableReading; 2] {
        &self.last_cables
    }

    /// The (saturated) motor torques applied during the last step, N m.
    pub fn last_motor_torque_nm(&self) -> [f64; 2] {
        self.last_torque_nm
    }

    /// The drive friction torque of the last step, N m (`f` of `J betadd = u - r tau - f`,
    /// the viscous part included; `cv betad` alone for a drive without dry friction).
    pub fn last_friction_nm(&self) -> [f64; 2] {
        self.last_friction_nm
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
    /// cable forces from the state at the start of the step,
    /// `J_i betadd_i = sat(u_i) - r_i tau_d,i - f_i`, where `tau_d,i` is the drive-side tension
    /// (`tau_i`, or `tau_i / eta` hauling in and `tau_i eta` paying out over a guide pulley of
    /// efficiency `eta`, [`guide_drive_side_tension`]) and `f_i` the drive friction: `cv_i betad_i`
    /// (explicit) without dry friction, else the implicit stick-slip step of
    /// [`crate::friction`]; a drive it holds gets exactly zero speed (its angle does not move).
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
        match self.disk {
            Some((disk, _)) => {
                let disk = &mut self.engine.bodies[disk];
                disk.reset_forces(false);
                disk.add_force(to_rapier(force), false);
            }
            None => {
                // the cable forces act at P on link 2, which carries the payload's mass there: the
                // force at its centre of mass and the moment `(P - G2) x F`, `P - G2 = (z2 - c2) u(phi1 + phi2r)`
                let (sn, cs) = (s.arm.phi1_rad + s.arm.phi2r_rad).sin_cos();
                let moment = (self.z2 - self.c2) * (cs * force.y - sn * force.x);
                let link2 = &mut self.engine.bodies[self.link2];
                link2.reset_forces(false);
                link2.reset_torques(false);
                link2.add_force(to_rapier(force), false);
                link2.add_torque(moment, false);
            }
        }
        let dt = self.engine.params.dt;
        for i in 0..2 {
            let d = self.drives[i];
            let u = motor_torque_nm[i].clamp(-d.torque_max_nm, d.torque_max_nm);
            let r = self.cables.as_ref().map_or(0.0, |c| c[i].radius_m);
            let rate = s.pulley_rate_radps[i];
            let mut tension = s.cables[i].tension_n;
            if d.guide_efficiency != 1.0 {
                tension = guide_drive_side_tension(tension, d.guide_efficiency, r * rate);
            }
            let torque = match d.friction {
                None => {
                    let f = d.damping_nms * rate;
                    self.last_friction_nm[i] = f;
                    u - r * tension - f
                }
                Some(fr) => {
                    let st = fr.step(d.inertia_kgm2, dt, u - r * tension, rate, self.friction_state[i]);
                    self.friction_state[i] = st.state;
                    self.last_friction_nm[i] = st.torque_nm;
                    if st.speed_radps == 0.0 {
                        // held: zero speed and zero net torque, so the step moves nothing
                        self.set_pulley_rate(i, 0.0);
                        0.0
                    } else {
                        u - r * tension - st.torque_nm
                    }
                }
            };
            if self.pulley_dofs[i].is_some() {
                let pulley = &mut self.engine.bodies[self.pulleys[i]];
                pulley.reset_torques(false);
                pulley.add_torque(torque, false);
            } else {
                self.rotors[i].torque_nm = torque;
            }
            self.last_torque_nm[i] = u;
        }
        self.last_cables = s.cables;
        self.engine.step();
        for i in 0..2 {
            if self.pulley_dofs[i].is_none() {
                self.rotors[i].step(dt, self.engine.params.num_solver_iterations);
            }
        }
        self.unwrap_pulleys();
        self.steps += 1;
        self.time_s = self.steps as f64 * self.engine.params.dt;
        &self.last_cables
    }

    /// Mechanical energy of the arm (links, encoder mass, payload disk), J, computed from rapier's
    /// body poses, masses and inertias and the generalized velocities (not from the robot crate):
    /// `sum 1/2 m |v_c|^2 + 1/2 I w^2 + m g y_c`, with `w1 = phi1d`, `w2 = w1 + phi2rd`,
    /// `w3 = w2 + spin`, `v_c` by rigid-body kinematics from O through E and P; with the payload
    /// folded into link 2, the free disk's spin energy `1/2 (M r^2 / 2) w_d^2` is added (`w_d` its
    /// constant absolute spin, set with the arm state).
    pub fn arm_energy_j(&self) -> f64 {
        let b = &self.engine.bodies;
        let w1 = self.coord(self.arm_dofs[0]).1;
        let w2 = w1 + self.coord(self.arm_dofs[1]).1;
        let g = -self.engine.gravity.y;
        let cross = |w: f64, r: Vector2<f64>| Vector2::new(-w * r.y, w * r.x);
        let o = to_na(b[self.link1].translation());
        let e = to_na(b[self.link2].translation());
        let v_e = cross(w1, e - o);
        let mut parts = vec![(self.link1, w1, o, Vector2::zeros()), (self.link2, w2, e, v_e)];
        let mut energy = 0.0;
        match self.disk {
            Some((disk, dof)) => {
                let w3 = w2 + self.coord(dof).1;
                let p = to_na(b[disk].translation());
                parts.push((disk, w3, p, v_e + cross(w2, p - e)));
            }
            None => {
                energy += 0.5 * self.disk_inertia_kgm2 * self.disk_spin_radps * self.disk_spin_radps;
            }
        }
        for (h, w, origin, v_origin) in parts {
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

    /// The TCP as rapier places it (the disk body, or the point `(z2, 0)` of the link-2 body when
    /// the payload is folded), m (for cross-checks of [`World::state`]).
    pub fn disk_position_m(&self) -> Vector2<f64> {
        match self.disk {
            Some((disk, _)) => to_na(self.engine.bodies[disk].translation()),
            None => {
                let pose = self.engine.bodies[self.link2].position();
                to_na(*pose * Vector::new(self.z2, 0.0))
            }
        }
    }

    /// The link-1 and link-2 body angles as rapier poses them (absolute, wrapped), rad.
    pub fn link_body_angles_rad(&self) -> [f64; 2] {
        let b = &self.engine.bodies;
        [b[self.link1].rotation().angle(), b[self.link2].rotation().angle()]
    }
}

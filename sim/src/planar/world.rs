//! The physical world of a point-mass robot of the planar family (issue 14): one dynamic rapier
//! body for the payload (mass `M` from the robot file, gravity `(0, -g)`), `m` elastic unilateral
//! cables from the exits `A_i` to the payload, each wound on its own drive pulley.
//!
//! * Cable `i` is the [`Cable`] of [`crate::cable`] (Kelvin-Voigt, `tau_i = max(0, k_i e_i + c_i ed_i)`
//!   while `e_i > 0`, `k_i = E A / l_free,i`, `l_free,i = l0_i - r_i beta_i`), evaluated at the state at the
//!   start of each physics step (explicit); the force `sum_i tau_i u_i` is applied to the body, and
//!   rapier integrates `M xdd = sum_i tau_i u_i + M g` (semi-implicit Euler, `substeps` substeps).
//! * Drive `i`: a 1-dof rotor `J_i betadd_i = sat(u_i) - r_i tau_i - f_i`, the torque held over
//!   the step and integrated like the Padova world's locked pulleys (per substep `h = dt / n`:
//!   `betad += (torque / J) h`, then `beta += betad h`), on the continuous angle itself (no unit
//!   complex: no wrap to undo). `sat` clamps at `motor_torque_max_nm`. The drive friction `f_i` is
//!   `cv_i betad_i` (explicit) unless the cable has `drive_coulomb_friction_nm` or
//!   `drive_stiction_nm` above 0; then it is the implicit stick-slip step of [`crate::friction`]
//!   (Coulomb `F_c`, breakaway `F_s = max(drive_stiction_nm, F_c)`, viscous `cv_i` inside), as in
//!   the Padova world: a drive it holds gets exactly zero speed and its angle does not move.
//! * [`PlanarWorld::set_drives_locked`] holds every pulley still (an ideal brake), for tests.
//! * No collider, nothing sleeps; the body's rotation carries no torque (all forces act at its centre).

use crate::cable::{Cable, CableReading};
use crate::config::RunConfig;
use crate::convert::{to_na, to_rapier};
use crate::error::SimError;
use crate::friction::{DriveFriction, FrictionState};
use crate::world::build::Engine;
use nalgebra::{DVector, Vector2};
use rapier2d_f64::prelude::{MassProperties, RigidBodyBuilder, RigidBodyHandle, Vector};
use taut_robot::planar::PlanarRobot;

/// One drive pulley with its motor: constants and the rotor state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Drive {
    inertia_kgm2: f64,
    damping_nms: f64,
    torque_max_nm: f64,
    angle_rad: f64,
    rate_radps: f64,
    /// Net torque of the current step, N m.
    torque_nm: f64,
    /// Stick-slip friction (viscous term inside); `None`: viscous only, explicit.
    friction: Option<DriveFriction>,
    friction_state: FrictionState,
}

/// The true state of a planar world at one instant (what no controller may see).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarState {
    pub time_s: f64,
    /// Payload position, m, and velocity, m/s (rapier's body).
    pub x_m: Vector2<f64>,
    pub xd_mps: Vector2<f64>,
    /// `beta_i`, rad (continuous), and `betad_i`, rad/s.
    pub pulley_angle_rad: Vec<f64>,
    pub pulley_rate_radps: Vec<f64>,
    /// Every cable evaluated at this state.
    pub cables: Vec<CableReading>,
}

/// The world of a point-mass planar robot. Build with [`PlanarWorld::new`], place with
/// [`PlanarWorld::start_at_rest`] or [`PlanarWorld::set_payload`], advance with [`PlanarWorld::step`].
pub struct PlanarWorld {
    robot: PlanarRobot,
    engine: Engine,
    payload: RigidBodyHandle,
    cables: Vec<Cable>,
    drives: Vec<Drive>,
    drives_locked: bool,
    substeps: usize,
    time_s: f64,
    steps: u64,
    last_cables: Vec<CableReading>,
    last_torque_nm: Vec<f64>,
    last_friction_nm: Vec<f64>,
}

impl PlanarWorld {
    /// The world of `robot` with the physics settings of `cfg.sim()` (`dt_s`, `substeps`,
    /// `stiffness_scale`, `cable_damping_scale`; the Padova-only keys are not used). The payload
    /// starts at the origin at rest, the pulleys at `beta = 0`, every cable just taut (zero tension).
    ///
    /// Drive friction (`drive_coulomb_friction_nm`, `drive_stiction_nm`) is modelled as in the
    /// Padova world. Guide pulleys are not modelled for this family yet: a cable with
    /// `guide_pulley_radius_m` above 0 or `guide_pulley_efficiency` below 1 is refused with its key.
    pub fn new(robot: &PlanarRobot, cfg: &RunConfig) -> Result<PlanarWorld, SimError> {
        let sim = cfg.sim();
        let p = &robot.params;
        for (i, c) in p.cables.iter().enumerate() {
            for (key, v, off) in [
                ("guide_pulley_radius_m", c.guide_pulley_radius_m, 0.0),
                ("guide_pulley_efficiency", c.guide_pulley_efficiency, 1.0),
            ] {
                if v != off {
                    return Err(SimError::config(
                        &format!("cables[{i}].{key}"),
                        v,
                        format!(
                            "not modelled for kind = \"point_mass\" robots yet: must be {off} (guide pulleys exist for the Padova machine only)"
                        ),
                    ));
                }
            }
        }
        // the Padova world's engine, stepped through rapier's full pipeline (no multibody)
        let mut engine = Engine::new(sim, p.gravity_mps2);
        let mass = p.payload.mass_kg;
        let inertia = 0.5 * mass * p.payload.disk_radius_m.powi(2);
        let payload = engine.bodies.insert(
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(MassProperties::new(Vector::ZERO, mass, inertia))
                .can_sleep(false),
        );
        // a zero-dt step applies the mass properties without simulating anything
        let dt = engine.params.dt;
        engine.params.dt = 0.0;
        engine.step();
        engine.params.dt = dt;
        let cables: Vec<Cable> = p
            .cables
            .iter()
            .map(|c| Cable::from_params(c, sim.stiffness_scale, sim.cable_damping_scale, 0.0))
            .collect();
        let drives = p
            .cables
            .iter()
            .enumerate()
            .map(|(i, c)| {
                // stiction 0: breakaway at the Coulomb level (as the Padova world)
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
                    inertia_kgm2: c.pulley_inertia_kgm2,
                    damping_nms: c.pulley_damping_nms,
                    torque_max_nm: c.motor_torque_max_nm,
                    angle_rad: 0.0,
                    rate_radps: 0.0,
                    torque_nm: 0.0,
                    friction,
                    friction_state: FrictionState::Stick,
                })
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        let m = cables.len();
        let mut world = PlanarWorld {
            robot: robot.clone(),
            engine,
            payload,
            cables,
            drives,
            drives_locked: false,
            substeps: sim.substeps,
            time_s: 0.0,
            steps: 0,
            last_cables: vec![CableReading::default(); m],
            last_torque_nm: vec![0.0; m],
            last_friction_nm: vec![0.0; m],
        };
        world.set_rest_lengths_for_tensions(&vec![0.0; m]);
        Ok(world)
    }

    /// The robot the world was built from.
    pub fn robot(&self) -> &PlanarRobot {
        &self.robot
    }

    /// The number of cables `m`.
    pub fn cable_count(&self) -> usize {
        self.cables.len()
    }

    /// The cables with their rest lengths.
    pub fn cables(&self) -> &[Cable] {
        &self.cables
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

    /// The cables as evaluated at the start of the last step (the forces that acted during it).
    pub fn last_cables(&self) -> &[CableReading] {
        &self.last_cables
    }

    /// The saturated motor torques of the last step, N m.
    pub fn last_motor_torque_nm(&self) -> &[f64] {
        &self.last_torque_nm
    }

    /// The drive friction torque of the last step, N m (`f_i` of
    /// `J_i betadd_i = sat(u_i) - r_i tau_i - f_i`, the viscous part included).
    pub fn last_friction_nm(&self) -> &[f64] {
        &self.last_friction_nm
    }

    /// Hold every pulley still (`true`: an ideal brake, the motor torques are ignored) or release them.
    pub fn set_drives_locked(&mut self, locked: bool) {
        self.drives_locked = locked;
        if locked {
            for d in &mut self.drives {
                d.rate_radps = 0.0;
            }
        }
    }

    /// Payload position, m, and velocity, m/s, from rapier's body.
    #[inline]
    pub fn payload(&self) -> (Vector2<f64>, Vector2<f64>) {
        let b = &self.engine.bodies[self.payload];
        (to_na(b.translation()), to_na(b.linvel()))
    }

    /// Place the payload at `x_m` with velocity `xd_mps`.
    pub fn set_payload(&mut self, x_m: Vector2<f64>, xd_mps: Vector2<f64>) {
        let b = &mut self.engine.bodies[self.payload];
        b.set_translation(to_rapier(x_m), false);
        b.set_linvel(to_rapier(xd_mps), false);
        b.set_angvel(0.0, false);
        self.refresh_cables();
    }

    /// Set every pulley angle, rad, and rate, rad/s.
    pub fn set_pulleys(&mut self, angle_rad: &[f64], rate_radps: &[f64]) {
        for (i, d) in self.drives.iter_mut().enumerate() {
            d.angle_rad = angle_rad[i];
            d.rate_radps = rate_radps[i];
        }
        self.refresh_cables();
    }

    /// Choose every `l0_i` so that the cables carry `tension_n` statically at the current payload
    /// position and pulley angles: `l0_i = (l_i + l_route,i) / (1 + tau_i / (E A)) + r_i beta_i`.
    pub fn set_rest_lengths_for_tensions(&mut self, tension_n: &[f64]) {
        let x = self.payload().0;
        for (i, c) in self.cables.iter_mut().enumerate() {
            let l = c.geometry(x).0;
            c.rest_length_m = c.free_length_for(l, tension_n[i]) + c.radius_m * self.drives[i].angle_rad;
        }
        self.refresh_cables();
    }

    fn refresh_cables(&mut self) {
        let (x, xd) = self.payload();
        for (i, c) in self.cables.iter().enumerate() {
            let d = &self.drives[i];
            self.last_cables[i] = c.evaluate(x, xd, d.angle_rad, d.rate_radps);
        }
    }

    /// Static equilibrium at `x0`: payload at rest there, pulleys at `beta = 0` at rest, rest
    /// lengths chosen so that the cables carry the tensions `T = distribute(x0, -M g)` of the robot's
    /// tension distribution (which balance gravity: `W(x0) T = -M g`). Returns `T`, N, and the
    /// holding torques `r_i T_i`, N m.
    pub fn start_at_rest(&mut self, x0: Vector2<f64>) -> Result<(DVector<f64>, Vec<f64>), SimError> {
        let w = self.robot.required_wrench(Vector2::zeros());
        let t = self.robot.distribute(x0, w).map_err(|e| {
            SimError::Reference(format!(
                "start point ({:.4}, {:.4}) m is outside the static equilibrium workspace: {e}",
                x0.x, x0.y
            ))
        })?;
        let m = self.cable_count();
        self.set_payload(x0, Vector2::zeros());
        self.set_pulleys(&vec![0.0; m], &vec![0.0; m]);
        self.set_rest_lengths_for_tensions(t.as_slice());
        let hold = (0..m).map(|i| self.cables[i].radius_m * t[i]).collect();
        Ok((t, hold))
    }

    /// The true state (allocates; [`PlanarWorld::step`] does not).
    pub fn state(&self) -> PlanarState {
        let (x, xd) = self.payload();
        let cables = self
            .cables
            .iter()
            .zip(&self.drives)
            .map(|(c, d)| c.evaluate(x, xd, d.angle_rad, d.rate_radps))
            .collect();
        PlanarState {
            time_s: self.time_s,
            x_m: x,
            xd_mps: xd,
            pulley_angle_rad: self.drives.iter().map(|d| d.angle_rad).collect(),
            pulley_rate_radps: self.drives.iter().map(|d| d.rate_radps).collect(),
            cables,
        }
    }

    /// One physics step with motor torques `u_i` (saturated here at `motor_torque_max_nm`): every
    /// cable evaluated at the state at the start of the step, `sum_i tau_i u_i` applied to the
    /// payload body, `J_i betadd_i = sat(u_i) - r_i tau_i - cv_i betad_i` on each rotor (unless the
    /// drives are locked), then one rapier step and the rotors' substeps. Returns the cables as
    /// evaluated for this step.
    #[inline]
    pub fn step(&mut self, motor_torque_nm: &[f64]) -> &[CableReading] {
        let (x, xd) = self.payload();
        let dt = self.engine.params.dt;
        let mut force = Vector2::zeros();
        for (i, c) in self.cables.iter().enumerate() {
            let d = &mut self.drives[i];
            let r = c.evaluate(x, xd, d.angle_rad, d.rate_radps);
            force += r.tension_n * r.unit;
            let u = motor_torque_nm[i].clamp(-d.torque_max_nm, d.torque_max_nm);
            let load = u - c.radius_m * r.tension_n;
            d.torque_nm = match d.friction {
                None => {
                    let f = d.damping_nms * d.rate_radps;
                    self.last_friction_nm[i] = f;
                    load - f
                }
                Some(fr) if !self.drives_locked => {
                    let st = fr.step(d.inertia_kgm2, dt, load, d.rate_radps, d.friction_state);
                    d.friction_state = st.state;
                    self.last_friction_nm[i] = st.torque_nm;
                    if st.speed_radps == 0.0 {
                        // held: zero speed and zero net torque, so the step moves nothing
                        d.rate_radps = 0.0;
                        0.0
                    } else {
                        load - st.torque_nm
                    }
                }
                Some(_) => 0.0,
            };
            self.last_torque_nm[i] = u;
            self.last_cables[i] = r;
        }
        let b = &mut self.engine.bodies[self.payload];
        b.reset_forces(false);
        b.add_force(to_rapier(force), false);
        self.engine.step();
        if !self.drives_locked {
            let n = self.substeps;
            let h = dt / n as f64;
            for d in &mut self.drives {
                let incr = d.torque_nm / d.inertia_kgm2 * h;
                for _ in 0..n {
                    d.rate_radps += incr;
                    d.angle_rad += d.rate_radps * h;
                }
            }
        }
        self.steps += 1;
        self.time_s = self.steps as f64 * dt;
        &self.last_cables
    }

    /// Mechanical energy, J: `1/2 M |xd|^2 + M g y + sum_i 1/2 J_i betad_i^2 + sum_i 1/2 k_i e_i^2`
    /// (`e_i > 0` only; `k_i = E A / l_free,i`), the elastic term being the potential of the spring
    /// part of `tau_i` (exact while `l_free,i` is constant, i.e. with the drives locked).
    pub fn energy_j(&self) -> f64 {
        let (x, xd) = self.payload();
        let p = &self.robot.params;
        let mass = p.payload.mass_kg;
        let mut e = 0.5 * mass * xd.norm_squared() + mass * p.gravity_mps2 * x.y;
        for (c, d) in self.cables.iter().zip(&self.drives) {
            e += 0.5 * d.inertia_kgm2 * d.rate_radps * d.rate_radps;
            let r = c.evaluate(x, xd, d.angle_rad, d.rate_radps);
            if r.stretch_m > 0.0 {
                e += 0.5 * c.axial_rigidity_n / r.free_length_m * r.stretch_m * r.stretch_m;
            }
        }
        e
    }
}

//! The run loop of a point-mass planar robot: world, motor encoders and controller in the loop,
//! statistics, and every control tick as a [`PlanarTickSample`] in the result.

use crate::actuator::{Delay, FirstOrderLag};
use crate::config::RunConfig;
use crate::error::SimError;
use crate::planar::control::{PlanarController, PlanarSensors};
use crate::planar::world::PlanarWorld;
use crate::recorder::SlackEvent;
use nalgebra::Vector2;
use serde::Serialize;
use std::time::Instant;
use taut_robot::planar::PlanarRobot;
use taut_robot::Reference;

/// One control tick of a planar run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanarTickSample {
    pub time_s: f64,
    pub planned_x_m: Vector2<f64>,
    pub planned_xd_mps: Vector2<f64>,
    pub true_x_m: Vector2<f64>,
    pub true_xd_mps: Vector2<f64>,
    /// The observer's payload estimate, m.
    pub estimated_x_m: Vector2<f64>,
    /// True cable tensions at the tick, N (one per cable).
    pub tension_n: Vec<f64>,
    /// Commanded tensions `T_c`, N.
    pub commanded_tension_n: Vec<f64>,
    /// Planned tensions `T_d`, N.
    pub planned_tension_n: Vec<f64>,
    /// Motor torques applied until the next tick (the command of `sim.actuation_delay_ticks`
    /// ticks ago, saturated), N m.
    pub motor_torque_nm: Vec<f64>,
    /// Torques the drives deliver at the tick (the current loop's output, `= motor_torque_nm` of
    /// the tick before without a lag), N m.
    pub drive_torque_nm: Vec<f64>,
    /// Drive friction torques of the last physics step, N m (`f_i`, viscous part included).
    pub friction_torque_nm: Vec<f64>,
    /// True pulley angles, rad.
    pub pulley_angle_rad: Vec<f64>,
    /// Cables transmitting no force at the tick.
    pub slack: Vec<bool>,
}

/// What a planar run measured (serialised without the samples, e.g. for `--json`).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct PlanarRunResult {
    pub steps: u64,
    pub control_ticks: u64,
    pub sim_time_s: f64,
    pub motion_duration_s: f64,
    pub wall_s: f64,
    pub us_per_step: f64,
    /// `max_k |x_d(t_k) - x(t_k)|` over the control ticks, m.
    pub tracking_error_max_m: f64,
    pub tracking_error_rms_m: f64,
    pub time_of_max_error_s: f64,
    /// `|x_d(t_end) - x(t_end)|`, m.
    pub final_error_m: f64,
    /// Per cable, over every physics step, N.
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    /// Slack intervals per cable (`cable` 1-based), over every physics step, sorted by start.
    pub slack_events: Vec<SlackEvent>,
    /// Per drive, `max |u_i|` applied, N m.
    pub torque_max_nm: Vec<f64>,
    /// Ticks where some commanded torque exceeded the motor limit.
    pub saturated_ticks: u64,
    /// Ticks where the tension distribution found no tensions in the bounds for the commanded wrench.
    pub distribution_failed_ticks: u64,
    /// Every control tick (not serialised).
    #[serde(skip)]
    pub samples: Vec<PlanarTickSample>,
}

impl PlanarRunResult {
    /// The result with the wall-clock fields zeroed (for comparing runs: the rest is deterministic).
    pub fn without_timing(&self) -> PlanarRunResult {
        PlanarRunResult {
            wall_s: 0.0,
            us_per_step: 0.0,
            ..self.clone()
        }
    }
}

/// Tension extremes and slack intervals over physics steps.
struct CableStats {
    t_min: Vec<f64>,
    t_max: Vec<f64>,
    slack_since: Vec<Option<f64>>,
    events: Vec<SlackEvent>,
}

impl CableStats {
    fn new(m: usize) -> Self {
        CableStats {
            t_min: vec![f64::INFINITY; m],
            t_max: vec![f64::NEG_INFINITY; m],
            slack_since: vec![None; m],
            events: Vec::new(),
        }
    }

    #[inline]
    fn record(&mut self, time_s: f64, i: usize, tension_n: f64, slack: bool) {
        self.t_min[i] = self.t_min[i].min(tension_n);
        self.t_max[i] = self.t_max[i].max(tension_n);
        match (slack, self.slack_since[i]) {
            (true, None) => self.slack_since[i] = Some(time_s),
            (false, Some(_)) => self.end(i, time_s),
            _ => {}
        }
    }

    fn end(&mut self, i: usize, end_s: f64) {
        if let Some(start_s) = self.slack_since[i].take() {
            self.events.push(SlackEvent {
                cable: i + 1,
                start_s,
                duration_s: end_s - start_s,
            });
        }
    }
}

/// Refuse the run settings a point-mass run does not model. Every key of `[sim]` and
/// `[controller]` is modelled or (documented) ignored today, so nothing is refused here:
/// `sim.actuation_delay_ticks`, `sim.torque_time_constant_s`, `controller.ki_per_s3`,
/// `controller.friction_compensation_nm` and `controller.delay_compensation_s` act as for the
/// Padova machine. (What stays refused is in the robot file: guide pulleys,
/// [`PlanarWorld::new`].) Kept so that callers keep one place to check.
pub fn check_planar_config(cfg: &RunConfig) -> Result<(), SimError> {
    let _ = cfg;
    Ok(())
}

/// Run `reference` on the point-mass robot `robot`, controlled with `robot` as its model:
/// [`simulate_planar_plant`] with the same robot for both.
pub fn simulate_planar(
    robot: &PlanarRobot,
    reference: &dyn Reference,
    cfg: &RunConfig,
) -> Result<PlanarRunResult, SimError> {
    simulate_planar_plant(robot, robot, reference, cfg)
}

/// Run `reference` on the world and encoders built from `plant`, with the controller built from
/// `model` (the nominal robot: it never sees `plant`): start in static equilibrium of the plant at
/// the reference's start ([`PlanarWorld::start_at_rest`]), simulate its duration plus
/// `cfg.sim().settle_s`, control at `cfg.sim().control_rate_hz` with zero-order hold of the motor
/// torques ([`PlanarController`], calibrated with its own model), encoders as `[sensors]` says
/// ([`PlanarSensors`]). The command is delayed by `sim.actuation_delay_ticks` periods
/// ([`Delay`], one per drive; the plant's static holding torques act until the first delayed
/// command arrives) and passed through the current loop `tau yd = u - y`
/// (`sim.torque_time_constant_s`, [`FirstOrderLag`], every physics step); the motor limit is the
/// plant's. `pulley_layout` and `payload_joint` are the same physics for a point mass on rotors
/// and are ignored, as are the link-encoder keys (`motor_encoder_fusion`,
/// `fusion_time_constant_s`, `link_noise_counts`: there are no link encoders). The plant and the
/// model must have the same number of cables.
pub fn simulate_planar_plant(
    plant: &PlanarRobot,
    model: &PlanarRobot,
    reference: &dyn Reference,
    cfg: &RunConfig,
) -> Result<PlanarRunResult, SimError> {
    check_planar_config(cfg)?;
    let duration = reference.duration_s();
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(SimError::Reference(format!(
            "duration {duration} s must be a finite number >= 0"
        )));
    }
    if plant.cable_count() != model.cable_count() {
        return Err(SimError::config(
            "plant cables",
            plant.cable_count(),
            format!(
                "the plant must have as many cables as the controller's model ({})",
                model.cable_count()
            ),
        ));
    }
    let start = reference.start_m();
    let mut world = PlanarWorld::new(plant, cfg)?;
    let (_, mut torque) = world.start_at_rest(start)?;
    let m = world.cable_count();
    let s0 = world.state();
    let mut sensors = PlanarSensors::new(plant, cfg.sensors(), &s0.pulley_angle_rad);
    let mut controller = PlanarController::new(model, cfg, start)?;
    let limit: Vec<f64> = plant
        .params
        .cables
        .iter()
        .map(|c| c.motor_torque_max_nm)
        .collect();

    let sim = cfg.sim();
    // the static holding torques act until the first delayed command arrives
    let mut delay: Vec<Delay<f64>> = torque
        .iter()
        .map(|&u| Delay::new(sim.actuation_delay_ticks, u))
        .collect();
    let mut lag = torque
        .iter()
        .map(|&u| FirstOrderLag::new(sim.torque_time_constant_s, sim.dt_s, u))
        .collect::<Result<Vec<_>, SimError>>()?;
    let mut drive = vec![0.0; m];
    let per_tick = sim.steps_per_tick();
    let tick_s = per_tick as f64 * sim.dt_s;
    let total_s = duration + sim.settle_s;
    let ticks = ((total_s / tick_s) * (1.0 - 1e-12)).ceil().max(0.0) as u64;
    let mut cs = CableStats::new(m);
    let (mut err_max, mut err_sq, mut err_time) = (0.0f64, 0.0, 0.0);
    let mut torque_max = vec![0.0f64; m];
    let (mut saturated, mut failed) = (0u64, 0u64);
    let mut samples = Vec::with_capacity(ticks as usize + 1);
    let wall = Instant::now();

    for k in 0..=ticks {
        let s = world.state();
        if !(s.x_m.iter().chain(&s.xd_mps).all(|v| v.is_finite())
            && s.pulley_angle_rad
                .iter()
                .chain(&s.pulley_rate_radps)
                .all(|v| v.is_finite()))
        {
            return Err(SimError::Diverged {
                time_s: s.time_s,
                what: "non-finite payload or pulley state".into(),
            });
        }
        let meas = sensors.read(&s);
        let out = controller.update(s.time_s, reference, &meas);
        let last = k == ticks;
        if !last {
            for (i, d) in delay.iter_mut().enumerate() {
                torque[i] = d.push(out.torque_nm[i]);
            }
        }
        failed += out.distribution_failed as u64;
        let applied: Vec<f64> = (0..m).map(|i| torque[i].clamp(-limit[i], limit[i])).collect();
        if applied != torque {
            saturated += 1;
        }
        let err = (out.planned.x_m - s.x_m).norm();
        if err > err_max {
            err_max = err;
            err_time = s.time_s;
        }
        err_sq += err * err;
        for (mx, u) in torque_max.iter_mut().zip(&applied) {
            *mx = mx.max(u.abs());
        }
        samples.push(PlanarTickSample {
            time_s: s.time_s,
            planned_x_m: out.planned.x_m,
            planned_xd_mps: out.planned.xd_mps,
            true_x_m: s.x_m,
            true_xd_mps: s.xd_mps,
            estimated_x_m: out.estimated_x_m,
            tension_n: s.cables.iter().map(|c| c.tension_n).collect(),
            commanded_tension_n: out.commanded_tension_n,
            planned_tension_n: out.planned_tension_n,
            motor_torque_nm: applied.clone(),
            drive_torque_nm: lag.iter().map(|l| l.output()).collect(),
            friction_torque_nm: world.last_friction_nm().to_vec(),
            pulley_angle_rad: s.pulley_angle_rad.clone(),
            slack: s.cables.iter().map(|c| c.slack).collect(),
        });
        if last {
            for (i, c) in s.cables.iter().enumerate() {
                cs.record(s.time_s, i, c.tension_n, c.slack);
            }
            break;
        }
        for _ in 0..per_tick {
            let t = world.time_s();
            for (i, l) in lag.iter_mut().enumerate() {
                drive[i] = l.step(applied[i]);
            }
            let c = world.step(&drive);
            for (i, r) in c.iter().enumerate() {
                cs.record(t, i, r.tension_n, r.slack);
            }
        }
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let (x_end, _) = world.payload();
    let end_s = world.time_s();
    for i in 0..m {
        cs.end(i, end_s);
    }
    cs.events
        .sort_by(|a, b| a.start_s.total_cmp(&b.start_s).then(a.cable.cmp(&b.cable)));
    let n = samples.len().max(1) as f64;
    let steps = world.steps();
    Ok(PlanarRunResult {
        steps,
        control_ticks: ticks,
        sim_time_s: end_s,
        motion_duration_s: duration,
        wall_s,
        us_per_step: wall_s * 1e6 / steps.max(1) as f64,
        tracking_error_max_m: err_max,
        tracking_error_rms_m: (err_sq / n).sqrt(),
        time_of_max_error_s: err_time,
        final_error_m: (reference.reference_at(end_s).x_m - x_end).norm(),
        tension_min_n: cs.t_min,
        tension_max_n: cs.t_max,
        slack_events: cs.events,
        torque_max_nm: torque_max,
        saturated_ticks: saturated,
        distribution_failed_ticks: failed,
        samples,
    })
}

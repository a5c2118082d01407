//! The run loop, one for every robot: world, sensors and controller in the loop, statistics and
//! telemetry streamed to a [`Recorder`] tick by tick (nothing of the run is kept but its
//! statistics and slack intervals; nothing is allocated per tick).

use crate::actuator::{Delay, FirstOrderLag};
use crate::config::{check_for_robot, RunConfig};
use crate::controller::{
    chain_model, joint_reference, BodyController, ChainController, ControlOutput, Controller,
};
use crate::error::SimError;
use crate::recorder::{Recorder, TickSample};
use crate::result::RunResult;
use crate::rig_estimate::TensionEstimator;
use crate::sensors::{Measurement, Sensors};
use crate::stats::Stats;
use crate::world::World;
use std::time::Instant;
use taut_robot::{Reference, Robot};

/// Most physics steps one run may take (about 8 h of wall time at 3 us per step): a reference
/// or settle time longer than that is refused before the run starts ([`planned_steps`]).
pub const MAX_STEPS: u64 = 10_000_000_000;

/// The control ticks and physics steps a run of `reference` with `cfg` takes: `ceil((duration +
/// settle_s) / T)` ticks of `steps_per_tick` steps. An error if the reference's duration is not a
/// finite number >= 0 or the run would exceed [`MAX_STEPS`].
pub fn planned_steps(reference: &dyn Reference, cfg: &RunConfig) -> Result<(u64, u64), SimError> {
    let duration = reference.duration_s();
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(SimError::Reference(format!(
            "duration {duration} s must be a finite number >= 0"
        )));
    }
    let sim = cfg.sim();
    let per_tick = sim.steps_per_tick();
    let tick_s = per_tick as f64 * sim.dt_s;
    let total_s = duration + sim.settle_s;
    let ticks = ((total_s / tick_s) * (1.0 - 1e-12)).ceil().max(0.0);
    let steps = ticks * per_tick as f64;
    if steps > MAX_STEPS as f64 {
        return Err(SimError::config(
            "sim.dt_s",
            sim.dt_s,
            format!(
                "the run ({duration} s of motion + sim.settle_s = {} s) would take {steps:.3e} physics steps, \
                 more than the cap of {MAX_STEPS:.0e}: use a larger sim.dt_s or a shorter run",
                sim.settle_s
            ),
        ));
    }
    Ok((ticks as u64, ticks as u64 * per_tick as u64))
}

/// Run `reference` on the testbed built from `true_robot`, controlled with `true_robot` as its
/// model: [`simulate_plant`] with the same robot for both.
pub fn simulate(
    true_robot: &Robot,
    reference: &dyn Reference,
    cfg: &RunConfig,
    recorder: &mut dyn Recorder,
) -> Result<RunResult, SimError> {
    simulate_plant(true_robot, true_robot, reference, cfg, recorder)
}

/// The plant and the model must be the same kind of machine: as many cables, an arm in both or
/// in neither.
fn check_plant(plant: &Robot, model: &Robot) -> Result<(), SimError> {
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
    if plant.arm().is_some() != model.arm().is_some() {
        let has = |r: &Robot| if r.arm().is_some() { "has" } else { "has no" };
        return Err(SimError::config(
            "plant arm",
            has(plant),
            format!(
                "the plant {} [arm] and the controller's model {}: both must, or neither",
                has(plant),
                has(model)
            ),
        ));
    }
    if plant.params.chain.is_some() != model.params.chain.is_some() {
        let has = |r: &Robot| if r.params.chain.is_some() { "has" } else { "has no" };
        return Err(SimError::config(
            "plant chain",
            has(plant),
            format!(
                "the plant {} [chain] and the controller's model {}: both must, or neither",
                has(plant),
                has(model)
            ),
        ));
    }
    if plant.body().is_some() != model.body().is_some() {
        let has = |r: &Robot| {
            if r.body().is_some() {
                "carries a rigid body"
            } else {
                "carries a point"
            }
        };
        return Err(SimError::config(
            "plant payload",
            has(plant),
            format!(
                "the plant {} and the controller's model {}: both must carry the same kind of payload",
                has(plant),
                has(model)
            ),
        ));
    }
    Ok(())
}

/// The controller of the run: the point law, or the pose-space law of a rigid body.
enum Control {
    Point(Box<Controller>),
    Body(Box<BodyController>),
    Chain(Box<ChainController>),
}

impl Control {
    fn update(
        &mut self,
        time_s: f64,
        r: &dyn Reference,
        m: &Measurement,
    ) -> Result<&ControlOutput, SimError> {
        match self {
            Control::Point(c) => c.update(time_s, r, m),
            Control::Body(c) => c.update(time_s, r, m),
            Control::Chain(c) => c.update(time_s, r, m),
        }
    }
}

/// Run `reference` on the testbed (world and encoders) built from `plant`, with the controller
/// built from `model` (the nominal robot: it never sees `plant`): start in static equilibrium at
/// the reference's start, simulate its duration plus `cfg.sim().settle_s`, control at
/// `cfg.sim().control_rate_hz` with zero-order hold, the command delayed by
/// `sim.actuation_delay_ticks` periods and passed through the current loop
/// (`sim.torque_time_constant_s`, every physics step), and report every tick to `recorder`
/// (asked at every tick whether to stop). The run keys must mean something for the robot
/// ([`check_for_robot`]); plant and model must have the same cables, both an arm or neither,
/// both a rigid-body payload or neither. A rigid body starts at rest at the reference's pose at
/// `t = 0` ([`World::start_pose_at_rest`]) and is controlled in pose space
/// ([`BodyController`]); its orientation, reference and error fill the samples' and the result's
/// orientation fields. A passive chain starts at rest at its inverse kinematics of the
/// reference's pose at `t = 0` ([`World::start_chain_at_rest`]) and is controlled in joint space
/// ([`ChainController`]); its coordinates fill the samples' joint fields and
/// `joint_error_max_rad`.
pub fn simulate_plant(
    plant: &Robot,
    model: &Robot,
    reference: &dyn Reference,
    cfg: &RunConfig,
    recorder: &mut dyn Recorder,
) -> Result<RunResult, SimError> {
    check_plant(plant, model)?;
    check_for_robot(cfg, plant)?;
    let (ticks, _) = planned_steps(reference, cfg)?;
    let duration = reference.duration_s();
    let start = reference.start_m();
    let m = plant.cable_count();
    let mut world = World::new(plant, cfg, true)?;
    let (mut torque, mut controller) = if plant.params.chain.is_some() {
        // each side's own inverse kinematics of the reference's start
        let s0 = reference.reference_at(0.0);
        let q_plant = joint_reference(&chain_model(plant)?, &s0, 0.0)?[0].clone();
        let q_model = joint_reference(&chain_model(model)?, &s0, 0.0)?[0].clone();
        let torque = world.start_chain_at_rest(q_plant.as_slice())?;
        (
            torque,
            Control::Chain(Box::new(ChainController::new(model, cfg, &q_model)?)),
        )
    } else if plant.body().is_some() {
        let q0 = reference.reference_at(0.0).pose()[0];
        let torque = world.start_pose_at_rest(q0)?;
        (
            torque,
            Control::Body(Box::new(BodyController::new(model, cfg, q0)?)),
        )
    } else {
        let torque = world.start_at_rest(start)?;
        (
            torque,
            Control::Point(Box::new(Controller::new(model, cfg, start)?)),
        )
    };
    let s0 = world.state();
    let mut meas = Measurement::of(s0);
    let mut sensors = Sensors::new(plant, cfg.sensors(), &meas);
    let mut rig = TensionEstimator::new(model, cfg.sim().control_rate_hz, cfg.sensors().estimate_filter_hz)?;
    let torque_limit: Vec<f64> = plant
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
    let tau_s = sim.torque_time_constant_s;
    let mut lag = torque
        .iter()
        .map(|&u| FirstOrderLag::new(tau_s, sim.dt_s, u))
        .collect::<Result<Vec<_>, SimError>>()?;
    let per_tick = sim.steps_per_tick();
    let mut st = Stats::new(m);
    let mut sample = TickSample {
        tension_mean_n: s0.cables.iter().map(|c| c.tension_n).collect(),
        ..TickSample::default()
    };
    let mut applied = vec![0.0; m];
    let mut drive = vec![0.0; m];
    let mut sum = vec![0.0; m];
    let mut joint_max: f64 = 0.0;
    let wall = Instant::now();

    for k in 0..=ticks {
        let s = world.state();
        if !s.is_finite() {
            return Err(SimError::Diverged {
                time_s: s.time_s,
                what: "non-finite payload, arm or pulley state".into(),
            });
        }
        sensors.read_into(s, &mut meas);
        let out = controller.update(s.time_s, reference, &meas)?;
        let last = k == ticks;
        if !last {
            for (i, d) in delay.iter_mut().enumerate() {
                torque[i] = d.push(out.torque_nm[i]);
            }
        }
        for i in 0..m {
            applied[i] = torque[i].clamp(-torque_limit[i], torque_limit[i]);
        }
        if applied != torque {
            st.saturated += 1;
        }
        st.failed += u64::from(out.distribution_failed);
        let err = (out.planned.x_m - s.x_m).norm();
        let enc = (out.planned.x_m - out.encoder_x_m).norm();
        st.errors(s.time_s, err, enc);
        for (mx, u) in st.torque_max.iter_mut().zip(&applied) {
            *mx = mx.max(u.abs());
        }
        fill_sample(&mut sample, s, out, &applied, &lag, world.last_friction_nm());
        if let Some(e) = sample.orientation_error_rad {
            st.orientation(s.time_s, e);
        }
        for e in &sample.joint_error_rad {
            joint_max = joint_max.max(e.abs());
        }
        sample.motor_encoder_rad.clone_from(&meas.pulley_angle_rad);
        let estimate = rig.update(&meas.pulley_angle_rad, &applied);
        sample.estimated_tension_n.clear();
        sample.estimated_tension_n.extend_from_slice(estimate);
        st.estimates(s.time_s, &sample.estimated_tension_n, &sample.tension_n);
        sensors.counts_into(
            &meas,
            &mut sample.motor_encoder_counts,
            &mut sample.link_encoder_counts,
        );
        sample.joint_encoder_counts.clone_from(&meas.joint_counts);
        recorder.tick(&sample);
        if recorder.stop_requested() {
            return Err(SimError::Interrupted { time_s: s.time_s });
        }
        if last {
            st.cables(s.time_s, &s.cables, recorder);
            break;
        }
        sum.fill(0.0);
        for _ in 0..per_tick {
            let t = world.time_s();
            for ((d, l), u) in drive.iter_mut().zip(lag.iter_mut()).zip(&applied) {
                *d = l.step(*u);
            }
            let c = world.step(&drive);
            for (total, r) in sum.iter_mut().zip(c) {
                *total += r.tension_n;
            }
            st.cables(t, c, recorder);
        }
        for (mean, total) in sample.tension_mean_n.iter_mut().zip(&sum) {
            *mean = total / per_tick as f64;
        }
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let end = world.state();
    st.close_slack(end.time_s, recorder);
    let n = st.samples.max(1) as f64;
    let steps = world.steps();
    let (t_min, t_max, t_min_at, t_max_at) = st.extremes();
    let result = RunResult {
        steps,
        control_ticks: ticks,
        sim_time_s: end.time_s,
        motion_duration_s: duration,
        wall_s,
        real_time_factor: if wall_s > 0.0 {
            end.time_s / wall_s
        } else {
            f64::INFINITY
        },
        us_per_step: wall_s * 1e6 / steps.max(1) as f64,
        tracking_error_max_m: st.err_max,
        tracking_error_rms_m: (st.err_sq / n).sqrt(),
        time_of_max_error_s: st.err_time,
        encoder_tracking_error_max_m: st.enc_max,
        encoder_tracking_error_rms_m: (st.enc_sq / n).sqrt(),
        final_error_m: (reference.reference_at(end.time_s).x_m - end.x_m).norm(),
        tension_min_n: t_min,
        tension_max_n: t_max,
        time_of_tension_min_s: t_min_at,
        time_of_tension_max_s: t_max_at,
        slack_events: st.slack_events,
        torque_max_nm: st.torque_max,
        saturated_ticks: st.saturated,
        distribution_failed_ticks: st.failed,
        estimated_tension_min_n: st.estimate_min,
        time_of_estimated_tension_min_s: st.estimate_min_at,
        estimated_tension_error_max_n: st.estimate_err,
        orientation_error_max_rad: end.body.map(|_| st.orient_max),
        orientation_error_rms_rad: end.body.map(|_| (st.orient_sq / n).sqrt()),
        time_of_max_orientation_error_s: end.body.map(|_| st.orient_time),
        joint_error_max_rad: end.chain.as_ref().map(|_| joint_max),
    };
    recorder.finish(&result);
    Ok(result)
}

/// Refill the loop's sample in place for the tick of state `s` (its vectors keep their storage;
/// `tension_mean_n` is the loop's own, filled after each control period).
fn fill_sample(
    sample: &mut TickSample,
    s: &crate::world::TrueState,
    out: &crate::controller::ControlOutput,
    applied: &[f64],
    lag: &[FirstOrderLag],
    friction_nm: &[f64],
) {
    sample.time_s = s.time_s;
    sample.planned_x_m = out.planned.x_m;
    sample.planned_xd_mps = out.planned.xd_mps;
    sample.true_x_m = s.x_m;
    sample.true_xd_mps = s.xd_mps;
    sample.encoder_x_m = out.encoder_x_m;
    sample.estimated_xd_mps = out.estimated_xd_mps;
    let m = s.cables.len();
    for v in [
        &mut sample.tension_n,
        &mut sample.commanded_tension_n,
        &mut sample.planned_tension_n,
        &mut sample.motor_torque_nm,
        &mut sample.pulley_angle_rad,
        &mut sample.drive_torque_nm,
        &mut sample.friction_torque_nm,
        &mut sample.wrap_angle_rad,
    ] {
        v.resize(m, 0.0);
    }
    sample.slack.resize(m, false);
    for (i, c) in s.cables.iter().enumerate() {
        sample.tension_n[i] = c.tension_n;
        sample.wrap_angle_rad[i] = c.wrap_angle_rad;
        sample.slack[i] = c.slack;
        sample.drive_torque_nm[i] = lag[i].output();
    }
    sample
        .commanded_tension_n
        .copy_from_slice(&out.commanded_tension_n);
    sample.planned_tension_n.copy_from_slice(&out.planned_tension_n);
    sample.motor_torque_nm.copy_from_slice(applied);
    sample.pulley_angle_rad.copy_from_slice(&s.pulley_angle_rad);
    sample.friction_torque_nm.copy_from_slice(friction_nm);
    sample.arm = s.arm;
    let body = s.body.map(|b| (b.phi_rad, out.planned.phi_rad));
    sample.orientation_rad = body.map(|b| b.0);
    sample.planned_orientation_rad = body.map(|b| b.1);
    sample.orientation_error_rad = body.map(|b| b.1 - b.0);
    sample.joint_rad.clear();
    sample.planned_joint_rad.clear();
    sample.joint_error_rad.clear();
    if let Some(c) = &s.chain {
        sample.joint_rad.extend_from_slice(&c.q_rad);
        sample.planned_joint_rad.extend_from_slice(&out.planned_joint_rad);
        let errors = out.planned_joint_rad.iter().zip(&c.q_rad).map(|(p, q)| p - q);
        sample.joint_error_rad.extend(errors);
    }
}

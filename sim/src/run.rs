//! The run loop: world, sensors and controller in the loop, statistics, telemetry.

use crate::actuator::{Delay, FirstOrderLag};
use crate::config::RunConfig;
use crate::controller::Controller;
use crate::error::SimError;
use crate::recorder::{Recorder, SimEvent, SlackEvent, TickSample};
use crate::result::RunResult;
use crate::sensors::{Measurement, Sensors};
use crate::world::{TrueState, World};
use std::time::Instant;
use taut_robot::{Reference, Robot};

/// Running statistics.
struct Stats {
    err_max: f64,
    err_sq: f64,
    err_time: f64,
    enc_max: f64,
    enc_sq: f64,
    samples: u64,
    t_min: [f64; 2],
    t_max: [f64; 2],
    t_min_at: [f64; 2],
    t_max_at: [f64; 2],
    torque_max: [f64; 2],
    saturated: u64,
    slack_since: [Option<f64>; 2],
    slack_events: Vec<SlackEvent>,
}

impl Stats {
    fn new() -> Self {
        Stats {
            err_max: 0.0,
            err_sq: 0.0,
            err_time: 0.0,
            enc_max: 0.0,
            enc_sq: 0.0,
            samples: 0,
            t_min: [f64::INFINITY; 2],
            t_max: [f64::NEG_INFINITY; 2],
            t_min_at: [0.0; 2],
            t_max_at: [0.0; 2],
            torque_max: [0.0; 2],
            saturated: 0,
            slack_since: [None; 2],
            slack_events: Vec::new(),
        }
    }

    #[inline]
    fn cables(&mut self, time_s: f64, tension: [f64; 2], slack: [bool; 2], recorder: &mut dyn Recorder) {
        for i in 0..2 {
            let v = tension[i];
            if v < self.t_min[i] {
                self.t_min[i] = v;
                self.t_min_at[i] = time_s;
            }
            if v > self.t_max[i] {
                self.t_max[i] = v;
                self.t_max_at[i] = time_s;
            }
            match (slack[i], self.slack_since[i]) {
                (true, None) => {
                    self.slack_since[i] = Some(time_s);
                    recorder.event(&SimEvent::SlackStart { cable: i + 1, time_s });
                }
                (false, Some(_)) => self.end_slack(i, time_s, recorder),
                _ => {}
            }
        }
    }

    /// End the slack interval of cable `i` (if one is open) at `end_s`.
    fn end_slack(&mut self, i: usize, end_s: f64, recorder: &mut dyn Recorder) {
        if let Some(start) = self.slack_since[i].take() {
            let e = SlackEvent {
                cable: i + 1,
                start_s: start,
                duration_s: end_s - start,
            };
            self.slack_events.push(e);
            recorder.event(&SimEvent::SlackEnd(e));
        }
    }

    fn close_slack(&mut self, end_s: f64, recorder: &mut dyn Recorder) {
        for i in 0..2 {
            self.end_slack(i, end_s, recorder);
        }
        self.slack_events
            .sort_by(|a, b| a.start_s.total_cmp(&b.start_s).then(a.cable.cmp(&b.cable)));
    }
}

fn finite(s: &TrueState) -> bool {
    let a = &s.arm;
    [a.phi1_rad, a.phi2r_rad, a.phi1d_radps, a.phi2rd_radps]
        .iter()
        .chain(&s.pulley_angle_rad)
        .chain(&s.pulley_rate_radps)
        .all(|v| v.is_finite())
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

/// Run `reference` on the testbed (world and encoders) built from `plant`, with the controller
/// built from `model` (the nominal robot: it never sees `plant`): start in static equilibrium at
/// the reference's start, simulate its duration plus `cfg.sim().settle_s`, control at
/// `cfg.sim().control_rate_hz` with zero-order hold, the command delayed by
/// `sim.actuation_delay_ticks` periods and passed through the current loop
/// (`sim.torque_time_constant_s`, every physics step), and report to `recorder`.
pub fn simulate_plant(
    plant: &Robot,
    model: &Robot,
    reference: &dyn Reference,
    cfg: &RunConfig,
    recorder: &mut dyn Recorder,
) -> Result<RunResult, SimError> {
    let true_robot = plant;
    let duration = reference.duration_s();
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(SimError::Reference(format!(
            "duration {duration} s must be a finite number >= 0"
        )));
    }
    let start = reference.start_m();
    let mut world = World::new(true_robot, cfg, true)?;
    let mut torque = world.start_at_rest(start)?;
    let s0 = world.state();
    let home = Measurement {
        phi1_rad: s0.arm.phi1_rad,
        phi2r_rad: s0.arm.phi2r_rad,
        pulley_angle_rad: s0.pulley_angle_rad,
    };
    let mut sensors = Sensors::new(true_robot, cfg.sensors(), home);
    let mut controller = Controller::new(model, cfg, start)?;
    let torque_limit = [0, 1].map(|i| true_robot.params.cables[i].motor_torque_max_nm);

    let sim = cfg.sim();
    // the static holding torques act until the first delayed command arrives
    let mut delay = Delay::new(sim.actuation_delay_ticks, torque);
    let tau_s = sim.torque_time_constant_s;
    let mut lag = [
        FirstOrderLag::new(tau_s, sim.dt_s, torque[0])?,
        FirstOrderLag::new(tau_s, sim.dt_s, torque[1])?,
    ];
    let per_tick = sim.steps_per_tick();
    let tick_s = per_tick as f64 * sim.dt_s;
    let total_s = duration + sim.settle_s;
    let ticks = ((total_s / tick_s) * (1.0 - 1e-12)).ceil().max(0.0) as u64;
    let mut st = Stats::new();
    let mut tension_mean = [s0.cables[0].tension_n, s0.cables[1].tension_n];
    let wall = Instant::now();

    for k in 0..=ticks {
        let s = world.state();
        if !finite(&s) {
            return Err(SimError::Diverged {
                time_s: s.time_s,
                what: "non-finite arm or pulley state".into(),
            });
        }
        let m = sensors.read(&s);
        let out = controller.update(s.time_s, reference, &m)?;
        let last = k == ticks;
        if !last {
            torque = delay.push(out.torque_nm);
        }
        let applied = [0, 1].map(|i| torque[i].clamp(-torque_limit[i], torque_limit[i]));
        if applied != torque {
            st.saturated += 1;
        }
        let err = (out.planned.x_m - s.x_m).norm();
        let enc = (out.planned.x_m - out.encoder_x_m).norm();
        if err > st.err_max {
            st.err_max = err;
            st.err_time = s.time_s;
        }
        st.err_sq += err * err;
        st.enc_max = st.enc_max.max(enc);
        st.enc_sq += enc * enc;
        st.samples += 1;
        for (m, u) in st.torque_max.iter_mut().zip(applied) {
            *m = m.max(u.abs());
        }
        recorder.tick(&TickSample {
            time_s: s.time_s,
            planned_x_m: out.planned.x_m,
            planned_xd_mps: out.planned.xd_mps,
            true_x_m: s.x_m,
            true_xd_mps: s.xd_mps,
            encoder_x_m: out.encoder_x_m,
            estimated_xd_mps: out.estimated_xd_mps,
            tension_n: [s.cables[0].tension_n, s.cables[1].tension_n],
            tension_mean_n: tension_mean,
            commanded_tension_n: out.commanded_tension_n,
            planned_tension_n: out.planned_tension_n,
            motor_torque_nm: applied,
            pulley_angle_rad: s.pulley_angle_rad,
            phi1_rad: s.arm.phi1_rad,
            phi2r_rad: s.arm.phi2r_rad,
            slack: [s.cables[0].slack, s.cables[1].slack],
            drive_torque_nm: [lag[0].output(), lag[1].output()],
            friction_torque_nm: world.last_friction_nm(),
            wrap_angle_rad: [s.cables[0].wrap_angle_rad, s.cables[1].wrap_angle_rad],
        });
        if recorder.stop_requested() {
            return Err(SimError::Interrupted { time_s: s.time_s });
        }
        if last {
            st.cables(
                s.time_s,
                [s.cables[0].tension_n, s.cables[1].tension_n],
                [s.cables[0].slack, s.cables[1].slack],
                recorder,
            );
            break;
        }
        let mut sum = [0.0; 2];
        for _ in 0..per_tick {
            let t = world.time_s();
            let drive = [lag[0].step(applied[0]), lag[1].step(applied[1])];
            let c = world.step(drive);
            let (tension, slack) = ([c[0].tension_n, c[1].tension_n], [c[0].slack, c[1].slack]);
            sum[0] += tension[0];
            sum[1] += tension[1];
            st.cables(t, tension, slack, recorder);
        }
        tension_mean = sum.map(|v| v / per_tick as f64);
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let end = world.state();
    st.close_slack(end.time_s, recorder);
    let n = st.samples.max(1) as f64;
    let steps = world.steps();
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
        tension_min_n: st.t_min,
        tension_max_n: st.t_max,
        time_of_tension_min_s: st.t_min_at,
        time_of_tension_max_s: st.t_max_at,
        slack_events: st.slack_events,
        torque_max_nm: st.torque_max,
        saturated_ticks: st.saturated,
    };
    recorder.finish(&result);
    Ok(result)
}

//! The logging interface. The physics and the controller never log; the run loop hands one
//! [`TickSample`] per control tick and every [`SimEvent`] to a [`Recorder`].

use crate::result::RunResult;
pub use crate::result::SlackEvent;
use nalgebra::Vector2;
use std::io::Write;

/// Everything worth plotting at one control tick. Stable public layout.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TickSample {
    /// Simulated time, s.
    pub time_s: f64,
    /// Planned TCP position, m, and velocity, m/s.
    pub planned_x_m: Vector2<f64>,
    pub planned_xd_mps: Vector2<f64>,
    /// True TCP position, m, and velocity, m/s.
    pub true_x_m: Vector2<f64>,
    pub true_xd_mps: Vector2<f64>,
    /// TCP by direct kinematics of the link encoders, m.
    pub encoder_x_m: Vector2<f64>,
    /// The controller's velocity estimate, m/s.
    pub estimated_xd_mps: Vector2<f64>,
    /// True cable tensions at `time_s`, N.
    pub tension_n: [f64; 2],
    /// True cable tensions averaged over the physics steps of the control period that ends at
    /// `time_s` (steps at `time_s - T + j dt`, `j = 0..T/dt`; at `time_s = 0` the instantaneous
    /// value), N. The held motor torque makes the tension ripple at the control rate; a sample taken
    /// always at the same phase of that ripple is biased, the period mean is not.
    pub tension_mean_n: [f64; 2],
    /// Tensions the controller commands, N.
    pub commanded_tension_n: [f64; 2],
    /// Model tensions along the plan (eq. 4), N.
    pub planned_tension_n: [f64; 2],
    /// Motor torques applied until the next tick (saturated), N m.
    pub motor_torque_nm: [f64; 2],
    /// True pulley angles, rad.
    pub pulley_angle_rad: [f64; 2],
    /// True arm angles: `phi1` and `phi2r = phi2 - phi1`, rad.
    pub phi1_rad: f64,
    pub phi2r_rad: f64,
    /// Is each cable slack (no tension)?
    pub slack: [bool; 2],
    /// The torque the current loop delivers at `time_s` (after the actuation delay and the lag;
    /// `motor_torque_nm` is the delayed command it follows), N m.
    pub drive_torque_nm: [f64; 2],
    /// Drive friction torque of the last physics step (viscous part included), N m.
    pub friction_torque_nm: [f64; 2],
    /// Wrap angle of each cable on its guide pulley, rad (0 for a point exit).
    pub wrap_angle_rad: [f64; 2],
}

/// Something that happened between ticks (detected at physics-step resolution).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SimEvent {
    /// Cable `cable` (1 or 2) went slack at `time_s`.
    SlackStart { cable: usize, time_s: f64 },
    /// A slack interval ended.
    SlackEnd(SlackEvent),
}

/// Receives the run's telemetry. All methods default to doing nothing.
pub trait Recorder {
    /// Called once per control tick (and once at the very end of the run).
    fn tick(&mut self, _sample: &TickSample) {}
    /// Called when an event is detected.
    fn event(&mut self, _event: &SimEvent) {}
    /// Called once after the run with its summary.
    fn finish(&mut self, _result: &RunResult) {}
    /// Asked once per control tick, after [`Recorder::tick`]: `true` ends the run there with
    /// [`crate::SimError::Interrupted`] (e.g. the user pressed Ctrl-C); `finish` is not called.
    fn stop_requested(&self) -> bool {
        false
    }
}

/// Discards everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NullRecorder;

impl Recorder for NullRecorder {}

/// Keeps every sample and event in memory.
#[derive(Debug, Clone, Default)]
pub struct MemoryRecorder {
    pub samples: Vec<TickSample>,
    pub events: Vec<SimEvent>,
    pub result: Option<RunResult>,
}

impl MemoryRecorder {
    /// An empty recorder.
    pub fn new() -> Self {
        Self::default()
    }

    /// The CSV header matching [`MemoryRecorder::write_csv`].
    pub const CSV_HEADER: &'static str = "time_s,planned_x_m,planned_y_m,planned_xd_mps,planned_yd_mps,\
true_x_m,true_y_m,true_xd_mps,true_yd_mps,encoder_x_m,encoder_y_m,estimated_xd_mps,estimated_yd_mps,\
tension1_n,tension2_n,tension_mean1_n,tension_mean2_n,commanded_tension1_n,commanded_tension2_n,planned_tension1_n,planned_tension2_n,\
motor_torque1_nm,motor_torque2_nm,pulley_angle1_rad,pulley_angle2_rad,phi1_rad,phi2r_rad,slack1,slack2,\
drive_torque1_nm,drive_torque2_nm,friction_torque1_nm,friction_torque2_nm,wrap_angle1_rad,wrap_angle2_rad";

    /// Write all samples as CSV (header, then one row per tick, full f64 precision).
    pub fn write_csv(&self, w: &mut dyn Write) -> std::io::Result<()> {
        writeln!(w, "{}", Self::CSV_HEADER)?;
        for s in &self.samples {
            let v = [
                s.time_s,
                s.planned_x_m.x,
                s.planned_x_m.y,
                s.planned_xd_mps.x,
                s.planned_xd_mps.y,
                s.true_x_m.x,
                s.true_x_m.y,
                s.true_xd_mps.x,
                s.true_xd_mps.y,
                s.encoder_x_m.x,
                s.encoder_x_m.y,
                s.estimated_xd_mps.x,
                s.estimated_xd_mps.y,
                s.tension_n[0],
                s.tension_n[1],
                s.tension_mean_n[0],
                s.tension_mean_n[1],
                s.commanded_tension_n[0],
                s.commanded_tension_n[1],
                s.planned_tension_n[0],
                s.planned_tension_n[1],
                s.motor_torque_nm[0],
                s.motor_torque_nm[1],
                s.pulley_angle_rad[0],
                s.pulley_angle_rad[1],
                s.phi1_rad,
                s.phi2r_rad,
            ];
            let mut line = String::with_capacity(512);
            for x in v {
                line.push_str(&format!("{x},"));
            }
            line.push_str(&format!("{},{}", s.slack[0] as u8, s.slack[1] as u8));
            let extra = [
                s.drive_torque_nm[0],
                s.drive_torque_nm[1],
                s.friction_torque_nm[0],
                s.friction_torque_nm[1],
                s.wrap_angle_rad[0],
                s.wrap_angle_rad[1],
            ];
            for x in extra {
                line.push_str(&format!(",{x}"));
            }
            writeln!(w, "{line}")?;
        }
        Ok(())
    }
}

impl Recorder for MemoryRecorder {
    fn tick(&mut self, sample: &TickSample) {
        self.samples.push(*sample);
    }
    fn event(&mut self, event: &SimEvent) {
        self.events.push(*event);
    }
    fn finish(&mut self, result: &RunResult) {
        self.result = Some(result.clone());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_rows_match_the_header() {
        let mut r = MemoryRecorder::new();
        r.tick(&TickSample {
            time_s: 0.5,
            slack: [false, true],
            ..Default::default()
        });
        let mut out = Vec::new();
        r.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].split(',').count(), lines[1].split(',').count());
        assert!(lines[1].starts_with("0.5,") && lines[1].contains(",0,1,"));
    }
}

//! The logging interface. The physics and the controller never log; the run loop hands one
//! [`TickSample`] per control tick and every [`SimEvent`] to a [`Recorder`].
//!
//! The sample's per-cable fields are `Vec`s with one entry per cable. The run loop owns one
//! sample and refills it in place every tick (the vectors keep their storage), so a run allocates
//! nothing per tick for its samples; a recorder that keeps samples clones them
//! ([`MemoryRecorder`]).

use crate::result::RunResult;
pub use crate::result::SlackEvent;
use crate::world::ArmState;
use nalgebra::Vector2;
use std::fmt::Write as _;
use std::io::Write;

/// Everything worth plotting at one control tick. Stable public layout; the per-cable fields
/// have one entry per cable, in the robot file's order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TickSample {
    /// Simulated time, s.
    pub time_s: f64,
    /// Planned payload position, m, and velocity, m/s.
    pub planned_x_m: Vector2<f64>,
    pub planned_xd_mps: Vector2<f64>,
    /// True payload position, m, and velocity, m/s.
    pub true_x_m: Vector2<f64>,
    pub true_xd_mps: Vector2<f64>,
    /// The payload from the encoders alone: the link encoders' direct kinematics where the robot
    /// has an arm, the motor encoders' location where it has none, m.
    pub encoder_x_m: Vector2<f64>,
    /// The controller's velocity estimate, m/s.
    pub estimated_xd_mps: Vector2<f64>,
    /// True cable tensions at `time_s`, N.
    pub tension_n: Vec<f64>,
    /// True cable tensions averaged over the physics steps of the control period that ends at
    /// `time_s` (steps at `time_s - T + j dt`, `j = 0..T/dt`; at `time_s = 0` the instantaneous
    /// value), N. The held motor torque makes the tension ripple at the control rate; a sample taken
    /// always at the same phase of that ripple is biased, the period mean is not.
    pub tension_mean_n: Vec<f64>,
    /// Tensions the controller commands, N.
    pub commanded_tension_n: Vec<f64>,
    /// Model tensions along the plan, N.
    pub planned_tension_n: Vec<f64>,
    /// Motor torques applied until the next tick (saturated), N m.
    pub motor_torque_nm: Vec<f64>,
    /// True pulley angles, rad.
    pub pulley_angle_rad: Vec<f64>,
    /// The true arm joints: `phi1` and `phi2r = phi2 - phi1`, rad, and their rates, rad/s
    /// (`None`: the robot has no arm).
    pub arm: Option<ArmState>,
    /// Is each cable slack (no tension)?
    pub slack: Vec<bool>,
    /// The torque the current loop delivers at `time_s` (after the actuation delay and the lag;
    /// `motor_torque_nm` is the delayed command it follows), N m.
    pub drive_torque_nm: Vec<f64>,
    /// Drive friction torque of the last physics step (viscous part included), N m.
    pub friction_torque_nm: Vec<f64>,
    /// Wrap angle of each cable on its guide pulley, rad (0 for a point exit).
    pub wrap_angle_rad: Vec<f64>,
    /// The motor encoders' reading (what the controller and the drives see), rad.
    pub motor_encoder_rad: Vec<f64>,
    /// The tension each drive estimates from its applied torque and its motor encoder with the
    /// controller's model of the pulley ([`crate::rig_estimate`]): what a real rig would log as
    /// the cable tension, N.
    pub estimated_tension_n: Vec<f64>,
    /// What each motor encoder's counter holds, counts since homing (the reading the controller
    /// got at `time_s`, noise and quantisation included; whole numbers unless `quantise = false`).
    pub motor_encoder_counts: Vec<f64>,
    /// The link encoders' counters (`phi1`, `phi2r`), counts since homing (`None`: no arm).
    pub link_encoder_counts: Option<[f64; 2]>,
    /// A rigid body's true orientation, its planned orientation and the error
    /// `planned - true`, rad (`None`: a point payload).
    pub orientation_rad: Option<f64>,
    pub planned_orientation_rad: Option<f64>,
    pub orientation_error_rad: Option<f64>,
    /// A passive chain's true coordinates, its planned ones and the errors `planned - true`,
    /// rad (empty without a chain).
    pub joint_rad: Vec<f64>,
    pub planned_joint_rad: Vec<f64>,
    pub joint_error_rad: Vec<f64>,
    /// A passive chain's joint encoders, one per link (`None`: that joint has no encoder; empty
    /// without a chain): the absolute count `floor(a / res + noise)` of each joint's angle `a`
    /// (the first link's from +X, every other link's relative to the link before), the reading the
    /// controller got at `time_s`.
    pub joint_encoder_counts: Vec<Option<i64>>,
}

impl TickSample {
    /// The number of cables.
    pub fn cable_count(&self) -> usize {
        self.tension_n.len()
    }
}

/// Something that happened between ticks (detected at physics-step resolution).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SimEvent {
    /// Cable `cable` (1-based) went slack at `time_s`.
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

/// Keeps every sample and event in memory (for tests and CSV; a long run's samples grow with it).
#[derive(Debug, Clone, Default)]
pub struct MemoryRecorder {
    pub samples: Vec<TickSample>,
    pub events: Vec<SimEvent>,
    pub result: Option<RunResult>,
}

/// The per-cable columns of the CSV before the arm's, as (prefix, suffix): `tension1_n`, ...
const CABLE_COLUMNS: [(&str, &str); 6] = [
    ("tension", "_n"),
    ("tension_mean", "_n"),
    ("commanded_tension", "_n"),
    ("planned_tension", "_n"),
    ("motor_torque", "_nm"),
    ("pulley_angle", "_rad"),
];

/// The columns of a rigid body's orientation, last in a row.
const BODY_COLUMNS: &str = ",orientation_rad,planned_orientation_rad,orientation_error_rad";

/// The per-cable columns after the slack flags.
const EXTRA_COLUMNS: [(&str, &str); 5] = [
    ("drive_torque", "_nm"),
    ("friction_torque", "_nm"),
    ("wrap_angle", "_rad"),
    ("motor_encoder", "_rad"),
    ("estimated_tension", "_n"),
];

impl MemoryRecorder {
    /// An empty recorder.
    pub fn new() -> Self {
        Self::default()
    }

    /// The CSV header of the paper's machine (two cables and the arm), [`MemoryRecorder::csv_header`]`(2, true)`.
    pub const CSV_HEADER: &'static str = "time_s,planned_x_m,planned_y_m,planned_xd_mps,planned_yd_mps,\
true_x_m,true_y_m,true_xd_mps,true_yd_mps,encoder_x_m,encoder_y_m,estimated_xd_mps,estimated_yd_mps,\
tension1_n,tension2_n,tension_mean1_n,tension_mean2_n,commanded_tension1_n,commanded_tension2_n,planned_tension1_n,planned_tension2_n,\
motor_torque1_nm,motor_torque2_nm,pulley_angle1_rad,pulley_angle2_rad,phi1_rad,phi2r_rad,slack1,slack2,\
drive_torque1_nm,drive_torque2_nm,friction_torque1_nm,friction_torque2_nm,wrap_angle1_rad,wrap_angle2_rad,\
motor_encoder1_rad,motor_encoder2_rad,estimated_tension1_n,estimated_tension2_n";

    /// The CSV header for `cables` cables, with the arm's `phi1_rad,phi2r_rad` columns if `arm`:
    /// time, planned, true and encoder position, velocities, then per cable `i = 1..m` the
    /// tensions, mean, commanded and planned tensions, motor torques, pulley angles, (the arm's
    /// angles,) the slack flags, drive and friction torques, wrap angles, motor encoder readings
    /// and the drives' tension estimates.
    pub fn csv_header(cables: usize, arm: bool) -> String {
        Self::csv_header_of(cables, arm, false)
    }

    /// [`MemoryRecorder::csv_header`] with, for a rigid-body payload (`body`), the orientation
    /// columns `orientation_rad,planned_orientation_rad,orientation_error_rad` at the end.
    pub fn csv_header_of(cables: usize, arm: bool, body: bool) -> String {
        Self::csv_header_with_joints(cables, arm, body, 0)
    }

    /// [`MemoryRecorder::csv_header_of`] with, for a passive chain of `joints` coordinates, the
    /// columns `joint{k}_rad`, `planned_joint{k}_rad`, `joint_error{k}_rad` (`k = 1..joints`) at
    /// the end.
    pub fn csv_header_with_joints(cables: usize, arm: bool, body: bool, joints: usize) -> String {
        let mut h = String::from(
            "time_s,planned_x_m,planned_y_m,planned_xd_mps,planned_yd_mps,\
true_x_m,true_y_m,true_xd_mps,true_yd_mps,encoder_x_m,encoder_y_m,estimated_xd_mps,estimated_yd_mps",
        );
        let group = |h: &mut String, prefix: &str, suffix: &str| {
            for i in 1..=cables {
                let _ = write!(h, ",{prefix}{i}{suffix}");
            }
        };
        for (p, s) in CABLE_COLUMNS {
            group(&mut h, p, s);
        }
        if arm {
            h.push_str(",phi1_rad,phi2r_rad");
        }
        group(&mut h, "slack", "");
        for (p, s) in EXTRA_COLUMNS {
            group(&mut h, p, s);
        }
        if body {
            h.push_str(BODY_COLUMNS);
        }
        for prefix in ["joint", "planned_joint", "joint_error"] {
            for k in 1..=joints {
                let _ = write!(h, ",{prefix}{k}_rad");
            }
        }
        h
    }

    /// Write all samples as CSV (the header of [`MemoryRecorder::csv_header_with_joints`] for the
    /// first sample's cable count, arm, body and chain coordinates, or [`MemoryRecorder::CSV_HEADER`] without samples;
    /// then one row per tick, full f64 precision).
    pub fn write_csv(&self, w: &mut dyn Write) -> std::io::Result<()> {
        let (m, arm, body, joints) = self.samples.first().map_or((2, true, false, 0), |s| {
            (
                s.cable_count(),
                s.arm.is_some(),
                s.orientation_rad.is_some(),
                s.joint_rad.len(),
            )
        });
        writeln!(w, "{}", Self::csv_header_with_joints(m, arm, body, joints))?;
        let mut line = String::with_capacity(512);
        for s in &self.samples {
            line.clear();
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
            ];
            for x in v {
                let _ = write!(line, "{x},");
            }
            for group in [
                &s.tension_n,
                &s.tension_mean_n,
                &s.commanded_tension_n,
                &s.planned_tension_n,
                &s.motor_torque_nm,
                &s.pulley_angle_rad,
            ] {
                for x in group {
                    let _ = write!(line, "{x},");
                }
            }
            if let Some(a) = s.arm {
                let _ = write!(line, "{},{},", a.phi1_rad, a.phi2r_rad);
            }
            for (i, b) in s.slack.iter().enumerate() {
                let sep = if i == 0 { "" } else { "," };
                let _ = write!(line, "{sep}{}", *b as u8);
            }
            for group in [
                &s.drive_torque_nm,
                &s.friction_torque_nm,
                &s.wrap_angle_rad,
                &s.motor_encoder_rad,
                &s.estimated_tension_n,
            ] {
                for x in group {
                    let _ = write!(line, ",{x}");
                }
            }
            if let (Some(phi), Some(planned), Some(err)) = (
                s.orientation_rad,
                s.planned_orientation_rad,
                s.orientation_error_rad,
            ) {
                let _ = write!(line, ",{phi},{planned},{err}");
            }
            for group in [&s.joint_rad, &s.planned_joint_rad, &s.joint_error_rad] {
                for x in group {
                    let _ = write!(line, ",{x}");
                }
            }
            writeln!(w, "{line}")?;
        }
        Ok(())
    }
}

impl Recorder for MemoryRecorder {
    fn tick(&mut self, sample: &TickSample) {
        self.samples.push(sample.clone());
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

    fn sample(m: usize, arm: bool) -> TickSample {
        let v = |k: f64| (0..m).map(|i| k + i as f64 / 8.0).collect::<Vec<f64>>();
        TickSample {
            time_s: 0.5,
            tension_n: v(10.0),
            tension_mean_n: v(11.0),
            commanded_tension_n: v(12.0),
            planned_tension_n: v(13.0),
            motor_torque_nm: v(14.0),
            pulley_angle_rad: v(15.0),
            arm: arm.then(|| ArmState {
                phi1_rad: -1.25,
                phi2r_rad: 2.5,
                ..Default::default()
            }),
            slack: (0..m).map(|i| i % 2 == 1).collect(),
            drive_torque_nm: v(16.0),
            friction_torque_nm: v(17.0),
            wrap_angle_rad: v(18.0),
            motor_encoder_rad: v(19.0),
            estimated_tension_n: v(20.0),
            ..Default::default()
        }
    }

    #[test]
    fn the_header_of_the_paper_machine_is_the_published_one() {
        assert_eq!(MemoryRecorder::csv_header(2, true), MemoryRecorder::CSV_HEADER);
        let h = MemoryRecorder::csv_header(3, false);
        assert!(
            h.contains(",pulley_angle3_rad,slack1,slack2,slack3,drive_torque1_nm,"),
            "{h}"
        );
        assert!(!h.contains("phi1"));
    }

    #[test]
    fn csv_rows_match_the_header_and_name_each_value() {
        for (m, arm) in [(2, true), (3, false), (4, false), (2, false)] {
            let mut r = MemoryRecorder::new();
            r.tick(&sample(m, arm));
            let mut out = Vec::new();
            r.write_csv(&mut out).unwrap();
            let text = String::from_utf8(out).unwrap();
            let lines: Vec<&str> = text.lines().collect();
            assert_eq!(lines.len(), 2);
            let (head, row): (Vec<&str>, Vec<&str>) =
                (lines[0].split(',').collect(), lines[1].split(',').collect());
            assert_eq!(head.len(), row.len(), "m = {m}, arm {arm}");
            let at = |name: &str| row[head.iter().position(|h| *h == name).unwrap()];
            // each column carries the value of its name
            assert_eq!(at("time_s"), "0.5");
            assert_eq!(
                at(&format!("tension{m}_n")),
                format!("{}", 10.0 + (m - 1) as f64 / 8.0)
            );
            assert_eq!(at("commanded_tension1_n"), "12");
            assert_eq!(
                at(&format!("pulley_angle{m}_rad")),
                format!("{}", 15.0 + (m - 1) as f64 / 8.0)
            );
            assert_eq!((at("slack1"), at("slack2")), ("0", "1"));
            assert_eq!(
                at(&format!("wrap_angle{m}_rad")),
                format!("{}", 18.0 + (m - 1) as f64 / 8.0)
            );
            assert_eq!(at("motor_encoder1_rad"), "19");
            assert_eq!(
                at(&format!("estimated_tension{m}_n")),
                format!("{}", 20.0 + (m - 1) as f64 / 8.0)
            );
            if arm {
                assert_eq!((at("phi1_rad"), at("phi2r_rad")), ("-1.25", "2.5"));
            }
            assert!(!head.contains(&"orientation_rad"));
        }
    }

    #[test]
    fn a_body_row_ends_with_its_orientation() {
        let mut s = sample(4, false);
        s.orientation_rad = Some(0.25);
        s.planned_orientation_rad = Some(0.5);
        s.orientation_error_rad = Some(0.25);
        let mut r = MemoryRecorder::new();
        r.tick(&s);
        let mut out = Vec::new();
        r.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], MemoryRecorder::csv_header_of(4, false, true));
        assert!(lines[0].starts_with(&MemoryRecorder::csv_header(4, false)));
        assert!(lines[0].ends_with(",orientation_rad,planned_orientation_rad,orientation_error_rad"));
        assert!(lines[1].ends_with(",0.25,0.5,0.25"), "{}", lines[1]);
        assert_eq!(lines[0].split(',').count(), lines[1].split(',').count());
    }
}

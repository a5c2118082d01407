//! The run's running statistics: tracking errors at the ticks, tension extremes and slack
//! intervals at every physics step, torques, in constant memory (but for the slack intervals).

use crate::recorder::{Recorder, SimEvent, SlackEvent};

/// The extremes and the open slack interval of one cable.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CableStat {
    pub(crate) min: f64,
    pub(crate) max: f64,
    pub(crate) min_at: f64,
    pub(crate) max_at: f64,
    slack_since: Option<f64>,
}

/// Running statistics of one run, one entry per cable in the per-cable fields.
pub(crate) struct Stats {
    pub(crate) err_max: f64,
    pub(crate) err_sq: f64,
    pub(crate) err_time: f64,
    pub(crate) enc_max: f64,
    pub(crate) enc_sq: f64,
    pub(crate) samples: u64,
    pub(crate) cables: Vec<CableStat>,
    pub(crate) torque_max: Vec<f64>,
    pub(crate) saturated: u64,
    pub(crate) failed: u64,
    pub(crate) slack_events: Vec<SlackEvent>,
    /// The drives' tension estimates: minimum, its time, largest |estimate - truth|, N.
    pub(crate) estimate_min: Vec<f64>,
    pub(crate) estimate_min_at: Vec<f64>,
    pub(crate) estimate_err: Vec<f64>,
    /// A rigid body's orientation error: largest `|phi_d - phi|`, its time, sum of squares.
    pub(crate) orient_max: f64,
    pub(crate) orient_time: f64,
    pub(crate) orient_sq: f64,
}

impl Stats {
    pub(crate) fn new(m: usize) -> Self {
        let cable = CableStat {
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            min_at: 0.0,
            max_at: 0.0,
            slack_since: None,
        };
        Stats {
            err_max: 0.0,
            err_sq: 0.0,
            err_time: 0.0,
            enc_max: 0.0,
            enc_sq: 0.0,
            samples: 0,
            cables: vec![cable; m],
            torque_max: vec![0.0; m],
            saturated: 0,
            failed: 0,
            slack_events: Vec::new(),
            estimate_min: vec![f64::INFINITY; m],
            estimate_min_at: vec![0.0; m],
            estimate_err: vec![0.0; m],
            orient_max: 0.0,
            orient_time: 0.0,
            orient_sq: 0.0,
        }
    }

    /// The tracking errors of one tick: of the true payload (`err`, at `time_s`) and of the
    /// payload from the encoders (`enc`), m.
    #[inline]
    pub(crate) fn errors(&mut self, time_s: f64, err: f64, enc: f64) {
        if err > self.err_max {
            self.err_max = err;
            self.err_time = time_s;
        }
        self.err_sq += err * err;
        self.enc_max = self.enc_max.max(enc);
        self.enc_sq += enc * enc;
        self.samples += 1;
    }

    /// A rigid body's orientation error `err` at the tick `time_s`, rad.
    #[inline]
    pub(crate) fn orientation(&mut self, time_s: f64, err: f64) {
        if err.abs() > self.orient_max {
            self.orient_max = err.abs();
            self.orient_time = time_s;
        }
        self.orient_sq += err * err;
    }

    /// The drives' tension estimates `est` at the tick `time_s` with the true tensions `truth`, N.
    pub(crate) fn estimates(&mut self, time_s: f64, est: &[f64], truth: &[f64]) {
        for (i, (&e, &t)) in est.iter().zip(truth).enumerate() {
            if e < self.estimate_min[i] {
                self.estimate_min[i] = e;
                self.estimate_min_at[i] = time_s;
            }
            self.estimate_err[i] = self.estimate_err[i].max((e - t).abs());
        }
    }

    /// Every cable at `time_s`: its tension, N, and whether it is slack.
    #[inline(always)]
    pub(crate) fn cables(
        &mut self,
        time_s: f64,
        readings: &[crate::cable::CableReading],
        recorder: &mut dyn Recorder,
    ) {
        for (i, (c, r)) in self.cables.iter_mut().zip(readings).enumerate() {
            let v = r.tension_n;
            if v < c.min {
                c.min = v;
                c.min_at = time_s;
            }
            if v > c.max {
                c.max = v;
                c.max_at = time_s;
            }
            if r.slack != c.slack_since.is_some() {
                slack_change(c, &mut self.slack_events, time_s, i, recorder);
            }
        }
    }

    /// Close every open slack interval at `end_s` and sort the intervals by start (then cable).
    pub(crate) fn close_slack(&mut self, end_s: f64, recorder: &mut dyn Recorder) {
        for (i, c) in self.cables.iter_mut().enumerate() {
            end_slack(c, &mut self.slack_events, i, end_s, recorder);
        }
        self.slack_events
            .sort_by(|a, b| a.start_s.total_cmp(&b.start_s).then(a.cable.cmp(&b.cable)));
    }

    /// The per-cable extremes as (min, max, time of min, time of max).
    pub(crate) fn extremes(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let f = |g: fn(&CableStat) -> f64| self.cables.iter().map(g).collect();
        (f(|c| c.min), f(|c| c.max), f(|c| c.min_at), f(|c| c.max_at))
    }
}

/// A slack interval of cable `i` starts or ends at `time_s`.
#[cold]
fn slack_change(
    c: &mut CableStat,
    events: &mut Vec<SlackEvent>,
    time_s: f64,
    i: usize,
    recorder: &mut dyn Recorder,
) {
    if c.slack_since.is_none() {
        c.slack_since = Some(time_s);
        recorder.event(&SimEvent::SlackStart { cable: i + 1, time_s });
    } else {
        end_slack(c, events, i, time_s, recorder);
    }
}

/// End the slack interval of cable `i` (if one is open) at `end_s`.
fn end_slack(
    c: &mut CableStat,
    events: &mut Vec<SlackEvent>,
    i: usize,
    end_s: f64,
    recorder: &mut dyn Recorder,
) {
    if let Some(start) = c.slack_since.take() {
        let e = SlackEvent {
            cable: i + 1,
            start_s: start,
            duration_s: end_s - start,
        };
        events.push(e);
        recorder.event(&SimEvent::SlackEnd(e));
    }
}

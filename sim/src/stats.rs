//! The run's running statistics: tracking errors at the ticks, tension extremes and slack
//! intervals at every physics step, torques, in constant memory (but for the slack intervals).

use crate::recorder::{Recorder, SimEvent, SlackEvent};

/// Running statistics of one run, one entry per cable in the per-cable fields.
pub(crate) struct Stats {
    pub(crate) err_max: f64,
    pub(crate) err_sq: f64,
    pub(crate) err_time: f64,
    pub(crate) enc_max: f64,
    pub(crate) enc_sq: f64,
    pub(crate) samples: u64,
    pub(crate) t_min: Vec<f64>,
    pub(crate) t_max: Vec<f64>,
    pub(crate) t_min_at: Vec<f64>,
    pub(crate) t_max_at: Vec<f64>,
    pub(crate) torque_max: Vec<f64>,
    pub(crate) saturated: u64,
    pub(crate) failed: u64,
    slack_since: Vec<Option<f64>>,
    pub(crate) slack_events: Vec<SlackEvent>,
}

impl Stats {
    pub(crate) fn new(m: usize) -> Self {
        Stats {
            err_max: 0.0,
            err_sq: 0.0,
            err_time: 0.0,
            enc_max: 0.0,
            enc_sq: 0.0,
            samples: 0,
            t_min: vec![f64::INFINITY; m],
            t_max: vec![f64::NEG_INFINITY; m],
            t_min_at: vec![0.0; m],
            t_max_at: vec![0.0; m],
            torque_max: vec![0.0; m],
            saturated: 0,
            failed: 0,
            slack_since: vec![None; m],
            slack_events: Vec::new(),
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

    /// Cable `i` at `time_s`: its tension, N, and whether it is slack.
    #[inline]
    pub(crate) fn cable(
        &mut self,
        time_s: f64,
        i: usize,
        tension_n: f64,
        slack: bool,
        recorder: &mut dyn Recorder,
    ) {
        if tension_n < self.t_min[i] {
            self.t_min[i] = tension_n;
            self.t_min_at[i] = time_s;
        }
        if tension_n > self.t_max[i] {
            self.t_max[i] = tension_n;
            self.t_max_at[i] = time_s;
        }
        match (slack, self.slack_since[i]) {
            (true, None) => {
                self.slack_since[i] = Some(time_s);
                recorder.event(&SimEvent::SlackStart { cable: i + 1, time_s });
            }
            (false, Some(_)) => self.end_slack(i, time_s, recorder),
            _ => {}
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

    /// Close every open slack interval at `end_s` and sort the intervals by start (then cable).
    pub(crate) fn close_slack(&mut self, end_s: f64, recorder: &mut dyn Recorder) {
        for i in 0..self.slack_since.len() {
            self.end_slack(i, end_s, recorder);
        }
        self.slack_events
            .sort_by(|a, b| a.start_s.total_cmp(&b.start_s).then(a.cable.cmp(&b.cable)));
    }
}

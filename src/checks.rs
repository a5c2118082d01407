//! The `[checks]` table of a scenario: pass/fail criteria on a simulated run.

use serde::{Deserialize, Serialize};
use taut_robot::FieldError;
use taut_sim::RunResult;

/// What a scenario expects of slack.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SlackExpectation {
    /// No cable may go slack (default).
    #[default]
    Forbidden,
    /// A cable must go slack (`slack_cable` says which; `slack_start_window_s` when).
    Expected,
    /// Slack is neither required nor forbidden.
    Allowed,
}

/// The `[checks]` table. Every limit is optional; unset limits are not checked.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ChecksSpec {
    /// Max |x_planned - x_true| over the run, m.
    pub tracking_error_max_m: Option<f64>,
    /// Max |x_planned - x_encoders| over the run, m.
    pub encoder_tracking_error_max_m: Option<f64>,
    /// A rigid body: max |phi_planned - phi_true| over the run, rad.
    pub orientation_error_max_rad: Option<f64>,
    /// Every simulated tension >= this, N.
    pub tension_min_n: Option<f64>,
    /// Every simulated tension <= this, N.
    pub tension_max_n: Option<f64>,
    /// Every drive's tension estimate (what a rig would log, [`taut_sim::rig_estimate`]) at
    /// every control tick >= this, N.
    pub estimated_tension_min_n: Option<f64>,
    /// `"forbidden"` (default), `"expected"` or `"allowed"`.
    #[serde(default)]
    pub slack: SlackExpectation,
    /// With `slack = "expected"`: the cable (1 or 2) that must go slack first.
    pub slack_cable: Option<u8>,
    /// With `slack = "expected"`: the first slack event must start in `[a, b]`, s.
    pub slack_start_window_s: Option<[f64; 2]>,
    /// Max |motor torque| of both motors, N m.
    pub torque_max_nm: Option<f64>,
    /// The run must be at least this many times faster than real time.
    pub real_time_factor_min: Option<f64>,
    /// `taut check` and `taut robust`: the upper end of the 95 % interval of the slack probability
    /// over the `[uncertainty]` table must be at most this (see `crate::robust`).
    pub slack_probability_max: Option<f64>,
    /// Samples of that study in `taut check` (default 32; `taut robust` takes `--samples`).
    pub robust_samples: Option<usize>,
}

/// What the checks look at: one run's extremes, over every cable.
#[derive(Debug, Clone, Copy)]
pub struct CheckInputs<'a> {
    pub tracking_error_max_m: f64,
    /// From the position the controller measured (link encoders, or motor encoders).
    pub encoder_tracking_error_max_m: f64,
    /// A rigid body's largest orientation error, rad (`None` for a point payload).
    pub orientation_error_max_rad: Option<f64>,
    /// Lowest simulated tension of any cable, N.
    pub tension_min_n: f64,
    /// Highest simulated tension of any cable, N.
    pub tension_max_n: f64,
    /// Lowest drive tension estimate of any cable, N.
    pub estimated_tension_min_n: f64,
    pub slack_events: &'a [taut_sim::SlackEvent],
    /// Largest |motor torque| of any motor, N m.
    pub torque_max_nm: f64,
    pub real_time_factor: f64,
}

/// The result of one check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckOutcome {
    pub name: String,
    pub passed: bool,
    pub value: serde_json::Value,
    pub limit: serde_json::Value,
}

fn num(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v)
        .map(serde_json::Value::Number)
        .unwrap_or(serde_json::Value::Null)
}

impl ChecksSpec {
    /// Check the values for a robot with `cables` cables (a rigid body's if `body`); the error
    /// names the key, the value and the valid range.
    pub fn validate(&self, cables: usize, body: bool) -> Result<(), FieldError> {
        let pos = |k: &str, v: Option<f64>| match v {
            Some(x) => FieldError::positive(&format!("checks.{k}"), x).map(|_| ()),
            None => Ok(()),
        };
        pos("tracking_error_max_m", self.tracking_error_max_m)?;
        pos("encoder_tracking_error_max_m", self.encoder_tracking_error_max_m)?;
        pos("orientation_error_max_rad", self.orientation_error_max_rad)?;
        if let (Some(x), false) = (self.orientation_error_max_rad, body) {
            return Err(FieldError::new(
                "checks.orientation_error_max_rad",
                x,
                "the robot's payload is a point, which has no orientation: the check applies to a rigid \
                 body ([payload] kind = \"body\"); remove the key",
            ));
        }
        pos("torque_max_nm", self.torque_max_nm)?;
        pos("real_time_factor_min", self.real_time_factor_min)?;
        for (k, v) in [
            ("tension_min_n", self.tension_min_n),
            ("estimated_tension_min_n", self.estimated_tension_min_n),
        ] {
            if let Some(x) = v.filter(|x| !x.is_finite()) {
                return Err(FieldError::new(format!("checks.{k}"), x, "must be finite"));
            }
        }
        if let Some(x) = self.tension_max_n {
            if !x.is_finite() || self.tension_min_n.is_some_and(|m| x <= m) {
                return Err(FieldError::new(
                    "checks.tension_max_n",
                    x,
                    "must be finite and exceed checks.tension_min_n",
                ));
            }
        }
        if let Some(p) = self.slack_probability_max {
            if !(p > 0.0 && p <= 1.0) {
                return Err(FieldError::new(
                    "checks.slack_probability_max",
                    p,
                    "must be in (0, 1]",
                ));
            }
        }
        if let Some(n) = self.robust_samples {
            if !(1..=100_000).contains(&n) {
                return Err(FieldError::new(
                    "checks.robust_samples",
                    n,
                    "must be in [1, 100000]",
                ));
            }
        }
        if let Some(c) = self.slack_cable {
            if c == 0 || c as usize > cables {
                return Err(FieldError::new(
                    "checks.slack_cable",
                    c,
                    format!("must be a cable of the robot, 1 to {cables}"),
                ));
            }
            if self.slack != SlackExpectation::Expected {
                return Err(FieldError::new(
                    "checks.slack_cable",
                    c,
                    "only applies with slack = \"expected\"",
                ));
            }
        }
        if let Some([a, b]) = self.slack_start_window_s {
            if !(a.is_finite() && b.is_finite() && 0.0 <= a && a < b) {
                return Err(FieldError::new(
                    "checks.slack_start_window_s",
                    format!("[{a}, {b}]"),
                    "must be [a, b] with 0 <= a < b",
                ));
            }
            if self.slack != SlackExpectation::Expected {
                return Err(FieldError::new(
                    "checks.slack_start_window_s",
                    format!("[{a}, {b}]"),
                    "only applies with slack = \"expected\"",
                ));
            }
        }
        Ok(())
    }

    /// Evaluate every configured check on a run.
    pub fn evaluate(&self, m: &RunResult) -> Vec<CheckOutcome> {
        let fold = |v: &[f64], f: fn(f64, f64) -> f64, init: f64| v.iter().copied().fold(init, f);
        self.evaluate_inputs(&CheckInputs {
            tracking_error_max_m: m.tracking_error_max_m,
            encoder_tracking_error_max_m: m.encoder_tracking_error_max_m,
            orientation_error_max_rad: m.orientation_error_max_rad,
            tension_min_n: fold(&m.tension_min_n, f64::min, f64::INFINITY),
            tension_max_n: fold(&m.tension_max_n, f64::max, f64::NEG_INFINITY),
            estimated_tension_min_n: fold(&m.estimated_tension_min_n, f64::min, f64::INFINITY),
            slack_events: &m.slack_events,
            torque_max_nm: fold(&m.torque_max_nm, f64::max, 0.0),
            real_time_factor: m.real_time_factor,
        })
    }

    /// Evaluate every configured check on what a run of any robot of the family measured.
    pub fn evaluate_inputs(&self, m: &CheckInputs) -> Vec<CheckOutcome> {
        let mut out = Vec::new();
        let mut push = |name: &str, passed: bool, value: serde_json::Value, limit: serde_json::Value| {
            out.push(CheckOutcome {
                name: name.to_string(),
                passed,
                value,
                limit,
            })
        };
        if let Some(lim) = self.tracking_error_max_m {
            let v = m.tracking_error_max_m;
            push("tracking_error_max_m", v <= lim, num(v), num(lim));
        }
        if let Some(lim) = self.encoder_tracking_error_max_m {
            let v = m.encoder_tracking_error_max_m;
            push("encoder_tracking_error_max_m", v <= lim, num(v), num(lim));
        }
        if let Some(lim) = self.orientation_error_max_rad {
            // a run without an orientation (not a body's) fails the check rather than passing it
            let v = m.orientation_error_max_rad.unwrap_or(f64::NAN);
            push("orientation_error_max_rad", v <= lim, num(v), num(lim));
        }
        if let Some(lim) = self.tension_min_n {
            let v = m.tension_min_n;
            push("tension_min_n", v >= lim, num(v), num(lim));
        }
        if let Some(lim) = self.tension_max_n {
            let v = m.tension_max_n;
            push("tension_max_n", v <= lim, num(v), num(lim));
        }
        if let Some(lim) = self.estimated_tension_min_n {
            let v = m.estimated_tension_min_n;
            push("estimated_tension_min_n", v >= lim, num(v), num(lim));
        }
        let n = m.slack_events.len();
        match self.slack {
            SlackExpectation::Forbidden => push("no_slack", n == 0, n.into(), 0.into()),
            SlackExpectation::Allowed => {}
            SlackExpectation::Expected => {
                push("slack_expected", n > 0, n.into(), ">= 1".into());
                if let Some(c) = self.slack_cable {
                    let first = m.slack_events.first().map(|e| e.cable);
                    let ok = first == Some(usize::from(c));
                    push("first_slack_cable", ok, serde_json::json!(first), c.into());
                }
                if let Some([a, b]) = self.slack_start_window_s {
                    let first = m.slack_events.first().map(|e| e.start_s);
                    let ok = first.is_some_and(|t| t >= a && t <= b);
                    push(
                        "slack_start_s",
                        ok,
                        first.map(num).unwrap_or(serde_json::Value::Null),
                        serde_json::json!([a, b]),
                    );
                }
            }
        }
        if let Some(lim) = self.torque_max_nm {
            let v = m.torque_max_nm;
            push("torque_max_nm", v <= lim, num(v), num(lim));
        }
        if let Some(lim) = self.real_time_factor_min {
            let v = m.real_time_factor;
            push("real_time_factor_min", v >= lim, num(v), num(lim));
        }
        out
    }
}

/// A check's value or limit in display units, chosen by the unit its name ends with: metres as
/// mm (4 decimals), N and N m with 3, seconds with 4, ratios with 2; counts and words as they are.
/// Full precision stays in `--json`.
pub fn shown(name: &str, v: &serde_json::Value) -> String {
    let one = |x: f64| {
        if name.ends_with("_rad") {
            format!("{:.4} mrad", x * 1e3)
        } else if name.ends_with("_m") {
            format!("{:.4} mm", x * 1e3)
        } else if name.ends_with("_nm") {
            format!("{x:.3} N m")
        } else if name.ends_with("_n") {
            format!("{x:.3} N")
        } else if name.ends_with("_s") {
            format!("{x:.4} s")
        } else if name.starts_with("real_time_factor") {
            format!("{x:.1}x")
        } else if name.starts_with("slack_probability") {
            format!("{x:.4}")
        } else {
            format!("{x}")
        }
    };
    match v {
        serde_json::Value::Number(n) if n.is_f64() => one(n.as_f64().unwrap_or(f64::NAN)),
        serde_json::Value::Array(a) => {
            let parts: Vec<String> = a.iter().map(|x| shown(name, x)).collect();
            format!("[{}]", parts.join(", "))
        }
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Null => "-".into(),
        other => other.to_string(),
    }
}

/// The checks as the text reports print them, then the verdict line.
pub fn checks_text(checks: &[CheckOutcome], passed: bool) -> String {
    let mut s = String::new();
    if checks.is_empty() {
        s += "checks       none configured\n";
    } else {
        s += "checks\n";
        for c in checks {
            s += &format!(
                "  {}  {:<30} value {}  limit {}\n",
                if c.passed { "pass" } else { "FAIL" },
                c.name,
                shown(&c.name, &c.value),
                shown(&c.name, &c.limit)
            );
        }
    }
    let failed = checks.iter().filter(|c| !c.passed).count();
    s += &format!(
        "result       {} ({} of {} passed)\n",
        if passed { "PASS" } else { "FAIL" },
        checks.len() - failed,
        crate::message::count(checks.len() as u64, "check")
    );
    s
}

/// The checks that failed, one line each: `name: value V limit L`.
pub fn failed_lines(checks: &[CheckOutcome]) -> Vec<String> {
    checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| {
            format!(
                "{}: value {} limit {}",
                c.name,
                shown(&c.name, &c.value),
                shown(&c.name, &c.limit)
            )
        })
        .collect()
}

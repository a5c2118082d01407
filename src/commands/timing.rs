//! The flags of `plan` and `run` that change the scenario before it is planned (`--timing`,
//! `--set`), defined once for both, and loading the scenario they apply to.

use crate::Scenario;
use std::path::Path;

/// Timing methods on the command line.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Timing {
    Quintic,
    TimeOptimal,
    Smooth,
    RateLimited,
}

impl From<Timing> for taut_planner::TimingMethod {
    fn from(t: Timing) -> Self {
        match t {
            Timing::Quintic => taut_planner::TimingMethod::Quintic,
            Timing::TimeOptimal => taut_planner::TimingMethod::TimeOptimal,
            Timing::Smooth => taut_planner::TimingMethod::Smooth,
            Timing::RateLimited => taut_planner::TimingMethod::RateLimited,
        }
    }
}

/// `--timing` and `--set` of `taut plan` and `taut run`.
#[derive(clap::Args, Debug, Default)]
pub struct Edits {
    /// Override the scenario's timing method.
    #[arg(long, value_enum)]
    pub timing: Option<Timing>,
    /// Set a scenario key first, as if the file said so: a number, true/false or a word, e.g.
    /// overrides.payload_mass_kg=2.1 or controller.structure=computed_torque (repeatable; `taut run
    /// --set` replays a `taut robust` sample).
    #[arg(long = "set", value_name = "KEY=V", requires = "scenario")]
    pub set: Vec<String>,
}

impl Edits {
    /// The scenario at `path` (without one: the embedded paper T1) with every `--set` written
    /// into it, its timing replaced by `--timing`.
    pub fn load(&self, path: Option<&Path>) -> anyhow::Result<Scenario> {
        let mut sc = match path {
            Some(p) if !self.set.is_empty() => crate::edit::load_with_sets(p, &self.set)?,
            Some(p) => Scenario::load(p)?,
            None => Scenario::embedded_t1(),
        };
        if let Some(t) = self.timing {
            set_timing(&mut sc, t.into());
        }
        Ok(sc)
    }
}

/// Replace the scenario's timing method (the planner's request and the file's `planner.timing`).
pub fn set_timing(sc: &mut Scenario, timing: taut_planner::TimingMethod) {
    sc.request.settings.timing = timing;
    sc.spec.planner.timing = timing;
}

/// A timing method by its name as `--timing` takes it (`time-optimal`; `time_optimal` too).
pub fn timing_named(name: &str) -> Result<taut_planner::TimingMethod, String> {
    <Timing as clap::ValueEnum>::from_str(&name.trim().replace('_', "-"), false)
        .map(Into::into)
        .map_err(|_| format!("timing {name:?}: must be one of quintic, time_optimal, smooth, rate_limited"))
}

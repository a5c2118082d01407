//! `taut plan`, `run`, `check` and `sew` on a planar robot of the family (issue 14: robot files
//! with `kind = "point_mass"`); the Padova machine keeps its own path through the CLI.

pub mod run;
pub mod scenario;

pub use run::{plan, run, ticks_csv, timed_csv, PlanarPlanSummary, PlanarRunSummary};
pub use scenario::{robot_kind, PlanarScenario};

//! # taut
//!
//! The command-line front of the taut testbed: scenario files, reports and output files. The
//! mathematics lives in `taut-robot` and `taut-planner`, the physics in `taut-sim`.

pub mod checks;
pub mod compare;
pub mod output;
pub mod plots;
pub mod report;
pub mod run;
pub mod scenario;
pub mod suite;
pub mod sweep;

pub use scenario::{Scenario, ScenarioError};

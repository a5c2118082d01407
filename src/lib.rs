//! # taut
//!
//! The command-line front of the taut testbed: scenario files, reports and output files. The
//! mathematics lives in `taut-robot` and `taut-planner`, the physics in `taut-sim`.

pub mod chain_keys;
pub mod chain_planning;
pub mod checks;
pub mod commands;
pub mod compare;
pub mod compare_body;
pub mod compare_chain;
pub mod compare_table;
pub mod design;
pub mod edit;
pub mod init;
pub mod init_arc;
pub mod input;
pub mod interrupt;
pub mod long_run;
pub mod message;
pub mod output;
pub mod plan_times;
pub mod plant;
pub mod plots;
pub mod progress;
pub mod report;
pub mod report_body;
pub mod report_chain;
pub mod robust;
pub mod run;
pub mod run_body;
pub mod run_chain;
pub mod scenario;
pub mod scenario_body;
pub mod scenario_chain;
pub mod scenario_file;
pub mod sew;
pub mod sew_body;
pub mod sew_chain;
pub mod suite;
pub mod summary;
pub mod sweep;

pub use scenario::{Scenario, ScenarioError};

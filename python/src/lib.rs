//! `import taut`: the scenarios, the planner, the simulation, the studies and identification of the taut CLI,
//! from Python, with numpy arrays. Every function here calls the CLI crate's library (`taut`):
//! the same loading, the same `--set` keys, the same plan, run and study code; this crate only
//! converts between Python values and Rust ones.

// The library's errors carry the key, the value and what would be valid: large by design, returned
// only on cold paths and turned into a Python exception at once.
#![allow(clippy::result_large_err)]

mod arrays;
mod errors;
mod identify;
mod plan;
mod robot;
mod run;
mod scenario;
mod studies;
mod values;

use pyo3::prelude::*;

#[pymodule]
fn _taut(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<run::Run>()?;
    m.add_class::<studies::Robust>()?;
    m.add_class::<studies::Sweep>()?;
    m.add_class::<studies::Sew>()?;
    m.add_class::<identify::Identification>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(studies::robust, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sew, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    Ok(())
}

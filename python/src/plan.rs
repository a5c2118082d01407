//! `taut.plan`: the scenario's path planned (the CLI's `taut plan`), its summary and its samples.

use crate::arrays::{self, Columns};
use crate::errors;
use crate::scenario::Scenario;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use taut::report::{model_tensions, PlanSummary};

/// Most samples of a plan's arrays (about 100 bytes each per cable).
pub const MAX_SAMPLES: f64 = 1e8;

/// A planned trajectory: `summary` is the object of `taut plan --json`; the arrays sample the
/// timed plan at `rate_hz` from 0 to `tf_s` (`l` is the path coordinate `s`, m on a line or
/// spline, rad on an arc; `ld`, `ldd` its first and second time derivatives).
#[pyclass(module = "taut", frozen)]
pub struct Plan {
    /// `taut plan --json`: tf_s, binding, tensions, verification, ...
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// Sample times, s, shape (N,).
    #[pyo3(get)]
    time_s: Py<PyAny>,
    /// Path coordinate `s` at each sample (m, or rad on an arc), shape (N,).
    #[pyo3(get)]
    l: Py<PyAny>,
    /// `s'`, path units/s, shape (N,).
    #[pyo3(get)]
    ld: Py<PyAny>,
    /// `s''`, path units/s^2, shape (N,).
    #[pyo3(get)]
    ldd: Py<PyAny>,
    /// Payload position, m, shape (N, 2).
    #[pyo3(get)]
    position_m: Py<PyAny>,
    /// Payload velocity, m/s, shape (N, 2).
    #[pyo3(get)]
    velocity_mps: Py<PyAny>,
    /// Payload acceleration, m/s^2, shape (N, 2).
    #[pyo3(get)]
    acceleration_mps2: Py<PyAny>,
    /// The model's cable tensions, N, shape (N, cables) (NaN where the model gives none).
    #[pyo3(get)]
    tension_n: Py<PyAny>,
    /// The constraint envelopes on the planning grid (`taut plan --csv`): `l` (K,), `ld_lim`
    /// (a float), `ldd_inf`, `ldd_sup` (K,), `u_n`, `s_n` (K, rows): one row per cable, or per
    /// wrench facet of a redundant robot.
    #[pyo3(get)]
    envelope: Py<PyAny>,
    /// Final time, s.
    #[pyo3(get)]
    pub(crate) tf_s: f64,
    /// The plan passes the dense tension verification.
    #[pyo3(get)]
    verified: bool,
    pub plan: taut_planner::Plan,
}

#[pymethods]
impl Plan {
    fn __repr__(&self) -> String {
        format!(
            "taut.Plan(timing={:?}, tf_s={:.6}, verified={})",
            self.plan.request.settings.timing.to_string(),
            self.tf_s,
            self.verified
        )
    }
}

/// The samples of a plan, gathered without the GIL.
struct Samples {
    time_s: Vec<f64>,
    l: Vec<f64>,
    ld: Vec<f64>,
    ldd: Vec<f64>,
    x: Columns,
    xd: Columns,
    xdd: Columns,
    tension: Columns,
}

fn samples(robot: &taut_robot::Robot, plan: &taut_planner::Plan, rate_hz: f64) -> Samples {
    let m = robot.cable_count();
    let points = plan.sample_at_rate(rate_hz);
    let mut s = Samples {
        time_s: Vec::with_capacity(points.len()),
        l: Vec::with_capacity(points.len()),
        ld: Vec::with_capacity(points.len()),
        ldd: Vec::with_capacity(points.len()),
        x: Columns::new(2),
        xd: Columns::new(2),
        xdd: Columns::new(2),
        tension: Columns::new(m),
    };
    for p in &points {
        s.time_s.push(p.time_s);
        s.l.push(p.l);
        s.ld.push(p.ld);
        s.ldd.push(p.ldd);
        s.x.push(&[p.x.x, p.x.y]);
        s.xd.push(&[p.xd.x, p.xd.y]);
        s.xdd.push(&[p.xdd.x, p.xdd.y]);
        s.tension.push(&model_tensions(robot, plan, p));
    }
    s
}

/// The scenario with its timing replaced (`timing` as `--timing` takes it).
pub fn with_timing(sc: &Scenario, timing: Option<&str>) -> PyResult<taut::Scenario> {
    let mut s = sc.base().clone();
    if let Some(t) = timing {
        let t = taut::commands::timing::timing_named(t).map_err(errors::argument)?;
        taut::commands::timing::set_timing(&mut s, t);
    }
    Ok(s)
}

/// The Python object of a plan of `sc`.
pub fn plan_object(
    py: Python<'_>,
    sc: &taut::Scenario,
    plan: taut_planner::Plan,
    rate_hz: f64,
) -> PyResult<Plan> {
    if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 1e6) {
        return Err(errors::argument(format!(
            "rate_hz = {rate_hz}: must be a number in (0, 1e6]"
        )));
    }
    if plan.tf_s * rate_hz > MAX_SAMPLES {
        return Err(errors::argument(format!(
            "rate_hz = {rate_hz}: {:.3e} samples of the {:.4} s plan, more than {MAX_SAMPLES:e}; use a lower rate",
            plan.tf_s * rate_hz,
            plan.tf_s
        )));
    }
    let s = py.detach(|| samples(&sc.robot, &plan, rate_hz));
    let summary = crate::values::to_py(py, &PlanSummary::new(&sc.spec.name, &plan))?.unbind();
    let env = PyDict::new(py);
    let points = &plan.envelope.points;
    let rows = points.first().map_or(0, |e| e.u.len());
    env.set_item("l", arrays::vector(py, points.iter().map(|e| e.l).collect()))?;
    env.set_item("ld_lim", plan.envelope.ld_lim)?;
    env.set_item(
        "ldd_inf",
        arrays::vector(py, points.iter().map(|e| e.ldd_inf).collect()),
    )?;
    env.set_item(
        "ldd_sup",
        arrays::vector(py, points.iter().map(|e| e.ldd_sup).collect()),
    )?;
    let flat = |f: fn(&taut_planner::constraints::EnvelopePoint) -> &Vec<f64>| {
        points
            .iter()
            .flat_map(|e| f(e).iter().copied())
            .collect::<Vec<f64>>()
    };
    env.set_item("u_n", arrays::matrix(py, flat(|e| &e.u), rows)?)?;
    env.set_item("s_n", arrays::matrix(py, flat(|e| &e.s), rows)?)?;
    Ok(Plan {
        summary,
        time_s: arrays::vector(py, s.time_s),
        l: arrays::vector(py, s.l),
        ld: arrays::vector(py, s.ld),
        ldd: arrays::vector(py, s.ldd),
        position_m: s.x.array(py)?,
        velocity_mps: s.xd.array(py)?,
        acceleration_mps2: s.xdd.array(py)?,
        tension_n: s.tension.array(py)?,
        envelope: env.into_any().unbind(),
        tf_s: plan.tf_s,
        verified: plan.verification.ok,
        plan,
    })
}

/// Plan the scenario's path (`taut plan`): the timing of `[planner]`, or `timing` (`"quintic"`,
/// `"time_optimal"`, `"smooth"`, `"rate_limited"`); the arrays sampled at `rate_hz`. The GIL is
/// released while planning.
#[pyfunction]
#[pyo3(signature = (scenario, timing=None, rate_hz=1000.0))]
pub fn plan(py: Python<'_>, scenario: &Scenario, timing: Option<&str>, rate_hz: f64) -> PyResult<Plan> {
    let sc = with_timing(scenario, timing)?;
    let planned = py.detach(|| sc.plan()).map_err(|e| errors::scenario(&e))?;
    plan_object(py, &sc, planned, rate_hz)
}

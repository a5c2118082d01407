//! `taut.robust`, `taut.sweep` and `taut.sew`: the CLI's studies, their summaries and their tables
//! (one numpy column per CSV column of the CLI, under the CSV's column names).

use crate::arrays;
use crate::errors::{self, Parts};
use crate::scenario::Scenario;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use taut::robust::{summarize, Meta, Study};
use taut::sweep::{Design, SweepRow, Vary};

/// A Monte Carlo study over the scenario's `[uncertainty]` table (`taut robust`).
#[pyclass(module = "taut", frozen)]
pub struct Robust {
    /// `taut robust --json`: slack probability and its 95 % interval, per-cable quantiles,
    /// tracking-error quantiles, the worst sample, the check's verdict.
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// The study passed (its check, and every sample ran unless `allow_sample_errors`).
    #[pyo3(get)]
    passed: bool,
    /// One entry per sample, the columns of `taut robust --csv`: `sample`, each uncertain key,
    /// `tension_min{i}_n`, `slack{i}`, `tracking_error_max_m` (NaN where the sample did not
    /// run) and `error` (a list: None, or why the sample could not run).
    #[pyo3(get)]
    table: Py<PyAny>,
}

/// A grid or Monte Carlo design over numeric scenario keys (`taut sweep`).
#[pyclass(module = "taut", frozen)]
pub struct Sweep {
    /// Counts (`runs`, `passed`, `failed`, `errors`), the worst cases and `text`, the CLI's
    /// summary.
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// Every run passed its checks.
    #[pyo3(get)]
    passed: bool,
    /// One entry per run, the columns of `taut sweep --csv`.
    #[pyo3(get)]
    table: Py<PyAny>,
}

/// The static equilibrium workspace over the robot's base polygon (`taut sew`).
#[pyclass(module = "taut", frozen)]
pub struct Sew {
    /// `taut sew --json`: the fraction of the base polygon and the count of each class.
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// One entry per grid point, the columns of `taut sew --csv`: `x_m`, `y_m`, `class`
    /// (`feasible`, `slack`, `overload`, `unreachable`, `singular`), `tension{i}_n`.
    #[pyo3(get)]
    table: Py<PyAny>,
    /// Grid points along X and Y (the table is row-major from the bottom-left, X fastest).
    #[pyo3(get)]
    nx: usize,
    #[pyo3(get)]
    ny: usize,
}

fn numpy_strings<'py>(py: Python<'py>, v: Vec<String>) -> PyResult<Bound<'py, PyAny>> {
    py.import("numpy")?
        .getattr("array")?
        .call1((PyList::new(py, v)?,))
}

fn errors_list<'py>(py: Python<'py>, v: Vec<Option<String>>) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyList::new(py, v)?.into_any())
}

/// Monte Carlo over the scenario's `[uncertainty]` (`taut robust`): `samples` draws seeded by
/// `seed` (sample k depends only on (seed, k)), the nominal plan simulated on each sampled plant
/// in parallel, without the GIL.
#[pyfunction]
#[pyo3(signature = (scenario, samples=100, seed=1, allow_sample_errors=false))]
pub fn robust(
    py: Python<'_>,
    scenario: &Scenario,
    samples: usize,
    seed: u64,
    allow_sample_errors: bool,
) -> PyResult<Robust> {
    if !(1..=taut::robust::MAX_SAMPLES).contains(&samples) {
        return Err(errors::argument(format!(
            "samples = {samples}: must be between 1 and {}",
            taut::robust::MAX_SAMPLES
        )));
    }
    let study = Study::from_editable(scenario.edit.clone()).map_err(robust_error)?;
    let base = study.base();
    let meta = Meta {
        scenario: base.spec.name.clone(),
        file: base.file.clone(),
        // identifies the files of a shard; a study here writes none
        digest: String::new(),
        seed,
        samples,
        keys: study.key_names(),
        slack_probability_max: base.spec.checks.slack_probability_max,
        allow_sample_errors,
    };
    let (records, summary) = py
        .detach(|| {
            let plan = taut::robust::Nominal::of(study.base())?;
            let records: Vec<_> = study
                .run(&plan, seed, 0..samples, None, None, &|| {})
                .into_iter()
                .map(|r| r.0)
                .collect();
            let summary = summarize(&meta, &records);
            Ok::<_, taut::ScenarioError>((records, summary))
        })
        .map_err(|e| errors::scenario(&e))?;
    let table = PyDict::new(py);
    table.set_item(
        "sample",
        arrays::ints(py, records.iter().map(|r| r.index as i64).collect()),
    )?;
    for (j, k) in meta.keys.iter().enumerate() {
        table.set_item(
            k,
            arrays::vector(py, records.iter().map(|r| r.params[j]).collect()),
        )?;
    }
    let m = base.robot.cable_count();
    for i in 0..m {
        let t = records
            .iter()
            .map(|r| r.tension_min_n.as_ref().map_or(f64::NAN, |t| t[i]))
            .collect();
        table.set_item(format!("tension_min{}_n", i + 1), arrays::vector(py, t))?;
    }
    for i in 0..m {
        let s = records
            .iter()
            .map(|r| r.slack.get(i).copied().unwrap_or(false))
            .collect();
        table.set_item(format!("slack{}", i + 1), arrays::flags(py, s))?;
    }
    let e = records
        .iter()
        .map(|r| r.tracking_error_max_m.unwrap_or(f64::NAN))
        .collect();
    table.set_item("tracking_error_max_m", arrays::vector(py, e))?;
    table.set_item(
        "error",
        errors_list(py, records.iter().map(|r| r.error.clone()).collect())?,
    )?;
    Ok(Robust {
        passed: summary.passed,
        summary: crate::values::to_py(py, &summary)?.unbind(),
        table: table.into_any().unbind(),
    })
}

fn robust_error(e: taut::robust::RobustError) -> PyErr {
    match e {
        taut::robust::RobustError::Scenario(e) => errors::scenario(&e),
        taut::robust::RobustError::Uncertainty(u) => {
            let mut p = Parts::message(u.to_string());
            (p.key, p.reason) = (Some(u.key.clone()), u.reason.clone());
            p.raise()
        }
        other => Parts::message(other.to_string()).raise(),
    }
}

/// `{key: (from, to, n)}`, `{key: (from, to)}` or `["key=a..b:n", ...]` as the CLI's `--vary`.
fn varies(vary: &Bound<'_, PyAny>) -> PyResult<Vec<Vary>> {
    let mut specs: Vec<(String, String)> = Vec::new();
    if let Ok(d) = vary.cast::<PyDict>() {
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let t: Vec<f64> = v
                .extract()
                .map_err(|_| Parts::key(&key, v.to_string(), "give (from, to, n) or (from, to)").raise())?;
            let spec = match t.as_slice() {
                [a, b] => format!("{key}={a:?}..{b:?}"),
                [a, b, n] if n.fract() == 0.0 && *n >= 0.0 => format!("{key}={a:?}..{b:?}:{n}"),
                _ => return Err(Parts::key(&key, v.to_string(), "give (from, to, n) or (from, to)").raise()),
            };
            specs.push((key, spec));
        }
    } else if vary.is_instance_of::<PyList>()
        || vary.is_instance_of::<PyTuple>()
        || vary.is_instance_of::<PyString>()
    {
        let items: Vec<String> = if vary.is_instance_of::<PyString>() {
            vec![vary.extract()?]
        } else {
            vary.extract()?
        };
        for s in items {
            let key = s.split_once('=').map_or(s.clone(), |(k, _)| k.trim().to_string());
            specs.push((key, s));
        }
    } else {
        return Err(errors::argument(
            "vary: give {key: (from, to, n)} or a list of \"key=a..b:n\" strings",
        ));
    }
    specs
        .into_iter()
        .map(|(key, spec)| {
            spec.parse::<Vary>()
                .map_err(|reason| Parts::key(&key, spec.split_once('=').map_or("", |x| x.1), reason).raise())
        })
        .collect()
}

fn sweep_error(e: taut::sweep::SweepError, vary: &[Vary]) -> PyErr {
    use taut::sweep::SweepError as E;
    match e {
        E::Scenario(e) => errors::scenario(&e),
        E::Twice { key } => Parts::key(
            &key,
            "(twice)",
            "the key is varied twice (each key once, with one range)",
        )
        .raise(),
        E::Corner { keys, reason } => {
            let mut p = Parts::message(format!("vary: the scenario with {keys} is not valid: {reason}"));
            p.key = vary
                .iter()
                .map(|v| v.key.clone())
                .find(|k| reason.contains(k.as_str()));
            p.raise()
        }
        other => Parts::message(other.to_string()).raise(),
    }
}

/// A grid (default) or Monte Carlo (`samples`, seeded by `seed`) design over numeric scenario
/// keys (`taut sweep`): `vary = {"controller.pulley_kp_nm_per_rad": (1, 4, 4)}` is `--vary
/// controller.pulley_kp_nm_per_rad=1..4:4`. Runs in parallel, without the GIL.
#[pyfunction]
#[pyo3(signature = (scenario, vary, samples=None, seed=1))]
pub fn sweep(
    py: Python<'_>,
    scenario: &Scenario,
    vary: &Bound<'_, PyAny>,
    samples: Option<usize>,
    seed: u64,
) -> PyResult<Sweep> {
    let vary = varies(vary)?;
    let keys = vary.clone();
    let sw = taut::sweep::Sweep::from_editable(scenario.edit.clone(), vary, samples)
        .map_err(|e| sweep_error(e, &keys))?;
    let design = Design {
        vary: sw.vary.clone(),
        samples,
        seed,
    };
    let (rows, tally) = py.detach(|| {
        let mut rows: Vec<SweepRow> = Vec::new();
        let tally = sw.run_streamed(&design, 0..design.len(), &|| {}, &mut |chunk| {
            rows.extend_from_slice(chunk);
            Ok(())
        });
        (rows, tally)
    });
    let tally = tally.map_err(|e| errors::argument(e.to_string()))?;
    let m = sw.base().robot.cable_count();
    let table = PyDict::new(py);
    table.set_item(
        "run",
        arrays::ints(py, rows.iter().map(|r| r.index as i64).collect()),
    )?;
    for (j, v) in sw.vary.iter().enumerate() {
        table.set_item(
            &v.key,
            arrays::vector(py, rows.iter().map(|r| r.values[j]).collect()),
        )?;
    }
    let ok = |f: &dyn Fn(&taut::summary::RunSummary) -> f64| -> Vec<f64> {
        rows.iter()
            .map(|r| r.outcome.as_ref().map_or(f64::NAN, f))
            .collect()
    };
    let passed: Vec<bool> = rows
        .iter()
        .map(|r| r.outcome.as_ref().is_ok_and(|o| o.passed))
        .collect();
    table.set_item("passed", arrays::flags(py, passed))?;
    table.set_item("tf_s", arrays::vector(py, ok(&|o| o.tf_s)))?;
    table.set_item(
        "tracking_error_max_m",
        arrays::vector(py, ok(&|o| o.tracking_error_max_m)),
    )?;
    table.set_item(
        "tracking_error_rms_m",
        arrays::vector(py, ok(&|o| o.tracking_error_rms_m)),
    )?;
    for i in 0..m {
        table.set_item(
            format!("tension_min{}_n", i + 1),
            arrays::vector(py, ok(&|o| o.tension_min_n[i])),
        )?;
    }
    for i in 0..m {
        table.set_item(
            format!("tension_max{}_n", i + 1),
            arrays::vector(py, ok(&|o| o.tension_max_n[i])),
        )?;
    }
    table.set_item(
        "slack_events",
        arrays::vector(py, ok(&|o| o.slack_events.len() as f64)),
    )?;
    for i in 0..m {
        table.set_item(
            format!("torque_max{}_nm", i + 1),
            arrays::vector(py, ok(&|o| o.torque_max_nm[i])),
        )?;
    }
    let errs = rows.iter().map(|r| r.outcome.as_ref().err().cloned()).collect();
    table.set_item("error", errors_list(py, errs)?)?;
    let summary = PyDict::new(py);
    summary.set_item("runs", tally.runs)?;
    summary.set_item("passed", tally.passed)?;
    summary.set_item("failed", tally.failed)?;
    summary.set_item("errors", tally.errors)?;
    let named = |values: &[f64]| -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        for (v, x) in sw.vary.iter().zip(values) {
            d.set_item(&v.key, x)?;
        }
        Ok(d)
    };
    match &tally.worst_tension {
        Some((run, values, t, cable)) => {
            let d = PyDict::new(py);
            d.set_item("run", run)?;
            d.set_item("values", named(values)?)?;
            d.set_item("tension_n", t)?;
            d.set_item("cable", cable)?;
            summary.set_item("worst_tension", d)?;
        }
        None => summary.set_item("worst_tension", py.None())?,
    }
    match &tally.worst_tracking {
        Some((run, values, e)) => {
            let d = PyDict::new(py);
            d.set_item("run", run)?;
            d.set_item("values", named(values)?)?;
            d.set_item("tracking_error_max_m", e)?;
            summary.set_item("worst_tracking", d)?;
        }
        None => summary.set_item("worst_tracking", py.None())?,
    }
    summary.set_item("text", sw.summary(&tally))?;
    Ok(Sweep {
        passed: tally.all_passed(),
        summary: summary.into_any().unbind(),
        table: table.into_any().unbind(),
    })
}

/// Why a point payload's map takes no orientation.
const POINT_ORIENTATION: &str = "the robot's payload is a point, which has no orientation (it applies to a \
    rigid body, [payload] kind = \"body\")";

/// The static equilibrium workspace (`taut sew`) of a robot: a `Robot`, the path of a robot file,
/// or a `Scenario` (its planner's robot: the robot file with `[overrides]` and the scenario's
/// tension bounds), on an `nx` x `ny` grid of the base polygon; a rigid body's at the orientation
/// `orientation_rad` (default 0; `--orientation-rad`), which a point payload has not.
#[pyfunction]
#[pyo3(signature = (robot, nx=72, ny=112, orientation_rad=None))]
pub fn sew(
    py: Python<'_>,
    robot: &Bound<'_, PyAny>,
    nx: usize,
    ny: usize,
    orientation_rad: Option<f64>,
) -> PyResult<Sew> {
    for (name, n) in [("nx", nx), ("ny", ny)] {
        if !(2..=2000).contains(&n) {
            return Err(errors::argument(format!(
                "{name} = {n}: must be between 2 and 2000"
            )));
        }
    }
    // the robot and the file it came from (none for a `Robot`)
    let (robot, file): (taut_robot::Robot, Option<String>) =
        if let Ok(r) = robot.cast::<crate::robot::Robot>() {
            (r.get().robot.clone(), None)
        } else if let Ok(s) = robot.cast::<Scenario>() {
            let s = s.borrow();
            (s.base().robot.clone(), Some(s.base().file.clone()))
        } else if let Ok(p) = robot.extract::<std::path::PathBuf>() {
            let r = py.import("taut")?.getattr("Robot")?.call_method1("load", (&p,))?;
            (
                r.cast::<crate::robot::Robot>()?.get().robot.clone(),
                Some(p.display().to_string()),
            )
        } else {
            return Err(errors::argument(
                "robot: give a taut.Robot, a taut.Scenario or a robot file's path",
            ));
        };
    if let Some(chain) = robot.chain() {
        let shown = file.clone().unwrap_or_else(|| robot.params.name.clone());
        let chain = chain.map_err(|e| errors::argument(format!("{shown}: {e}")))?;
        return chain_sew(py, &robot, &chain, nx, ny, orientation_rad);
    }
    let phi = match (robot.body().is_some(), orientation_rad) {
        (true, phi) => Some(orientation(phi)?),
        (false, None) => None,
        (false, Some(phi)) => {
            return Err(errors::argument(format!(
                "orientation_rad = {phi}: {POINT_ORIENTATION}"
            )))
        }
    };
    let map = py.detach(|| match phi {
        Some(phi) => taut_robot::body::body_sew_map(&robot, phi, nx, ny),
        None => Some(taut_robot::prelude::sew_map(&robot, nx, ny)),
    });
    let map = map.ok_or_else(|| errors::argument("robot: not a rigid body"))?;
    let table = PyDict::new(py);
    table.set_item(
        "x_m",
        arrays::vector(py, map.points.iter().map(|p| p.x_m).collect()),
    )?;
    table.set_item(
        "y_m",
        arrays::vector(py, map.points.iter().map(|p| p.y_m).collect()),
    )?;
    let classes: Vec<String> = map
        .points
        .iter()
        .map(|p| taut::sew::class_name(p.class))
        .collect();
    table.set_item("class", numpy_strings(py, classes)?)?;
    for i in 0..robot.cable_count() {
        let t = map.points.iter().map(|p| p.tension_n[i]).collect();
        table.set_item(format!("tension{}_n", i + 1), arrays::vector(py, t))?;
    }
    Ok(Sew {
        summary: crate::values::json(py, &taut::sew::json(&robot, &map, phi))?.unbind(),
        table: table.into_any().unbind(),
        nx,
        ny,
    })
}

/// The map's orientation, rad: `orientation_rad` (default 0), finite and within the bound a
/// scenario's orientation takes.
fn orientation(orientation_rad: Option<f64>) -> PyResult<f64> {
    let phi = orientation_rad.unwrap_or(0.0);
    let max = taut::scenario_body::MAX_ORIENTATION_RAD;
    if !(phi.is_finite() && phi.abs() <= max) {
        return Err(errors::argument(format!(
            "orientation_rad = {phi}: must be a finite orientation with |value| <= {max} (rad)"
        )));
    }
    Ok(phi)
}

/// The map of a payload on a passive chain (`taut sew` of a chain): its static balance at the
/// orientation where the pose takes one (0 by default), with a column per joint coordinate.
fn chain_sew(
    py: Python<'_>,
    robot: &taut_robot::Robot,
    chain: &taut_robot::chain::Chain,
    nx: usize,
    ny: usize,
    orientation_rad: Option<f64>,
) -> PyResult<Sew> {
    let phi = match (chain.no_orientation_reason(), orientation_rad) {
        (Some(why), Some(phi)) => {
            return Err(errors::argument(format!("orientation_rad = {phi}: {why}")));
        }
        (Some(_), None) => None,
        (None, phi) => Some(orientation(phi)?),
    };
    let map = py
        .detach(|| taut_robot::chain::chain_sew_map(robot, phi, nx, ny))
        .ok_or_else(|| errors::argument("robot: not on a passive chain"))?
        .map_err(|e| errors::argument(format!("robot: {e}")))?;
    let points = &map.map.points;
    let table = PyDict::new(py);
    table.set_item("x_m", arrays::vector(py, points.iter().map(|p| p.x_m).collect()))?;
    table.set_item("y_m", arrays::vector(py, points.iter().map(|p| p.y_m).collect()))?;
    let classes: Vec<String> = points.iter().map(|p| taut::sew::class_name(p.class)).collect();
    table.set_item("class", numpy_strings(py, classes)?)?;
    for k in 0..chain.freedom() {
        let q = map.q_rad.iter().map(|q| q[k]).collect();
        table.set_item(format!("joint{}_rad", k + 1), arrays::vector(py, q))?;
    }
    for i in 0..robot.cable_count() {
        let t = points.iter().map(|p| p.tension_n[i]).collect();
        table.set_item(format!("tension{}_n", i + 1), arrays::vector(py, t))?;
    }
    Ok(Sew {
        summary: crate::values::json(py, &taut::sew_chain::json(robot, chain, &map))?.unbind(),
        table: table.into_any().unbind(),
        nx,
        ny,
    })
}

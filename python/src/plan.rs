//! `taut.plan`: the scenario's path planned (the CLI's `taut plan`), whichever the robot's payload
//! (a point, a rigid body, a payload on a passive chain), its summary and its samples.

use crate::arrays::{self, Columns};
use crate::errors::{self, Parts};
use crate::scenario::Scenario;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use taut::report::{model_tensions, PlanSummary};
use taut::robust::{Nominal, NominalPlan};

/// Most samples of a point payload's plan arrays (about 100 bytes each per cable).
pub const MAX_SAMPLES: f64 = 1e8;

/// A planned trajectory: `summary` is the object of `taut plan --json`; the arrays sample the
/// timed plan at `rate_hz` from 0 to `tf_s` (`l` is the path coordinate `s`: m on a line or
/// spline, rad on a point's arc, m of the pose coordinate for a body or a chain; `ld`, `ldd` its
/// first and second time derivatives). `kind` is the payload's: `"point"`, `"body"` or
/// `"chain"`; an array that means nothing for the kind is None.
#[pyclass(module = "taut", frozen)]
pub struct Plan {
    /// `taut plan --json`: tf_s, binding, tensions, verification, ... (`body` or `chain` the
    /// kind's own part).
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// `"point"`, `"body"` (a free rigid body) or `"chain"` (a payload on a passive chain).
    #[pyo3(get)]
    kind: &'static str,
    /// Sample times, s, shape (N,).
    #[pyo3(get)]
    time_s: Py<PyAny>,
    /// Path coordinate `s` at each sample (m, or rad on a point's arc), shape (N,).
    #[pyo3(get)]
    l: Py<PyAny>,
    /// `s'`, path units/s, shape (N,).
    #[pyo3(get)]
    ld: Py<PyAny>,
    /// `s''`, path units/s^2, shape (N,).
    #[pyo3(get)]
    ldd: Py<PyAny>,
    /// Payload position (a body's origin, a chain's end), m, shape (N, 2).
    #[pyo3(get)]
    position_m: Py<PyAny>,
    /// Its velocity, m/s, shape (N, 2).
    #[pyo3(get)]
    velocity_mps: Py<PyAny>,
    /// Its acceleration, m/s^2, shape (N, 2).
    #[pyo3(get)]
    acceleration_mps2: Py<PyAny>,
    /// A body payload's pose `(x_m, y_m, phi_rad)`, shape (N, 3); None for a point.
    #[pyo3(get)]
    pose: Py<PyAny>,
    /// Its time derivative (m/s, m/s, rad/s), shape (N, 3); None for a point.
    #[pyo3(get)]
    pose_velocity: Py<PyAny>,
    /// Its second time derivative (m/s^2, m/s^2, rad/s^2), shape (N, 3); None for a point.
    #[pyo3(get)]
    pose_acceleration: Py<PyAny>,
    /// A chain's coordinates, rad, shape (N, freedom): each link's absolute angle from +X, then
    /// a pivoted body's orientation; None without a chain.
    #[pyo3(get)]
    joints_rad: Py<PyAny>,
    /// Their rates, rad/s, shape (N, freedom); None without a chain.
    #[pyo3(get)]
    joint_velocity_radps: Py<PyAny>,
    /// Their accelerations, rad/s^2, shape (N, freedom); None without a chain.
    #[pyo3(get)]
    joint_acceleration_radps2: Py<PyAny>,
    /// The model's cable lengths (from each exit point to the payload or the cable's attachment),
    /// m, shape (N, cables).
    #[pyo3(get)]
    cable_length_m: Py<PyAny>,
    /// The model's cable tensions, N, shape (N, cables) (NaN where the model gives none).
    #[pyo3(get)]
    tension_n: Py<PyAny>,
    /// A point payload's constraint envelopes on the planning grid (`taut plan --csv`): `l` (K,),
    /// `ld_lim` (a float), `ldd_inf`, `ldd_sup` (K,), `u_n`, `s_n` (K, rows): one row per cable,
    /// or per wrench facet of a redundant robot. None for a body or a chain (their timings are
    /// planned on tension rows, not on these envelopes).
    #[pyo3(get)]
    envelope: Py<PyAny>,
    /// Final time, s.
    #[pyo3(get)]
    pub(crate) tf_s: f64,
    /// The plan passes the dense tension verification.
    #[pyo3(get)]
    verified: bool,
    timing: String,
}

#[pymethods]
impl Plan {
    fn __repr__(&self) -> String {
        format!(
            "taut.Plan(kind={:?}, timing={:?}, tf_s={:.6}, verified={})",
            self.kind,
            self.timing,
            self.tf_s,
            if self.verified { "True" } else { "False" }
        )
    }
}

/// The samples of a plan, gathered without the GIL; `pose` and `joints` only for the kinds that
/// have them.
struct Samples {
    time_s: Vec<f64>,
    l: Vec<f64>,
    ld: Vec<f64>,
    ldd: Vec<f64>,
    x: Columns,
    xd: Columns,
    xdd: Columns,
    pose: Option<[Columns; 3]>,
    joints: Option<[Columns; 3]>,
    length: Columns,
    tension: Columns,
}

impl Samples {
    fn new(cables: usize, pose: bool, freedom: Option<usize>) -> Samples {
        Samples {
            time_s: Vec::new(),
            l: Vec::new(),
            ld: Vec::new(),
            ldd: Vec::new(),
            x: Columns::new(2),
            xd: Columns::new(2),
            xdd: Columns::new(2),
            pose: pose.then(|| [Columns::new(3), Columns::new(3), Columns::new(3)]),
            joints: freedom.map(|f| [Columns::new(f), Columns::new(f), Columns::new(f)]),
            length: Columns::new(cables),
            tension: Columns::new(cables),
        }
    }

    fn path(&mut self, t: f64, s: f64, sd: f64, sdd: f64) {
        self.time_s.push(t);
        self.l.push(s);
        self.ld.push(sd);
        self.ldd.push(sdd);
    }

    /// The payload's position rows, and a body's pose rows from them (`x`, `xd`, `xdd` of two or
    /// three entries).
    fn motion(&mut self, x: &[f64], xd: &[f64], xdd: &[f64]) {
        self.x.push(&x[..2]);
        self.xd.push(&xd[..2]);
        self.xdd.push(&xdd[..2]);
        if let Some([p, pd, pdd]) = &mut self.pose {
            p.push(x);
            pd.push(xd);
            pdd.push(xdd);
        }
    }
}

fn point_samples(robot: &taut_robot::Robot, plan: &taut_planner::Plan, rate_hz: f64) -> Samples {
    let mut s = Samples::new(robot.cable_count(), false, None);
    for p in &plan.sample_at_rate(rate_hz) {
        s.path(p.time_s, p.l, p.ld, p.ldd);
        s.motion(&[p.x.x, p.x.y], &[p.xd.x, p.xd.y], &[p.xdd.x, p.xdd.y]);
        s.length.push(&robot.lengths(p.x));
        s.tension.push(&model_tensions(robot, plan, p));
    }
    s
}

fn body_samples(
    sc: &taut::Scenario,
    b: &taut::scenario_body::BodyRequest,
    plan: &taut_planner::body_plan::BodyPlan,
    rate_hz: f64,
) -> Samples {
    use taut::report_body::{rate_times, samples};
    let mut s = Samples::new(sc.robot.cable_count(), true, None);
    let Some(body) = sc.robot.body() else {
        return s;
    };
    for p in samples(&sc.robot, b, plan, rate_times(plan, rate_hz).into_iter()) {
        s.path(p.time_s, p.s, p.sd, p.sdd);
        s.motion(p.q.as_slice(), p.qd.as_slice(), p.qdd.as_slice());
        s.length.push(&body.lengths(p.q));
        s.tension.push(&p.tension_n);
    }
    s
}

/// The chain's samples: the pose's rates from the joints' (`J qd`, `J qdd + Jd qd`).
fn chain_samples(
    chain: &taut_robot::chain::Chain,
    (lo, hi): (f64, f64),
    plan: &taut_planner::chain_plan::ChainPlan,
    rate_hz: f64,
) -> Result<Samples, String> {
    use taut::report_chain::{rate_times, samples};
    let body = chain.params.payload.body().is_some();
    let mut s = Samples::new(chain.cable_count(), body, Some(chain.freedom()));
    for p in samples(chain, plan, rate_times(plan, rate_hz).into_iter(), lo, hi)? {
        s.path(p.time_s, p.s, p.sd, p.sdd);
        let j = chain.payload_jacobian(&p.q);
        let v = &j * &p.qd;
        let a = &j * &p.qdd + chain.payload_jd_qd(&p.q, &p.qd);
        let mut x = vec![p.end.x, p.end.y];
        x.extend(p.phi);
        s.motion(&x, v.as_slice(), a.as_slice());
        if let Some([q, qd, qdd]) = &mut s.joints {
            q.push(p.q.as_slice());
            qd.push(p.qd.as_slice());
            qdd.push(p.qdd.as_slice());
        }
        s.length.push(&chain.cable_lengths(&p.q));
        s.tension.push(&p.tension_n);
    }
    Ok(s)
}

/// The samples at `rate_hz` and the `taut plan --json` object of a plan of `sc` (the CLI's own
/// summary: a body's and a chain's from their dense samples, as `taut plan` takes them).
fn sampled(
    sc: &taut::Scenario,
    plan: &Nominal,
    rate_hz: f64,
) -> Result<(Samples, serde_json::Value), String> {
    fn json<T: serde::Serialize>(v: &T) -> Result<serde_json::Value, String> {
        serde_json::to_value(v).map_err(|e| e.to_string())
    }
    match plan {
        Nominal::Point(p) => Ok((
            point_samples(&sc.robot, p, rate_hz),
            json(&PlanSummary::new(&sc.spec.name, p))?,
        )),
        Nominal::Body(p) => {
            use taut::report_body::{even_times, samples, BodyPlanSummary};
            let b = sc
                .body
                .as_ref()
                .ok_or("the scenario's robot carries no rigid body")?;
            let n = p.verification.samples.clamp(2, 100_000);
            let dense = samples(&sc.robot, b, p, even_times(p, n));
            let summary = BodyPlanSummary::new(&sc.spec.name, b, sc.request.path.kind(), p, &dense);
            Ok((body_samples(sc, b, p, rate_hz), json(&summary)?))
        }
        Nominal::Chain(p) => {
            use taut::report_chain::{even_times, samples, ChainPlanSummary};
            let c = sc
                .chain
                .as_ref()
                .ok_or("the scenario's robot has no passive [chain]")?;
            let chain = taut_planner::chain_plan::chain_of(&sc.robot).map_err(|e| e.to_string())?;
            let bounds = (sc.robot.params.limits.min_n(), sc.robot.params.limits.max_n());
            let n = p.verification.samples.clamp(2, 100_000);
            let dense = samples(&chain, p, even_times(p, n), bounds.0, bounds.1)?;
            let summary = ChainPlanSummary::new(&sc.spec.name, &chain, c, sc.request.path.kind(), p, &dense);
            Ok((chain_samples(&chain, bounds, p, rate_hz)?, json(&summary)?))
        }
    }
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

/// The point payload's envelopes as a dict.
fn envelope(py: Python<'_>, plan: &taut_planner::Plan) -> PyResult<Py<PyAny>> {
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
    Ok(env.into_any().unbind())
}

/// The Python object of a plan of `sc`.
pub fn plan_object(py: Python<'_>, sc: &taut::Scenario, plan: Nominal, rate_hz: f64) -> PyResult<Plan> {
    if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 1e6) {
        return Err(errors::argument(format!(
            "rate_hz = {rate_hz}: must be a number in (0, 1e6]"
        )));
    }
    let (kind, verified, most) = match &plan {
        Nominal::Point(p) => ("point", p.verification.ok, MAX_SAMPLES),
        Nominal::Body(p) => ("body", p.verification.ok, taut::report_body::MAX_SAMPLES as f64),
        Nominal::Chain(p) => ("chain", p.verification.ok, taut::report_chain::MAX_SAMPLES as f64),
    };
    let tf_s = plan.tf_s();
    if tf_s * rate_hz > most {
        return Err(errors::argument(format!(
            "rate_hz = {rate_hz}: {:.3e} samples of the {tf_s:.4} s plan, more than {most:e}; use a lower rate",
            tf_s * rate_hz,
        )));
    }
    let (s, summary) = py.detach(|| sampled(sc, &plan, rate_hz)).map_err(|e| {
        let mut p = Parts::message(format!("{}: {e}", sc.file));
        (p.file, p.reason) = (Some(sc.file.clone()), e);
        p.raise()
    })?;
    let envelope = match &plan {
        Nominal::Point(p) => envelope(py, p)?,
        _ => py.None(),
    };
    let three = |c: Option<[Columns; 3]>| -> PyResult<[Py<PyAny>; 3]> {
        Ok(match c {
            Some([a, b, c]) => [a.array(py)?, b.array(py)?, c.array(py)?],
            None => [py.None(), py.None(), py.None()],
        })
    };
    let [pose, pose_velocity, pose_acceleration] = three(s.pose)?;
    let [joints_rad, joint_velocity_radps, joint_acceleration_radps2] = three(s.joints)?;
    Ok(Plan {
        summary: crate::values::json(py, &summary)?.unbind(),
        kind,
        time_s: arrays::vector(py, s.time_s),
        l: arrays::vector(py, s.l),
        ld: arrays::vector(py, s.ld),
        ldd: arrays::vector(py, s.ldd),
        position_m: s.x.array(py)?,
        velocity_mps: s.xd.array(py)?,
        acceleration_mps2: s.xdd.array(py)?,
        pose,
        pose_velocity,
        pose_acceleration,
        joints_rad,
        joint_velocity_radps,
        joint_acceleration_radps2,
        cable_length_m: s.length.array(py)?,
        tension_n: s.tension.array(py)?,
        envelope,
        tf_s,
        verified,
        timing: sc.request.settings.timing.to_string(),
    })
}

/// Plan the scenario's path (`taut plan`), whichever its payload: the timing of `[planner]`, or
/// `timing` (`"quintic"`, `"time_optimal"`, `"smooth"`, `"rate_limited"`); the arrays sampled at
/// `rate_hz`. The GIL is released while planning.
#[pyfunction]
#[pyo3(signature = (scenario, timing=None, rate_hz=1000.0))]
pub fn plan(py: Python<'_>, scenario: &Scenario, timing: Option<&str>, rate_hz: f64) -> PyResult<Plan> {
    let sc = with_timing(scenario, timing)?;
    let planned = py.detach(|| Nominal::of(&sc)).map_err(|e| errors::scenario(&e))?;
    plan_object(py, &sc, planned, rate_hz)
}

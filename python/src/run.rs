//! `taut.run`: plan, simulate and check a scenario (the CLI's `taut run`), whichever its payload
//! (a point, a rigid body, a payload on a passive chain), with every control tick as numpy arrays.

use crate::arrays::{self, Columns};
use crate::errors::{self, Parts};
use crate::scenario::Scenario;
use pyo3::prelude::*;
use pyo3::types::IntoPyDict;
use std::cell::{Cell, RefCell};
use std::path::{Path, PathBuf};
use taut::robust::{Nominal, NominalPlan};
use taut_sim::identify::RigLogWriter;
use taut_sim::{Recorder, TickSample};

/// Control ticks between two looks for a pending KeyboardInterrupt.
const SIGNAL_TICKS: usize = 2000;

/// A simulated run: `summary` is the object of `taut run --json` (its `checks` too); the arrays
/// hold every `every`-th control tick, one row per tick.
#[pyclass(module = "taut", frozen)]
pub struct Run {
    /// `taut run --json`: passed, tf_s, tracking errors, tension extremes, slack events, checks...
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// Every configured check passed.
    #[pyo3(get)]
    passed: bool,
    /// The checks: a list of `{"name", "passed", "value", "limit"}`.
    #[pyo3(get)]
    checks: Py<PyAny>,
    /// The plan that was simulated.
    #[pyo3(get)]
    plan: Py<crate::plan::Plan>,
    /// Tick times, s, shape (N,).
    #[pyo3(get)]
    time_s: Py<PyAny>,
    /// Planned payload position, m, shape (N, 2).
    #[pyo3(get)]
    planned_position_m: Py<PyAny>,
    /// True payload position, m, shape (N, 2).
    #[pyo3(get)]
    true_position_m: Py<PyAny>,
    /// The payload's position estimated from the encoders (the arm's link encoders, or the
    /// motor encoders where it has none), m, shape (N, 2).
    #[pyo3(get)]
    encoder_position_m: Py<PyAny>,
    /// Planned payload velocity, m/s, shape (N, 2).
    #[pyo3(get)]
    planned_velocity_mps: Py<PyAny>,
    /// True payload velocity, m/s, shape (N, 2).
    #[pyo3(get)]
    true_velocity_mps: Py<PyAny>,
    /// The controller's velocity estimate, m/s, shape (N, 2).
    #[pyo3(get)]
    estimated_velocity_mps: Py<PyAny>,
    /// True cable tensions, N, shape (N, cables).
    #[pyo3(get)]
    tension_n: Py<PyAny>,
    /// True tensions averaged over the control period ending at the tick, N, shape (N, cables).
    #[pyo3(get)]
    tension_mean_n: Py<PyAny>,
    /// Tensions the controller commands, N, shape (N, cables).
    #[pyo3(get)]
    commanded_tension_n: Py<PyAny>,
    /// The model's tensions along the plan, N, shape (N, cables).
    #[pyo3(get)]
    planned_tension_n: Py<PyAny>,
    /// Motor torques commanded until the next tick (saturated), N m, shape (N, cables).
    #[pyo3(get)]
    motor_torque_nm: Py<PyAny>,
    /// Torque the current loop delivers, N m, shape (N, cables).
    #[pyo3(get)]
    drive_torque_nm: Py<PyAny>,
    /// Pulley angles, rad, shape (N, cables).
    #[pyo3(get)]
    pulley_angle_rad: Py<PyAny>,
    /// Drive friction torque of the last physics step (viscous part included), N m, shape
    /// (N, cables).
    #[pyo3(get)]
    friction_torque_nm: Py<PyAny>,
    /// Wrap angle of each cable on its guide pulley, rad (0 for a point exit), shape (N, cables).
    #[pyo3(get)]
    wrap_angle_rad: Py<PyAny>,
    /// Whether each cable is slack, shape (N, cables), bool.
    #[pyo3(get)]
    slack: Py<PyAny>,
    /// The arm's joints `phi1`, `phi2r = phi2 - phi1`, rad, shape (N, 2); None without an arm.
    #[pyo3(get)]
    arm_rad: Py<PyAny>,
    /// A body payload's planned pose `(x_m, y_m, phi_rad)`, shape (N, 3); None for a point.
    #[pyo3(get)]
    planned_pose: Py<PyAny>,
    /// A body payload's true pose `(x_m, y_m, phi_rad)`, shape (N, 3); None for a point.
    #[pyo3(get)]
    true_pose: Py<PyAny>,
    /// A body payload's orientation error `planned - true`, rad, shape (N,); None for a point.
    #[pyo3(get)]
    orientation_error_rad: Py<PyAny>,
    /// A passive chain's true coordinates (the links' absolute angles, then a pivoted body's
    /// orientation), rad, shape (N, freedom); None without a chain.
    #[pyo3(get)]
    joints_rad: Py<PyAny>,
    /// The coordinates the controller aims at, rad, shape (N, freedom); None without a chain.
    #[pyo3(get)]
    planned_joints_rad: Py<PyAny>,
    /// `planned - true` of each coordinate, rad, shape (N, freedom); None without a chain.
    #[pyo3(get)]
    joint_error_rad: Py<PyAny>,
}

#[pymethods]
impl Run {
    /// `|planned - true|` at every tick, m, shape (N,).
    #[getter]
    fn tracking_error_m<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = self
            .planned_position_m
            .bind(py)
            .sub(self.true_position_m.bind(py))?;
        py.import("numpy")?.getattr("linalg")?.call_method(
            "norm",
            (d,),
            Some(&[("axis", 1)].into_py_dict(py)?),
        )
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let tf = self.plan.bind(py).get().tf_s;
        format!(
            "taut.Run(passed={}, tf_s={tf:.6})",
            if self.passed { "True" } else { "False" }
        )
    }
}

/// Every `every`-th tick's values, column by column.
struct Ticks {
    every: usize,
    seen: usize,
    cables: usize,
    arm: bool,
    time_s: Vec<f64>,
    planned_x: Columns,
    true_x: Columns,
    encoder_x: Columns,
    planned_xd: Columns,
    true_xd: Columns,
    estimated_xd: Columns,
    tension: Columns,
    tension_mean: Columns,
    commanded: Columns,
    planned_tension: Columns,
    motor_torque: Columns,
    drive_torque: Columns,
    pulley: Columns,
    friction: Columns,
    wrap: Columns,
    slack: Vec<bool>,
    arm_rad: Columns,
    /// A body's true and planned orientation and its error, rad (empty for a point).
    orientation: Vec<f64>,
    planned_orientation: Vec<f64>,
    orientation_error: Vec<f64>,
    /// A chain's true and planned coordinates and their errors (width 0 without a chain).
    joints: Columns,
    planned_joints: Columns,
    joint_error: Columns,
    /// A KeyboardInterrupt (or other error) raised by a signal handler during the run.
    signal: RefCell<Option<PyErr>>,
    checks: Cell<usize>,
}

impl Ticks {
    fn new(every: usize, cables: usize, arm: bool) -> Ticks {
        let c = || Columns::new(cables);
        let two = || Columns::new(2);
        Ticks {
            every,
            seen: 0,
            cables,
            arm,
            time_s: Vec::new(),
            planned_x: two(),
            true_x: two(),
            encoder_x: two(),
            planned_xd: two(),
            true_xd: two(),
            estimated_xd: two(),
            tension: c(),
            tension_mean: c(),
            commanded: c(),
            planned_tension: c(),
            motor_torque: c(),
            drive_torque: c(),
            pulley: c(),
            friction: c(),
            wrap: c(),
            slack: Vec::new(),
            arm_rad: two(),
            orientation: Vec::new(),
            planned_orientation: Vec::new(),
            orientation_error: Vec::new(),
            joints: Columns::new(0),
            planned_joints: Columns::new(0),
            joint_error: Columns::new(0),
            signal: RefCell::new(None),
            checks: Cell::new(0),
        }
    }
}

impl Recorder for Ticks {
    fn tick(&mut self, s: &TickSample) {
        self.seen += 1;
        if (self.seen - 1) % self.every != 0 {
            return;
        }
        let v = |x: nalgebra::Vector2<f64>| [x.x, x.y];
        self.time_s.push(s.time_s);
        self.planned_x.push(&v(s.planned_x_m));
        self.true_x.push(&v(s.true_x_m));
        self.encoder_x.push(&v(s.encoder_x_m));
        self.planned_xd.push(&v(s.planned_xd_mps));
        self.true_xd.push(&v(s.true_xd_mps));
        self.estimated_xd.push(&v(s.estimated_xd_mps));
        self.tension.push(&s.tension_n);
        self.tension_mean.push(&s.tension_mean_n);
        self.commanded.push(&s.commanded_tension_n);
        self.planned_tension.push(&s.planned_tension_n);
        self.motor_torque.push(&s.motor_torque_nm);
        self.drive_torque.push(&s.drive_torque_nm);
        self.pulley.push(&s.pulley_angle_rad);
        self.friction.push(&s.friction_torque_nm);
        self.wrap.push(&s.wrap_angle_rad);
        self.slack.extend_from_slice(&s.slack);
        if let Some(a) = &s.arm {
            self.arm_rad.push(&[a.phi1_rad, a.phi2r_rad]);
        }
        if let (Some(o), Some(p), Some(e)) = (
            s.orientation_rad,
            s.planned_orientation_rad,
            s.orientation_error_rad,
        ) {
            self.orientation.push(o);
            self.planned_orientation.push(p);
            self.orientation_error.push(e);
        }
        if !s.joint_rad.is_empty() {
            let f = s.joint_rad.len();
            for c in [&mut self.joints, &mut self.planned_joints, &mut self.joint_error] {
                c.width = f;
            }
            self.joints.push(&s.joint_rad);
            self.planned_joints.push(&s.planned_joint_rad);
            self.joint_error.push(&s.joint_error_rad);
        }
    }

    /// Every [`SIGNAL_TICKS`] ticks, let Python run its signal handlers (Ctrl-C stops the run).
    fn stop_requested(&self) -> bool {
        if self.signal.borrow().is_some() {
            return true;
        }
        let n = self.checks.get() + 1;
        self.checks.set(n);
        if n % SIGNAL_TICKS != 0 {
            return false;
        }
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                *self.signal.borrow_mut() = Some(e);
                true
            }
        }
    }
}

/// Plan, simulate and check the scenario (`taut run`), whichever its payload: the timing of
/// `[planner]`, or `timing`; every `every`-th control tick kept in the arrays; with `rrd`, a
/// Rerun recording written to that file as `taut run --rrd` writes it; with `rig_log`, the rig
/// log (what a real machine records: time, applied motor torques, encoder counts; the input of
/// `identify`) written to that file as `taut run --rig-log` writes it (a temporary renamed over
/// it when the run is done; the scenario's own files are never overwritten). The GIL is released
/// while planning and simulating; Ctrl-C stops the run (KeyboardInterrupt). A run of more than
/// 1e9 physics steps is refused unless `allow_long_run`.
#[pyfunction]
#[pyo3(signature = (scenario, timing=None, every=1, rrd=None, rate_hz=1000.0, allow_long_run=false, rig_log=None))]
#[allow(clippy::too_many_arguments)]
pub fn run(
    py: Python<'_>,
    scenario: &Scenario,
    timing: Option<&str>,
    every: usize,
    rrd: Option<PathBuf>,
    rate_hz: f64,
    allow_long_run: bool,
    rig_log: Option<PathBuf>,
) -> PyResult<Run> {
    if every == 0 {
        return Err(errors::argument("every = 0: must be a whole number >= 1"));
    }
    let sc = crate::plan::with_timing(scenario, timing)?;
    // the rig log's path is checked and its temporary staged before any work
    let rig_fail = |e: String| errors::argument(e);
    let mut staged = taut::output::Outputs::new();
    let mut rig = match &rig_log {
        Some(p) => {
            staged.scenario(Path::new(&sc.file));
            let id = staged
                .file("rig_log", p)
                .map_err(|e| rig_fail(format!("{e:#}")))?;
            let file = staged.open(id).map_err(|e| rig_fail(format!("{e:#}")))?;
            Some(RigLogWriter::new(std::io::BufWriter::new(file), &sc.plant))
        }
        None => None,
    };
    let planned = py.detach(|| Nominal::of(&sc)).map_err(|e| errors::scenario(&e))?;
    let (dt_s, simulated_s) = (sc.run.sim().dt_s, planned.tf_s() + sc.run.sim().settle_s);
    if !allow_long_run {
        taut::long_run::check_steps(taut::long_run::steps(simulated_s, dt_s), simulated_s, dt_s)
            .map_err(|m| Parts::message(format!("{}: {m}", sc.file)).raise())?;
    }
    let mut ticks = Ticks::new(every, sc.plant.cable_count(), sc.plant.arm().is_some());
    let mut rerun = match &rrd {
        Some(f) => Some(
            planned
                .recorder(taut_telemetry::Sink::File(f.clone()), &sc)
                .map_err(|e| errors::argument(format!("rrd = {}: {e:#}", f.display())))?,
        ),
        None => None,
    };
    let outcome = py.detach(|| {
        let mut tee = taut::run::Tee::default();
        tee.recorders.push(&mut ticks);
        if let Some(r) = rerun.as_mut() {
            tee.recorders.push(r as &mut dyn Recorder);
        }
        if let Some(r) = rig.as_mut() {
            tee.recorders.push(r);
        }
        planned.simulate(&sc, &mut tee)
    });
    if let Some(e) = ticks.signal.borrow_mut().take() {
        return Err(e);
    }
    let summary = outcome.map_err(|e| errors::scenario(&e))?;
    if let (Some(r), Some(p)) = (rig, &rig_log) {
        r.finish_file()
            .map_err(|e| rig_fail(format!("rig_log {}: cannot write: {e}", p.display())))?;
        staged.commit().map_err(|e| rig_fail(format!("{e:#}")))?;
    }
    if let (Some(r), Some(f)) = (rerun, &rrd) {
        py.detach(|| r.finish_recording())
            .map_err(|e| errors::argument(format!("rrd = {}: {e}", f.display())))?;
    }
    let json = taut::summary::RunJson {
        scenario: &sc.spec.name,
        run: &summary,
    };
    let json = crate::values::to_py(py, &json)?;
    let checks = crate::values::to_py(py, &summary.checks)?.unbind();
    let plan = Py::new(py, crate::plan::plan_object(py, &sc, planned, rate_hz)?)?;
    let t = ticks;
    let m = |c: Columns| c.array(py);
    let n = t.time_s.len();
    let body = n > 0 && t.orientation.len() == n;
    let pose = |x: &Columns, phi: &[f64]| -> PyResult<Py<PyAny>> {
        if !body {
            return Ok(py.None());
        }
        let mut c = Columns::new(3);
        for (xy, p) in x.flat.chunks_exact(2).zip(phi) {
            c.push(&[xy[0], xy[1], *p]);
        }
        c.array(py)
    };
    let (planned_pose, true_pose) = (
        pose(&t.planned_x, &t.planned_orientation)?,
        pose(&t.true_x, &t.orientation)?,
    );
    let chain = t.joints.width > 0;
    let joints = |c: Columns| if chain { c.array(py) } else { Ok(py.None()) };
    Ok(Run {
        summary: json.unbind(),
        passed: summary.passed,
        checks,
        plan,
        time_s: arrays::vector(py, t.time_s),
        planned_position_m: m(t.planned_x)?,
        true_position_m: m(t.true_x)?,
        encoder_position_m: m(t.encoder_x)?,
        planned_velocity_mps: m(t.planned_xd)?,
        true_velocity_mps: m(t.true_xd)?,
        estimated_velocity_mps: m(t.estimated_xd)?,
        tension_n: m(t.tension)?,
        tension_mean_n: m(t.tension_mean)?,
        commanded_tension_n: m(t.commanded)?,
        planned_tension_n: m(t.planned_tension)?,
        motor_torque_nm: m(t.motor_torque)?,
        drive_torque_nm: m(t.drive_torque)?,
        pulley_angle_rad: m(t.pulley)?,
        friction_torque_nm: m(t.friction)?,
        wrap_angle_rad: m(t.wrap)?,
        slack: arrays::matrix(py, t.slack, t.cables)?,
        arm_rad: if t.arm { m(t.arm_rad)? } else { py.None() },
        planned_pose,
        true_pose,
        orientation_error_rad: if body {
            arrays::vector(py, t.orientation_error)
        } else {
            py.None()
        },
        joints_rad: joints(t.joints)?,
        planned_joints_rad: joints(t.planned_joints)?,
        joint_error_rad: joints(t.joint_error)?,
    })
}

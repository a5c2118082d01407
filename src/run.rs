//! `taut run`: plan a scenario, simulate it, evaluate its checks.

use crate::scenario::{Scenario, ScenarioError};
use crate::summary::{RunJson, RunSummary};
use std::io::Write;
use taut_planner::Plan;
use taut_sim::{simulate_plant, MemoryRecorder, Recorder, RunResult, SimEvent, TickSample};

/// A plan and what its simulated run gave.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub plan: Plan,
    pub summary: RunSummary,
}

/// Plan and simulate `sc`, reporting every tick to `recorder`.
pub fn run_scenario(sc: &Scenario, recorder: &mut dyn Recorder) -> Result<RunOutcome, ScenarioError> {
    let plan = sc.plan()?;
    run_plan(sc, plan, recorder)
}

/// Simulate an existing plan of `sc` and judge it by the scenario's checks: the world is built
/// from the scenario's plant, the controller from its robot.
pub fn run_plan(sc: &Scenario, plan: Plan, recorder: &mut dyn Recorder) -> Result<RunOutcome, ScenarioError> {
    let result =
        simulate_plant(&sc.plant, &sc.robot, &plan, &sc.run, recorder).map_err(|e| sc.sim_error(e))?;
    let summary = RunSummary::new(&plan, &result, sc.run.sim().dt_s, &sc.spec.checks);
    Ok(RunOutcome { plan, summary })
}

impl RunOutcome {
    /// The `taut run --json` object.
    pub fn json<'a>(&'a self, sc: &'a Scenario) -> RunJson<'a> {
        RunJson {
            scenario: &sc.spec.name,
            run: &self.summary,
        }
    }

    /// The readable report of `taut run`.
    pub fn text(&self, sc: &Scenario) -> String {
        run_text(sc, &self.summary, self.plan.verification.ok)
    }
}

/// The readable report of `taut run` of `sc`: its summary `r`, of a plan that passed its dense
/// verification or not (`verified`).
pub fn run_text(sc: &Scenario, r: &RunSummary, verified: bool) -> String {
    let mm = 1e3;
    let mut s = String::new();
    s += &format!("scenario     {}\n", sc.spec.name);
    if !sc.spec.description.is_empty() {
        s += &format!("             {}\n", sc.spec.description);
    }
    if sc.plant != sc.robot {
        let keys = if sc.spec.plant.is_empty() {
            String::new()
        } else {
            format!(
                " with [plant] {}",
                sc.spec.plant.0.keys().cloned().collect::<Vec<_>>().join(", ")
            )
        };
        s += &format!(
            "plant        {}{keys} (the simulated world; planner and controller: {})\n",
            sc.plant.params.name, sc.robot.params.name
        );
    }
    s += &format!(
        "plan         {} timing, tf {:.4} s ({} bound){}\n",
        r.timing,
        r.tf_s,
        r.binding,
        if verified {
            ""
        } else {
            ", DOES NOT pass the dense tension verification"
        }
    );
    s += &format!(
        "simulated    {:.4} s (motion + {} s settle): {} of {} ms, wall {:.3} s, {:.1}x real time ({:.2} us/step)\n",
        r.sim_time_s,
        sc.run.sim().settle_s,
        crate::message::count(r.steps, "step"),
        sc.run.sim().dt_s * 1e3,
        r.wall_s,
        r.real_time_factor,
        r.us_per_step
    );
    s += &format!(
        "tracking     max {:.4} mm, rms {:.4} mm (true TCP); max {:.4} mm, rms {:.4} mm (from encoders)\n",
        r.tracking_error_max_m * mm,
        r.tracking_error_rms_m * mm,
        r.encoder_tracking_error_max_m * mm,
        r.encoder_tracking_error_rms_m * mm
    );
    if let (Some(max), Some(rms)) = (r.orientation_error_max_rad, r.orientation_error_rms_rad) {
        s += &format!(
            "orientation  error max {:.4} mrad, rms {:.4} mrad (true body)\n",
            max * 1e3,
            rms * 1e3
        );
    }
    if let Some(max) = r.joint_error_max_rad {
        s += &format!("joints       error max {:.4} mrad (true chain)\n", max * 1e3);
    }
    for i in 0..r.tension_min_n.len() {
        s += &format!(
            "{:<12} tension {:8.3} .. {:8.3} N (planned {:8.3} .. {:8.3} N), motor torque max {:.3} N m\n",
            cable_label(sc, i),
            r.tension_min_n[i],
            r.tension_max_n[i],
            r.planned_tension_min_n[i],
            r.planned_tension_max_n[i],
            r.torque_max_nm[i]
        );
        s += &format!(
            "{:<12} drive estimate of the tension: min {:8.3} N, |estimate - tension| max {:.3} N\n",
            "", r.estimated_tension_min_n[i], r.estimated_tension_error_max_n[i]
        );
    }
    if r.slack_events.is_empty() {
        s += "slack        none\n";
    } else {
        for e in &r.slack_events {
            s += &format!(
                "slack        {} at t = {:.4} s for {:.2} ms\n",
                cable_label(sc, e.cable - 1),
                e.start_s,
                e.duration_s * 1e3
            );
        }
    }
    s += &crate::checks::checks_text(&r.checks, r.passed);
    s
}

/// Cable `i` (from 0) as the reports name it: its name in the robot file (`cable N` by default),
/// with its number when the name does not say it.
pub fn cable_label(sc: &Scenario, i: usize) -> String {
    let n = format!("cable {}", i + 1);
    match sc.robot.params.cables.get(i).map(|c| c.name.as_str()) {
        Some(name) if name == n => n,
        Some(name) => format!("{n} ({name})"),
        None => n,
    }
}

/// Sends every call to each of its recorders.
#[derive(Default)]
pub struct Tee<'a> {
    pub recorders: Vec<&'a mut dyn Recorder>,
}

impl Recorder for Tee<'_> {
    fn tick(&mut self, sample: &TickSample) {
        for r in self.recorders.iter_mut() {
            r.tick(sample);
        }
    }
    fn event(&mut self, event: &SimEvent) {
        for r in self.recorders.iter_mut() {
            r.event(event);
        }
    }
    fn finish(&mut self, result: &RunResult) {
        for r in self.recorders.iter_mut() {
            r.finish(result);
        }
    }
    /// Ctrl-C (once [`crate::interrupt::install`]ed), or any recorder asking.
    fn stop_requested(&self) -> bool {
        crate::interrupt::requested() || self.recorders.iter().any(|r| r.stop_requested())
    }
}

/// Writes one CSV row per control tick to a file as the run goes, so a long run's table is on
/// disk, not in memory: the header and rows of [`MemoryRecorder::write_csv`] (one format, written
/// by it, one sample at a time).
pub struct CsvRecorder {
    out: std::io::BufWriter<std::fs::File>,
    one: MemoryRecorder,
    row: Vec<u8>,
    /// Bytes of the header line (with its newline) that [`MemoryRecorder::write_csv`] writes first.
    header_len: usize,
    error: Option<std::io::Error>,
}

impl CsvRecorder {
    /// Write the header of a run of `robot` (its cables, its arm, rigid body or chain, if any) to
    /// `file`.
    pub fn new(file: std::fs::File, robot: &taut_robot::Robot) -> std::io::Result<CsvRecorder> {
        let mut out = std::io::BufWriter::with_capacity(1 << 16, file);
        // a chain's rows end with its coordinates, and a body on it with its orientation
        let (body, joints) = match &robot.params.chain {
            Some(c) => (c.payload.body().is_some(), c.freedom()),
            None => (robot.body().is_some(), 0),
        };
        let header =
            MemoryRecorder::csv_header_with_joints(robot.cable_count(), robot.arm().is_some(), body, joints);
        writeln!(out, "{header}")?;
        Ok(CsvRecorder {
            out,
            one: MemoryRecorder::new(),
            row: Vec::with_capacity(1024),
            header_len: header.len() + 1,
            error: None,
        })
    }

    /// Flush and sync the file; the first write error of the run, if any.
    pub fn finish_file(mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.flush()?;
        self.out.get_ref().sync_all()
    }
}

impl Recorder for CsvRecorder {
    fn tick(&mut self, sample: &TickSample) {
        if self.error.is_some() {
            return;
        }
        match self.one.samples.first_mut() {
            Some(kept) => kept.clone_from(sample),
            None => self.one.samples.push(sample.clone()),
        }
        self.row.clear();
        let header = self.header_len;
        let written = self
            .one
            .write_csv(&mut self.row)
            .and_then(|_| self.out.write_all(&self.row[header..]));
        if let Err(e) = written {
            self.error = Some(e);
        }
    }
}

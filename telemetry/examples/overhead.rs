//! The cost of recording: the real-time factor of a run (`RunConfig::default()`) without a
//! recorder (`NullRecorder`), with the in-memory recorder, and with `RerunRecorder` writing a file,
//! for the paper's T1 on its two-cable machine with the arm and for a line on the redundant point
//! masses on three and four cables.
//!
//! `cargo run --release -p taut-telemetry --example overhead [-- REPEATS [OUT_DIR]]`
//! (recordings `OUT_DIR/NAME.rrd`, default the temporary directory)
//!
//! The real-time factor is `RunResult::real_time_factor` (simulated s per wall s of the run loop,
//! which calls the recorder every tick); "total" adds opening the recording (static content,
//! workspace map) and `finish_recording` (last batch, flush, footer, rename). On a loaded machine
//! the loop times are noisy, so the time spent inside the recorder's methods is also measured
//! directly (`Timed`).

use std::path::{Path, PathBuf};
use std::time::Instant;
use taut_planner::prelude::*;
use taut_sim::prelude::*;
use taut_telemetry::prelude::*;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let repeats: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(5).max(1);
    let dir: PathBuf = args.next().map(PathBuf::from).unwrap_or_else(std::env::temp_dir);
    let robots = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/robots"));
    let padova = Robot::load(&robots.join("padova_2cable.toml"))?;
    let t1 = plan(&padova, &t1_request())?;
    measure(
        "T1 (padova_2cable)",
        &padova,
        &t1,
        repeats,
        &dir.join("taut-overhead-t1.rrd"),
    )?;
    for (name, start_m, end_m) in [
        ("point_mass_3cable", [-0.2, -0.3], [0.25, 0.1]),
        ("point_mass_4cable_horizontal", [-0.2, -0.2], [0.2, 0.15]),
    ] {
        let robot = Robot::load(&robots.join(format!("{name}.toml")))?;
        let req = PlanRequest {
            path: PathSpec::Line(Line { start_m, end_m }),
            speed_limit: SpeedLimit::Value(1.5),
            bounds: robot.params.limits,
            settings: PlannerSettings::default(),
        };
        let line = plan(&robot, &req)?;
        let out = dir.join(format!("taut-overhead-{name}.rrd"));
        measure(&format!("line ({name})"), &robot, &line, repeats, &out)?;
    }
    Ok(())
}

/// Run `plan` on `robot` `repeats` times with each recorder; print the medians.
fn measure(
    what: &str,
    robot: &Robot,
    plan: &Plan,
    repeats: usize,
    out: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let cfg = RunConfig::default();
    println!(
        "{what}: {} cables, tf = {:.4} s + settle {} s, {} repeats (median)",
        robot.cable_count(),
        plan.tf_s,
        cfg.sim().settle_s,
        repeats
    );
    let (mut null_rtf, mut mem_rtf, mut rr_rtf, mut rr_total) = (vec![], vec![], vec![], vec![]);
    let (mut in_rec, mut open_s, mut finish_s, mut loop_s) = (vec![], vec![], vec![], vec![]);
    let (mut sim_s, mut ticks) = (0.0, 0);
    for _ in 0..repeats {
        let r = simulate(robot, plan, &cfg, &mut NullRecorder)?;
        null_rtf.push(r.real_time_factor);
        let mut mem = MemoryRecorder::new();
        let r = simulate(robot, plan, &cfg, &mut mem)?;
        mem_rtf.push(r.real_time_factor);
        let start = Instant::now();
        let rec = RerunRecorder::new(Sink::File(out.to_path_buf()), what, robot, plan)?;
        open_s.push(start.elapsed().as_secs_f64());
        let mut timed = Timed {
            inner: rec,
            spent_s: 0.0,
        };
        let r = simulate(robot, plan, &cfg, &mut timed)?;
        in_rec.push(timed.spent_s);
        loop_s.push(r.wall_s);
        let t_fin = Instant::now();
        timed.inner.finish_recording()?;
        finish_s.push(t_fin.elapsed().as_secs_f64());
        let total = start.elapsed().as_secs_f64();
        rr_rtf.push(r.real_time_factor);
        rr_total.push(r.sim_time_s / total);
        (sim_s, ticks) = (r.sim_time_s, r.control_ticks + 1);
    }
    let (n, m, rr, tot) = (
        median(null_rtf),
        median(mem_rtf),
        median(rr_rtf),
        median(rr_total),
    );
    println!("  simulated {sim_s:.3} s per run, {ticks} ticks");
    println!("  real-time factor, no recorder (NullRecorder): {n:8.2}x");
    println!("  real-time factor, MemoryRecorder:             {m:8.2}x");
    println!(
        "  real-time factor, RerunRecorder (file):       {rr:8.2}x  ({:+.1} % wall time of the loop)",
        100.0 * (n / rr - 1.0)
    );
    println!("    including open + finish_recording:          {tot:8.2}x");
    let (spent, lp) = (median(in_rec), median(loop_s));
    println!(
        "  time inside the RerunRecorder's methods: {:.2} ms of a {:.2} ms loop ({:.1} %, {:.2} us per tick); \
         open {:.1} ms, finish_recording {:.1} ms",
        1e3 * spent,
        1e3 * lp,
        100.0 * spent / lp,
        1e6 * spent / ticks as f64,
        1e3 * median(open_s),
        1e3 * median(finish_s)
    );
    let size = std::fs::metadata(out).map(|m| m.len()).unwrap_or(0);
    println!("  recording: {} ({:.1} KiB)", out.display(), size as f64 / 1024.0);
    for (e, rows) in read_back(out)?.iter().filter(|(e, _)| e.starts_with("/plots")) {
        println!("    {e}: {rows} rows");
    }
    Ok(())
}

/// Measures the wall time spent in the wrapped recorder.
struct Timed<R> {
    inner: R,
    spent_s: f64,
}

impl<R: Recorder> Recorder for Timed<R> {
    fn tick(&mut self, s: &TickSample) {
        let t = Instant::now();
        self.inner.tick(s);
        self.spent_s += t.elapsed().as_secs_f64();
    }
    fn event(&mut self, e: &SimEvent) {
        let t = Instant::now();
        self.inner.event(e);
        self.spent_s += t.elapsed().as_secs_f64();
    }
    fn finish(&mut self, r: &RunResult) {
        let t = Instant::now();
        self.inner.finish(r);
        self.spent_s += t.elapsed().as_secs_f64();
    }
}

//! `taut check`: every scenario found, run in parallel, summarised as a table, JSON or JUnit XML.

use crate::scenario::Scenario;
use crate::summary::RunSummary;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Every `*.toml` under the given files and folders (recursively), sorted, each file once. A
/// folder reached again through a symbolic link (`DIR/self -> .`) is not entered twice, and a file
/// reached by two paths runs once (the first path in sorted order).
pub fn collect(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    let mut visited = HashSet::new();
    for p in paths {
        if p.is_dir() {
            walk(p, &mut out, &mut visited)
                .map_err(|e| format!("{}: cannot read the folder: {e}", p.display()))?;
        } else if std::fs::symlink_metadata(p).is_ok() {
            out.push(p.clone());
        } else {
            return Err(format!("{}: no such file or folder", p.display()));
        }
    }
    out.sort();
    out.dedup();
    let mut seen = HashSet::new();
    out.retain(|p| seen.insert(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone())));
    Ok(out)
}

/// Whether the file at `path` reads as a robot file rather than a scenario: a TOML table with
/// `[[cables]]` and neither `robot` nor `[path]` (an unreadable file is not: the scenario loader
/// reports it).
pub fn is_robot_file(path: &Path) -> bool {
    let Ok(text) = crate::input::read_text(path, crate::input::MAX_TEXT_BYTES) else {
        return false;
    };
    let Ok(doc) = toml::from_str::<toml::Table>(&text) else {
        return false;
    };
    doc.contains_key("cables") && !doc.contains_key("robot") && !doc.contains_key("path")
}

/// The line `taut check` prints for a robot file it skips, and whether the file is valid.
pub fn robot_note(path: &Path) -> (String, bool) {
    match taut_robot::Robot::load(path) {
        Ok(r) => (
            format!(
                "skipped {}: a robot file ({} cables), not a scenario",
                path.display(),
                r.cable_count()
            ),
            true,
        ),
        Err(e) => (
            format!(
                "skipped {}: a robot file, not a scenario, and it has mistakes:\n{}",
                path.display(),
                crate::message::tidy(&e.to_string())
            ),
            false,
        ),
    }
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>, visited: &mut HashSet<PathBuf>) -> std::io::Result<()> {
    if !visited.insert(std::fs::canonicalize(dir)?) {
        return Ok(());
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out, visited)?;
        } else if p.extension().is_some_and(|e| e == "toml") {
            out.push(p);
        }
    }
    Ok(())
}

/// One scenario's line of the summary.
#[derive(Debug, Clone, Serialize)]
pub struct CaseSummary {
    pub file: String,
    pub scenario: String,
    /// `"pass"`, `"fail"` (a check failed) or `"error"` (bad input, or the run could not be done).
    pub status: String,
    /// The run (serialised as a few of its columns, each `null` without a run).
    #[serde(flatten, serialize_with = "run_columns")]
    pub run: Option<CaseRun>,
    pub wall_s: f64,
    pub failed_checks: Vec<String>,
    pub error: Option<String>,
    pub checks: Vec<crate::checks::CheckOutcome>,
}

/// What the summary shows of a run, for any robot of the family.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRun {
    pub tf_s: f64,
    pub tracking_error_max_m: f64,
    /// Per cable, N.
    pub tension_min_n: Vec<f64>,
    pub slack_events: usize,
    pub passed: bool,
    pub checks: Vec<crate::checks::CheckOutcome>,
}

impl CaseRun {
    fn failed_checks(&self) -> Vec<String> {
        crate::checks::failed_lines(&self.checks)
    }
}

impl From<RunSummary> for CaseRun {
    fn from(r: RunSummary) -> Self {
        CaseRun {
            tf_s: r.tf_s,
            tracking_error_max_m: r.tracking_error_max_m,
            tension_min_n: r.tension_min_n.clone(),
            slack_events: r.slack_events.len(),
            passed: r.passed,
            checks: r.checks,
        }
    }
}

/// The columns of the run in `taut check --json`.
fn run_columns<S: serde::Serializer>(run: &Option<CaseRun>, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Columns<'a> {
        tf_s: Option<f64>,
        tracking_error_max_m: Option<f64>,
        tension_min_n: Option<&'a [f64]>,
        slack_events: Option<usize>,
    }
    let r = run.as_ref();
    Columns {
        tf_s: r.map(|r| r.tf_s),
        tracking_error_max_m: r.map(|r| r.tracking_error_max_m),
        tension_min_n: r.map(|r| r.tension_min_n.as_slice()),
        slack_events: r.map(|r| r.slack_events),
    }
    .serialize(s)
}

fn summarise(file: &Path, result: Result<(String, CaseRun), String>, wall_s: f64) -> CaseSummary {
    let file_s = file.display().to_string();
    match result {
        Ok((scenario, run)) => CaseSummary {
            file: file_s,
            scenario,
            status: if run.passed { "pass" } else { "fail" }.into(),
            wall_s,
            failed_checks: run.failed_checks(),
            error: None,
            checks: run.checks.clone(),
            run: Some(run),
        },
        Err(e) => CaseSummary {
            file: file_s,
            scenario: file
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_default(),
            status: "error".into(),
            run: None,
            wall_s,
            failed_checks: Vec::new(),
            error: Some(crate::message::tidy(&e)),
            checks: Vec::new(),
        },
    }
}

/// One scenario file.
fn run_file(f: &Path) -> Result<(String, CaseRun), String> {
    crate::input::preflight_scenario(f)?;
    let sc = Scenario::load(f).map_err(|e| e.to_string())?;
    let mut run = crate::run_body::run_any(&sc, &mut taut_sim::NullRecorder).map_err(|e| e.to_string())?;
    // `checks.slack_probability_max`: a small study over the `[uncertainty]` table
    if let Some(c) = crate::robust::check(f, &sc)? {
        run.passed &= c.passed;
        run.checks.push(c);
    }
    Ok((sc.spec.name, run.into()))
}

/// Run every file in parallel; `progress` is told after each one finishes.
pub fn run_all(files: &[PathBuf], progress: &(dyn Fn(&CaseSummary) + Sync)) -> Vec<CaseSummary> {
    let mut out: Vec<(usize, CaseSummary)> = files
        .par_iter()
        .enumerate()
        .map(|(i, f)| {
            let t = Instant::now();
            let r = run_file(f);
            let s = summarise(f, r, t.elapsed().as_secs_f64());
            progress(&s);
            (i, s)
        })
        .collect();
    out.sort_by_key(|(i, _)| *i);
    out.into_iter().map(|(_, s)| s).collect()
}

fn opt(v: Option<f64>, scale: f64, prec: usize) -> String {
    v.map(|x| format!("{:.*}", prec, x * scale))
        .unwrap_or_else(|| "-".into())
}

/// The summary table.
pub fn table(cases: &[CaseSummary]) -> String {
    let w = cases.iter().map(|c| c.scenario.len()).max().unwrap_or(8).max(8);
    let mut s = format!(
        "{:<w$}  {:>8}  {:>12}  {:>9}  {:>9}  {:>5}  {:>6}  {:>8}\n",
        "scenario", "tf [s]", "err max [mm]", "tmin1 [N]", "tmin2 [N]", "slack", "result", "wall [s]"
    );
    for c in cases {
        let r = c.run.as_ref();
        // cable 1, and the lowest of the other cables (cable 2 on a two-cable robot)
        let (t1, t2) = match r.map(|r| r.tension_min_n.as_slice()) {
            Some([a, rest @ ..]) if !rest.is_empty() => (
                format!("{a:.3}"),
                format!("{:.3}", rest.iter().copied().fold(f64::INFINITY, f64::min)),
            ),
            _ => ("-".into(), "-".into()),
        };
        s += &format!(
            "{:<w$}  {:>8}  {:>12}  {:>9}  {:>9}  {:>5}  {:>6}  {:>8.3}\n",
            c.scenario,
            opt(r.map(|r| r.tf_s), 1.0, 4),
            opt(r.map(|r| r.tracking_error_max_m), 1e3, 4),
            t1,
            t2,
            r.map(|r| r.slack_events.to_string())
                .unwrap_or_else(|| "-".into()),
            c.status.to_uppercase(),
            c.wall_s
        );
        for f in &c.failed_checks {
            s += &format!("{:<w$}    failed: {f}\n", "");
        }
        if let Some(e) = &c.error {
            s += &format!("{:<w$}    error: {e}\n", "");
        }
    }
    let n = cases.len();
    let pass = cases.iter().filter(|c| c.status == "pass").count();
    let fail = cases.iter().filter(|c| c.status == "fail").count();
    s += &format!(
        "{pass} passed, {fail} failed, {}, {}\n",
        crate::message::count((n - pass - fail) as u64, "error"),
        crate::message::count(n as u64, "scenario")
    );
    s
}

fn xml_escape(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '<' => "&lt;".to_string(),
            '>' => "&gt;".to_string(),
            '&' => "&amp;".to_string(),
            '"' => "&quot;".to_string(),
            '\'' => "&apos;".to_string(),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => " ".to_string(),
            c => c.to_string(),
        })
        .collect()
}

/// JUnit XML: one testcase per scenario; failed checks as `<failure>`, bad input as `<error>`.
pub fn junit(cases: &[CaseSummary]) -> String {
    let fails = cases.iter().filter(|c| c.status == "fail").count();
    let errors = cases.iter().filter(|c| c.status == "error").count();
    let time: f64 = cases.iter().map(|c| c.wall_s).sum();
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s += &format!(
        "<testsuites name=\"taut\" tests=\"{}\" failures=\"{fails}\" errors=\"{errors}\" time=\"{time:.3}\">\n",
        cases.len()
    );
    s += &format!(
        "  <testsuite name=\"taut check\" tests=\"{}\" failures=\"{fails}\" errors=\"{errors}\" time=\"{time:.3}\">\n",
        cases.len()
    );
    for c in cases {
        s += &format!(
            "    <testcase classname=\"taut.scenarios\" name=\"{}\" file=\"{}\" time=\"{:.3}\"",
            xml_escape(&c.scenario),
            xml_escape(&c.file),
            c.wall_s
        );
        match c.status.as_str() {
            "pass" => s += "/>\n",
            "fail" => {
                s += ">\n";
                s += &format!(
                    "      <failure message=\"{}\" type=\"check\">{}</failure>\n",
                    xml_escape(&format!("{} check(s) failed", c.failed_checks.len())),
                    xml_escape(&c.failed_checks.join("\n"))
                );
                s += "    </testcase>\n";
            }
            _ => {
                let e = c.error.clone().unwrap_or_default();
                s += ">\n";
                s += &format!(
                    "      <error message=\"{}\" type=\"input\">{}</error>\n",
                    xml_escape(e.lines().next().unwrap_or("")),
                    xml_escape(&e)
                );
                s += "    </testcase>\n";
            }
        }
    }
    s += "  </testsuite>\n</testsuites>\n";
    s
}

//! SIGTERM and Ctrl-C from the outside (the README's promise): every long command ends with one
//! message, exit 128 + the signal (143 for SIGTERM, 130 for SIGINT), and leaves neither an output
//! nor a temporary behind; a run's simulation stops at its next control tick and says where, and a
//! second Ctrl-C right after the first ends it at once, just as cleanly.

mod common;

use common::*;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn spawn(cmd: &mut Command) -> Child {
    cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
}

fn signal(child: &Child, sig: libc::c_int) {
    // SAFETY: kill(2) on our own child's pid
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, sig) }, 0);
}

/// Wait until the CSV's temporary beside its output in `dir` has more than 100 kB (the simulation
/// is running: the CSV's rows are buffered 64 kB at a time; a recording's temporary grows before the
/// first tick, with the scene and the plan), at most `limit`.
fn wait_for_temporary(dir: &Path, limit: Duration) {
    let start = Instant::now();
    while start.elapsed() < limit {
        let busy = std::fs::read_dir(dir).unwrap().any(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            name.starts_with('.')
                && name.contains(".csv")
                && e.metadata().map(|m| m.len() > 100_000).unwrap_or(false)
        });
        if busy {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Exit `code`, exactly one line saying it was interrupted (containing `says`), and `dir` as it
/// was before the command.
fn ended_cleanly(
    child: Child,
    code: i32,
    says: &str,
    dir: &Path,
    before: &std::collections::BTreeMap<String, Vec<u8>>,
) {
    let out = child.wait_with_output().unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(code), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.contains("interrupted")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].contains(says) && lines[0].contains("nothing written"),
        "{err}"
    );
    assert_eq!(&snapshot(dir), before, "left behind; stderr: {err}");
}

/// A T1 whose run lasts many seconds: `settle_s` seconds of settling after the motion.
fn long_t1(dir: &Path, settle_s: f64, extra: &str) -> std::path::PathBuf {
    let (s, _) = t1_in(dir, &format!("[sim]\nsettle_s = {settle_s}\n{extra}"));
    s
}

#[test]
fn sigterm_during_a_recorded_run_stops_at_a_tick_and_writes_nothing() {
    let d = tmpdir("signals", "run");
    let s = long_t1(&d, 3000.0, "");
    let before = snapshot(&d);
    let child = spawn(
        taut()
            .arg("run")
            .arg(&s)
            .arg("--csv")
            .arg(d.join("out.csv"))
            .arg("--rrd")
            .arg(d.join("out.rrd")),
    );
    wait_for_temporary(&d, Duration::from_secs(30));
    signal(&child, libc::SIGTERM);
    // the temporaries, the Rerun recorder's among them, are part of `before`'s absence
    ended_cleanly(child, 143, "interrupted (SIGTERM) at t = ", &d, &before);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_second_ctrl_c_right_after_the_first_also_leaves_nothing() {
    let d = tmpdir("signals", "twice");
    let s = long_t1(&d, 3000.0, "");
    let before = snapshot(&d);
    let child = spawn(
        taut()
            .arg("run")
            .arg(&s)
            .arg("--csv")
            .arg(d.join("out.csv"))
            .arg("--rrd")
            .arg(d.join("out.rrd")),
    );
    wait_for_temporary(&d, Duration::from_secs(30));
    signal(&child, libc::SIGINT);
    signal(&child, libc::SIGINT);
    ended_cleanly(child, 130, "interrupted (Ctrl-C)", &d, &before);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn sigterm_ends_check_sweep_robust_and_a_point_mass_run_with_one_message() {
    let d = tmpdir("signals", "others");
    let s = long_t1(&d, 600.0, UNCERTAIN);
    let pm = d.join("pm.toml");
    let text = std::fs::read_to_string(root().join("scenarios/point_mass_3cable_line.toml")).unwrap();
    let robot = root().join("assets/robots");
    let text = text.replace("../assets/robots", robot.to_str().unwrap());
    let text = if text.contains("[sim]") {
        text.replace("[sim]", "[sim]\nsettle_s = 3000.0")
    } else {
        text + "\n[sim]\nsettle_s = 3000.0\n"
    };
    std::fs::write(&pm, text).unwrap();
    let before = snapshot(&d);
    let cases: Vec<(&str, Command)> = vec![
        ("taut check", {
            let mut c = taut();
            c.arg("check").arg(&s).arg("--junit").arg(d.join("j.xml"));
            c
        }),
        ("taut sweep", {
            let mut c = taut();
            c.arg("sweep")
                .arg(&s)
                .args(["--vary", "controller.pulley_kp_nm_per_rad=1..3:2", "--csv"])
                .arg(d.join("s.csv"));
            c
        }),
        ("taut robust", {
            let mut c = taut();
            c.arg("robust")
                .arg(&s)
                .args(["--samples", "4", "--csv"])
                .arg(d.join("r.csv"));
            c
        }),
        ("taut run", {
            let mut c = taut();
            c.arg("run").arg(&pm).arg("--csv").arg(d.join("pm.csv"));
            c
        }),
    ];
    for (name, mut cmd) in cases {
        let child = spawn(&mut cmd);
        std::thread::sleep(Duration::from_millis(1500));
        signal(&child, libc::SIGTERM);
        // a run stops at the next control tick and says the simulated time it reached, for the
        // point mass as for the paper's machine
        let says = if name == "taut run" {
            "interrupted (SIGTERM) at t =".to_string()
        } else {
            format!("{name}: interrupted (SIGTERM)")
        };
        ended_cleanly(child, 143, &says, &d, &before);
    }
    let _ = std::fs::remove_dir_all(&d);
}

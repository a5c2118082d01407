//! Output files from the outside (the README's "nothing written on exit 2" and "no input ever
//! overwritten"): every output flag of every command refuses a path that is a file the command
//! reads (directly, through a symbolic link or a hard link), with both named; a command that fails
//! leaves no output and no temporary behind, whichever of its outputs was the bad one; a symbolic
//! link is written through to its target; devices, FIFOs and folders are refused as outputs.

mod common;

use common::*;
use std::path::Path;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(120);

fn args(list: &[&dyn AsRef<std::ffi::OsStr>]) -> Vec<std::ffi::OsString> {
    list.iter().map(|a| a.as_ref().to_os_string()).collect()
}

#[test]
fn no_output_flag_may_name_a_file_the_command_reads() {
    let d = tmpdir("outputs", "inputs");
    let (s, r) = t1_in(&d, UNCERTAIN);
    let plant = d.join("plant.toml");
    std::fs::copy(&r, &plant).unwrap();
    let sp = d.join("sp.toml");
    std::fs::write(
        &sp,
        std::fs::read_to_string(&s).unwrap().replace(
            "robot = \"robot.toml\"",
            "robot = \"robot.toml\"\nplant_robot = \"plant.toml\"",
        ),
    )
    .unwrap();
    let link = d.join("link.csv");
    std::os::unix::fs::symlink("s.toml", &link).unwrap();
    let hard = d.join("hard.csv");
    std::fs::hard_link(&r, &hard).unwrap();
    let before = snapshot(&d);
    let vary = "controller.pulley_kp_nm_per_rad=1..3:2";
    let cases: Vec<(Vec<std::ffi::OsString>, &Path)> = vec![
        (args(&[&"run", &s, &"--csv", &s]), &s),
        (args(&[&"run", &s, &"--rrd", &r]), &r),
        (args(&[&"run", &s, &"--csv", &link]), &s),
        (args(&[&"run", &s, &"--csv", &hard]), &r),
        (args(&[&"run", &sp, &"--csv", &plant]), &plant),
        (args(&[&"plan", &s, &"--csv", &s]), &s),
        (args(&[&"check", &s, &"--junit", &s]), &s),
        (args(&[&"check", &d, &"--junit", &r]), &r),
        (args(&[&"robust", &s, &"--samples", &"2", &"--csv", &s]), &s),
        (
            args(&[
                &"robust",
                &s,
                &"--samples",
                &"2",
                &"--shard",
                &"1/2",
                &"--out",
                &r,
            ]),
            &r,
        ),
        (args(&[&"robust", &s, &"--samples", &"2", &"--rrd-worst", &r]), &r),
        (args(&[&"sweep", &s, &"--vary", &vary, &"--csv", &s]), &s),
        (args(&[&"sew", &r, &"--csv", &r]), &r),
    ];
    for (a, input) in &cases {
        let out = run_within(taut().args(a), LIMIT);
        let err = stderr(&out);
        let name = input.file_name().unwrap().to_string_lossy().to_string();
        assert_eq!(out.status.code(), Some(2), "{a:?}: {err}");
        assert!(
            err.contains("this command reads") && err.contains(&name),
            "{a:?} does not name the input {name}: {err}"
        );
        assert_eq!(snapshot(&d), before, "{a:?} changed the folder");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_failed_command_leaves_no_output_behind_whichever_output_was_bad() {
    let d = tmpdir("outputs", "failed");
    let (s, _) = t1_in(&d, UNCERTAIN);
    let not_a_dir = d.join("plots_is_a_file");
    std::fs::write(&not_a_dir, "x").unwrap();
    std::fs::create_dir(d.join("x.timed.csv")).unwrap();
    let before = snapshot(&d);
    let cases: Vec<Vec<std::ffi::OsString>> = vec![
        // a good output before a bad one
        args(&[
            &"run",
            &s,
            &"--rrd",
            &d.join("ok.rrd"),
            &"--csv",
            &d.join("missing/x.csv"),
        ]),
        args(&[&"run", &s, &"--csv", &d.join("ok.csv"), &"--plots", &not_a_dir]),
        args(&[
            &"robust",
            &s,
            &"--samples",
            &"2",
            &"--csv",
            &d.join("ok.csv"),
            &"--plots",
            &not_a_dir,
        ]),
        // the timed sibling of the envelopes' file is a folder
        args(&[&"plan", &s, &"--csv", &d.join("x.csv")]),
        // the same path for two outputs
        args(&[&"run", &s, &"--csv", &d.join("a.out"), &"--rrd", &d.join("a.out")]),
        // an output that is not a regular file
        args(&[&"run", &s, &"--csv", &d]),
        args(&[&"run", &s, &"--csv", &"/dev/null"]),
        args(&[&"check", &s, &"--junit", &d.join("missing/j.xml")]),
        args(&[
            &"sweep",
            &s,
            &"--vary",
            &"controller.kp_per_s2=300..400:2",
            &"--csv",
            &d.join("missing/s.csv"),
        ]),
    ];
    for a in &cases {
        let out = run_within(taut().args(a), LIMIT);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{a:?}: {err}");
        assert!(!err.contains("panicked"), "{a:?}: {err}");
        assert_eq!(snapshot(&d), before, "{a:?} left something behind: {err}");
    }
    // a plan that cannot be made leaves no figures folder either
    let bad = root().join("tests/bad/17_unreachable_point.toml");
    let plots = d.join("new/figures");
    let out = run_within(taut().arg("plan").arg(&bad).arg("--plots").arg(&plots), LIMIT);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(snapshot(&d), before);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn symbolic_links_are_written_through_and_fifos_refused_without_waiting() {
    let d = tmpdir("outputs", "links");
    let (s, _) = t1_in(&d, "");
    std::fs::write(d.join("real.csv"), "old").unwrap();
    std::os::unix::fs::symlink("real.csv", d.join("link.csv")).unwrap();
    std::os::unix::fs::symlink("new.csv", d.join("dangling.csv")).unwrap();
    for link in ["link.csv", "dangling.csv"] {
        let out = run_within(taut().arg("plan").arg(&s).arg("--csv").arg(d.join(link)), LIMIT);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        assert!(std::fs::symlink_metadata(d.join(link))
            .unwrap()
            .file_type()
            .is_symlink());
    }
    // the envelopes went to the links' targets, the timed plans beside the links (the sibling of
    // the path as given)
    for target in ["real.csv", "new.csv"] {
        let text = std::fs::read_to_string(d.join(target)).unwrap();
        assert!(text.starts_with("l,"), "{target}: {text:.40}");
    }
    assert!(d.join("link.timed.csv").is_file() && d.join("dangling.timed.csv").is_file());
    let fifo = d.join("out.csv");
    mkfifo(&fifo);
    let out = run_within(taut().arg("run").arg(&s).arg("--csv").arg(&fifo), LIMIT);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("FIFO"), "{err}");
    let left: Vec<String> = snapshot(&d)
        .keys()
        .filter(|k| k.contains(".tmp") || k.contains(".partial"))
        .cloned()
        .collect();
    assert!(left.is_empty(), "temporaries left: {left:?}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_successful_run_writes_every_output_and_no_temporary() {
    let d = tmpdir("outputs", "ok");
    let (s, _) = t1_in(&d, "");
    let out = run_within(
        taut()
            .arg("run")
            .arg(&s)
            .arg("--csv")
            .arg(d.join("t.csv"))
            .arg("--rrd")
            .arg(d.join("t.rrd"))
            .arg("--plots")
            .arg(d.join("figs/new")),
        LIMIT,
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let files = snapshot(&d);
    assert!(files.contains_key("t.csv") && files.contains_key("t.rrd") && files.contains_key("figs"));
    assert!(
        files.keys().all(|k| !k.starts_with('.')),
        "temporaries left: {:?}",
        files.keys()
    );
    assert!(std::fs::read_dir(d.join("figs/new")).unwrap().count() >= 5);
    let _ = std::fs::remove_dir_all(&d);
}

/// The README states the exit codes and the output promises once, and they are the ones the
/// tests above and `tests/cli_signals.rs` check: 0, 1, 2, 130, 143; nothing written on 2, 130,
/// 143; no input overwritten; links written through; devices refused.
#[test]
fn the_readme_states_the_promises_once() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert_eq!(readme.matches("Exit codes, for every command:").count(), 1);
    let start = readme.find("Exit codes, for every command:").unwrap();
    let para = &readme[start..start + readme[start..].find("\n\n").unwrap()];
    for claim in [
        "`0` success",
        "`1` a check failed",
        "`2` bad input",
        "`130` / `143`",
        "on exit 2,\n130 or 143 no output file is created, replaced or half-written",
        "may not be a file the command reads",
        "written through to its target",
        "device, FIFO or folder is refused",
    ] {
        assert!(
            para.contains(claim),
            "the README's promise lacks {claim:?}:\n{para}"
        );
    }
}

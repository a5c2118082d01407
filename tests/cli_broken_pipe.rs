//! A reader that closes stdout before the command prints (`taut ... | head -c 10`): every
//! command printing to stdout ends quietly, with exit code 0 or 141 and no panic message.

use std::os::fd::FromRawFd;
use std::path::PathBuf;
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run `taut args` with its stdout a pipe whose reader is already closed: its exit code and
/// stderr.
fn closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    let mut fds = [0 as libc::c_int; 2];
    // SAFETY: a valid array of two descriptors
    assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0);
    // SAFETY: both descriptors were just opened and are owned here alone
    let writer = unsafe {
        libc::close(fds[0]);
        std::os::fd::OwnedFd::from_raw_fd(fds[1])
    };
    let out = Command::new(env!("CARGO_BIN_EXE_taut"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(Stdio::from(writer))
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_closed_stdout_ends_every_printing_command_quietly() {
    let dir = std::env::temp_dir().join(format!("taut-test-{}-pipe", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let robot = dir.join("robot.toml");
    let robot = robot.to_str().unwrap();
    let runs: Vec<Vec<&str>> = vec![
        vec!["plan", "scenarios/paper_t1_line.toml", "--json"],
        vec!["plan", "scenarios/paper_t1_line.toml"],
        vec!["sew", "assets/robots/point_mass_3cable.toml", "--json"],
        vec!["sew", "assets/robots/kntu_planar_4cable_vertical.toml"],
        vec!["init", "robot", robot],
    ];
    std::fs::create_dir_all(&dir).unwrap();
    for args in &runs {
        let (code, stderr) = closed_stdout(args);
        println!("taut {}: exit {code:?}, stderr {stderr:?}", args.join(" "));
        assert!(!stderr.contains("panicked"), "taut {}: {stderr}", args.join(" "));
        assert!(
            matches!(code, Some(0 | 141)),
            "taut {}: exit {code:?}: {stderr}",
            args.join(" ")
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

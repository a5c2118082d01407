//! Helpers shared by the CLI tests: the binary, fresh folders, and a scenario with its robot file
//! copied into a folder (so a test can see every file a command creates or changes there).

#![allow(dead_code)]

pub mod robots;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// The scenario files of the library (`scenarios/*.toml`): what `taut check scenarios/` runs.
pub fn library_scenario_count() -> usize {
    std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "toml")
        })
        .count()
}

pub fn taut() -> Command {
    Command::new(env!("CARGO_BIN_EXE_taut"))
}

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A new empty folder for one test.
pub fn tmpdir(prefix: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Paper T1 as `dir/s.toml` with its robot file beside it as `dir/robot.toml`, with `extra`
/// appended (tables such as `[uncertainty]`).
pub fn t1_in(dir: &Path, extra: &str) -> (PathBuf, PathBuf) {
    let text = std::fs::read_to_string(root().join("scenarios/paper_t1_line.toml")).unwrap();
    let text = text.replace("../assets/robots/padova_2cable.toml", "robot.toml") + "\n" + extra;
    let (s, r) = (dir.join("s.toml"), dir.join("robot.toml"));
    std::fs::write(&s, text).unwrap();
    std::fs::copy(root().join("assets/robots/padova_2cable.toml"), &r).unwrap();
    (s, r)
}

/// An `[uncertainty]` table for quick studies.
pub const UNCERTAIN: &str =
    "[uncertainty]\npayload_mass_kg = { normal = [1.9, 0.15], within = [1.2, 2.6] }\n";

/// Every file in `dir` (not following links) with its bytes (a link as `-> target`).
pub fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().to_string();
        let t = e.file_type().unwrap();
        let bytes = if t.is_symlink() {
            format!("-> {}", std::fs::read_link(e.path()).unwrap().display()).into_bytes()
        } else if t.is_dir() {
            b"(folder)".to_vec()
        } else if t.is_file() {
            std::fs::read(e.path()).unwrap()
        } else {
            b"(special)".to_vec()
        };
        m.insert(name, bytes);
    }
    m
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// Run `cmd`, killing it after `limit` (a hang is a failure with the command named).
pub fn run_within(cmd: &mut Command, limit: Duration) -> Output {
    let mut child = cmd
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            let shown: String = format!("{cmd:?}").chars().take(300).collect();
            panic!(
                "{shown} did not finish within {limit:?} (hung); stderr: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Make a FIFO at `path`.
pub fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
}

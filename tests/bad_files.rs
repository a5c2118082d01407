//! Every file in `tests/bad/` is a different mistake (or several). Each must fail with exit code 2,
//! one message naming the file and every offending key or position (the `# expect:` lines that open
//! the file), no panic, and no output file created.

use std::path::PathBuf;
use std::process::Command;

fn bad_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/bad")
}

fn cases() -> Vec<(PathBuf, Vec<String>)> {
    let mut v: Vec<_> = std::fs::read_dir(bad_dir())
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            let expect: Vec<String> = text
                .lines()
                .map_while(|l| l.strip_prefix("# expect: "))
                .map(str::to_string)
                .collect();
            assert!(
                !expect.is_empty(),
                "{} lacks an `# expect:` first line",
                p.display()
            );
            (p, expect)
        })
        .collect();
    v.sort();
    // one number a mistake: two files with one number are two mistakes filed as one
    let mut numbers: Vec<&str> = v
        .iter()
        .filter_map(|(p, _)| p.file_name()?.to_str()?.split('_').next())
        .collect();
    let all = numbers.len();
    numbers.dedup();
    assert_eq!(numbers.len(), all, "two files in tests/bad share a number");
    v
}

fn check(subcommand: &[&str], out_flag: &str) {
    let cases = cases();
    assert!(cases.len() >= 25, "only {} bad files", cases.len());
    let mut failures = Vec::new();
    for (file, expect) in &cases {
        let dir = std::env::temp_dir().join(format!(
            "taut-bad-{}-{}-{}",
            std::process::id(),
            subcommand.join("-"),
            file.file_stem().unwrap().to_string_lossy()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_taut"))
            .args(subcommand)
            .arg(file)
            .arg(out_flag)
            .arg(dir.join("out.csv"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr).to_string();
        let name = file.file_name().unwrap().to_string_lossy().to_string();
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        if out.status.code() != Some(2) {
            failures.push(format!("{name}: exit {:?}, stderr {stderr}", out.status.code()));
        } else if let Some(e) = expect.iter().find(|e| !stderr.contains(e.as_str())) {
            failures.push(format!("{name}: message lacks `{e}`: {stderr}"));
        } else if !stderr.contains(&name) {
            failures.push(format!("{name}: message does not name the file: {stderr}"));
        } else if stderr.contains("panicked") {
            failures.push(format!("{name}: panicked: {stderr}"));
        } else if !left.is_empty() {
            failures.push(format!("{name}: left {} file(s) behind", left.len()));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad files misbehaved:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn bad_files_fail_clearly_in_plan() {
    check(&["plan"], "--csv");
}

#[test]
fn bad_files_fail_clearly_in_run() {
    check(&["run"], "--csv");
}

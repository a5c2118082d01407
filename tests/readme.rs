//! The README's "Your own robot" walkthrough as written: its commands, taken from the README's
//! code block, run in an empty folder one after the other, each succeeding, with the outcome the
//! README states (`1 passed`); and the five-minute tour, its `taut plan` output as the README prints it.

mod common;

use common::*;
use std::time::Duration;

/// The commands of the first `sh` block under `heading`, without their comments.
fn commands(readme: &str, heading: &str) -> Vec<Vec<String>> {
    let start = readme.find(heading).unwrap_or_else(|| panic!("no {heading}"));
    let body = &readme[start..];
    let open = body.find("```sh\n").expect("an sh block") + 6;
    let close = open + body[open..].find("```").unwrap();
    body[open..close]
        .lines()
        .map(|l| {
            l.split('#')
                .next()
                .unwrap()
                .split_whitespace()
                .map(String::from)
                .collect::<Vec<_>>()
        })
        .filter(|w| !w.is_empty())
        .collect()
}

#[test]
fn the_own_robot_walkthrough_works_as_written() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let cmds = commands(&readme, "## Your own robot");
    assert!(cmds.len() >= 3, "{cmds:?}");
    assert!(cmds.iter().any(|c| c[..2] == ["taut", "init"]));
    let d = tmpdir("readme", "own-robot");
    let mut last = String::new();
    for c in &cmds {
        assert_eq!(c[0], "taut", "every command of the walkthrough is taut's: {c:?}");
        let mut cmd = taut();
        cmd.args(&c[1..]).current_dir(&d);
        let out = run_within(&mut cmd, Duration::from_secs(300));
        last = String::from_utf8_lossy(&out.stdout).to_string();
        assert_eq!(out.status.code(), Some(0), "{c:?}: {}\n{last}", stderr(&out));
    }
    let promised = "1 passed, 0 failed, 0 errors, 1 scenario";
    assert!(readme.contains(promised));
    assert!(last.contains(promised), "{last}");
    // and the files it wrote are not replaced by a second walk
    let before = snapshot(&d);
    let out = run_within(
        taut().args(&cmds[0][1..]).current_dir(&d),
        Duration::from_secs(60),
    );
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(snapshot(&d), before);
    let _ = std::fs::remove_dir_all(&d);
}

/// The first `text` block after `marker`.
fn text_block<'a>(readme: &'a str, marker: &str) -> &'a str {
    let start = readme.find(marker).unwrap_or_else(|| panic!("no {marker}"));
    let body = &readme[start..];
    let open = body.find("```text\n").expect("a text block") + 8;
    let close = open + body[open..].find("```").unwrap();
    &body[open..close]
}

#[test]
fn the_tour_works_as_written() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let cmds = commands(&readme, "## A five-minute tour");
    assert!(cmds.len() >= 4, "{cmds:?}");
    // the tour runs from a checkout: its library folders, and nothing else, in a fresh folder
    let d = tmpdir("readme", "tour");
    for lib in ["scenarios", "assets"] {
        std::os::unix::fs::symlink(root().join(lib), d.join(lib)).unwrap();
    }
    let mut outputs = Vec::new();
    for c in &cmds {
        assert_eq!(c[0], "taut", "every command of the tour is taut's: {c:?}");
        let out = run_within(taut().args(&c[1..]).current_dir(&d), Duration::from_secs(300));
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        assert_eq!(out.status.code(), Some(0), "{c:?}: {}\n{text}", stderr(&out));
        outputs.push((c.clone(), text));
    }
    // `taut plan` prints what the README shows, line for line
    let (_, plan) = outputs
        .iter()
        .find(|(c, _)| c[1] == "plan")
        .expect("a plan in the tour");
    assert_eq!(
        plan.trim_end(),
        text_block(&readme, "`taut plan` prints:").trim_end()
    );
    // `--plots figs/` wrote the figures, among them the tensions the README pictures
    if let Some((c, _)) = outputs.iter().find(|(c, _)| c.iter().any(|a| a == "--plots")) {
        let dir = &c[c.iter().position(|a| a == "--plots").unwrap() + 1];
        let figs: Vec<String> = std::fs::read_dir(d.join(dir))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(figs.iter().any(|f| f.ends_with("tensions.svg")), "{figs:?}");
    }
    // `taut check scenarios/` passes every scenario file of the library
    let (_, check) = outputs
        .iter()
        .find(|(c, _)| c[1] == "check")
        .expect("a check in the tour");
    let n = library_scenario_count();
    let all = format!("{n} passed, 0 failed, 0 errors, {n} scenarios");
    assert!(check.contains(&all), "expected `{all}`:\n{check}");
    let _ = std::fs::remove_dir_all(&d);
}

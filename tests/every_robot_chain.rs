//! The robot files of `assets/robots/` on a passive `[chain]` in the CLI's feature matrix: every
//! command refuses them with the reason (exit 2, nothing written) until the planner and the
//! simulator carry chains.

mod common;

use common::robots::chain_robots;
use std::path::Path;
use std::process::{Command, Output};

fn taut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_taut"))
        .args(args)
        .output()
        .unwrap()
}

/// A short line at a constant orientation near the chain's home (the library hybrid's (0.1, -0.1)
/// m).
fn chain_scenario(dir: &Path, name: &str, robot: &Path) -> std::path::PathBuf {
    let text = format!(
        "name = \"{name}\"\nrobot = \"{}\"\n[path]\nkind = \"line\"\nstart_m = [0.05, -0.1]\nend_m = [0.15, -0.1]\n\
         orientation_rad = 0.0\n[limits]\nspeed_limit_mps = 0.2\n",
        robot.display()
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn every_command_refuses_a_chain_robot_naming_the_reason() {
    let robots = chain_robots();
    assert!(!robots.is_empty(), "no chain robot file in assets/robots");
    for (name, file, _) in robots {
        let d = std::env::temp_dir().join(format!("taut-every-chain-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let sc = chain_scenario(&d, &name, &file);
        let (sc, f) = (sc.to_str().unwrap(), file.to_str().unwrap());
        let out_csv = d.join("out.csv");
        let out_csv = out_csv.to_str().unwrap();
        let init = d.join("init.toml");
        for args in [
            vec!["plan", sc, "--csv", out_csv],
            vec!["run", sc, "--csv", out_csv],
            vec!["check", sc],
            vec!["compare", sc],
            vec!["sweep", sc, "--vary", "controller.kp_per_s2=300..500:2"],
            vec!["robust", sc, "--samples", "4"],
            vec!["sew", f, "--csv", out_csv],
            vec!["init", "scenario", init.to_str().unwrap(), "--robot", f],
        ] {
            let out = taut(&args);
            let e = String::from_utf8_lossy(&out.stderr);
            let what = format!("{name} {}", args[0]);
            // `taut check` reports a scenario that does not load as an error of the suite
            assert!(
                out.status.code() == Some(2) || (args[0] == "check" && out.status.code() != Some(0)),
                "{what}: exit {:?}: {e}",
                out.status.code()
            );
            let all = format!("{e}{}", String::from_utf8_lossy(&out.stdout));
            assert!(all.contains("passive [chain]"), "{what}: {all}");
            assert!(
                !Path::new(out_csv).exists() && !init.exists(),
                "{what} wrote a file"
            );
        }
        let _ = std::fs::remove_dir_all(&d);
    }
}

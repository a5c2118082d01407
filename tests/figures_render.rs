//! Every figure renders to pixels (resvg) with its series' colours in its plot area, the plan's
//! dashed lines visible on top of the actual ones; the README's figures in docs/figures/ are what
//! `docs/figures/regenerate.sh` makes now.
//!
//! Set `TAUT_FIGURES_PNG=DIR` to also write the rendered PNGs into DIR.

mod figures_svg;

use figures_svg::*;
use std::path::PathBuf;
use std::process::Command;

#[test]
fn every_figure_renders_to_pixels() {
    let png = std::env::var("TAUT_FIGURES_PNG").ok().map(PathBuf::from);
    if let Some(d) = &png {
        std::fs::create_dir_all(d).unwrap();
    }
    let dir = tmp("render");
    for sc in [
        "paper_t1_line.toml",
        "paper_t2_circle.toml",
        "point_mass_4cable_circle.toml",
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_taut"))
            .arg("run")
            .arg(root().join("scenarios").join(sc))
            .arg("--plots")
            .arg(dir.join(sc))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        for e in std::fs::read_dir(dir.join(sc)).unwrap() {
            let p = e.unwrap().path();
            let file = format!("{}_{}", &sc[..8], p.file_name().unwrap().to_string_lossy());
            let text = std::fs::read_to_string(&p).unwrap();
            if sc.starts_with("point_mass") {
                // the planar family's figures: the same layout rules (legends off the data)
                check_layout(&file, &layout(&text));
            }
            check_render(&file, &text, png.as_deref());
        }
    }
    for e in std::fs::read_dir(root().join("docs/figures")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "svg") {
            let text = std::fs::read_to_string(&p).unwrap();
            let file = format!("readme_{}", p.file_name().unwrap().to_string_lossy());
            check_layout(&file, &layout(&text));
            check_render(&file, &text, png.as_deref());
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The SVG without its small print (the date changes from day to day).
fn without_small_print(s: &str) -> String {
    s.lines()
        .filter(|l| !l.contains(r#"class="smallprint""#))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_readme_figures_are_current() {
    let dir = tmp("readme");
    let out = Command::new("bash")
        .arg(root().join("docs/figures/regenerate.sh"))
        .arg(&dir)
        .env("TAUT", env!("CARGO_BIN_EXE_taut"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let committed = std::fs::read_to_string(root().join("docs/figures").join(&name))
            .unwrap_or_else(|e| panic!("docs/figures/{name}: {e}"));
        let fresh = std::fs::read_to_string(&p).unwrap();
        assert!(
            without_small_print(&committed) == without_small_print(&fresh),
            "docs/figures/{name} is stale: run `bash docs/figures/regenerate.sh` and commit the result"
        );
        n += 1;
    }
    assert_eq!(n, 6, "the README and docs/results.md show six figures");
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let results = std::fs::read_to_string(root().join("docs/results.md")).unwrap();
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(
            readme.contains(&format!("docs/figures/{name}"))
                || results.contains(&format!("](figures/{name})")),
            "neither the README nor docs/results.md shows {name}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

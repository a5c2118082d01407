//! `taut sweep --plots DIR`, read back from the SVG: over one key a figure per output whose dots,
//! mapped back through the axis, are the CSV's values, a red ring on each run that failed its
//! checks and a mark where one could not run; over two keys a heat map per output column whose
//! cells sit at their runs' key values and hold their CSV values; the drawing rules of every
//! figure; a folder that cannot be written, or a sweep that cannot be drawn, is exit 2 with
//! nothing written.

mod figures_svg;

use figures_svg::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn taut(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_taut"))
        .args(args)
        .output()
        .unwrap()
}

/// Paper T1 in `dir` with its robot by absolute path and the run's lowest tension checked at
/// 5 N: at `planner.time_scale` 0.9 it cannot be planned, at 1.1 its cable 2 falls to 3.8 N.
fn scenario(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/paper_t1_line.toml"))
        .unwrap()
        .replace(
            "../assets/robots/padova_2cable.toml",
            root().join("assets/robots/padova_2cable.toml").to_str().unwrap(),
        )
        .replace("\ntension_min_n = 0.0", "\ntension_min_n = 5.0");
    let p = dir.join("t1.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// The CSV's rows by column name, as text.
fn rows(text: &str) -> Vec<HashMap<String, String>> {
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            head.iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn sweep(dir: &Path, vary: &[&str], plots: &Path) -> Vec<HashMap<String, String>> {
    let s = scenario(dir);
    let mut args: Vec<&std::ffi::OsStr> = vec!["sweep".as_ref(), s.as_os_str()];
    for v in vary {
        args.push("--vary".as_ref());
        args.push(v.as_ref());
    }
    args.extend(["--plots".as_ref(), plots.as_os_str()]);
    let out = taut(&args);
    // exit 1: some run failed its checks or could not run, as designed
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    rows(&String::from_utf8_lossy(&out.stdout))
}

/// `(name, data-x, data-y, cx, cy)` of every marker (`circle class="dot"`).
fn dots(text: &str) -> Vec<(String, f64, f64, f64, f64)> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("dot"))
        .map(|n| {
            (
                n.attribute("data-name").unwrap().to_string(),
                num(&n, "data-x"),
                num(&n, "data-y"),
                num(&n, "cx"),
                num(&n, "cy"),
            )
        })
        .collect()
}

/// Pixel `(cx, cy)` back to data through the panel's axis mapping.
fn data_of(p: &Panel, (cx, cy): (f64, f64)) -> (f64, f64) {
    let [x0, x1, y0, y1] = p.range;
    (
        x0 + (cx - p.area.x) / p.area.w * (x1 - x0),
        y1 - (cy - p.area.y) / p.area.h * (y1 - y0),
    )
}

/// `$TAUT_FIGURES_PNG/sub` (created) when the figures are to be saved as PNG.
fn png_dir(sub: &str) -> Option<PathBuf> {
    let d = PathBuf::from(std::env::var("TAUT_FIGURES_PNG").ok()?).join(sub);
    std::fs::create_dir_all(&d).unwrap();
    Some(d)
}

fn value(r: &HashMap<String, String>, col: &str) -> Option<f64> {
    r[col].parse().ok()
}

#[test]
fn a_one_key_sweep_draws_each_output_at_the_csvs_values() {
    let d = tmp("sweep-1d");
    let figs = d.join("figs");
    let rows = sweep(&d, &["planner.time_scale=0.9..1.7:5"], &figs);
    let png = png_dir("sweep_1d");
    // (file, CSV columns, factor to the figure's unit, its label)
    let outputs: [(&str, &[&str], f64, &str); 8] = [
        ("tf_s.svg", &["tf_s"], 1.0, "plan duration tf [s]"),
        (
            "tracking_error_max_m.svg",
            &["tracking_error_max_m"],
            1e3,
            "max tracking error [mm]",
        ),
        (
            "tracking_error_rms_m.svg",
            &["tracking_error_rms_m"],
            1e3,
            "rms tracking error [mm]",
        ),
        (
            "tension_min_n.svg",
            &["tension_min1_n", "tension_min2_n"],
            1.0,
            "min tension [N]",
        ),
        (
            "tension_max_n.svg",
            &["tension_max1_n", "tension_max2_n"],
            1.0,
            "max tension [N]",
        ),
        ("slack_events.svg", &["slack_events"], 1.0, "slack events [count]"),
        (
            "torque_max_nm.svg",
            &["torque_max1_nm", "torque_max2_nm"],
            1.0,
            "max motor torque [N m]",
        ),
        (
            "estimated_tension_min_n.svg",
            &["estimated_tension_min1_n", "estimated_tension_min2_n"],
            1.0,
            "min tension, drives' estimate [N]",
        ),
    ];
    let mut names: Vec<String> = std::fs::read_dir(&figs)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut expected: Vec<String> = outputs.iter().map(|o| o.0.to_string()).collect();
    expected.sort();
    assert_eq!(names, expected);
    let ran: Vec<&HashMap<String, String>> = rows.iter().filter(|r| r["error"].is_empty()).collect();
    let failed = ran.iter().filter(|r| r["passed"] == "false").count();
    assert_eq!((rows.len(), ran.len(), failed), (5, 4, 1), "{rows:?}");
    for (file, cols, scale, y_label) in outputs {
        let text = std::fs::read_to_string(figs.join(file)).unwrap();
        let l = layout(&text);
        check_layout(file, &l);
        check_render(file, &text, png.as_deref());
        assert!(
            l.texts.iter().any(|t| t == "planner.time_scale [-]"),
            "{file}: {:?}",
            l.texts
        );
        assert!(l.texts.iter().any(|t| t == y_label), "{file}: {:?}", l.texts);
        let p = &l.panels[0];
        let marks = dots(&text);
        // a dot per run that ran and per line, at the CSV's value (to the SVG's 0.1 px)
        let tol = |span: f64, px: f64| 0.06 * span / px;
        let (tx, ty) = (
            tol(p.range[1] - p.range[0], p.area.w),
            tol(p.range[3] - p.range[2], p.area.h),
        );
        let plain: Vec<_> = marks.iter().filter(|m| m.0.is_empty()).collect();
        assert_eq!(plain.len(), ran.len() * cols.len(), "{file}");
        let rings: Vec<_> = marks.iter().filter(|m| m.0 == "failed its checks").collect();
        assert_eq!(rings.len(), failed * cols.len(), "{file}");
        for r in &ran {
            let x = value(r, "planner.time_scale").unwrap();
            for c in cols {
                let y = value(r, c).unwrap() * scale;
                let at = |m: &&&(String, f64, f64, f64, f64)| {
                    let (u, v) = data_of(p, (m.3, m.4));
                    (u - x).abs() <= tx && (v - y).abs() <= ty
                };
                assert!(
                    plain.iter().any(|m| at(&m)),
                    "{file}: no dot at ({x}, {y}) of {c}"
                );
                assert_eq!(
                    rings.iter().any(|m| at(&m)),
                    r["passed"] == "false",
                    "{file}: ring at ({x}, {y}) of {c} iff the run failed"
                );
            }
        }
        // the run that could not run: a mark at its key value, named
        let err: Vec<&Rule> = p.rules.iter().filter(|r| r.class == "mark").collect();
        assert_eq!(err.len(), 1, "{file}");
        assert_eq!((err[0].name.as_str(), err[0].value), ("could not run", 0.9));
        assert!(
            l.texts.iter().any(|t| t == "could not run 0.9"),
            "{file}: {:?}",
            l.texts
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_two_key_grid_draws_a_heat_map_per_output_column() {
    let d = tmp("sweep-2d");
    let figs = d.join("figs");
    let rows = sweep(
        &d,
        &[
            "planner.time_scale=0.9..1.5:4",
            "overrides.payload_mass_kg=1.5..2.5:3",
        ],
        &figs,
    );
    assert_eq!(rows.len(), 12);
    let header: Vec<&str> = [
        "tf_s",
        "tracking_error_max_m",
        "tracking_error_rms_m",
        "tension_min1_n",
        "tension_min2_n",
        "tension_max1_n",
        "tension_max2_n",
        "slack_events",
        "torque_max1_nm",
        "torque_max2_nm",
    ]
    .to_vec();
    let png = png_dir("sweep_2d");
    for col in header {
        let file = format!("{col}.svg");
        let text = std::fs::read_to_string(figs.join(&file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        check_render(&file, &text, png.as_deref());
        let l = layout(&text);
        let p = &l.panels[0];
        for label in ["planner.time_scale [-]", "overrides.payload_mass_kg [kg]"] {
            assert!(l.texts.iter().any(|t| t == label), "{file}: {:?}", l.texts);
        }
        let doc = roxmltree::Document::parse(&text).unwrap();
        let bar = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("colorbar"))
            .expect("a colour scale");
        let unit = if col.ends_with("_m") {
            "[mm]"
        } else if col.ends_with("_nm") {
            "[N m]"
        } else if col.ends_with("_n") {
            "[N]"
        } else if col == "tf_s" {
            "[s]"
        } else {
            "[count]"
        };
        let bar_label = bar
            .descendants()
            .find(|n| n.attribute("class") == Some("colorbar-label"))
            .and_then(|n| n.text())
            .unwrap();
        assert!(bar_label.ends_with(unit), "{file}: {bar_label}");
        let bar_area = Rect {
            x: num(&bar, "data-left"),
            y: num(&bar, "data-top"),
            w: num(&bar, "data-width"),
            h: num(&bar, "data-height"),
        };
        assert!(
            !bar_area.overlaps(&p.area),
            "{file}: the colour scale covers the map"
        );
        for g in &l.legends {
            assert!(
                !g.overlaps(&p.area) && !g.overlaps(&bar_area),
                "{file}: legend over the map"
            );
        }
        let (lo, hi) = (num(&bar, "data-lo"), num(&bar, "data-hi"));
        let scale = if col.starts_with("tracking") { 1e3 } else { 1.0 };
        let cells: Vec<roxmltree::Node> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("cell"))
            .collect();
        assert_eq!(cells.len(), 12, "{file}");
        // the colour scale runs dark to light (viridis): the cells' luminance rises with their value
        let luminance = |c: &roxmltree::Node| {
            let [r, g, b] = hex(c.attribute("fill").unwrap()).map(|v| v as f64);
            0.2126 * r + 0.7152 * g + 0.0722 * b
        };
        let mut by_value: Vec<(f64, f64)> = cells
            .iter()
            .filter_map(|c| {
                c.attribute("data-value")
                    .unwrap()
                    .parse()
                    .ok()
                    .map(|v: f64| (v, luminance(c)))
            })
            .collect();
        by_value.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in by_value.windows(2) {
            assert!(
                w[1].1 >= w[0].1 - 1.0 || w[1].0 == w[0].0,
                "{file}: {} is drawn darker than {}",
                w[1].0,
                w[0].0
            );
        }
        let rings = dots(&text);
        for r in &rows {
            let (kx, ky) = (
                value(r, "planner.time_scale").unwrap(),
                value(r, "overrides.payload_mass_kg").unwrap(),
            );
            // the cell whose centre maps back to the run's key values
            let cell = cells
                .iter()
                .find(|c| {
                    let centre = (
                        num(c, "x") + num(c, "width") / 2.0,
                        num(c, "y") + num(c, "height") / 2.0,
                    );
                    let (u, v) = data_of(p, centre);
                    (u - kx).abs() < 1e-3 && (v - ky).abs() < 1e-3
                })
                .unwrap_or_else(|| panic!("{file}: no cell at ({kx}, {ky})"));
            match value(r, col) {
                Some(v) => {
                    let shown: f64 = cell.attribute("data-value").unwrap().parse().unwrap();
                    assert!(
                        (shown - v * scale).abs() <= 1e-12 * (1.0 + v.abs() * scale),
                        "{file}: {shown} vs {v}"
                    );
                    assert!(
                        lo <= shown && shown <= hi,
                        "{file}: {shown} outside the scale [{lo}, {hi}]"
                    );
                }
                None => assert_eq!(
                    cell.attribute("data-value"),
                    Some(""),
                    "{file}: run {} could not run",
                    r["run"]
                ),
            }
            let ringed = rings.iter().any(|m| m.1 == kx && m.2 == ky);
            assert_eq!(
                ringed,
                r["passed"] == "false" && r["error"].is_empty(),
                "{file}: ({kx}, {ky})"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_folder_that_cannot_be_written_or_a_sweep_that_cannot_be_drawn_is_exit_2_with_nothing_written() {
    let d = tmp("sweep-bad");
    let s = scenario(&d);
    let file = d.join("a_file");
    std::fs::write(&file, "keep").unwrap();
    let csv = d.join("rows.csv");
    let one = "planner.time_scale=1.0..1.2:2";
    let new = d.join("figs");
    let cases: Vec<(Vec<&std::ffi::OsStr>, &str)> = vec![
        (
            vec![
                "--vary".as_ref(),
                one.as_ref(),
                "--plots".as_ref(),
                file.as_os_str(),
            ],
            "not a folder",
        ),
        (
            vec!["--vary".as_ref(), one.as_ref(), "--plots".as_ref(), s.as_os_str()],
            "--plots",
        ),
        (
            vec![
                "--vary".as_ref(),
                one.as_ref(),
                "--vary".as_ref(),
                "overrides.payload_mass_kg=1..2:2".as_ref(),
                "--vary".as_ref(),
                "controller.kp_per_s2=300..400:2".as_ref(),
                "--plots".as_ref(),
                new.as_os_str(),
            ],
            "3 keys",
        ),
        (
            vec![
                "--vary".as_ref(),
                one.as_ref(),
                "--vary".as_ref(),
                "overrides.payload_mass_kg=1..2:2".as_ref(),
                "--samples".as_ref(),
                "4".as_ref(),
                "--plots".as_ref(),
                new.as_os_str(),
            ],
            "needs a grid",
        ),
        (
            vec![
                "--vary".as_ref(),
                "planner.time_scale=1.0..1.2:20000".as_ref(),
                "--plots".as_ref(),
                new.as_os_str(),
            ],
            "10000",
        ),
        (
            vec![
                "--vary".as_ref(),
                one.as_ref(),
                "--shard".as_ref(),
                "1/2".as_ref(),
                "--plots".as_ref(),
                new.as_os_str(),
            ],
            "--shard",
        ),
    ];
    for (extra, needle) in cases {
        let mut args: Vec<&std::ffi::OsStr> =
            vec!["sweep".as_ref(), s.as_os_str(), "--csv".as_ref(), csv.as_os_str()];
        args.extend(extra);
        let before = snapshot(&d);
        let out = taut(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(snapshot(&d), before, "{args:?}: something was written");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
    let _ = std::fs::remove_dir_all(&d);
}

/// The names and bytes of the files in `dir`.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap_or_default(),
            )
        })
        .collect();
    v.sort();
    v
}

//! The drawing rules of the figures, read back from the SVG geometry:
//! - the plan is drawn after (on top of) its actual line, narrower, so both stay visible;
//! - the end of the motion is marked at the plan's `tf` (from `--json`, not from the SVG);
//! - an axis is fitted to its data: a limit far from it (0 N for a histogram of 80-120 N) is
//!   named "off scale" and left out of the range, one near it is drawn;
//! - the slack line, the tension floor and the tension ceiling are stroked differently;
//! - every cable exit of the workspace map is labelled; the path's start and end markers are
//!   what the legend says, and both stay visible on a closed path.

mod figures_svg;

use figures_svg::*;
use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

/// `taut run SCENARIO --plots DIR --json`: the figures' folder and the run's JSON summary.
fn run_json(scenario: &str, tag: &str) -> (std::path::PathBuf, serde_json::Value) {
    let dir = tmp(tag);
    let out = Command::new(env!("CARGO_BIN_EXE_taut"))
        .arg("run")
        .arg(root().join("scenarios").join(scenario))
        .arg("--plots")
        .arg(dir.join("figs"))
        .arg("--json")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json = serde_json::from_slice(&out.stdout).expect("--json prints JSON");
    (dir, json)
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The drawn series of `text` in document order: (name, stroke width, dashed).
fn series_order(text: &str) -> Vec<(String, f64, bool)> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("series"))
        .map(|n| {
            (
                n.attribute("data-name").unwrap_or("").to_string(),
                num(&n, "stroke-width"),
                n.attribute("stroke-dasharray").is_some(),
            )
        })
        .collect()
}

#[test]
fn the_plan_is_drawn_on_top_of_the_actual_line_and_narrower() {
    let (dir, _) = run_json("paper_t1_line.toml", "ontop");
    let figs = dir.join("figs");
    let mut pairs = 0;
    for file in ["displacement.svg", "velocity.svg", "tensions.svg"] {
        let order = series_order(&read(&figs, file));
        for (k, (name, width, dashed)) in order.iter().enumerate() {
            let Some(base) = name.strip_suffix(" planned") else {
                continue;
            };
            assert!(*dashed, "{file}: {name:?} is dashed");
            let actual = [format!("{base} actual"), base.to_string()];
            let (j, (_, aw, _)) = order
                .iter()
                .enumerate()
                .find(|(_, s)| actual.contains(&s.0))
                .unwrap_or_else(|| panic!("{file}: no actual line for {name:?}"));
            assert!(j < k, "{file}: {name:?} drawn before its actual line (under it)");
            assert!(
                width < aw,
                "{file}: {name:?} {width} px not narrower than {aw} px"
            );
            pairs += 1;
        }
    }
    assert!(pairs >= 6, "x, y, xd, yd and two cables: {pairs} pairs");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_end_of_the_motion_is_marked_at_the_plans_tf() {
    let (dir, json) = run_json("paper_t1_line.toml", "end");
    let figs = dir.join("figs");
    let tf = json["tf_s"].as_f64().unwrap();
    // the samples are control ticks: the scenario's 1 kHz default
    let tick = 1e-3;
    let sim = json["sim_time_s"].as_f64().unwrap();
    assert!(
        sim > tf + 0.1,
        "the run settles after the motion: {sim} s vs tf {tf} s"
    );
    for file in [
        "displacement.svg",
        "velocity.svg",
        "tracking_error.svg",
        "tensions.svg",
        "torques.svg",
    ] {
        let text = read(&figs, file);
        let l = layout(&text);
        check_layout(file, &l);
        for (i, p) in l.panels.iter().enumerate() {
            let marks: Vec<&Rule> = p.rules.iter().filter(|r| r.class == "mark").collect();
            assert_eq!(marks.len(), 1, "{file} panel {i}: one end-of-motion mark");
            let m = marks[0];
            assert_eq!(m.name, "end of motion");
            // the first control tick at or after tf
            assert!(
                m.value >= tf - 1e-9 && m.value <= tf + tick + 1e-9,
                "{file}: mark at {} s, tf {tf} s, control tick {tick} s",
                m.value
            );
            assert!(
                m.value > p.range[0] && m.value < p.range[1],
                "{file}: mark inside the x axis"
            );
        }
        assert!(
            l.texts
                .iter()
                .any(|t| t.starts_with("end of motion ") && t.ends_with(" s")),
            "{file}: the legend names the mark"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The x range and the slack mark of a histogram of `values`.
fn histogram(values: &[f64]) -> (Layout, String) {
    let text = taut::robust::plots::histogram("synthetic", "minimum tension", values, 40).unwrap();
    let l = layout(&text);
    check_layout("histogram", &l);
    (l, text)
}

#[test]
fn a_histogram_is_fitted_to_its_data_and_shows_zero_only_near_it() {
    // 80-120 N: 0 N lies two data spans away; the axis holds the data and leaves 0 out
    let far: Vec<f64> = (0..200)
        .map(|k| 80.0 + 40.0 * (k as f64 * 0.618).fract())
        .collect();
    let (l, _) = histogram(&far);
    let p = &l.panels[0];
    let (lo, hi) = extent(&far);
    assert!(
        p.range[0] <= lo && hi <= p.range[1],
        "axis {:?} holds [{lo}, {hi}]",
        p.range
    );
    assert!(p.range[0] > 0.0, "0 N excluded: {:?}", p.range);
    assert!(
        hi - lo > 0.8 * (p.range[1] - p.range[0]),
        "the data fills the axis: [{lo}, {hi}] of {:?}",
        p.range
    );
    assert!(
        p.rules.iter().all(|r| r.name != "slack"),
        "no slack line off scale"
    );
    assert!(
        l.texts.iter().any(|t| t == "slack 0 N, off scale"),
        "{:?}",
        l.texts
    );
    assert!(l.texts.iter().any(|t| t == "minimum tension over the run [N]"));
    // -2-10 N: 0 N lies inside; drawn as a vertical line at 0 N
    let near: Vec<f64> = (0..200)
        .map(|k| -2.0 + 12.0 * (k as f64 * 0.618).fract())
        .collect();
    let (l, _) = histogram(&near);
    let p = &l.panels[0];
    let slack: Vec<&Rule> = p.rules.iter().filter(|r| r.name == "slack").collect();
    assert_eq!(slack.len(), 1, "the slack line is drawn");
    assert_eq!(slack[0].class, "mark");
    assert_eq!(slack[0].value, 0.0);
    // 30 N with 0 N near (one span of data holds it): drawn, and the axis widened to it
    let (l, _) = histogram(&[20.0, 25.0, 40.0]);
    assert!(l.panels[0].range[0] <= 0.0, "{:?}", l.panels[0].range);
}

#[test]
fn the_slack_line_the_floor_and_the_ceiling_differ_in_style() {
    // point_mass_3cable: tension_min 5 N in the robot file; its tensions come near it
    let mut both = 0;
    for (sc, tag) in [
        ("point_mass_3cable_line.toml", "styles3"),
        ("paper_t1_too_fast.toml", "stylesfast"),
    ] {
        let (dir, _) = run_json(sc, tag);
        let text = read(&dir.join("figs"), "tensions.svg");
        let l = layout(&text);
        let styles: HashMap<&str, (&str, Option<&str>)> = l.panels[0]
            .rules
            .iter()
            .map(|r| (r.name.as_str(), (r.stroke.as_str(), r.dash.as_deref())))
            .collect();
        let drawn: Vec<&&str> = styles.keys().collect();
        for (a, b) in [
            ("slack", "tension_min"),
            ("slack", "tension_max"),
            ("tension_min", "tension_max"),
        ] {
            if let (Some(x), Some(y)) = (styles.get(a), styles.get(b)) {
                assert_ne!(x, y, "{sc}: {a} and {b} share a style");
            }
        }
        if styles.contains_key("slack") && styles.contains_key("tension_min") {
            both += 1;
        }
        assert!(!drawn.is_empty(), "{sc}: some limit is drawn");
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(both >= 1, "no figure drew the slack line and the floor together");
}

/// `(cx, cy)` of the circles of class `class`.
fn circles(text: &str, class: &str) -> Vec<(f64, f64, f64)> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .map(|n| (num(&n, "cx"), num(&n, "cy"), num(&n, "r")))
        .collect()
}

#[test]
fn exits_are_labelled_and_the_path_markers_are_as_the_legend_says() {
    for (sc, robot, closed) in [
        ("paper_t1_line.toml", "padova_2cable.toml", false),
        ("point_mass_4cable_circle.toml", "point_mass_4cable.toml", true),
    ] {
        let (dir, _) = run_json(sc, &format!("sew{}", &sc[..5]));
        let text = read(&dir.join("figs"), "sew.svg");
        let l = layout(&text);
        check_layout(sc, &l);
        let area = l.panels[0].area;
        // one exit per cable of the robot file, each labelled A1..Am next to it
        let m = std::fs::read_to_string(root().join("assets/robots").join(robot))
            .unwrap()
            .matches("[[cables]]")
            .count();
        let exits = circles(&text, "exit");
        assert_eq!(exits.len(), m, "{sc}: {m} exits");
        let doc = roxmltree::Document::parse(&text).unwrap();
        let labels: Vec<(String, f64, f64)> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("exit-label"))
            .map(|n| (n.text().unwrap_or("").to_string(), num(&n, "x"), num(&n, "y")))
            .collect();
        assert_eq!(labels.len(), m, "{sc}: a label per exit");
        for (i, (e, lab)) in exits.iter().zip(&labels).enumerate() {
            assert!(lab.0.starts_with(&format!("A{}", i + 1)), "{sc}: {lab:?}");
            let d = ((e.0 - lab.1).powi(2) + (e.1 - lab.2).powi(2)).sqrt();
            assert!(d < 25.0, "{sc}: label {:?} {d} px from its exit", lab.0);
            assert!(
                area.contains((lab.1, lab.2), 0.0),
                "{sc}: label {:?} inside the map",
                lab.0
            );
        }
        // the end a filled dot, the start an open ring around it drawn after it (on top)
        let (start, end) = (circles(&text, "path-start"), circles(&text, "path-end"));
        assert_eq!((start.len(), end.len()), (1, 1), "{sc}: one start, one end");
        let (pos_s, pos_e) = (text.find("path-start").unwrap(), text.find("path-end").unwrap());
        assert!(pos_e < pos_s, "{sc}: the start is drawn last");
        assert!(
            start[0].2 > end[0].2 + 1.0,
            "{sc}: the ring is wider than the dot"
        );
        let d = ((start[0].0 - end[0].0).powi(2) + (start[0].1 - end[0].1).powi(2)).sqrt();
        assert_eq!(d < 1.0, closed, "{sc}: start and end {d} px apart");
        let node = |class: &str| {
            doc.descendants()
                .find(|n| n.attribute("class") == Some(class))
                .unwrap()
        };
        assert_eq!(
            node("path-start").attribute("fill"),
            Some("none"),
            "{sc}: the start is open"
        );
        assert_ne!(
            node("path-end").attribute("fill"),
            Some("none"),
            "{sc}: the end is filled"
        );
        // the legend: an open ring before "start", a filled dot before "end"
        let legend = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("legend"))
            .unwrap();
        let kids: Vec<roxmltree::Node> = legend.children().filter(|n| n.is_element()).collect();
        for (word, open) in [("start", true), ("end", false)] {
            let k = kids
                .iter()
                .position(|n| n.text() == Some(word))
                .unwrap_or_else(|| panic!("{sc}: no legend entry {word:?}"));
            let sw = kids[k - 1];
            assert!(sw.has_tag_name("circle"), "{sc}: {word}: a circle swatch");
            assert_eq!(
                sw.attribute("fill") == Some("#ffffff"),
                open,
                "{sc}: {word} swatch"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

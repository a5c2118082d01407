//! `--plots` writes figures a person reads at a glance, checked from their layout (the `class` /
//! `data-*` attributes `src/plots/` writes) against the CSV of the same run:
//! - legends never overlap a plot area, every drawn vertex lies inside its plot area;
//! - the axis ranges contain the data (read from the CSV, not from the SVG);
//! - each polyline passes within a quarter pixel of every sample (sub-pixel precision);
//! - a limit far from the data is named "off scale", one near it is drawn.
//!
//! `figures_render.rs` renders every figure to pixels; `figures_rules.rs` checks the drawing
//! rules (the plan on top, the end of the motion, fitted axes, line styles, labels, markers).

mod figures_svg;

use std::collections::HashMap;

use figures_svg::*;
use std::process::Command;

#[test]
fn run_plots_show_their_data_with_legends_off_the_data() {
    let (dir, c) = run_plots("paper_t1_line.toml", "t1");
    let figs = dir.join("figs");
    let expect: &[(&str, &[&str])] = &[
        (
            "envelope_acceleration.svg",
            &["ldd_sup(l)", "ldd_inf(l)", "planned ldd", "path coordinate l [m]"],
        ),
        ("envelope_speed.svg", &["planned ld", "path speed [m/s]"]),
        (
            "displacement.svg",
            &[
                "x planned",
                "x actual",
                "y planned",
                "y actual",
                "time [s]",
                "position [m]",
            ],
        ),
        ("velocity.svg", &["xd planned", "yd actual", "velocity [m/s]"]),
        (
            "tracking_error.svg",
            &[
                "X (true TCP)",
                "Y (encoders, spread)",
                "true TCP error [mm]",
                "encoder-based error [mm]",
            ],
        ),
        (
            "tensions.svg",
            &[
                "cable 1",
                "cable 2",
                "cable 1 planned",
                "slack 0 N",
                "tension_max 200 N, off scale",
                "tension [N]",
            ],
        ),
        ("torques.svg", &["motor 1", "motor 2", "torque [N m]"]),
        (
            "sew.svg",
            &["X [m]", "Y [m]", "planned path", "start", "end", "A1", "A2"],
        ),
    ];
    let mut layouts = HashMap::new();
    for (file, labels) in expect {
        let text = std::fs::read_to_string(figs.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let l = layout(&text);
        check_layout(file, &l);
        assert!(
            l.texts.iter().any(|x| x.contains("paper_t1_line")),
            "{file}: names the scenario"
        );
        for want in *labels {
            assert!(
                l.texts.iter().any(|x| x == want),
                "{file}: no label {want:?} in {:?}",
                l.texts
            );
        }
        // compact coordinates: at most one decimal
        let doc = roxmltree::Document::parse(&text).unwrap();
        for n in doc.descendants().filter_map(|n| n.attribute("points")) {
            for v in n.split([' ', ',']) {
                assert!(
                    v.split('.').nth(1).is_none_or(|d| d.len() == 1),
                    "{file}: coordinate {v}"
                );
            }
        }
        layouts.insert(*file, l);
    }
    let t = &c["time_s"];
    // tensions: the axis holds every tension of the CSV and 0 N (within one data span of the
    // data: on scale); the 200 N limit is not drawn
    let p = &layouts["tensions.svg"].panels[0];
    let yr = (p.range[2], p.range[3]);
    for col in [
        "tension1_n",
        "tension2_n",
        "planned_tension1_n",
        "planned_tension2_n",
    ] {
        assert_contains("tensions.svg", col, yr, &c[col]);
    }
    assert_contains("tensions.svg", "time", (p.range[0], p.range[1]), t);
    assert!(
        yr.0 < 0.0 && yr.1 < 100.0,
        "tensions.svg: scaled to the data, 0 N shown: {yr:?}"
    );
    let (_, hi) = extent(&c["tension1_n"]);
    assert!(
        hi > 0.6 * yr.1,
        "tensions.svg: the data fills the height: max {hi} of {yr:?}"
    );
    // every sample lies within a quarter pixel of its drawn line (sub-pixel, no staircase)
    for (i, name) in [(1, "cable 1"), (2, "cable 2")] {
        let line = p.series(name);
        assert!(line.len() < t.len(), "{name}: simplified polyline");
        for (k, (&tk, &v)) in t.iter().zip(&c[&format!("tension{i}_n")]).enumerate() {
            let d = dist_to(line, p.px(tk, v));
            assert!(
                d <= 0.25,
                "tensions.svg {name}: sample {k} ({tk} s, {v} N) is {d} px off its line"
            );
        }
    }
    // tracking error: panel 0 the true TCP error, panel 1 the encoder-based error, each scaled
    let e = &layouts["tracking_error.svg"].panels;
    assert_eq!(e.len(), 2);
    for axis in ["x", "y"] {
        let tr: Vec<f64> = c[&format!("planned_{axis}_m")]
            .iter()
            .zip(&c[&format!("true_{axis}_m")])
            .map(|(a, b)| 1e3 * (a - b))
            .collect();
        let en: Vec<f64> = c[&format!("planned_{axis}_m")]
            .iter()
            .zip(&c[&format!("encoder_{axis}_m")])
            .map(|(a, b)| 1e3 * (a - b))
            .collect();
        assert_contains(
            "tracking_error.svg",
            "true error",
            (e[0].range[2], e[0].range[3]),
            &tr,
        );
        assert_contains(
            "tracking_error.svg",
            "encoder error",
            (e[1].range[2], e[1].range[3]),
            &en,
        );
        // the true error fills its own panel: not buried under the encoder noise
        let (lo, hi) = extent(&tr);
        assert!(
            hi - lo > 0.3 * (e[0].range[3] - e[0].range[2]),
            "true error flattened"
        );
    }
    // displacement and the envelope: axis ranges contain the CSV and the drawn curves
    let d = &layouts["displacement.svg"].panels[0];
    for col in ["planned_x_m", "planned_y_m", "true_x_m", "true_y_m"] {
        assert_contains("displacement.svg", col, (d.range[2], d.range[3]), &c[col]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_limit_near_the_data_is_drawn() {
    // the too-fast T1 slacks: tensions reach the 200 N limit, which is then on scale
    let dir = tmp("fast");
    let out = Command::new(env!("CARGO_BIN_EXE_taut"))
        .arg("run")
        .arg(root().join("scenarios/paper_t1_too_fast.toml"))
        .arg("--plots")
        .arg(&dir)
        .arg("--csv")
        .arg(dir.join("ticks.csv"))
        .output()
        .unwrap();
    assert!(
        dir.join("tensions.svg").exists(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let c = csv(&dir.join("ticks.csv"));
    let text = std::fs::read_to_string(dir.join("tensions.svg")).unwrap();
    let l = layout(&text);
    check_layout("too fast tensions.svg", &l);
    let p = &l.panels[0];
    let cols = [
        "tension1_n",
        "tension2_n",
        "planned_tension1_n",
        "planned_tension2_n",
    ];
    let all: Vec<f64> = cols.iter().flat_map(|k| c[*k].iter().copied()).collect();
    let (lo, hi) = extent(&all);
    let has_max_line = text.contains(r#"class="limit" data-name="tension_max""#);
    assert_eq!(
        has_max_line,
        200.0 <= hi + (hi - lo),
        "tension_max drawn iff within one data span of [{lo}, {hi}] N"
    );
    assert_eq!(
        text.contains(r#"class="limit" data-name="slack""#),
        0.0 >= lo - (hi - lo),
        "the slack line drawn iff within one data span of [{lo}, {hi}] N"
    );
    for col in ["tension1_n", "tension2_n"] {
        assert_contains("too fast tensions.svg", col, (p.range[2], p.range[3]), &c[col]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_tension_figure_draws_what_the_rig_reads_next_to_the_truth() {
    // the realistic T1: the drives' estimate is off the true tension by up to a few newtons
    let (dir, c) = run_plots("paper_t1_realistic.toml", "estimate");
    let text = std::fs::read_to_string(dir.join("figs/tensions.svg")).unwrap();
    let l = layout(&text);
    check_layout("realistic tensions.svg", &l);
    let p = &l.panels[0];
    let t = &c["time_s"];
    for i in 1..=2 {
        let name = format!("cable {i} drive estimate");
        assert!(l.texts.contains(&name), "the legend names {name:?}");
        let est = &c[&format!("estimated_tension{i}_n")];
        assert_contains("realistic tensions.svg", &name, (p.range[2], p.range[3]), est);
        // every sample of the CSV's estimate lies on the drawn line; the true tension does not
        // (the line is the estimate, not the truth redrawn)
        let line = p.series(&name);
        let mut off_truth: f64 = 0.0;
        for (k, ((&tk, &v), &truth)) in t.iter().zip(est).zip(&c[&format!("tension{i}_n")]).enumerate() {
            let d = dist_to(line, p.px(tk, v));
            assert!(
                d <= 0.25,
                "{name}: sample {k} ({tk} s, {v} N) is {d} px off its line"
            );
            off_truth = off_truth.max(dist_to(line, p.px(tk, truth)));
        }
        assert!(
            off_truth > 3.0,
            "{name}: the true tension is {off_truth} px from it at most"
        );
    }
    // drawn wide, light and solid, under (before) the true tensions: a halo where they agree
    let doc = roxmltree::Document::parse(&text).unwrap();
    let series: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("series"))
        .collect();
    let pos = |name: &str| {
        series
            .iter()
            .position(|n| n.attribute("data-name") == Some(name))
            .unwrap()
    };
    for i in 1..=2 {
        let (je, ja) = (
            pos(&format!("cable {i} drive estimate")),
            pos(&format!("cable {i}")),
        );
        let (e, a) = (&series[je], &series[ja]);
        assert!(je < ja, "cable {i}: the estimate is drawn under the true tension");
        assert!(e.attribute("stroke-dasharray").is_none());
        assert!(num(e, "stroke-width") > num(a, "stroke-width"));
        assert_ne!(e.attribute("stroke"), a.attribute("stroke"), "a lighter shade");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

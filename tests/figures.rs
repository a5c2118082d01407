//! `--plots` writes well-formed SVG figures that hold the plotted series: parsed as XML, legends
//! checked, and the long series checked to carry one vertex per control tick (read from the CSV
//! of the same run).

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .collect()
}

fn longest_polyline(doc: &roxmltree::Document) -> usize {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter_map(|n| n.attribute("points"))
        .map(|p| p.split_whitespace().count())
        .max()
        .unwrap_or(0)
}

#[test]
fn run_plots_are_well_formed_svg_with_their_series() {
    let dir = std::env::temp_dir().join(format!("taut-figs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let csv = dir.join("ticks.csv");
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_taut"))
        .arg("run")
        .arg(root().join("scenarios/paper_t1_line.toml"))
        .arg("--plots")
        .arg(dir.join("figs"))
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let ticks = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    let expect: &[(&str, &[&str], bool)] = &[
        (
            "envelope_acceleration.svg",
            &["ldd_sup(l)", "ldd_inf(l)", "planned ldd", "path coordinate l [m]"],
            false,
        ),
        ("envelope_speed.svg", &["ld_lim", "planned ld"], false),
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
            true,
        ),
        (
            "velocity.svg",
            &["xd planned", "yd actual", "velocity [m/s]"],
            true,
        ),
        (
            "tracking_error.svg",
            &["X (true TCP)", "Y (encoders)", "error [mm]"],
            true,
        ),
        (
            "tensions.svg",
            &["cable 1", "cable 2", "tension_min", "tension_max", "tension [N]"],
            true,
        ),
        (
            "torques.svg",
            &["motor 1", "motor 2", "+limit", "-limit", "torque [N m]"],
            true,
        ),
        ("sew.svg", &["X [m]", "Y [m]", "path"], false),
    ];
    for (file, labels, per_tick) in expect {
        let text =
            std::fs::read_to_string(dir.join("figs").join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{file} is not well-formed XML: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        let t = texts(&doc);
        assert!(
            t.iter().any(|x| x.contains("paper_t1_line")),
            "{file}: the title names the scenario"
        );
        for l in *labels {
            assert!(t.iter().any(|x| x == l), "{file}: no label {l:?} in {t:?}");
        }
        if *per_tick {
            assert_eq!(
                longest_polyline(&doc),
                ticks,
                "{file}: one vertex per control tick"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

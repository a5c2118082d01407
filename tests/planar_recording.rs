//! The Rerun recording of a planar run (`taut run --rrd` on a `kind = "point_mass"` robot, issue 14).
//!
//! Independent routes: the recording is decoded with the Rerun SDK's own decoder; the ticks, the
//! tensions and the slack flags are those of the same run's `--csv` (written by the CLI from the
//! run's samples, not by the recorder), the cable exits are read from the robot file's text with
//! the `toml` crate, not through `taut_robot`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use taut_telemetry::layout::{EXITS, TENSION};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-planar-rec-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `taut run SCENARIO --rrd d/run.rrd --csv d/run.csv`; the two paths.
fn run(scenario: &str, d: &Path) -> (PathBuf, PathBuf) {
    let (rrd, csv) = (d.join("run.rrd"), d.join("run.csv"));
    let out = Command::new(env!("CARGO_BIN_EXE_taut"))
        .arg("run")
        .arg(root().join("scenarios").join(scenario))
        .arg("--rrd")
        .arg(&rrd)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (rrd, csv)
}

/// The CSV as columns by header name.
fn csv_columns(path: &Path) -> BTreeMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let mut cols: BTreeMap<String, Vec<f64>> = header.iter().map(|h| (h.clone(), Vec::new())).collect();
    for line in lines {
        for (h, v) in header.iter().zip(line.split(',')) {
            cols.get_mut(h).unwrap().push(v.parse().unwrap());
        }
    }
    cols
}

/// The cable exits `[x, y]` of the robot file a scenario names, from the text.
fn exits_of(scenario: &str) -> Vec<[f64; 2]> {
    let sc_path = root().join("scenarios").join(scenario);
    let sc: toml::Value = toml::from_str(&std::fs::read_to_string(&sc_path).unwrap()).unwrap();
    let robot = sc_path.parent().unwrap().join(sc["robot"].as_str().unwrap());
    let r: toml::Value = toml::from_str(&std::fs::read_to_string(robot).unwrap()).unwrap();
    r["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let p = c["exit_point_m"].as_array().unwrap();
            [p[0].as_float().unwrap(), p[1].as_float().unwrap()]
        })
        .collect()
}

/// Rows of line strips: (time ns, the strips of the row).
type StripRows = Vec<(i64, Vec<Vec<[f32; 2]>>)>;

/// What the test reads back: per entity, the rows of scalars and of strips with their time (ns on
/// the timeline `time`; static rows have none), and the static points of the exits.
#[derive(Default)]
struct Decoded {
    scalars: BTreeMap<String, Vec<(i64, Vec<f64>)>>,
    strips: BTreeMap<String, StripRows>,
    exits: Vec<[f32; 2]>,
}

fn decode(rrd: &Path) -> Decoded {
    use re_sdk::external::re_log_encoding::DecoderApp;
    use re_sdk::log::{Chunk, LogMsg};
    let mut out = Decoded::default();
    let file = std::fs::File::open(rrd).unwrap();
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).unwrap() {
        let LogMsg::ArrowMsg(store_id, arrow) = msg.unwrap() else {
            continue;
        };
        if store_id.kind() != re_sdk::StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        let entity = chunk.entity_path().to_string();
        let times: Vec<i64> = chunk
            .timelines()
            .iter()
            .find(|(name, _)| name.as_str() == "time")
            .map(|(_, col)| col.times_raw().to_vec())
            .unwrap_or_default();
        let components: Vec<_> = chunk.component_descriptors().map(|c| c.component).collect();
        for c in components {
            let name = c.as_str().to_string();
            if name.ends_with(":scalars") && !times.is_empty() {
                let rows = out.scalars.entry(entity.clone()).or_default();
                for (k, row) in chunk.iter_slices::<f64>(c).enumerate() {
                    rows.push((times[k], row.to_vec()));
                }
            } else if name.ends_with(":strips") && !times.is_empty() {
                let rows = out.strips.entry(entity.clone()).or_default();
                for (k, row) in chunk.iter_slices::<&[[f32; 2]]>(c).enumerate() {
                    rows.push((times[k], row.iter().map(|s| s.to_vec()).collect()));
                }
            } else if name.ends_with(":positions") && entity == EXITS {
                for row in chunk.iter_slices::<[f32; 2]>(c) {
                    out.exits.extend_from_slice(row);
                }
            }
        }
    }
    for rows in out.scalars.values_mut() {
        rows.sort_by_key(|r| r.0);
    }
    for rows in out.strips.values_mut() {
        rows.sort_by_key(|r| r.0);
    }
    out
}

/// Seconds of the CSV to the recording's nanoseconds.
fn ns(t_s: f64) -> i64 {
    (t_s * 1e9).round() as i64
}

/// Every check of one scenario; returns the number of slack scene rows seen.
fn check(scenario: &str) -> usize {
    let d = tmpdir(scenario.trim_end_matches(".toml"));
    let (rrd, csv) = run(scenario, &d);
    let cols = csv_columns(&csv);
    let exits = exits_of(scenario);
    let m = exits.len();
    let ticks = cols["time_s"].len();
    assert!(ticks > 100, "{scenario}: {ticks} ticks");
    let rec = decode(&rrd);

    // the exits where the robot file puts them (f32 in the recording)
    assert_eq!(rec.exits.len(), m, "{scenario}: exits {:?}", rec.exits);
    for (got, want) in rec.exits.iter().zip(&exits) {
        for k in 0..2 {
            assert!(
                (got[k] as f64 - want[k]).abs() <= 1e-6,
                "{scenario}: exit {got:?} != file's {want:?}"
            );
        }
    }

    // one tension row per tick, each with the m tensions then the m planned tensions of that tick
    let rows = &rec.scalars[TENSION];
    assert_eq!(rows.len(), ticks, "{scenario}: tension rows vs ticks of the CSV");
    for (k, (t, row)) in rows.iter().enumerate() {
        assert_eq!(*t, ns(cols["time_s"][k]), "{scenario}: time of row {k}");
        assert_eq!(row.len(), 2 * m, "{scenario}: row {k} has {} values", row.len());
        for i in 0..m {
            assert_eq!(
                row[i],
                cols[&format!("tension{}_n", i + 1)][k],
                "{scenario}: row {k} cable {}",
                i + 1
            );
            assert_eq!(
                row[m + i],
                cols[&format!("planned_tension{}_n", i + 1)][k],
                "{scenario}: row {k} planned cable {}",
                i + 1
            );
        }
    }

    // every cable of the scene runs from its exit to the payload: one strip when taut, dashes along
    // that segment when the CSV says slack at that tick
    let tick_of: BTreeMap<i64, usize> = cols["time_s"]
        .iter()
        .enumerate()
        .map(|(k, t)| (ns(*t), k))
        .collect();
    let mut slack_rows = 0;
    for (i, exit) in exits.iter().enumerate() {
        let entity = format!("/world/cable{}", i + 1);
        let scene = &rec.strips[&entity];
        assert!(scene.len() >= 2, "{entity}: {} scene rows", scene.len());
        assert_eq!(
            scene.last().unwrap().0,
            ns(*cols["time_s"].last().unwrap()),
            "{entity}: last tick missing"
        );
        for (t, strips) in scene {
            let k = tick_of[t];
            let payload = [cols["true_x_m"][k], cols["true_y_m"][k]];
            let slack = cols[&format!("slack{}", i + 1)][k] == 1.0;
            let (first, last) = (strips[0][0], *strips.last().unwrap().last().unwrap());
            let near =
                |a: [f32; 2], b: [f64; 2], tol: f64| ((a[0] as f64 - b[0]).hypot(a[1] as f64 - b[1])) <= tol;
            assert!(
                near(first, *exit, 1e-6),
                "{entity} at tick {k} starts at {first:?}, not {exit:?}"
            );
            if slack {
                slack_rows += 1;
                assert!(
                    strips.len() > 1,
                    "{entity} at tick {k}: slack but drawn as one strip"
                );
                // the last dash ends 0.45 / 12 of the cable short of the payload
                let len = (payload[0] - exit[0]).hypot(payload[1] - exit[1]);
                assert!(
                    near(last, payload, 0.05 * len),
                    "{entity} at tick {k}: dashes end at {last:?}"
                );
            } else {
                assert_eq!(strips.len(), 1, "{entity} at tick {k}: taut but dashed");
                assert!(
                    near(last, payload, 1e-6),
                    "{entity} at tick {k} ends at {last:?}, not {payload:?}"
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&d);
    slack_rows
}

#[test]
fn a_four_cable_recording_has_every_tension_per_tick_and_the_file_s_exits() {
    // slack is forbidden by this scenario's checks: none is drawn
    assert_eq!(check("point_mass_4cable_circle.toml"), 0);
}

#[test]
fn a_three_cable_time_optimal_recording_draws_its_slack() {
    // its bang-bang tensions slack the cables (the scenario allows it): some scene rows are dashed
    assert!(check("point_mass_3cable_time_optimal.toml") > 0);
}

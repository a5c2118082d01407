//! `taut run --csv` streams its rows to the file as the run goes (`taut::run::CsvRecorder`):
//! the file is byte for byte what the in-memory recorder writes for the same run, so streaming
//! changed where the rows wait, not what they say.

use taut::run::{run_scenario, CsvRecorder, Tee};
use taut_sim::MemoryRecorder;

#[test]
fn the_streamed_csv_is_the_memory_recorders_csv() {
    let sc = taut::Scenario::load(&std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/paper_t2_circle.toml"
    )))
    .unwrap();
    let path = std::env::temp_dir().join(format!("taut-run-csv-{}.csv", std::process::id()));
    let mut memory = MemoryRecorder::new();
    let mut streamed = CsvRecorder::new(std::fs::File::create(&path).unwrap(), &sc.plant).unwrap();
    let mut tee = Tee::default();
    tee.recorders.push(&mut memory);
    tee.recorders.push(&mut streamed);
    run_scenario(&sc, &mut tee).unwrap();
    drop(tee);
    streamed.finish_file().unwrap();
    let mut want = Vec::new();
    memory.write_csv(&mut want).unwrap();
    let got = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(memory.samples.len() > 1000, "{} ticks", memory.samples.len());
    assert_eq!(got.len(), want.len());
    assert!(got == want, "the streamed CSV differs from the in-memory one");
}

/// `docs/outputs.md` lists the columns of `taut run --csv` in the header's order: its table,
/// `{i}` expanded over the cables, `{k}` over a chain's coordinates and the arm's row kept only
/// for a robot with an arm, is the header of every robot kind.
#[test]
fn the_documented_columns_are_the_header() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/outputs.md")).unwrap();
    let start = doc.find("## `taut run --csv FILE`").expect("the run CSV section");
    let body = &doc[start..];
    let body = &body[..body[3..].find("\n## ").map_or(body.len(), |e| e + 3)];
    let rows: Vec<Vec<String>> = body
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            let cell = l.split('|').nth(1).unwrap();
            cell.split(',')
                .map(|c| c.trim().trim_matches('`').to_string())
                .collect()
        })
        .collect();
    for (m, arm, body, joints) in [
        (2, true, false, 0),
        (2, false, false, 0),
        (3, false, false, 0),
        (4, false, false, 0),
        (4, false, true, 0),
        (3, false, false, 2),
        (3, false, true, 3),
    ] {
        let mut want = Vec::new();
        for names in &rows {
            if names[0] == "phi1_rad" && !arm {
                continue;
            }
            if names[0].contains("orientation") && !body {
                continue;
            }
            if names[0].contains("{i}") {
                for i in 1..=m {
                    want.push(names[0].replace("{i}", &i.to_string()));
                }
            } else if names[0].contains("{k}") {
                for k in 1..=joints {
                    want.push(names[0].replace("{k}", &k.to_string()));
                }
            } else {
                want.extend(names.iter().cloned());
            }
        }
        let header = MemoryRecorder::csv_header_with_joints(m, arm, body, joints);
        let got: Vec<&str> = header.split(',').collect();
        assert_eq!(
            got, want,
            "{m} cables, arm {arm}, rigid body {body}, {joints} joints"
        );
    }
}

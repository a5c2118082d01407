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
    let mut streamed = CsvRecorder::new(std::fs::File::create(&path).unwrap(), 2, true).unwrap();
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

//! `taut sweep`: a grid or Monte Carlo design over scenario keys, run in parallel, sharded.

use crate::output::Outputs;
use crate::sweep::{Design, Shard, Sweep, Vary};
use anyhow::Result;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Scenario TOML file.
    scenario: PathBuf,
    /// `key=a..b:n`: vary a dotted scenario key (e.g. overrides.payload_mass_kg=1.5..2.5:5; a chain's
    /// link: plant.chain.links.0.mass_kg=0.1..0.2:3). Repeatable.
    #[arg(long, required = true)]
    vary: Vec<Vary>,
    /// Monte Carlo: N uniform samples in the ranges instead of a grid.
    #[arg(long, value_name = "N", value_parser = super::count)]
    samples: Option<usize>,
    /// Seed of the Monte Carlo samples.
    #[arg(long, default_value_t = 1, value_parser = super::seed)]
    seed: u64,
    /// Run only the K-th of N slices (1-based), for array jobs; slices' CSVs concatenate.
    #[arg(long, value_name = "K/N", allow_hyphen_values = true)]
    shard: Option<Shard>,
    /// CSV output (default: stdout). Only slice 1 writes the header.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write SVG figures into DIR: over one key the response of each output, over two keys on a
    /// grid a heat map of each output column (at most 10000 runs; not with --shard).
    #[arg(long, value_name = "DIR", conflicts_with = "shard")]
    plots: Option<PathBuf>,
}

impl Args {
    /// Why the sweep cannot be plotted, if it cannot: checked before any run.
    fn plottable(&self) -> Result<()> {
        if self.plots.is_none() {
            return Ok(());
        }
        let runs = self
            .samples
            .unwrap_or_else(|| self.vary.iter().fold(1usize, |n, v| n.saturating_mul(v.n)));
        let keys = self.vary.len();
        anyhow::ensure!(
            keys <= 2,
            "--plots: a sweep over {keys} keys cannot be drawn; --plots draws one key (a response) or two \
             (a heat map)"
        );
        anyhow::ensure!(
            keys == 1 || self.samples.is_none(),
            "--plots: a heat map needs a grid; this sweep draws --samples {} Monte Carlo points over two \
             keys: drop --samples, or vary one key",
            self.samples.unwrap_or(0)
        );
        let max = crate::plots::MAX_PLOTTED_RUNS;
        anyhow::ensure!(
            runs <= max,
            "--plots: the sweep has {runs} runs, more than the {max} a figure shows; use fewer points"
        );
        Ok(())
    }
}

/// Check the sweep, run this slice of it chunk by chunk (its CSV rows written as each chunk
/// finishes), print the worst cases; exit 1 unless every run passed.
pub fn run(a: Args) -> Result<ExitCode> {
    crate::input::preflight_scenario(&a.scenario).map_err(anyhow::Error::msg)?;
    a.plottable()?;
    let sweep = Sweep::new(&a.scenario, a.vary, a.samples)?;
    let mut out = Outputs::new();
    out.scenario(&a.scenario);
    let csv = a.csv.as_deref().map(|f| out.file("--csv", f)).transpose()?;
    let design = Design {
        vary: sweep.vary.clone(),
        samples: a.samples,
        seed: a.seed,
    };
    let plots = a.plots.as_deref().map(|p| out.dir("--plots", p)).transpose()?;
    let mut kept: Vec<crate::sweep::SweepRow> = Vec::new();
    let shard = a.shard.unwrap_or(Shard { k: 1, n: 1 });
    let range = shard.range(design.len());
    let bar = crate::progress::bar(range.len(), "runs");
    eprintln!(
        "sweep of {}; slice {}/{}: runs {}..{}",
        crate::message::count(design.len() as u64, "run"),
        shard.k,
        shard.n,
        range.start,
        range.end
    );
    let mut sink: Box<dyn Write> = match csv {
        Some(id) => Box::new(std::io::BufWriter::new(out.open(id)?)),
        None => Box::new(std::io::stdout().lock()),
    };
    if shard.k == 1 {
        sink.write_all(sweep.csv_header().as_bytes())?;
    }
    let tally = sweep.run_streamed(&design, range, &|| bar.inc(1), &mut |rows| {
        if plots.is_some() {
            kept.extend_from_slice(rows);
        }
        sink.write_all(sweep.csv(rows, false).as_bytes())
    });
    let flushed = tally.and_then(|t| sink.flush().map(|_| t));
    drop(sink);
    bar.finish_and_clear();
    let tally = flushed.map_err(|e| match csv {
        Some(id) => anyhow::anyhow!("--csv {}: cannot write: {e}", out.shown(id).display()),
        None => anyhow::anyhow!("cannot write the CSV to stdout: {e}"),
    })?;
    if let Some(dir) = plots {
        let keys: Vec<String> = sweep.vary.iter().map(|v| v.key.clone()).collect();
        let base = sweep.base();
        let figs = crate::plots::sweep_figures(&base.spec.name, &base.robot, &keys, &kept)
            .map_err(anyhow::Error::msg)?;
        out.figures(dir, figs);
    }
    out.commit()?;
    eprint!("{}", sweep.summary(&tally));
    Ok(if tally.all_passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

//! `meadow report RUN_DIR`: redraw a finished run's figures (time series, spectra, heights along
//! the flume: first-harmonic H1 when every run is a regular wave, zero-crossing Hrms otherwise)
//! from its saved `case.toml` and `gauges.csv`, without re-running it; for one run folder also
//! the table of what arrived that `meadow run` ends with. RUN_DIR may be
//! one run folder or a case report folder holding several. The window and Welch segments are
//! those given here (a validation case's own are used by `meadow validate --replay`).
use crate::validate::config::Analysis;
use crate::validate::evaluate::Ctx;
use crate::validate::figures;
use crate::validate::record::RunResult;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `meadow report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A run folder (gauges.csv + case.toml) or a folder of run folders.
    pub run_dir: PathBuf,
    /// Analyse from this time on \[s\] (default: the whole record; `meadow validate` uses the
    /// case's `analysis.t_start`).
    #[arg(long)]
    pub t_start: Option<f64>,
    /// Analyse up to this time \[s\].
    #[arg(long)]
    pub t_end: Option<f64>,
    /// Welch segment length \[s\] (default: max(window/8, 8 peak periods)).
    #[arg(long)]
    pub segment: Option<f64>,
}

/// Run `meadow report`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let d = &args.run_dir;
    if !d.is_dir() {
        anyhow::bail!("argument RUN_DIR = {}: not a directory", d.display());
    }
    let mut dirs = Vec::new();
    if d.join("gauges.csv").is_file() {
        dirs.push(d.clone());
    } else {
        for e in std::fs::read_dir(d)? {
            let p = e?.path();
            if p.join("gauges.csv").is_file() {
                dirs.push(p);
            }
        }
    }
    let mut runs = BTreeMap::new();
    for p in dirs {
        let name = p
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        runs.insert(
            name,
            RunResult::load_dir(&p).map_err(|e| anyhow::anyhow!(e))?,
        );
    }
    if runs.is_empty() {
        anyhow::bail!(
            "argument RUN_DIR = {}: no gauges.csv in it or its sub-folders",
            d.display()
        );
    }
    let analysis = Analysis {
        t_start: args.t_start,
        t_end: args.t_end,
        segment: args.segment,
        ..Default::default()
    };
    let planned = BTreeSet::new();
    let ctx = Ctx {
        runs: &runs,
        planned: &planned,
        analysis: &analysis,
    };
    let fig = |e: Box<dyn std::error::Error>| anyhow::anyhow!("figures: {e}");
    for (name, r) in &runs {
        figures::run_figures(&ctx, name, r).map_err(fig)?;
    }
    // Regular waves by their first harmonic, anything else by the zero-crossing Hrms.
    let regular = runs
        .values()
        .all(|r| crate::validate::evaluate::regular_period(r, "").is_ok());
    let measure = if regular {
        figures::Measure::H1
    } else {
        figures::Measure::Hrms
    };
    let all = [(String::new(), runs.keys().cloned().collect::<Vec<_>>())];
    let file = d.join("heights_along_flume.png");
    figures::heights_along_flume(&ctx, &file, measure, &all, &BTreeMap::new(), &[]).map_err(fig)?;
    println!("redrew figures of {} run(s) in {}", runs.len(), d.display());
    if d.join("gauges.csv").is_file() {
        // One run: the table `meadow run` ends with (its own window, not --t-start).
        match crate::validate::answer::answer(d) {
            Ok(a) => print!("{}", a.table()),
            Err(why) => eprintln!("what arrived: not analysed ({why})"),
        }
    }
    Ok(ExitCode::SUCCESS)
}

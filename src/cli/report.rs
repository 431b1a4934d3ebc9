//! `meadow report RUN_DIR`: redraw a finished run's figures (time series, spectra, heights along
//! the flume) from its saved `gauges.csv` and `case.toml`, without re-running it. RUN_DIR may be
//! one run folder (with `gauges.csv`) or a case report folder holding several.
use crate::validate::evaluate::{GaugeRecord, RunResult};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `meadow report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A run folder (gauges.csv + case.toml) or a folder of run folders.
    pub run_dir: PathBuf,
    /// Heights along the flume from this time on [s] (default: the whole record; `meadow
    /// validate` uses the case's `analysis.t_start`).
    #[arg(long)]
    pub t_start: Option<f64>,
    /// Heights along the flume up to this time [s].
    #[arg(long)]
    pub t_end: Option<f64>,
}

fn load(dir: &Path) -> anyhow::Result<RunResult> {
    let record = GaugeRecord::read(&dir.join("gauges.csv")).map_err(|e| anyhow::anyhow!(e))?;
    let case_path = dir.join("case.toml");
    let case: toml::Value = match std::fs::read_to_string(&case_path) {
        Ok(t) => toml::from_str(&t).map_err(|e| anyhow::anyhow!("{}: {e}", case_path.display()))?,
        Err(_) => toml::Value::Table(Default::default()),
    };
    let summary = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok());
    Ok(RunResult {
        case,
        dir: dir.to_path_buf(),
        record,
        summary,
    })
}

/// Run `meadow report`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let d = &args.run_dir;
    if !d.is_dir() {
        anyhow::bail!("argument RUN_DIR = {}: not a directory", d.display());
    }
    let mut runs = BTreeMap::new();
    if d.join("gauges.csv").is_file() {
        let name = d
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        runs.insert(name, load(d)?);
    } else {
        for e in std::fs::read_dir(d)? {
            let p = e?.path();
            if p.join("gauges.csv").is_file() {
                let name = p
                    .file_name()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                runs.insert(name, load(&p)?);
            }
        }
    }
    if runs.is_empty() {
        anyhow::bail!(
            "argument RUN_DIR = {}: no gauges.csv in it or its sub-folders",
            d.display()
        );
    }
    crate::plot::validation::case_figures(d, &runs, (args.t_start, args.t_end), &[])
        .map_err(|e| anyhow::anyhow!("figures: {e}"))?;
    println!("redrew figures of {} run(s) in {}", runs.len(), d.display());
    Ok(ExitCode::SUCCESS)
}

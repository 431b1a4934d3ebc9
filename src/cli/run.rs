//! `meadow run CASE.toml --out DIR`, `meadow run --default --out DIR`, `meadow run --resume DIR`:
//! run the SPH flume on a case (see [`meadow::run::run_case`](crate::run::run_case)). The case text
//! is copied to `DIR/case.toml` so that `--resume DIR` needs nothing else.
use crate::case::CaseFile;
use crate::run::{run_case, RunOptions};
use anyhow::Context;
use std::path::PathBuf;
use std::process::ExitCode;

/// The built-in default flume case (`validation/default/case.toml`).
pub const DEFAULT_CASE: &str = include_str!("../../validation/default/case.toml");

/// Arguments of `meadow run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The case file (TOML).
    pub case: Option<PathBuf>,
    /// Run the built-in default flume case.
    #[arg(long, conflicts_with = "case")]
    pub default: bool,
    /// Output directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the run in this directory from its checkpoint.
    #[arg(long, conflicts_with_all = ["case", "default", "out"])]
    pub resume: Option<PathBuf>,
    /// Write a restartable checkpoint every T simulated seconds.
    #[arg(long, value_name = "T")]
    pub checkpoint_every: Option<f64>,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// No progress bar and nothing on the terminal but warnings and errors (`answer.json`, the
    /// gauges and the figures are written as without it; `meadow report DIR` prints the table).
    #[arg(long)]
    pub quiet: bool,
}

/// Run `meadow run`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if let Some(t) = args.checkpoint_every {
        if !(t.is_finite() && t > 0.0) {
            anyhow::bail!(
                "option --checkpoint-every = {t}: must be a finite number of seconds > 0"
            );
        }
    }
    if args.threads == 0 {
        anyhow::bail!("option --threads = 0: must be ≥ 1");
    }
    let (text, name, out, resume) = if let Some(dir) = &args.resume {
        let p = dir.join("case.toml");
        let text = std::fs::read_to_string(&p)
            .with_context(|| format!("option --resume: cannot read {}", p.display()))?;
        (text, "case".to_string(), dir.clone(), true)
    } else if args.default {
        let out = args.out.clone().context("option --out is required")?;
        (DEFAULT_CASE.to_string(), "default".to_string(), out, false)
    } else {
        let p = args
            .case
            .clone()
            .context("give a CASE.toml, --default or --resume DIR")?;
        let out = args.out.clone().context("option --out is required")?;
        let text = std::fs::read_to_string(&p)
            .with_context(|| format!("cannot read case file {}", p.display()))?;
        let stem = p
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "case".into());
        (text, stem, out, false)
    };
    let file = CaseFile::from_toml(&text).map_err(|e| anyhow::anyhow!("case file: {e}"))?;
    let case = file.validate(&name)?;
    for w in &case.warnings {
        eprintln!("warning: {w}");
    }
    if !resume {
        std::fs::create_dir_all(&out)
            .with_context(|| format!("cannot create {}", out.display()))?;
        std::fs::write(out.join("case.toml"), &text)?;
    }
    let opts = RunOptions {
        threads: args.threads,
        progress: !args.quiet,
        checkpoint_every: args.checkpoint_every,
        quiet: args.quiet,
        resume,
        bar: None,
        // Without a terminal (a log), a line at every tenth of the duration.
        label: (!args.quiet).then(|| case.name.clone()),
    };
    let s = run_case(&case, &out, &opts)?;
    if !args.quiet {
        eprintln!(
            "{}: {} particles, {} steps, {:.1} s wall, {:.3e} particle-steps/s",
            s.case, s.particles, s.steps, s.wall_seconds, s.particle_steps_per_second
        );
    }
    // What arrived against what was asked for, and the figures of it (answer.json beside).
    match crate::validate::answer::answer(&out) {
        Ok(a) => {
            if !args.quiet {
                print!("{}", a.table());
            }
            std::fs::write(out.join("answer.json"), serde_json::to_string_pretty(&a)?)?;
        }
        Err(why) => eprintln!("what arrived: not analysed ({why})"),
    }
    Ok(ExitCode::SUCCESS)
}

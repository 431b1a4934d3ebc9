//! The validation harness: case folders under `validation/`, their runs, checks and reports.
//!
//! A validation case is a folder `validation/<name>/` holding a `README.md` (what it validates,
//! citations, what the result shows), a base case TOML in the solver's format and a
//! `checks.toml`: the runs made from the base case by overrides (optionally one set per row of a
//! table in `data/`), the per-tier overrides (resolution, record length), calibrations measured
//! on one run and used by later ones, and the checks (quantity, reference, tolerance per tier,
//! source). Adding a folder adds a case: nothing here lists them ([`discover`]).
//!
//! The pipeline, one module each:
//!
//! 1. [`spec`] — `checks.toml` as written (serde, unknown keys are errors);
//! 2. [`config`] — validated against the base case and the `data/` tables ([`load`]): every
//!    run, gauge, tier and column name checked, gauge sets and table cells resolved, table-driven
//!    checks expanded ([`quantity`] holds the validated vocabulary);
//! 3. [`plan`] — the rows, runs and check instances of one tier (and `--case` row selection);
//! 4. [`driver`] — the runs ([`assemble`]d TOML, the [`Runner`], `--reuse` by [`reuse`]), read
//!    back as typed [`record::RunResult`]s, the calibrations, then every check instance
//!    ([`check`], [`evaluate`], [`references`], [`long_wave`]) and the [`figures`];
//! 5. [`report`] — `SUMMARY.md` and `summary.json`; [`baseline`] — the quick tier's regression
//!    baseline.
//!
//! [`cluster`]: the same runs handed to Slurm (`--plan DIR`, `--task`, `--collect DIR`).
//!
//! A check of the plan is always in the report: if its run failed or its value cannot be
//! computed it is a failed check with the reason.
//!
//! Threads: `--jobs J` makes J solver runs at once — runs, not cases: the runs of every case
//! share J slots, and a run waits only for the calibrations its overrides use
//! ([`driver::Slots`]) — each on its own rayon pool of `max(1, T / J)` threads (T = available
//! cores), so the machine is never oversubscribed. Results do not depend on J because every run
//! is bitwise reproducible for any thread count and the reports are written in discovery order.

pub mod answer;
pub mod assemble;
pub mod baseline;
pub mod check;
pub mod cluster;
pub mod config;
pub mod driver;
pub mod evaluate;
pub mod figures;
pub mod long_wave;
pub mod plan;
pub mod quantity;
pub mod record;
pub mod references;
pub mod report;
pub mod reuse;
pub mod spec;
pub mod tables;

pub use config::{load, CaseConfig, SpecError};
pub use driver::run_case;
pub use spec::Tier;

use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why a run produced no results (the runner's message).
#[derive(Debug, Clone)]
pub struct RunFailure(pub String);

/// Runs one assembled case: `(case_toml_text, run_name, base_dir, out_dir, context)`; must write
/// `out_dir/gauges.csv` (and should write `summary.json`).
pub type Runner<'a> =
    &'a (dyn Fn(&str, &str, &Path, &Path, &RunContext) -> Result<(), RunFailure> + Sync);

/// What a [`Runner`] is given besides the case: its threads and how to show its progress.
#[derive(Debug, Clone)]
pub struct RunContext {
    /// Solver threads of the run.
    pub threads: usize,
    /// `case/run`, naming the run in progress lines.
    pub label: String,
    /// The run's line in `meadow validate`'s progress display (`None`: none is drawn; the
    /// solver then writes a line at every tenth of the duration, see
    /// [`crate::run::RunOptions::label`]).
    pub bar: Option<indicatif::ProgressBar>,
    /// Continue from `out_dir/checkpoint.bin` ([`crate::run::RunOptions::resume`]).
    pub resume: bool,
}

/// The checkpoint a run of `meadow validate` writes in its folder while it runs (and removes
/// when it ends).
pub use crate::run::checkpoint::FILE as CHECKPOINT_FILE;

/// Remove `path` if it exists.
pub(crate) fn remove_if_present(path: &Path) -> std::io::Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}

/// The production runner: the SPH solver ([`crate::run::run_case`]) on the validated case.
pub fn solver_runner(
    toml: &str,
    name: &str,
    base: &Path,
    out: &Path,
    cx: &RunContext,
) -> Result<(), RunFailure> {
    let case = record::validated_case(toml, base, name).map_err(RunFailure)?;
    let opts = crate::run::RunOptions {
        threads: cx.threads,
        progress: false,
        // A checkpoint at every tenth of the duration: an interrupted validation loses at most
        // a tenth of each run it was making (`--resume`).
        checkpoint_every: Some(case.run.duration / 10.0),
        quiet: true,
        resume: cx.resume,
        bar: cx.bar.clone(),
        label: (!cx.label.is_empty()).then(|| cx.label.clone()),
    };
    crate::run::run_case(&case, out, &opts).map_err(|e| RunFailure(format!("solver: {e}")))?;
    // A finished run needs no checkpoint (and a report should not carry one).
    let ck = out.join(CHECKPOINT_FILE);
    remove_if_present(&ck).map_err(|e| RunFailure(format!("cannot remove {}: {e}", ck.display())))
}

/// The label of the failed check a failed run or calibration adds to its case's report.
pub const RUN_COMPLETED: &str = "run completed";

/// One evaluated check (a row of SUMMARY.md / an entry of summary.json).
#[derive(Debug, Clone, Serialize)]
pub struct CheckResult {
    /// The check's label (with the series row, if any).
    pub quantity: String,
    /// Reference value (absent for pure bound checks or when it could not be evaluated).
    pub reference: Option<f64>,
    /// meadow's value.
    pub value: Option<f64>,
    /// Relative error (rel tolerance) or absolute difference (abs tolerance).
    pub error: Option<f64>,
    /// The tolerance, as text.
    pub tolerance: String,
    /// Whether it passed.
    pub pass: bool,
    /// Citation of the reference.
    pub source: String,
    /// Why it could not be evaluated, if so.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// What the quantity is, with its unit ([`quantity::Quantity::axis`]; empty for a failed
    /// run): the panel of `predicted_vs_reference.png` it is drawn in.
    #[serde(skip)]
    pub axis: &'static str,
    /// The interval the tolerance allows the value (lower, upper; `None`: unbounded), from the
    /// reference and the tolerance as [`check::compare`] judges them.
    #[serde(skip)]
    pub allowed: (Option<f64>, Option<f64>),
}

impl CheckResult {
    /// The failed check of a run or calibration that failed.
    pub fn failed_run(why: &str) -> Self {
        CheckResult {
            quantity: RUN_COMPLETED.into(),
            reference: None,
            value: None,
            error: None,
            tolerance: "-".into(),
            pass: false,
            source: "-".into(),
            note: Some(why.to_string()),
            axis: "",
            allowed: (None, None),
        }
    }
}

/// The outcome of one case folder.
#[derive(Debug, Clone, Serialize)]
pub struct CaseReport {
    /// Folder name.
    pub name: String,
    /// Tier.
    pub tier: Tier,
    /// Description from checks.toml.
    pub description: String,
    /// `ok` or `failed` (a run failed).
    pub status: String,
    /// Checks.
    pub checks: Vec<CheckResult>,
    /// Checks bound to a series row that a `--case NAME:ROW,ROW` selection left out.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub not_selected: Vec<String>,
    /// Wall seconds per run.
    pub run_seconds: BTreeMap<String, f64>,
}

impl CaseReport {
    /// True when every run completed and every check passed.
    pub fn passed(&self) -> bool {
        self.status == "ok" && self.checks.iter().all(|c| c.pass)
    }
}

/// The case folders under `root` (each a directory with a `checks.toml`), sorted by name.
pub fn discover(root: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("checks.toml").is_file())
        .collect();
    v.sort();
    Ok(v)
}

/// Options of a validation run.
pub struct Options<'a> {
    /// The tier.
    pub tier: Tier,
    /// Repository root (for `data/` tables).
    pub repo_root: PathBuf,
    /// Where `reports/<case>/` goes.
    pub reports: PathBuf,
    /// Threads for each solver run.
    pub threads: usize,
    /// The runner.
    pub runner: Runner<'a>,
    /// Whether the runner reads finished runs back instead of making them (`--replay`,
    /// `--collect`): the progress lines then say "read back", not "started … finished in 0 s".
    pub reads_back: bool,
    /// Series rows to run instead of the tier's, per case name (`--case NAME:ROW,ROW`); cases
    /// not in the map run their tier's rows.
    pub rows: BTreeMap<String, Vec<String>>,
    /// `--reuse DIR`: take finished identical runs from there ([`reuse`]).
    pub reuse: Option<PathBuf>,
    /// `--resume`: continue a run from the checkpoint an interrupted run left in its folder
    /// (with its `gauges.csv` and the same `case.toml`); otherwise a checkpoint there is removed
    /// and the run starts afresh.
    pub resume: bool,
    /// Where the runs' progress is drawn (one line per running run, with its ETA); `None`: no
    /// bars, and the progress lines go to stderr as they are.
    pub display: Option<indicatif::MultiProgress>,
}

impl Options<'_> {
    /// Write a progress line above the bars (or to stderr when there are none).
    pub fn say(&self, line: &str) {
        match &self.display {
            Some(m) => m.suspend(|| eprintln!("{line}")),
            None => eprintln!("{line}"),
        }
    }
}

/// Load and run one case folder.
pub fn run_case_dir(dir: &Path, opts: &Options) -> anyhow::Result<CaseReport> {
    let cfg = load(dir, &opts.repo_root)?;
    run_case(&cfg, opts)
}

/// Run cases with `jobs` solver runs at a time (runs of any case, [`driver::Slots`]); the
/// reports come back in the cases' order.
pub fn run_all(
    cases: &[CaseConfig],
    opts: &Options,
    jobs: usize,
) -> Vec<anyhow::Result<CaseReport>> {
    let slots = driver::Slots::new(jobs);
    std::thread::scope(|s| {
        let handles: Vec<_> = cases
            .iter()
            .enumerate()
            .map(|(i, cfg)| {
                let slots = &slots;
                s.spawn(move || driver::run_case_in(cfg, opts, slots, i))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a case thread panicked"))
            .collect()
    })
}

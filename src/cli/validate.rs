//! `meadow validate [--tier quick|full] [--case NAME[:ROW,ROW]…] [--jobs N]`: discover the case
//! folders under `validation/`, load and check every `checks.toml` (an error in one stops before
//! anything runs), run them, compare with their references, write `reports/<case>/`,
//! `reports/SUMMARY.md` and `reports/summary.json`; exit code 1 if any check or run fails. With
//! `--update-baseline` (quick tier) the values are written to `validation/baseline_quick.json`;
//! without it a quick-tier run says which values moved from that baseline.
use crate::validate::{self, baseline, CaseConfig, CaseReport, RunFailure, Tier};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `meadow validate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Tier: `quick` (coarse, short; what `cargo test` runs) or `full` (the reported results).
    #[arg(long, default_value = "quick")]
    pub tier: String,
    /// Only these cases (folder names); default: every folder with a checks.toml. `NAME:ROW,ROW`
    /// runs only those rows of a series case (e.g. `anderson_smith_2014:13,14`), in any tier,
    /// plus the row a shared calibration is measured on.
    #[arg(long = "case", num_args = 1..)]
    pub cases: Vec<String>,
    /// Solver runs at once (runs of any case; a run waits only for the calibrations it uses);
    /// each gets max(1, cores / jobs) threads.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// The folder holding the case folders.
    #[arg(long, default_value = "validation")]
    pub root: PathBuf,
    /// Where the reports go.
    #[arg(long, default_value = "reports")]
    pub out: PathBuf,
    /// Re-evaluate the checks on the runs already in this reports folder (its
    /// `<case>/<run>/gauges.csv` and `summary.json`) instead of running the solver; a run missing
    /// there fails. For changed checks or tolerances, or a run that was interrupted after some
    /// of its runs finished.
    #[arg(long, conflicts_with = "reuse")]
    pub replay: Option<PathBuf>,
    /// Take every run already finished in this reports folder whose `case.toml` is exactly the
    /// one this invocation would run (`gauges.csv` and a readable `summary.json` present) and run
    /// only the others: to add rows or runs to a report, or to finish an interrupted validation.
    /// A run whose `summary.json` reports another vegetation (Cd, drag heights) than this build
    /// derives from the same case is run again. The solver's version is not compared: after a
    /// change to the solver, run without it.
    #[arg(long)]
    pub reuse: Option<PathBuf>,
    /// Write the values of this quick-tier run to `<root>/baseline_quick.json` (the regression
    /// baseline `cargo test` compares with), keeping the other cases' entries. Commit the file
    /// with the change that moved the values and say why in the commit message.
    #[arg(long)]
    pub update_baseline: bool,
}

/// Run `meadow validate`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let tier: Tier = args
        .tier
        .parse()
        .map_err(|_| anyhow::anyhow!("option --tier = {}: must be `quick` or `full`", args.tier))?;
    if args.jobs == 0 {
        anyhow::bail!("option --jobs = 0: must be >= 1");
    }
    let repo_root = args
        .root
        .canonicalize()
        .ok()
        .and_then(|p| p.parent().map(|q| q.to_path_buf()))
        .unwrap_or_else(|| PathBuf::from("."));
    let (configs, rows) = selected_cases(&args, tier, &repo_root)?;
    if args.update_baseline && (tier != Tier::Quick || !rows.is_empty()) {
        anyhow::bail!(
            "option --update-baseline: the baseline holds the quick tier's rows; use it with \
             --tier quick and without a NAME:ROW selection"
        );
    }
    let reports = run_cases(&args, tier, repo_root, &configs, rows)?;
    validate::report::write(&args.out, &reports)?;
    let n: usize = reports.iter().map(|c| c.checks.len()).sum();
    let failed: usize = reports
        .iter()
        .map(|c| c.checks.iter().filter(|k| !k.pass).count())
        .sum();
    println!(
        "{} cases, {n} checks, {failed} failed; see {}",
        reports.len(),
        args.out.join("SUMMARY.md").display()
    );
    if tier == Tier::Quick {
        baseline_step(&args, &reports)?;
    }
    let errors = configs.len() - reports.len();
    Ok(if failed > 0 || errors > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// Series rows selected per case (`--case NAME:ROW,ROW`).
type RowSelection = BTreeMap<String, Vec<String>>;

/// The case folders to run, each loaded and checked, and the row selections; errors name the
/// option or the file before anything runs.
fn selected_cases(
    args: &Args,
    tier: Tier,
    repo_root: &Path,
) -> anyhow::Result<(Vec<CaseConfig>, RowSelection)> {
    let all = validate::discover(&args.root).map_err(|e| {
        anyhow::anyhow!("cannot read validation folder {}: {e}", args.root.display())
    })?;
    let names: Vec<String> = all
        .iter()
        .filter_map(|p| p.file_name().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    let mut cases = Vec::new();
    let mut rows = BTreeMap::new();
    for c in &args.cases {
        let (name, sel) = match c.split_once(':') {
            Some((n, r)) => (n.to_string(), Some(r)),
            None => (c.clone(), None),
        };
        if !names.contains(&name) {
            anyhow::bail!(
                "option --case = {c}: no such case (allowed: {}, each optionally NAME:ROW,ROW)",
                names.join(", ")
            );
        }
        if let Some(r) = sel {
            let keys: Vec<String> = r
                .split(',')
                .map(|k| k.trim().to_string())
                .filter(|k| !k.is_empty())
                .collect();
            if keys.is_empty() {
                anyhow::bail!(
                    "option --case = {c}: empty row list (allowed: NAME:ROW,ROW with keys of the \
                     case's series table)"
                );
            }
            rows.insert(name.clone(), keys);
        }
        cases.push(name);
    }
    let mut configs = Vec::new();
    for (dir, name) in all.iter().zip(&names) {
        if cases.is_empty() || cases.contains(name) {
            let cfg = validate::load(dir, repo_root)?;
            if let Some(keys) = rows.get(name) {
                validate::plan::Plan::new(&cfg, tier, Some(keys)).map_err(|e| {
                    anyhow::anyhow!("option --case = {name}:{}: {e}", keys.join(","))
                })?;
            }
            configs.push(cfg);
        }
    }
    Ok((configs, rows))
}

/// Run the cases (through the solver, or `--replay`), returning the reports of those that ran;
/// a case that stopped with an error is printed.
fn run_cases(
    args: &Args,
    tier: Tier,
    repo_root: PathBuf,
    configs: &[CaseConfig],
    rows: RowSelection,
) -> anyhow::Result<Vec<CaseReport>> {
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let from = args.replay.clone().unwrap_or_default();
    let replay = move |_: &str, run: &str, base: &Path, out: &Path, _: usize| {
        replay_runner(&from, base, run, out)
    };
    let runner: validate::Runner = if args.replay.is_some() {
        &replay
    } else {
        &validate::solver_runner
    };
    let opts = validate::Options {
        tier,
        repo_root,
        reports: args.out.clone(),
        threads: (cores / args.jobs).max(1),
        runner,
        rows,
        reuse: args.reuse.clone(),
    };
    let mut reports = Vec::new();
    for r in validate::run_all(configs, &opts, args.jobs) {
        match r {
            Ok(c) => reports.push(c),
            Err(e) => eprintln!("error: {e:#}"),
        }
    }
    Ok(reports)
}

/// The runner of `--replay DIR`: copy `DIR/<case>/<run>/{gauges.csv, summary.json}` into the run's
/// output folder (`base` is the case folder, so its name is the case's).
fn replay_runner(from: &Path, base: &Path, run: &str, out: &Path) -> Result<(), RunFailure> {
    let case = base
        .file_name()
        .map(|s| s.to_os_string())
        .unwrap_or_default();
    let src = from.join(case).join(run);
    for f in ["gauges.csv", "summary.json"] {
        let (a, b) = (src.join(f), out.join(f));
        if !a.is_file() {
            if f == "gauges.csv" {
                return Err(RunFailure(format!("--replay: no {}", a.display())));
            }
            continue;
        }
        if a.canonicalize().ok() != b.canonicalize().ok() {
            std::fs::copy(&a, &b)
                .map_err(|e| RunFailure(format!("--replay: {}: {e}", a.display())))?;
        }
    }
    Ok(())
}

/// `--update-baseline`: write the baseline; otherwise say which values moved from it.
fn baseline_step(args: &Args, reports: &[CaseReport]) -> anyhow::Result<()> {
    let path = args.root.join(baseline::FILE);
    let repo_root = args
        .root
        .canonicalize()
        .ok()
        .and_then(|p| p.parent().map(|q| q.to_path_buf()))
        .unwrap_or_else(|| PathBuf::from("."));
    if args.update_baseline {
        let b = baseline::update(&path, reports, &repo_root).map_err(|e| anyhow::anyhow!(e))?;
        println!(
            "wrote {} (commit {}{}); commit it with the change, saying why the values moved",
            path.display(),
            b.commit,
            if b.uncommitted_changes {
                " plus uncommitted changes"
            } else {
                ""
            }
        );
        return Ok(());
    }
    if let Ok(b) = baseline::read(&path) {
        let diffs = baseline::compare(&b, reports, args.cases.is_empty());
        if !diffs.is_empty() {
            println!(
                "{} difference(s) from {} (cargo test fails on them):\n  {}",
                diffs.len(),
                path.display(),
                diffs.join("\n  ")
            );
        }
    }
    Ok(())
}

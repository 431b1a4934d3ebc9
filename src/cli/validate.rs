//! `meadow validate [--tier quick|full] [--case NAME[:ROW,ROW]…] [--jobs N]`: discover the case
//! folders under `validation/`, load and check every `checks.toml` (an error in one stops before
//! anything runs), run them, compare with their references, write `reports/<case>/`,
//! `reports/SUMMARY.md` and `reports/summary.json`; exit code 1 if any check or run fails. With
//! `--update-baseline` (quick tier) the values are written to `validation/baseline_quick.json`;
//! without it a quick-tier run says which values moved from that baseline. `--plan DIR`,
//! `--task` and `--collect DIR` hand the runs to a cluster instead ([`validate::cluster`]).
use crate::validate::{self, baseline, CaseConfig, CaseReport, RunContext, RunFailure, Tier};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `meadow validate`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = CLUSTER_HELP)]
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
    /// A run whose `summary.json` reports other numerics (coefh, coefsound, wall model, ... with
    /// this build's defaults filled in), another vegetation (Cd, drag heights, drag cell) or
    /// other gauge kinds (the SWL `elevation` gauge was the default before the mass column) than
    /// this build derives from the same case is run again. The solver's code itself is not
    /// compared: after a change to the solver that keeps its options, run without it.
    #[arg(long)]
    pub reuse: Option<PathBuf>,
    /// Continue the runs an interrupted invocation left in `--out` from their last checkpoint
    /// (every run writes `checkpoint.bin` at each tenth of its duration and removes it when it
    /// ends): a run whose folder holds a checkpoint, its `gauges.csv` and exactly the `case.toml`
    /// this invocation assembles resumes there, bit for bit as if never stopped; the others run
    /// from the start. Give the same command as before with `--resume` added. A checkpoint made
    /// with other numerics, vegetation or gauge kinds than this build resolves (`made_with.json`) is not
    /// resumed: that run starts afresh, and says so. As with `--reuse`, the solver's code itself
    /// is not compared: after a change to the solver that keeps its options, run without it.
    #[arg(long, conflicts_with_all = ["replay", "collect"])]
    pub resume: bool,
    /// Write the values of this quick-tier run to `<root>/baseline_quick.json` (the regression
    /// baseline `cargo test` compares with), keeping the other cases' entries. Commit the file
    /// with the change that moved the values and say why in the commit message.
    #[arg(long)]
    pub update_baseline: bool,
    /// On a cluster (Slurm): do not run; write every run that can be assembled now into
    /// `DIR/<case>/<run>/case.toml` and a job-array script `DIR/round<N>.sbatch` over the list
    /// `DIR/round<N>.runs`, and print the script's path (nothing when every run is settled).
    /// Runs using a calibration measured on a run not finished yet wait: plan again once the
    /// array has ended. See below.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["replay", "reuse", "collect", "update_baseline"])]
    pub plan: Option<PathBuf>,
    /// Evaluate the runs made from a `--plan DIR` (as `--reuse DIR` would, running nothing) and
    /// write the reports to `--out`; a run not finished there is a failed check saying so. Give
    /// the same --root, --tier and --case as the plan.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["replay", "reuse"])]
    pub collect: Option<PathBuf>,
    /// One array task of a plan: make the run `DIR/<case>/<run>` (its planned `case.toml`) with
    /// the solver, as `meadow validate` makes it, the case being `<root>/<case>`.
    #[arg(long, value_name = "RUN_DIR", conflicts_with_all = ["plan", "collect", "replay", "reuse", "update_baseline", "cases"])]
    pub task: Option<PathBuf>,
    /// Solver threads of each run with --task, and the `--cpus-per-task` --plan writes
    /// (default 1).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// `meadow validate --help`: the cluster workflow.
const CLUSTER_HELP: &str = "\
On a cluster (Slurm):
  meadow validate --plan DIR [--root R --tier T --case C]   # prints DIR/round1.sbatch
  sbatch --wait DIR/round1.sbatch                           # one array task per run
  meadow validate --plan DIR [same options]                 # next round, if runs wait for a
                                                            # calibration; else prints nothing
  meadow validate --collect DIR [same options] --out reports
or, in one loop:
  while s=$(meadow validate --plan DIR); [ -n \"$s\" ]; do sbatch --wait \"$s\"; done
  meadow validate --collect DIR --out reports
Each task runs `meadow validate --root R --task DIR/<case>/<run> --threads N`: the same solver
entry and case text as a local run, so the collected reports hold the same values bit for bit
(wall times aside). Edit the script's #SBATCH lines (time, partition) as the cluster needs.";

/// Run `meadow validate`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.threads == Some(0) {
        anyhow::bail!("option --threads = 0: must be >= 1");
    }
    if let Some(dir) = &args.task {
        return task_step(&args, dir);
    }
    if args.threads.is_some() && args.plan.is_none() {
        anyhow::bail!(
            "option --threads: only with --plan or --task (a local validation gives each of its \
             --jobs runs max(1, cores / jobs) threads)"
        );
    }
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
    if let Some(dir) = &args.plan {
        return plan_step(&args, tier, repo_root, &configs, rows, dir);
    }
    if let Some(dir) = &args.collect {
        let plan = validate::cluster::PlanFile::read(dir)?.ok_or_else(|| {
            anyhow::anyhow!(
                "option --collect = {}: no {} there (not a folder written by --plan)",
                dir.display(),
                validate::cluster::PLAN_FILE
            )
        })?;
        plan.same_selection(dir, &args.tier, &args.cases, &absolute(&args.root)?)?;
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
        if names.is_empty() {
            anyhow::bail!(
                "option --case = {c}: --root {} holds no case folder (a folder with a \
                 checks.toml); a relative --root is taken from the working directory",
                args.root.display()
            );
        }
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
    let replay = move |_: &str, run: &str, base: &Path, out: &Path, _: &RunContext| {
        replay_runner(&from, base, run, out)
    };
    let plan = args.collect.clone().unwrap_or_default();
    let collect = move |text: &str, run: &str, base: &Path, _: &Path, _: &RunContext| {
        validate::cluster::collected(&plan, base, run, text)
    };
    let runner: validate::Runner = if args.replay.is_some() {
        &replay
    } else if args.collect.is_some() {
        &collect
    } else {
        &validate::solver_runner
    };
    let opts = validate::Options {
        tier,
        repo_root,
        reports: args.out.clone(),
        threads: (cores / args.jobs).max(1),
        runner,
        reads_back: args.replay.is_some() || args.collect.is_some(),
        rows,
        reuse: args.reuse.clone().or_else(|| args.collect.clone()),
        resume: args.resume,
        // A line per running run (its simulated time, throughput and ETA), on a terminal.
        display: (args.replay.is_none()
            && args.collect.is_none()
            && std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .then(indicatif::MultiProgress::new),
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

/// A path made absolute (canonical).
fn absolute(p: &Path) -> anyhow::Result<PathBuf> {
    p.canonicalize()
        .map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))
}

/// `--task RUN_DIR`: one planned run through the solver; exit code 1 if it fails.
fn task_step(args: &Args, dir: &Path) -> anyhow::Result<ExitCode> {
    let t0 = std::time::Instant::now();
    match validate::cluster::run_task(&args.root, dir, args.threads.unwrap_or(1))? {
        Ok(()) => {
            eprintln!(
                "{}: finished in {:.0} s",
                dir.display(),
                t0.elapsed().as_secs_f64()
            );
            Ok(ExitCode::SUCCESS)
        }
        Err(f) => {
            eprintln!(
                "{}: failed: {} (written to failed.json)",
                dir.display(),
                f.0
            );
            Ok(ExitCode::from(1))
        }
    }
}

/// `--plan DIR`: assemble what can run now, write the round's list and script, print its path.
fn plan_step(
    args: &Args,
    tier: Tier,
    repo_root: PathBuf,
    configs: &[CaseConfig],
    rows: RowSelection,
    dir: &Path,
) -> anyhow::Result<ExitCode> {
    use validate::cluster::{self, PlanFile};
    std::fs::create_dir_all(dir)
        .map_err(|e| anyhow::anyhow!("option --plan = {}: {e}", dir.display()))?;
    let dir = absolute(dir)?;
    let root = absolute(&args.root)?;
    let threads = args.threads.unwrap_or(1);
    let meadow = absolute(&std::env::current_exe()?)?;
    let mut plan = match PlanFile::read(&dir)? {
        Some(p) => {
            p.same_selection(&dir, &args.tier, &args.cases, &root)?;
            p
        }
        None => PlanFile {
            tier: args.tier.clone(),
            cases: args.cases.clone(),
            root,
            threads,
            meadow: meadow.clone(),
            rounds: 0,
        },
    };
    let never =
        |_: &str, run: &str, _: &Path, _: &Path, _: &RunContext| -> Result<(), RunFailure> {
            Err(RunFailure(format!("--plan runs nothing ({run})")))
        };
    let opts = validate::Options {
        tier,
        repo_root,
        reports: dir.clone(),
        threads,
        runner: &never,
        reads_back: false,
        rows,
        reuse: Some(dir.clone()),
        resume: false,
        display: None,
    };
    let mut ready = Vec::new();
    let (mut finished, mut waiting, mut failed) = (0, 0, 0);
    for cfg in configs {
        let p = validate::driver::plan_case(cfg, &opts)?;
        eprintln!(
            "{}: {} run(s) finished, {} to make now, {} waiting for a calibration, {} failed",
            p.case,
            p.finished.len(),
            p.ready.len(),
            p.waiting.len(),
            p.failed.len()
        );
        for (run, on) in &p.waiting {
            eprintln!("  {run} waits for {}", on.join(", "));
        }
        for f in &p.failed {
            eprintln!("  failed (the reports will say so): {f}");
        }
        finished += p.finished.len();
        waiting += p.waiting.len();
        failed += p.failed.len();
        ready.extend(p.ready.iter().map(|r| format!("{}/{r}", p.case)));
    }
    let again: Vec<String> = cluster::round_runs(&dir, plan.rounds)
        .into_iter()
        .filter(|r| ready.contains(r))
        .collect();
    if !again.is_empty() {
        eprintln!(
            "{} run(s) of round {} did not finish (see {}), planned again: {}",
            again.len(),
            plan.rounds,
            dir.join("logs").display(),
            again.join(", ")
        );
    }
    if ready.is_empty() {
        plan.write(&dir)?;
        eprintln!(
            "every planned run is settled ({finished} finished, {failed} failed): \
             meadow validate --collect {} {} --out REPORTS",
            dir.display(),
            plan.options()
        );
        return Ok(ExitCode::SUCCESS);
    }
    plan.rounds += 1;
    plan.threads = threads;
    plan.meadow = meadow;
    let script = cluster::write_round(&dir, &plan, &ready, waiting)?;
    plan.write(&dir)?;
    eprintln!(
        "round {}: {} run(s) to make: sbatch {}",
        plan.rounds,
        ready.len(),
        script.display()
    );
    if waiting > 0 {
        eprintln!(
            "then {waiting} run(s) wait for calibrations measured in this round: once its array \
             has ended, plan again (the same command) for the next round"
        );
    } else {
        eprintln!(
            "then: meadow validate --collect {} {} --out REPORTS",
            dir.display(),
            plan.options()
        );
    }
    println!("{}", script.display());
    Ok(ExitCode::SUCCESS)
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

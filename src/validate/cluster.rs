//! `meadow validate --plan DIR` / `--task` / `--collect DIR`: the runs of a validation handed to a
//! cluster (Slurm) instead of made here.
//!
//! * `--plan DIR` ([`super::driver::plan_case`]) assembles every run that can be assembled now
//!   into `DIR/<case>/<run>/case.toml`, exactly the text a local `meadow validate` runs, and
//!   writes them as one *round*: `DIR/round<N>.runs` (one `<case>/<run>` a line) and
//!   `DIR/round<N>.sbatch`, a job array with one task per line ([`write_round`]). A run that uses
//!   a calibration (`[[calibrations]]`) measured on a run not finished yet cannot be assembled:
//!   it waits, and `--plan DIR` again, once the round's array has ended, evaluates the
//!   calibrations on the finished runs and writes the next round. Runs finished in DIR are taken
//!   as `--reuse` takes them; the plan's options are kept in `DIR/plan.json` and must be the
//!   same each time.
//! * Each task runs `meadow validate --root ROOT --task DIR/<case>/<run> --threads N`
//!   ([`run_task`]): the same solver entry as a local validation ([`super::solver_runner`], with
//!   the case folder as base), so the run is bitwise the local one (runs do not depend on the
//!   thread count). A run the solver refuses or that fails leaves `failed.json` (the case text
//!   and the reason), which the next plan and the collection report as the local run would.
//! * `--collect DIR --out REPORTS` evaluates like `--reuse DIR` with a runner that makes nothing
//!   ([`collected`]): a run not finished in DIR is a failed check saying so.

use super::{solver_runner, RunContext, RunFailure};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The plan folder's record of what it was planned with (`DIR/plan.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PlanFile {
    /// `--tier`.
    pub tier: String,
    /// `--case` as given (empty: every case).
    pub cases: Vec<String>,
    /// The validation root (`--root`), absolute.
    pub root: PathBuf,
    /// Threads per task of the last round (`--cpus-per-task`).
    pub threads: usize,
    /// The meadow binary the last round's script runs.
    pub meadow: PathBuf,
    /// Rounds written so far.
    pub rounds: usize,
}

/// The plan file's name in the plan folder.
pub const PLAN_FILE: &str = "plan.json";

impl PlanFile {
    /// Read `dir/plan.json`; `Ok(None)` when there is none.
    pub fn read(dir: &Path) -> anyhow::Result<Option<PlanFile>> {
        let p = dir.join(PLAN_FILE);
        let Ok(text) = std::fs::read_to_string(&p) else {
            return Ok(None);
        };
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))
    }

    /// Write `dir/plan.json`.
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        std::fs::write(
            dir.join(PLAN_FILE),
            serde_json::to_string_pretty(self)? + "\n",
        )?;
        Ok(())
    }

    /// The options that select the runs, as a command line: `--root R --tier T [--case C…]`.
    pub fn options(&self) -> String {
        let mut s = format!("--root {} --tier {}", sh_quote(&self.root), self.tier);
        if !self.cases.is_empty() {
            s.push_str(" --case");
            for c in &self.cases {
                s.push(' ');
                s.push_str(c);
            }
        }
        s
    }

    /// An error unless `tier`, `cases` and `root` are the ones the folder was planned with.
    pub fn same_selection(
        &self,
        dir: &Path,
        tier: &str,
        cases: &[String],
        root: &Path,
    ) -> anyhow::Result<()> {
        if self.tier != tier || self.cases != cases || self.root != root {
            anyhow::bail!(
                "{} was planned with `{}`, not `{}`: give the same options, or plan into a new \
                 folder",
                dir.join(PLAN_FILE).display(),
                self.options(),
                PlanFile {
                    tier: tier.to_string(),
                    cases: cases.to_vec(),
                    root: root.to_path_buf(),
                    ..self.clone()
                }
                .options()
            );
        }
        Ok(())
    }
}

/// What a failed task leaves in its run folder.
const FAILED_FILE: &str = "failed.json";

#[derive(Serialize, Deserialize)]
struct Failed {
    /// The case text the task ran.
    case_toml: String,
    /// The runner's reason.
    error: String,
}

/// The reason the task of `dir` failed, if it failed on exactly the case `text`.
pub fn failed_run(dir: &Path, text: &str) -> Option<String> {
    let f: Failed =
        serde_json::from_str(&std::fs::read_to_string(dir.join(FAILED_FILE)).ok()?).ok()?;
    (f.case_toml == text).then_some(f.error)
}

/// Remove what an earlier attempt of a run left (`gauges.csv`, `summary.json`, `failed.json`),
/// so that a task that stops half-way is never taken for a finished run.
pub fn clear_outputs(dir: &Path) -> std::io::Result<()> {
    for f in ["gauges.csv", "summary.json", FAILED_FILE] {
        super::remove_if_present(&dir.join(f))?;
    }
    Ok(())
}

/// `--task DIR/<case>/<run>`: make the planned run with the solver exactly as a local
/// `meadow validate` makes it (its `case.toml`, the run's name, the case folder `root/<case>` as
/// the base of relative paths). `Ok(Err(_))`: the solver failed (`failed.json` written).
pub fn run_task(
    root: &Path,
    run_dir: &Path,
    threads: usize,
) -> anyhow::Result<Result<(), RunFailure>> {
    let name = |p: Option<&Path>| -> anyhow::Result<String> {
        p.and_then(|p| p.file_name())
            .map(|s| s.to_string_lossy().into_owned())
            .ok_or_else(|| {
                anyhow::anyhow!(
                    "option --task = {}: must be a run folder DIR/<case>/<run> of a plan",
                    run_dir.display()
                )
            })
    };
    let (case, run) = (name(run_dir.parent())?, name(Some(run_dir))?);
    let case_dir = root.join(&case);
    if !case_dir.join("checks.toml").is_file() {
        anyhow::bail!(
            "option --task = {}: no case `{case}` under --root {} (no {})",
            run_dir.display(),
            root.display(),
            case_dir.join("checks.toml").display()
        );
    }
    let p = run_dir.join("case.toml");
    let text = std::fs::read_to_string(&p)
        .map_err(|e| anyhow::anyhow!("option --task: cannot read {}: {e}", p.display()))?;
    // A task that was stopped (e.g. requeued by Slurm) continues from its checkpoint, if it
    // left one with its gauges; otherwise it starts afresh.
    let checkpoint = run_dir.join(super::CHECKPOINT_FILE);
    let resume = checkpoint.is_file() && run_dir.join("gauges.csv").is_file();
    if resume {
        for f in ["summary.json", FAILED_FILE] {
            super::remove_if_present(&run_dir.join(f))?;
        }
    } else {
        clear_outputs(run_dir)?;
        super::remove_if_present(&checkpoint)?;
    }
    let cx = RunContext {
        threads,
        label: format!("{case}/{run}"),
        bar: None,
        resume,
    };
    let r = solver_runner(&text, &run, &case_dir, run_dir, &cx);
    if let Err(f) = &r {
        let failed = Failed {
            case_toml: text,
            error: f.0.clone(),
        };
        std::fs::write(
            run_dir.join(FAILED_FILE),
            serde_json::to_string_pretty(&failed)?,
        )?;
    }
    Ok(r)
}

/// The runner of `--collect PLAN`: nothing is made; called for a run that is not finished in
/// the plan folder, it fails with the task's reason or says that the run was not made there.
pub fn collected(plan: &Path, base: &Path, run: &str, text: &str) -> Result<(), RunFailure> {
    let case = base.file_name().map(PathBuf::from).unwrap_or_default();
    let dir = plan.join(case).join(run);
    if let Some(why) = failed_run(&dir, text) {
        return Err(RunFailure(why));
    }
    Err(RunFailure(format!(
        "not made: {} holds no finished run of this case (its task did not end, or the case \
         changed since it was planned; `meadow validate --plan` on that folder plans what is left)",
        dir.display()
    )))
}

/// Quote a path for the shell (single quotes).
fn sh_quote(p: &Path) -> String {
    let s = p.to_string_lossy();
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,@".contains(c))
    {
        return s.into_owned();
    }
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// Write round `plan.rounds` of the plan folder `dir` (absolute): `round<N>.runs` with `runs`
/// (`<case>/<run>`, one a line, task i on line i + 1) and `round<N>.sbatch`, its job array;
/// `waiting` runs wait for a later round. Returns the script's path.
pub fn write_round(
    dir: &Path,
    plan: &PlanFile,
    runs: &[String],
    waiting: usize,
) -> anyhow::Result<PathBuf> {
    check_sbatch_path(dir)?;
    let n = plan.rounds;
    let list = dir.join(format!("round{n}.runs"));
    std::fs::write(&list, runs.join("\n") + "\n")?;
    std::fs::create_dir_all(dir.join("logs"))?;
    let then = after_round(dir, plan, waiting);
    let script = round_script(dir, plan, &list, runs, &then);
    let path = dir.join(format!("round{n}.sbatch"));
    std::fs::write(&path, script)?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))?;
    }
    Ok(path)
}

/// Refuse a plan folder whose path cannot go into `#SBATCH` lines (whitespace, quotes, `%`).
fn check_sbatch_path(dir: &Path) -> anyhow::Result<()> {
    let bad = |p: &Path| {
        p.to_string_lossy()
            .chars()
            .any(|c| c.is_whitespace() || c == '%' || c == '\'' || c == '"')
    };
    if bad(dir) {
        anyhow::bail!(
            "option --plan = {}: the folder's path goes into #SBATCH lines and must not hold \
             spaces, quotes or `%`",
            dir.display()
        );
    }
    Ok(())
}

/// What to do when round `plan.rounds` has ended (the script's "Then:" comment): plan again if
/// `waiting` runs wait for it, else collect the reports.
fn after_round(dir: &Path, plan: &PlanFile, waiting: usize) -> String {
    if waiting > 0 {
        format!(
            "{waiting} more run(s) use calibrations measured on these runs: when this\n\
             # array has ended, plan again (the same command) and submit the round it writes."
        )
    } else {
        format!(
            "when this array has ended, collect the reports:\n\
             #   meadow validate --collect {} {} --out REPORTS",
            dir.display(),
            plan.options()
        )
    }
}

/// The job-array script of round `plan.rounds`: one task per line of `list` (`runs`), each a
/// `meadow validate --task`; `then` is what to do after it.
fn round_script(dir: &Path, plan: &PlanFile, list: &Path, runs: &[String], then: &str) -> String {
    let n = plan.rounds;
    format!(
        r#"#!/bin/bash
# meadow validate, round {n} of the plan in {dir}: one array task per line of
# {list} ({count} run(s); task i makes line i + 1), each one solver run
#   meadow validate --root ROOT --task {dir}/<case>/<run> --threads N
# into that run folder (case.toml written by the plan; gauges.csv, summary.json; failed.json
# if the solver fails), bitwise what a local `meadow validate` makes.
# Then: {then}
# Planned with: meadow validate --plan {dir} {opts}
# Edit the time limit, partition or account for your cluster (and MEADOW if the nodes see the
# binary elsewhere); keep --array, the paths and the command.
#SBATCH --job-name=meadow-validate-{n}
#SBATCH --array=0-{last}
#SBATCH --cpus-per-task={threads}
#SBATCH --time=24:00:00
#SBATCH --chdir={dir}
#SBATCH --output={dir}/logs/round{n}_%a.out
##SBATCH --partition=NAME
##SBATCH --account=NAME
set -euo pipefail
MEADOW={meadow}
ROOT={root}
PLAN={plan_q}
RUN=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$PLAN/round{n}.runs")
if [ -z "$RUN" ]; then
    echo "task $SLURM_ARRAY_TASK_ID: no line $((SLURM_ARRAY_TASK_ID + 1)) in $PLAN/round{n}.runs" >&2
    exit 2
fi
echo "task $SLURM_ARRAY_TASK_ID: $RUN on $(hostname), ${{SLURM_CPUS_PER_TASK:-{threads}}} thread(s)"
exec "$MEADOW" validate --root "$ROOT" --task "$PLAN/$RUN" --threads "${{SLURM_CPUS_PER_TASK:-{threads}}}"
"#,
        dir = dir.display(),
        list = list.display(),
        count = runs.len(),
        last = runs.len().saturating_sub(1),
        threads = plan.threads,
        opts = plan.options(),
        meadow = sh_quote(&plan.meadow),
        root = sh_quote(&plan.root),
        plan_q = sh_quote(dir),
    )
}

/// The runs round `n` of the plan in `dir` listed (empty if it has no list).
pub fn round_runs(dir: &Path, n: usize) -> Vec<String> {
    std::fs::read_to_string(dir.join(format!("round{n}.runs")))
        .map(|t| t.lines().map(String::from).collect())
        .unwrap_or_default()
}

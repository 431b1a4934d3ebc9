//! Running one case folder: for each planned row and run, assemble the case TOML (base ← tier ←
//! run overrides, placeholders from the row, the calibrations and the lookups), take it from
//! `--reuse` or run it into `reports/<case>/<run>/` (the assembled `case.toml` is written there),
//! read it back as a [`RunResult`], evaluate the calibrations measured on it; then evaluate every
//! check instance of the plan and draw the figures.
//!
//! Runs are scheduled, not cases: a run starts as soon as every calibration its overrides use
//! (a `{name}` placeholder in the tier's or the run's `set`) has been measured, and takes one of
//! the invocation's solver [`Slots`] (`--jobs`), which are shared by all cases. Slots are handed
//! out lowest (case, run) first, so the order in which runs start does not depend on timing more
//! than it must; the results do not depend on it at all (every run is bitwise reproducible on any
//! thread count, and failures are reported in plan order).

use super::assemble::{self, Vars};
use super::config::{CalibrationDef, CaseConfig, RunDef};
use super::evaluate::{run_name, Ctx};
use super::plan::Plan;
use super::record::RunResult;
use super::{figures, reuse, CaseReport, CheckResult, Options, RunFailure, Tier};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::mpsc::Sender;
use std::sync::{Condvar, Mutex};
use std::thread::Scope;

/// Solver slots shared by the cases of one invocation: at most `n` runs at once, handed to the
/// lowest waiting key (case index, run index in its plan) first.
pub struct Slots {
    state: Mutex<SlotState>,
    freed: Condvar,
}

struct SlotState {
    free: usize,
    waiting: BTreeSet<(usize, usize)>,
}

/// One taken slot; dropping it frees the slot.
pub struct Slot<'a>(&'a Slots);

impl Slots {
    /// `n` slots (at least one).
    pub fn new(n: usize) -> Slots {
        Slots {
            state: Mutex::new(SlotState {
                free: n.max(1),
                waiting: BTreeSet::new(),
            }),
            freed: Condvar::new(),
        }
    }

    /// Wait for a slot; among waiting keys the lowest is served first.
    pub fn acquire(&self, key: (usize, usize)) -> Slot<'_> {
        let mut st = self.state.lock().expect("slot lock");
        st.waiting.insert(key);
        while !(st.free > 0 && st.waiting.first() == Some(&key)) {
            st = self.freed.wait(st).expect("slot lock");
        }
        st.waiting.remove(&key);
        st.free -= 1;
        drop(st);
        // The next-lowest key may now be first and a slot may still be free.
        self.freed.notify_all();
        Slot(self)
    }
}

impl Drop for Slot<'_> {
    fn drop(&mut self) {
        self.0.state.lock().expect("slot lock").free += 1;
        self.0.freed.notify_all();
    }
}

/// The state of one case's runs while they are made.
struct Execution<'a> {
    cfg: &'a CaseConfig,
    opts: &'a Options<'a>,
    plan: &'a Plan,
    out_root: PathBuf,
    bases: BTreeMap<String, toml::Value>,
    results: BTreeMap<String, RunResult>,
    /// Values of shared calibrations (measured on one row, used by all).
    shared: Vars,
    /// Why runs or calibrations failed, keyed by the job (plan order) they belong to.
    failures: Vec<(usize, String)>,
    run_seconds: BTreeMap<String, f64>,
}

/// One run of one row, in plan order.
struct Job<'a> {
    row_index: usize,
    row: Option<String>,
    run: &'a RunDef,
    /// The jobs that measure a calibration this run's overrides use.
    after: Vec<usize>,
}

/// What the case thread does with a job before any solver runs.
enum Prepared {
    /// Nothing to run: reused and read back, or failed (recorded).
    Settled,
    /// The solver must make it.
    Run {
        text: String,
        name: String,
        dir: PathBuf,
        /// Continue from the checkpoint in `dir` (`--resume`).
        resume: bool,
    },
}

/// A solver run that ended: its job, wall seconds and the runner's outcome.
type Finished = (usize, f64, Result<(), RunFailure>);

/// Run every planned run of `cfg` and evaluate its checks (one solver run at a time).
pub fn run_case(cfg: &CaseConfig, opts: &Options) -> anyhow::Result<CaseReport> {
    run_case_in(cfg, opts, &Slots::new(1), 0)
}

/// [`run_case`] with the solver slots of a whole invocation; `case_index` orders this case's
/// runs among the others' for the slots.
pub fn run_case_in(
    cfg: &CaseConfig,
    opts: &Options,
    slots: &Slots,
    case_index: usize,
) -> anyhow::Result<CaseReport> {
    let tier = opts.tier;
    if !cfg.has_checks(tier) {
        return Ok(not_run(cfg, tier));
    }
    let select = opts.rows.get(&cfg.name).map(|v| v.as_slice());
    let plan = Plan::new(cfg, tier, select).map_err(|e| anyhow::anyhow!("{}: {e}", cfg.name))?;
    let mut ex = Execution::new(cfg, opts, &plan)?;
    let mut schedule = Schedule::new(cfg, &plan);
    std::thread::scope(|s| -> anyhow::Result<()> {
        let (tx, rx) = std::sync::mpsc::channel::<Finished>();
        let launcher = Launcher {
            slots,
            case_index,
            case_name: &cfg.name,
            runs: schedule.jobs.len(),
            case_dir: &cfg.dir,
            opts,
            tx,
        };
        loop {
            if schedule.start_ready(&mut ex, &launcher, s)? {
                continue;
            }
            if schedule.pending.is_empty() {
                break;
            }
            let finished = rx.recv().expect("a running job reports");
            schedule.record(&mut ex, finished)?;
        }
        Ok(())
    })?;
    let rows_done = schedule.rows_done(&plan, &ex.shared);
    Ok(ex.finish(&rows_done))
}

/// The report of a case with no checks in `tier`: nothing is run.
fn not_run(cfg: &CaseConfig, tier: Tier) -> CaseReport {
    // Nothing this case measures is resolved in this tier (its README says why).
    CaseReport {
        name: cfg.name.clone(),
        tier,
        description: format!("{} (no {tier}-tier checks: not run)", cfg.description),
        status: "ok".into(),
        checks: Vec::new(),
        not_selected: Vec::new(),
        run_seconds: BTreeMap::new(),
    }
}

/// Where a job of [`run_case_in`] is.
#[derive(Clone, Copy, PartialEq)]
enum JobState {
    /// Not started: waiting for the calibrations its overrides use.
    Waiting,
    /// Its run is on a solver thread.
    Running,
    /// Settled: read back (its calibrations evaluated) or failed.
    Done,
}

/// One case's jobs while [`run_case_in`] makes them.
struct Schedule<'a> {
    jobs: Vec<Job<'a>>,
    /// Each row's variables, its calibrations added as they are measured.
    row_vars: Vec<Vars>,
    state: Vec<JobState>,
    /// The runs on solver threads, by job: case text, run folder, run name.
    pending: BTreeMap<usize, (String, PathBuf, String)>,
}

/// What a solver thread of one case needs: the slots and this case's key among the cases, its
/// name (for the progress lines), folder and options, and where to report the outcome.
struct Launcher<'a> {
    slots: &'a Slots,
    case_index: usize,
    case_name: &'a str,
    /// The number of this case's runs in its plan.
    runs: usize,
    case_dir: &'a Path,
    opts: &'a Options<'a>,
    tx: Sender<Finished>,
}

impl<'a> Schedule<'a> {
    /// Every job of `plan` waiting, with its row's variables before any calibration.
    fn new(cfg: &'a CaseConfig, plan: &Plan) -> Self {
        let jobs = jobs(cfg, plan);
        let row_vars = row_vars(cfg, plan);
        let state = vec![JobState::Waiting; jobs.len()];
        Schedule {
            jobs,
            row_vars,
            state,
            pending: BTreeMap::new(),
        }
    }

    /// Start, in plan order, every waiting job whose calibrations are measured; true if any
    /// started.
    fn start_ready<'l, 'scope, 'env>(
        &mut self,
        ex: &mut Execution,
        launcher: &Launcher<'l>,
        scope: &'scope Scope<'scope, 'env>,
    ) -> anyhow::Result<bool>
    where
        'l: 'scope,
    {
        // If none can start and none runs, the rest wait on something that will not come (a
        // calibration on a run that is not made, or on itself): start the first, whose assembly
        // then fails naming the missing variable.
        let mut progressed = false;
        for j in 0..self.jobs.len() {
            let ready = self.jobs[j]
                .after
                .iter()
                .all(|&k| self.state[k] == JobState::Done);
            let stuck = !progressed && self.pending.is_empty();
            let forced = stuck
                && j == self
                    .state
                    .iter()
                    .position(|x| *x == JobState::Waiting)
                    .unwrap_or(usize::MAX);
            if self.state[j] != JobState::Waiting || !(ready || forced) {
                continue;
            }
            progressed = true;
            self.start(j, ex, launcher, scope)?;
        }
        Ok(progressed)
    }

    /// Assemble job `j` with its row's and the shared variables: settle it here (reused or
    /// failed; its calibrations evaluated) or hand its run to a solver thread.
    fn start<'l, 'scope, 'env>(
        &mut self,
        j: usize,
        ex: &mut Execution,
        launcher: &Launcher<'l>,
        scope: &'scope Scope<'scope, 'env>,
    ) -> anyhow::Result<()>
    where
        'l: 'scope,
    {
        let job = &self.jobs[j];
        let mut vars = self.row_vars[job.row_index].clone();
        vars.extend(ex.shared.clone());
        match ex.prepare(j, job, &vars)? {
            Prepared::Settled => {
                ex.calibrate(j, job, &mut self.row_vars[job.row_index])?;
                self.state[j] = JobState::Done;
            }
            Prepared::Run {
                text,
                name,
                dir,
                resume,
            } => {
                self.state[j] = JobState::Running;
                launcher.spawn(scope, j, text.clone(), name.clone(), dir.clone(), resume);
                self.pending.insert(j, (text, dir, name));
            }
        }
        Ok(())
    }

    /// Record a run that ended: read it back and evaluate its calibrations, or record why it
    /// failed.
    fn record(&mut self, ex: &mut Execution, (j, secs, outcome): Finished) -> anyhow::Result<()> {
        let (text, dir, name) = self.pending.remove(&j).expect("the job was running");
        self.state[j] = JobState::Done;
        let job = &self.jobs[j];
        match outcome {
            Ok(()) => {
                ex.run_seconds.insert(name.clone(), secs);
                if ex.load(j, &name, &dir, &text) {
                    ex.calibrate(j, job, &mut self.row_vars[job.row_index])?;
                }
            }
            Err(f) => ex.failures.push((j, format!("{name}: {}", f.0))),
        }
        Ok(())
    }

    /// Each planned row with its variables once every job is settled: its own calibrations
    /// and the `shared` ones.
    fn rows_done(self, plan: &Plan, shared: &Vars) -> Vec<(Option<String>, Vars)> {
        plan.rows
            .iter()
            .zip(self.row_vars)
            .map(|(row, mut vars)| {
                vars.extend(shared.clone());
                (row.clone(), vars)
            })
            .collect()
    }
}

impl<'a> Launcher<'a> {
    /// Run job `j` (`text` as run `name` into `dir`, from its checkpoint with `resume`) on a
    /// thread of `scope` once it has a slot, print its progress lines and send its outcome.
    #[allow(clippy::too_many_arguments)]
    fn spawn<'scope, 'env>(
        &self,
        scope: &'scope Scope<'scope, 'env>,
        j: usize,
        text: String,
        name: String,
        dir: PathBuf,
        resume: bool,
    ) where
        'a: 'scope,
    {
        let (tx, opts, case_dir) = (self.tx.clone(), self.opts, self.case_dir);
        let (slots, key) = (self.slots, (self.case_index, j));
        let label = format!("{}/{name}", self.case_name);
        let of = format!("run {} of {}", j + 1, self.runs);
        scope.spawn(move || {
            let _slot = slots.acquire(key);
            if !opts.reads_back {
                let how = if resume {
                    "resumed from its checkpoint"
                } else {
                    "started"
                };
                opts.say(&format!(
                    "{label}: {how} ({of}, {} thread(s))",
                    opts.threads
                ));
            }
            let bar = opts.display.as_ref().filter(|_| !opts.reads_back).map(|m| {
                let b = m.add(indicatif::ProgressBar::new(1).with_style(crate::run::bar_style()));
                b.set_prefix(format!("{label:<32} "));
                b.set_message("setting up");
                b
            });
            let cx = super::RunContext {
                threads: opts.threads,
                label: label.clone(),
                bar: bar.clone(),
                resume,
            };
            let t0 = std::time::Instant::now();
            // A runner that panics (a defect, not bad input) fails its run like any other
            // error: unwinding out of this thread would leave `rx.recv()` in `run_case_in`
            // waiting for a report that never comes, and the invocation would hang.
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                (opts.runner)(&text, &name, case_dir, &dir, &cx)
            }))
            .unwrap_or_else(|p| Err(RunFailure(format!("the run panicked: {}", panic_text(&*p)))));
            let secs = t0.elapsed().as_secs_f64();
            if let (Some(m), Some(b)) = (&opts.display, &bar) {
                b.finish_and_clear();
                m.remove(b);
            }
            opts.say(&match (&r, opts.reads_back) {
                (Ok(()), true) => format!("{label}: read back"),
                (Err(_), true) => format!("{label}: could not be read back (see the report)"),
                _ => format!("{label}: finished in {}", crate::run::minutes_seconds(secs)),
            });
            let _ = tx.send((j, secs, r));
        });
    }
}

/// The message a panic was raised with (`panic!` with a literal or a formatted string).
fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// Each planned row's variables before any calibration: the lookups and the series row's columns.
fn row_vars(cfg: &CaseConfig, plan: &Plan) -> Vec<Vars> {
    plan.rows
        .iter()
        .map(|row| {
            let mut vars = cfg.lookups.clone();
            if let (Some(s), Some(k)) = (&cfg.series, row) {
                vars.extend(s.vars(k));
            }
            vars
        })
        .collect()
}

/// What `meadow validate --plan DIR` found for one case ([`plan_case`]); run names in plan order.
#[derive(Debug, Clone, Default)]
pub struct CasePlan {
    /// The case's name.
    pub case: String,
    /// Runs assembled now and not finished in DIR: their `case.toml` is written, to be made.
    pub ready: Vec<String>,
    /// Runs finished in DIR (exactly this case text, as `--reuse` takes them).
    pub finished: Vec<String>,
    /// Runs that cannot be assembled yet: each with the runs, not finished, that measure a
    /// calibration it uses.
    pub waiting: Vec<(String, Vec<String>)>,
    /// Why runs or calibrations failed (a run that failed on the cluster, a calibration that
    /// could not be measured, a run that does not assemble): `--collect` reports them as failed
    /// checks, as a local `meadow validate` does.
    pub failed: Vec<String>,
}

/// `--plan`: the runs of `cfg` that can be made now, in `opts.reports` (= `opts.reuse`, the plan
/// folder). A run whose calibrations are all measured on runs finished there is assembled
/// exactly as [`run_case_in`] assembles it (the calibrations evaluated on those runs) and is
/// either finished there already (taken, its calibrations evaluated, as `--reuse` does), failed
/// there (`failed.json` of the same case text, written by [`super::cluster::run_task`]), or
/// ready: its `case.toml` is written and any outputs of an earlier attempt are removed. A run
/// using a calibration measured on a run not finished waits for the next `--plan`.
pub fn plan_case(cfg: &CaseConfig, opts: &Options) -> anyhow::Result<CasePlan> {
    let mut out = CasePlan {
        case: cfg.name.clone(),
        ..Default::default()
    };
    if !cfg.has_checks(opts.tier) {
        return Ok(out);
    }
    let select = opts.rows.get(&cfg.name).map(|v| v.as_slice());
    let plan =
        Plan::new(cfg, opts.tier, select).map_err(|e| anyhow::anyhow!("{}: {e}", cfg.name))?;
    let mut ex = Execution::new(cfg, opts, &plan)?;
    let jobs = jobs(cfg, &plan);
    let mut row_vars = row_vars(cfg, &plan);
    #[derive(Clone, Copy, PartialEq)]
    enum State {
        Waiting,
        Ready,
        Settled,
    }
    let mut state = vec![State::Waiting; jobs.len()];
    loop {
        // As run_case_in: every job whose calibrations are settled, in plan order; if none is
        // and none is ready to be made, the first waiting one (its assembly fails naming the
        // missing variable).
        let settled =
            |state: &[State], j: usize| jobs[j].after.iter().all(|&k| state[k] == State::Settled);
        let next = (0..jobs.len())
            .find(|&j| state[j] == State::Waiting && settled(&state, j))
            .or_else(|| {
                (!state.contains(&State::Ready))
                    .then(|| state.iter().position(|s| *s == State::Waiting))
                    .flatten()
            });
        let Some(j) = next else { break };
        let job = &jobs[j];
        let rn = run_name(&job.run.name, job.row.as_deref());
        let mut vars = row_vars[job.row_index].clone();
        vars.extend(ex.shared.clone());
        match ex.prepare(j, job, &vars)? {
            Prepared::Settled => {
                if ex.results.contains_key(&rn) {
                    out.finished.push(rn);
                }
                ex.calibrate(j, job, &mut row_vars[job.row_index])?;
                state[j] = State::Settled;
            }
            Prepared::Run {
                text, name, dir, ..
            } => {
                if let Some(why) = super::cluster::failed_run(&dir, &text) {
                    ex.failures.push((j, format!("{name}: {why}")));
                    state[j] = State::Settled;
                } else {
                    super::cluster::clear_outputs(&dir)?;
                    out.ready.push(name);
                    state[j] = State::Ready;
                }
            }
        }
    }
    for (j, job) in jobs.iter().enumerate() {
        if state[j] == State::Waiting {
            let on = job
                .after
                .iter()
                .filter(|&&k| state[k] != State::Settled)
                .map(|&k| run_name(&jobs[k].run.name, jobs[k].row.as_deref()))
                .collect();
            out.waiting
                .push((run_name(&job.run.name, job.row.as_deref()), on));
        }
    }
    ex.failures.sort_by_key(|(j, _)| *j);
    out.failed = ex.failures.into_iter().map(|(_, f)| f).collect();
    Ok(out)
}

/// The jobs of the plan (rows in plan order, runs in the configuration's), each with the jobs
/// measuring the calibrations its overrides use: a per-row calibration on the same row's run, a
/// shared one on its row's run.
fn jobs<'a>(cfg: &'a CaseConfig, plan: &Plan) -> Vec<Job<'a>> {
    let mut out: Vec<Job> = Vec::new();
    for (row_index, row) in plan.rows.iter().enumerate() {
        for run in plan.runs_for(cfg, row.as_deref()) {
            out.push(Job {
                row_index,
                row: row.clone(),
                run,
                after: Vec::new(),
            });
        }
    }
    let tier_set = &cfg.tier(plan.tier).set;
    for j in 0..out.len() {
        let used: BTreeSet<String> = tier_set
            .values()
            .chain(out[j].run.set.values())
            .flat_map(assemble::expressions)
            .filter_map(|e| assemble::expr_vars(e).ok())
            .flatten()
            .collect();
        let mut after = Vec::new();
        for cal in cfg.calibrations.iter().filter(|c| used.contains(&c.name)) {
            for (k, other) in out.iter().enumerate() {
                let same_row = match &cal.row {
                    Some(r) => other.row.as_ref() == Some(r),
                    None => other.row_index == out[j].row_index,
                };
                if k != j && same_row && other.run.name == cal.run {
                    after.push(k);
                }
            }
        }
        out[j].after = after;
    }
    out
}

impl<'a> Execution<'a> {
    /// Nothing made yet for `plan` of `cfg`; its reports folder created.
    fn new(cfg: &'a CaseConfig, opts: &'a Options<'a>, plan: &'a Plan) -> anyhow::Result<Self> {
        let ex = Execution {
            cfg,
            opts,
            plan,
            out_root: opts.reports.join(&cfg.name),
            bases: BTreeMap::new(),
            results: BTreeMap::new(),
            shared: Vars::new(),
            failures: Vec::new(),
            run_seconds: BTreeMap::new(),
        };
        std::fs::create_dir_all(&ex.out_root)?;
        Ok(ex)
    }

    /// Assemble one job and take it from `--reuse` if it can be; `Settled` when nothing is left
    /// to run (reused and read back, or failed and recorded).
    fn prepare(&mut self, j: usize, job: &Job, vars: &Vars) -> anyhow::Result<Prepared> {
        let rn = run_name(&job.run.name, job.row.as_deref());
        let text = match self.assemble(job.run, vars) {
            Ok(t) => t,
            Err(e) => {
                self.failures.push((j, format!("{rn}: not run: {e}")));
                return Ok(Prepared::Settled);
            }
        };
        let run_dir = self.out_root.join(&rn);
        std::fs::create_dir_all(&run_dir)?;
        let earlier = self
            .opts
            .reuse
            .as_ref()
            .map(|d| d.join(&self.cfg.name).join(&rn))
            .filter(|d| reuse::reusable(d, &text, &self.cfg.dir));
        if let Some(from) = earlier {
            reuse::copy_run(&from, &run_dir)
                .map_err(|e| anyhow::anyhow!("--reuse {}: {e}", from.display()))?;
            self.opts.say(&format!(
                "{}/{rn}: reused the finished run in {}",
                self.cfg.name,
                from.display()
            ));
            self.load(j, &rn, &run_dir, &text);
            return Ok(Prepared::Settled);
        }
        // `--resume`: an interrupted run of exactly this text, started with the numerics,
        // vegetation and gauge kinds this build resolves from it (`made_with.json`; a
        // checkpoint without the record predates it and is taken on its text), continues from
        // its checkpoint; any other checkpoint is stale and goes.
        let checkpoint = run_dir.join(super::CHECKPOINT_FILE);
        let same_text = self.opts.resume
            && checkpoint.is_file()
            && run_dir.join("gauges.csv").is_file()
            && std::fs::read_to_string(run_dir.join("case.toml")).is_ok_and(|t| t == text);
        let resume = same_text && {
            let made = super::record::validated_case(&text, &self.cfg.dir, &rn)
                .map(|c| crate::run::checkpoint::MadeWith::of(&c).matches_record(&run_dir));
            match made {
                Ok(Some(false)) | Err(_) => {
                    eprintln!(
                        "{}/{rn}: its checkpoint was made with other numerics, vegetation or \
                         gauge kinds than this build resolves; run from the start",
                        self.cfg.name
                    );
                    false
                }
                Ok(_) => true,
            }
        };
        if !resume {
            super::remove_if_present(&checkpoint)?;
        }
        std::fs::write(run_dir.join("case.toml"), &text)?;
        Ok(Prepared::Run {
            text,
            name: rn,
            dir: run_dir,
            resume,
        })
    }

    /// Read back a finished run (its wall time from its `summary.json` when it has one); false
    /// (and a failure recorded) if it has no results.
    fn load(&mut self, j: usize, rn: &str, run_dir: &Path, text: &str) -> bool {
        match RunResult::load(run_dir, text, &self.cfg.dir) {
            Ok(r) => {
                // The solver's own wall time, also for a reused or replayed run.
                if let Ok(Some(s)) = &r.summary {
                    self.run_seconds.insert(rn.to_string(), s.wall_seconds);
                }
                self.results.insert(rn.to_string(), r);
                true
            }
            Err(m) => {
                self.failures.push((j, format!("{rn}: {m}")));
                false
            }
        }
    }

    /// The assembled case text of `run` with the row's variables.
    fn assemble(&mut self, run: &RunDef, vars: &Vars) -> anyhow::Result<String> {
        if !self.bases.contains_key(&run.base) {
            let p = self.cfg.dir.join(&run.base);
            let t =
                std::fs::read_to_string(&p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
            let v: toml::Value =
                toml::from_str(&t).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
            self.bases.insert(run.base.clone(), v);
        }
        let tier_set = &self.cfg.tier(self.plan.tier).set;
        let case = assemble::assemble(&self.bases[&run.base], &[tier_set, &run.set], vars)?;
        Ok(toml::to_string(&case)?)
    }

    /// Evaluate the calibrations measured on job `j`'s run and add their values to its row's
    /// `vars` (and, for a shared one, to the values every row gets).
    fn calibrate(&mut self, j: usize, job: &Job, vars: &mut Vars) -> anyhow::Result<()> {
        let cfg = self.cfg;
        let (run, row) = (job.run, job.row.as_deref());
        let rn = run_name(&run.name, row);
        if !self.results.contains_key(&rn) {
            // The run failed: its calibrations are not measured (the failure is recorded).
            return Ok(());
        }
        for cal in cfg.calibrations.iter().filter(|c| c.run == run.name) {
            if cal.row.is_some() && cal.row.as_deref() != row {
                continue;
            }
            let value = match self.calibration(cal, row, vars) {
                Ok(v) => v,
                Err(e) => {
                    let at = row.map(|r| format!(" [{r}]")).unwrap_or_default();
                    self.failures
                        .push((j, format!("calibration `{}`{at}: {e}", cal.name)));
                    continue;
                }
            };
            vars.insert(cal.name.clone(), value.value);
            if cal.row.is_some() {
                self.shared.insert(cal.name.clone(), value.value);
            }
            // One file per row for a per-row calibration of a series case (every row's
            // calibration stays on record), one file for a shared or plain one.
            let file = match (row, &cal.row) {
                (Some(k), None) => format!("calibration_{}_{k}.json", cal.name),
                _ => format!("calibration_{}.json", cal.name),
            };
            std::fs::write(
                self.out_root.join(file),
                serde_json::to_string_pretty(&serde_json::json!({
                    "name": cal.name, "run": run_name(&run.name, row), "initial": value.initial,
                    "measured": value.measured, "target": value.target, "value": value.value,
                }))?,
            )?;
        }
        Ok(())
    }

    fn calibration(
        &self,
        cal: &CalibrationDef,
        row: Option<&str>,
        vars: &Vars,
    ) -> Result<Calibrated, String> {
        let planned = self.plan.planned(self.cfg);
        let ctx = Ctx {
            runs: &self.results,
            planned: &planned,
            analysis: &self.cfg.tier(self.plan.tier).analysis,
        };
        let this_row = [(row.map(String::from), vars.clone())];
        let measured = ctx.quantity(&cal.quantity, row, &this_row)?;
        let target = ctx.reference(&cal.target, row, vars, &this_row)?;
        let initial = match assemble::resolve(&cal.initial, vars).map_err(|e| e.to_string())? {
            toml::Value::Float(f) => f,
            toml::Value::Integer(i) => i as f64,
            other => return Err(format!("initial {other} is not a number")),
        };
        Ok(Calibrated {
            initial,
            measured,
            target,
            value: initial * (target / measured).powf(cal.power),
        })
    }

    /// Evaluate the checks, draw the figures, and make the report.
    fn finish(self, rows: &[(Option<String>, Vars)]) -> CaseReport {
        let cfg = self.cfg;
        let planned = self.plan.planned(cfg);
        let analysis = &cfg.tier(self.plan.tier).analysis;
        let ctx = Ctx {
            runs: &self.results,
            planned: &planned,
            analysis,
        };
        let (instances, not_selected) = self.plan.instances(cfg);
        let mut checks: Vec<CheckResult> = instances
            .iter()
            .map(|i| super::check::evaluate(&ctx, cfg, self.plan.tier, i, rows))
            .collect();
        // Plan order, whatever order the runs ended in.
        let mut failures = self.failures.clone();
        failures.sort_by_key(|(j, _)| *j);
        checks.extend(failures.iter().map(|(_, f)| CheckResult::failed_run(f)));
        if let Err(e) =
            figures::case_figures(&ctx, cfg, self.plan.tier, &instances, rows, &self.out_root)
        {
            self.opts
                .say(&format!("validate {}: figures: {e}", cfg.name));
        }
        CaseReport {
            name: cfg.name.clone(),
            tier: self.plan.tier,
            description: cfg.description.clone(),
            status: if self.failures.is_empty() {
                "ok"
            } else {
                "failed"
            }
            .into(),
            checks,
            not_selected,
            run_seconds: self.run_seconds,
        }
    }
}

/// A calibration's numbers (written to `calibration_<name>.json`).
struct Calibrated {
    initial: f64,
    measured: f64,
    target: f64,
    value: f64,
}

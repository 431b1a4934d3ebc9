//! Running one case folder: for each planned row and run, assemble the case TOML (base ← tier ←
//! run overrides, placeholders from the row, the calibrations and the lookups), take it from
//! `--reuse` or run it into `reports/<case>/<run>/` (the assembled `case.toml` is written there),
//! read it back as a [`RunResult`], evaluate the calibrations measured on it; then evaluate every
//! check instance of the plan and draw the figures.

use super::assemble::{self, Vars};
use super::config::{CalibrationDef, CaseConfig, RunDef};
use super::evaluate::{run_name, Ctx};
use super::plan::Plan;
use super::record::RunResult;
use super::{figures, reuse, CaseReport, CheckResult, Options};
use std::collections::BTreeMap;
use std::path::PathBuf;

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
    /// Why runs or calibrations failed.
    failures: Vec<String>,
    run_seconds: BTreeMap<String, f64>,
}

/// Run every planned run of `cfg` and evaluate its checks.
pub fn run_case(cfg: &CaseConfig, opts: &Options) -> anyhow::Result<CaseReport> {
    let tier = opts.tier;
    if !cfg.has_checks(tier) {
        // Nothing this case measures is resolved in this tier (its README says why).
        return Ok(CaseReport {
            name: cfg.name.clone(),
            tier,
            description: format!("{} (no {tier}-tier checks: not run)", cfg.description),
            status: "ok".into(),
            checks: Vec::new(),
            not_selected: Vec::new(),
            run_seconds: BTreeMap::new(),
        });
    }
    let select = opts.rows.get(&cfg.name).map(|v| v.as_slice());
    let plan = Plan::new(cfg, tier, select).map_err(|e| anyhow::anyhow!("{}: {e}", cfg.name))?;
    let mut ex = Execution {
        cfg,
        opts,
        plan: &plan,
        out_root: opts.reports.join(&cfg.name),
        bases: BTreeMap::new(),
        results: BTreeMap::new(),
        shared: Vars::new(),
        failures: Vec::new(),
        run_seconds: BTreeMap::new(),
    };
    std::fs::create_dir_all(&ex.out_root)?;
    let mut rows_done = Vec::new();
    for row in &plan.rows {
        let mut vars = cfg.lookups.clone();
        if let (Some(s), Some(k)) = (&cfg.series, row) {
            vars.extend(s.vars(k));
        }
        vars.extend(ex.shared.clone());
        for run in plan.runs_for(cfg, row.as_deref()) {
            if ex.execute(run, row.as_deref(), &vars)? {
                ex.calibrate(run, row.as_deref(), &mut vars)?;
            }
        }
        rows_done.push((row.clone(), vars));
    }
    Ok(ex.finish(&rows_done))
}

impl Execution<'_> {
    /// Assemble, reuse or run, and read back one run; false (and a failure recorded) if it did
    /// not produce results.
    fn execute(&mut self, run: &RunDef, row: Option<&str>, vars: &Vars) -> anyhow::Result<bool> {
        let rn = run_name(&run.name, row);
        let text = match self.assemble(run, vars) {
            Ok(t) => t,
            Err(e) => {
                self.failures.push(format!("{rn}: not run: {e}"));
                return Ok(false);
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
            eprintln!(
                "{}/{rn}: reused the finished run in {}",
                self.cfg.name,
                from.display()
            );
        } else {
            std::fs::write(run_dir.join("case.toml"), &text)?;
            let t0 = std::time::Instant::now();
            let threads = self.opts.threads;
            if let Err(f) = (self.opts.runner)(&text, &rn, &self.cfg.dir, &run_dir, threads) {
                self.failures.push(format!("{rn}: {}", f.0));
                return Ok(false);
            }
            self.run_seconds
                .insert(rn.clone(), t0.elapsed().as_secs_f64());
        }
        match RunResult::load(&run_dir, &text, &self.cfg.dir) {
            Ok(r) => {
                self.results.insert(rn, r);
                Ok(true)
            }
            Err(m) => {
                self.failures.push(format!("{rn}: {m}"));
                Ok(false)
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

    /// Evaluate the calibrations measured on `run` (row `row`) and add their values to `vars`
    /// (and, for a shared one, to every later row's).
    fn calibrate(
        &mut self,
        run: &RunDef,
        row: Option<&str>,
        vars: &mut Vars,
    ) -> anyhow::Result<()> {
        let cfg = self.cfg;
        for cal in cfg.calibrations.iter().filter(|c| c.run == run.name) {
            if cal.row.is_some() && cal.row.as_deref() != row {
                continue;
            }
            let value = match self.calibration(cal, row, vars) {
                Ok(v) => v,
                Err(e) => {
                    let at = row.map(|r| format!(" [{r}]")).unwrap_or_default();
                    self.failures
                        .push(format!("calibration `{}`{at}: {e}", cal.name));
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
        checks.extend(self.failures.iter().map(|f| CheckResult::failed_run(f)));
        if let Err(e) = figures::case_figures(&ctx, cfg, &instances, rows, &self.out_root) {
            eprintln!("validate {}: figures: {e}", cfg.name);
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

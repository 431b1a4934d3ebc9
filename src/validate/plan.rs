//! What one invocation runs and evaluates for a case: the series rows (those of the tier, or the
//! `--case NAME:ROW,ROW` selection plus every row a shared calibration is measured on, calibration
//! rows first), the runs of each row, and the check instances. Decided from the configuration
//! alone, before anything runs: a check instance in the plan is evaluated — and fails if a run it
//! needs failed — or it is listed as not selected.

use super::config::{Binding, CaseConfig, RunDef};
use super::evaluate::run_name;
use super::spec::Tier;
use std::collections::BTreeSet;

/// One check evaluated on one row (`None`: no series, or an aggregate).
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// Index into [`CaseConfig::checks`].
    pub check: usize,
    /// The row.
    pub row: Option<String>,
    /// The label in the report (` [row]` added for a per-row check).
    pub label: String,
}

/// The plan of one case in one tier.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The tier.
    pub tier: Tier,
    /// Rows in the order they run (calibration rows first); `[None]` without a series.
    pub rows: Vec<Option<String>>,
}

impl Plan {
    /// The plan for `tier`; `select`: the rows of `--case NAME:ROW,ROW`.
    pub fn new(cfg: &CaseConfig, tier: Tier, select: Option<&[String]>) -> Result<Plan, String> {
        let Some(series) = &cfg.series else {
            if let Some(sel) = select {
                return Err(format!(
                    "rows {} selected, but the case has no [series] table (allowed: no row list)",
                    sel.join(",")
                ));
            }
            return Ok(Plan {
                tier,
                rows: vec![None],
            });
        };
        let cal_rows: Vec<&String> = cfg
            .calibrations
            .iter()
            .filter_map(|c| c.row.as_ref())
            .collect();
        let wanted: Vec<String> = match select {
            Some(sel) => {
                for k in sel {
                    if !series.keys.contains(k) {
                        return Err(format!(
                            "row `{k}` is not in {} (allowed: {})",
                            series.table.path,
                            series.keys.join(", ")
                        ));
                    }
                }
                let mut w = sel.to_vec();
                w.extend(cal_rows.iter().map(|k| k.to_string()));
                w
            }
            None => cfg.tier(tier).rows.clone().unwrap_or_default(),
        };
        let mut rows: Vec<Option<String>> = series
            .keys
            .iter()
            .filter(|k| wanted.contains(k))
            .map(|k| Some(k.clone()))
            .collect();
        rows.sort_by_key(|k| !k.as_ref().is_some_and(|k| cal_rows.contains(&k)));
        Ok(Plan { tier, rows })
    }

    /// The runs made for `row` in this tier, in the configuration's order.
    pub fn runs_for<'a>(&self, cfg: &'a CaseConfig, row: Option<&str>) -> Vec<&'a RunDef> {
        cfg.runs
            .iter()
            .filter(|r| r.exists(self.tier, row))
            .collect()
    }

    /// The expanded names of every run of the plan.
    pub fn planned(&self, cfg: &CaseConfig) -> BTreeSet<String> {
        self.rows
            .iter()
            .flat_map(|row| {
                self.runs_for(cfg, row.as_deref())
                    .into_iter()
                    .map(move |r| run_name(&r.name, row.as_deref()))
            })
            .collect()
    }

    /// The check instances of the tier, in the checks' order then the rows', and the labels of
    /// the row-bound checks whose row this plan does not run (a `--case` row selection).
    pub fn instances(&self, cfg: &CaseConfig) -> (Vec<Instance>, Vec<String>) {
        let (mut out, mut not_selected) = (Vec::new(), Vec::new());
        for (i, c) in cfg.checks.iter().enumerate() {
            if c.tolerance.get(self.tier).is_none() {
                continue;
            }
            let runs = c.runs();
            let has_runs =
                |row: Option<&str>| runs.iter().all(|r| cfg.run(r).exists(self.tier, row));
            let mut push = |row: Option<String>, label: String| {
                out.push(Instance {
                    check: i,
                    row,
                    label,
                })
            };
            match &c.binding {
                Binding::Once => push(None, c.label.clone()),
                Binding::Row(r) if self.rows.iter().any(|x| x.as_ref() == Some(r)) => {
                    push(Some(r.clone()), c.label.clone())
                }
                Binding::Row(_) => not_selected.push(c.label.clone()),
                Binding::EveryRow => {
                    for row in self.rows.iter().flatten() {
                        if has_runs(Some(row)) {
                            push(Some(row.clone()), format!("{} [{row}]", c.label));
                        }
                    }
                }
            }
        }
        (out, not_selected)
    }
}

//! A finished run as the harness reads it: the validated [`Case`] it was made from, its
//! `summary.json` as the solver's [`RunSummary`] and its gauge record. Read from a run folder
//! (`case.toml`, `gauges.csv`, `summary.json`) only, so `meadow report`, `--replay` and the tests
//! evaluate any finished run the same way.

use crate::case::{Case, CaseFile};
use crate::run::RunSummary;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A gauge record: `time` and one column per gauge column, as `gauges.csv` holds them.
#[derive(Debug, Clone, Default)]
pub struct GaugeRecord {
    /// Sample times \[s\].
    pub time: Vec<f64>,
    /// Columns by name.
    pub columns: BTreeMap<String, Vec<f64>>,
    /// Column names in file order.
    pub names: Vec<String>,
}

impl GaugeRecord {
    /// Read `gauges.csv` (first column time, a header row with the column names, `#` lines
    /// ignored; a cell that is not a number reads as NaN, e.g. a velocity probe left dry).
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let (header, rows) =
            super::tables::parse(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let (tname, names) = header
            .split_first()
            .ok_or_else(|| format!("{}: no header", path.display()))?;
        let mut rec = GaugeRecord {
            names: names.to_vec(),
            ..Default::default()
        };
        for r in &rows {
            let num = |k: &str| {
                r.get(k)
                    .and_then(|s| s.parse::<f64>().ok())
                    .unwrap_or(f64::NAN)
            };
            rec.time.push(num(tname));
            for n in names {
                rec.columns.entry(n.clone()).or_default().push(num(n));
            }
        }
        Ok(rec)
    }

    /// The sample times in `[t0, t1]` (those of [`GaugeRecord::window`]).
    pub fn times(&self, t0: f64, t1: f64) -> Vec<f64> {
        self.time
            .iter()
            .copied()
            .filter(|&t| t >= t0 && t <= t1)
            .collect()
    }

    /// The samples of column `gauge` inside `[t0, t1]` and the sampling rate (mean step over
    /// the window); at least 16 samples.
    pub fn window(&self, gauge: &str, t0: f64, t1: f64) -> Result<(Vec<f64>, f64), String> {
        let col = self.columns.get(gauge).ok_or_else(|| {
            format!(
                "no gauge `{gauge}` in gauges.csv (have {})",
                self.names.join(", ")
            )
        })?;
        let idx: Vec<usize> = (0..self.time.len())
            .filter(|&i| self.time[i] >= t0 && self.time[i] <= t1)
            .collect();
        if idx.len() < 16 {
            return Err(format!(
                "gauge `{gauge}`: only {} samples in [{t0}, {t1}] s",
                idx.len()
            ));
        }
        let dt = (self.time[idx[idx.len() - 1]] - self.time[idx[0]]) / (idx.len() - 1) as f64;
        Ok((idx.iter().map(|&i| col[i]).collect(), 1.0 / dt))
    }

    /// The last sample time (0 for an empty record).
    pub fn end(&self) -> f64 {
        self.time.last().copied().unwrap_or(0.0)
    }
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The case it ran, validated as the solver validates it.
    pub case: Case,
    /// Its output folder.
    pub dir: PathBuf,
    /// The gauge record.
    pub record: GaugeRecord,
    /// `summary.json`: absent (`Ok(None)`, e.g. a replayed run that kept only its gauges), or
    /// the reason it does not read as a [`RunSummary`].
    pub summary: Result<Option<RunSummary>, String>,
}

impl RunResult {
    /// Read the run in `dir`: `case_text` is its case (the assembled TOML; relative paths in it
    /// resolve against `base_dir`), `gauges.csv` and `summary.json` are read from `dir`.
    pub fn load(dir: &Path, case_text: &str, base_dir: &Path) -> Result<Self, String> {
        let case = validated_case(case_text, base_dir, &dir.display().to_string())?;
        let record = GaugeRecord::read(&dir.join("gauges.csv"))?;
        Ok(RunResult {
            case,
            dir: dir.to_path_buf(),
            record,
            summary: read_summary(&dir.join("summary.json")),
        })
    }

    /// Read a run folder holding its own `case.toml` (relative paths resolve against the folder).
    pub fn load_dir(dir: &Path) -> Result<Self, String> {
        let p = dir.join("case.toml");
        let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        Self::load(dir, &text, dir)
    }

    /// The Cd of vegetation patch `patch` as the run used it: `summary.json`'s (the value the
    /// solver evaluated, e.g. from a named relation), else the validated case's.
    pub fn cd_used(&self, patch: usize) -> Result<f64, String> {
        let summary = self
            .summary
            .as_ref()
            .map_err(|e| format!("the Cd the run used: {e}"))?;
        if let Some(s) = summary {
            return s.vegetation.get(patch).map(|p| p.cd).ok_or_else(|| {
                format!(
                    "summary.json reports {} vegetation patch(es), not patch {patch}",
                    s.vegetation.len()
                )
            });
        }
        self.patch(patch).map(|p| p.cd())
    }

    /// Vegetation patch `patch` of the case.
    pub fn patch(&self, patch: usize) -> Result<&crate::case::vegetation::Patch, String> {
        self.case.vegetation.get(patch).ok_or_else(|| {
            format!(
                "the case has {} vegetation patch(es), not patch {patch}",
                self.case.vegetation.len()
            )
        })
    }

    /// The x of gauge `name`.
    pub fn gauge_x(&self, name: &str) -> Result<f64, String> {
        self.case
            .gauges
            .iter()
            .find(|g| g.name == name)
            .map(|g| g.x)
            .ok_or_else(|| format!("the case has no gauge `{name}`"))
    }
}

/// Parse and validate a case's TOML text as the solver does (`name` when it gives none).
pub fn validated_case(text: &str, base_dir: &Path, name: &str) -> Result<Case, String> {
    let mut file = CaseFile::from_toml(text).map_err(|e| format!("case {name}: {e}"))?;
    file.base_dir = Some(base_dir.to_path_buf());
    file.validate(name).map_err(|e| format!("case {name}: {e}"))
}

fn read_summary(path: &Path) -> Result<Option<RunSummary>, String> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None);
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| format!("{}: {e}", path.display()))
}

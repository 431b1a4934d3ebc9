//! A case folder's `checks.toml`, validated ([`load`]): every run, gauge, gauge set, tier, table
//! and column it names is checked against the folder's base case and the `data/` tables, the
//! table-driven checks are expanded into one check per row, and gauge sets and table cells are
//! resolved. An error names the file, the check (number and label) or calibration, and the value
//! ([`SpecError`]); a configuration that loads cannot skip a check at run time.

use super::assemble::{self, Vars};
use super::quantity::{Gauges, Height, Quantity, Reference, Theory, Tol};
use super::spec::{
    self, AnalysisFile, AttenuationFile, BoundFile, CalibrationFile, CaseSpecFile, CheckFile,
    DecayFile, GaugeAt, GaugeList, GaugesFile, LowFreqFile, OneGaugeFile, PerTier, QuantityFile,
    ReferenceFile, RmsFile, TheoryFile, Tier, TolFile,
};
use super::tables::Table;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A `checks.toml` that does not validate: the file and what is wrong, naming the check or
/// calibration and the value.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{file}: {message}")]
pub struct SpecError {
    /// The `checks.toml` path.
    pub file: String,
    /// What is wrong, e.g. ``check 3 `Hm0 at g1`: unknown run `kelpp` (runs: no_kelp, kelp)``.
    pub message: String,
}

/// The validated analysis window and band.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Analysis {
    /// Start of the window \[s\] (default 0).
    pub t_start: Option<f64>,
    /// End of the window \[s\] (default: the record's end).
    pub t_end: Option<f64>,
    /// Lower band limit \[Hz\] (default: the wavemaker's f_min).
    pub f_lo: Option<f64>,
    /// Upper band limit \[Hz\] (default: the wavemaker's f_max).
    pub f_hi: Option<f64>,
    /// Welch segment \[s\] (default: max(window/8, 8 Tp)).
    pub segment: Option<f64>,
    /// Incident-height arrays, gauge → the gauges separated over.
    pub arrays: BTreeMap<String, Vec<String>>,
}

/// One tier's overrides, analysis and rows.
#[derive(Debug, Clone, Default)]
pub struct TierConfig {
    /// Overrides applied to every run.
    pub set: BTreeMap<String, toml::Value>,
    /// The case's analysis with the tier's overrides.
    pub analysis: Analysis,
    /// The series rows of the tier, in table order (`None` without a series).
    pub rows: Option<Vec<String>>,
}

/// The series table.
#[derive(Debug, Clone)]
pub struct Series {
    /// The table.
    pub table: Table,
    /// The key column.
    pub key: String,
    /// The rows' keys, in table order.
    pub keys: Vec<String>,
}

impl Series {
    /// The numeric cells of the row with key `key`.
    pub fn vars(&self, key: &str) -> Vars {
        let i = self
            .keys
            .iter()
            .position(|k| k == key)
            .expect("checked key");
        self.table.vars(i)
    }
}

/// A gauge of a run's case, as far as the harness needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeInfo {
    /// Name (column of gauges.csv).
    pub name: String,
    /// Position \[m\] (`None` if an override computes it).
    pub x: Option<f64>,
    /// A velocity probe (columns `name_u`, `name_w`) or a drag-power gauge, not an elevation
    /// gauge.
    pub velocity: bool,
}

/// One run: the base case plus overrides, and where it exists.
#[derive(Debug, Clone)]
pub struct RunDef {
    /// Name (unexpanded).
    pub name: String,
    /// Base case file, relative to the folder.
    pub base: String,
    /// Overrides.
    pub set: BTreeMap<String, toml::Value>,
    /// The series rows it is made for (`None`: every row, or no series).
    pub rows: Option<Vec<String>>,
    /// The tiers it is made in.
    pub tiers: Vec<Tier>,
    /// The gauges of its case.
    pub gauges: Vec<GaugeInfo>,
    /// The number of vegetation patches of its case.
    pub patches: usize,
}

impl RunDef {
    /// Whether the run is made in `tier` for series row `row`.
    pub fn exists(&self, tier: Tier, row: Option<&str>) -> bool {
        self.tiers.contains(&tier)
            && match (&self.rows, row) {
                (Some(rows), Some(r)) => rows.iter().any(|k| k == r),
                _ => true,
            }
    }
}

/// A calibration: `value = initial · (target/measured)^power`, measured on `run`.
#[derive(Debug, Clone)]
pub struct CalibrationDef {
    /// Variable name.
    pub name: String,
    /// The run (unexpanded) it is measured on.
    pub run: String,
    /// The one row of a shared calibration.
    pub row: Option<String>,
    /// What is measured.
    pub quantity: Quantity,
    /// What it should be.
    pub target: Reference,
    /// The run's parameter value (number or expression).
    pub initial: toml::Value,
    /// Exponent.
    pub power: f64,
}

/// Which series rows a check is evaluated on.
#[derive(Debug, Clone, PartialEq)]
pub enum Binding {
    /// Once (no series, or an aggregate over the rows).
    Once,
    /// Every row whose runs the check reads exist (label suffix ` [row]`).
    EveryRow,
    /// One row.
    Row(String),
}

/// A validated check.
#[derive(Debug, Clone)]
pub struct CheckDef {
    /// The label (unique in the case; a per-row instance adds ` [row]`).
    pub label: String,
    /// Where it is evaluated.
    pub binding: Binding,
    /// What is measured.
    pub quantity: Quantity,
    /// Against what.
    pub reference: Option<Reference>,
    /// Tolerance per tier.
    pub tolerance: PerTier<Tol>,
    /// Citation.
    pub source: String,
}

impl CheckDef {
    /// Every run the check reads (quantity and reference).
    pub fn runs(&self) -> Vec<String> {
        let mut v = self.quantity.runs();
        for r in self.reference.iter().flat_map(Reference::runs) {
            if !v.contains(&r) {
                v.push(r);
            }
        }
        v
    }
}

/// A validated case folder.
#[derive(Debug, Clone)]
pub struct CaseConfig {
    /// Folder name.
    pub name: String,
    /// The folder.
    pub dir: PathBuf,
    /// Description.
    pub description: String,
    /// Both tiers.
    pub tiers: BTreeMap<Tier, TierConfig>,
    /// The series, if any.
    pub series: Option<Series>,
    /// Runs, in order.
    pub runs: Vec<RunDef>,
    /// Calibrations, in order.
    pub calibrations: Vec<CalibrationDef>,
    /// Checks, table-driven ones expanded.
    pub checks: Vec<CheckDef>,
    /// `[lookup]` values.
    pub lookups: Vars,
}

impl CaseConfig {
    /// The run called `name`.
    pub fn run(&self, name: &str) -> &RunDef {
        self.runs
            .iter()
            .find(|r| r.name == name)
            .expect("checked run")
    }

    /// The tier's configuration.
    pub fn tier(&self, tier: Tier) -> &TierConfig {
        &self.tiers[&tier]
    }

    /// Whether any check has a tolerance in `tier`.
    pub fn has_checks(&self, tier: Tier) -> bool {
        self.checks.iter().any(|c| c.tolerance.get(tier).is_some())
    }
}

/// Read and validate `dir/checks.toml`; tables are read relative to `repo_root`.
pub fn load(dir: &Path, repo_root: &Path) -> Result<CaseConfig, SpecError> {
    let path = dir.join("checks.toml");
    let err = |message: String| SpecError {
        file: path.display().to_string(),
        message,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| err(e.to_string()))?;
    let file: CaseSpecFile = toml::from_str(&text).map_err(|e| err(e.to_string()))?;
    let mut l = Loader {
        dir,
        repo_root,
        tables: BTreeMap::new(),
    };
    l.case(file).map_err(err)
}

/// Table cache and paths while loading one folder.
struct Loader<'a> {
    dir: &'a Path,
    repo_root: &'a Path,
    tables: BTreeMap<String, Table>,
}

impl Loader<'_> {
    fn table(&mut self, path: &str) -> Result<Table, String> {
        if !self.tables.contains_key(path) {
            let t = Table::read(self.repo_root, path)?;
            self.tables.insert(path.to_string(), t);
        }
        Ok(self.tables[path].clone())
    }

    fn case(&mut self, f: CaseSpecFile) -> Result<CaseConfig, String> {
        let lookups = self.lookups(&f.lookup)?;
        let series = match &f.series {
            Some(s) => Some(self.series(s)?),
            None => None,
        };
        let tiers = tiers(&f, series.as_ref())?;
        let runs = self.runs(&f, series.as_ref(), &tiers)?;
        let scope = Scope {
            repo_root: self.repo_root,
            calibrations: f
                .calibrations
                .iter()
                .filter_map(|c| c.get("name").and_then(|n| n.as_str()).map(String::from))
                .collect(),
            runs: &runs,
            sets: &f.gauge_sets,
            series: series.as_ref(),
            lookups: &lookups,
            tiers: &tiers,
        };
        scope.check_sets()?;
        scope.check_variable_names()?;
        let calibrations = f
            .calibrations
            .iter()
            .enumerate()
            .map(|(i, v)| scope.calibration(i, v))
            .collect::<Result<Vec<_>, _>>()?;
        scope.check_placeholders(&calibrations)?;
        let mut checks = Vec::new();
        for (i, v) in f.checks.iter().enumerate() {
            checks.extend(self.checks(&scope, i, v)?);
        }
        unique_labels(&checks)?;
        Ok(CaseConfig {
            name: self
                .dir
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            dir: self.dir.to_path_buf(),
            description: f.description.clone(),
            tiers,
            series,
            runs,
            calibrations,
            checks,
            lookups,
        })
    }

    fn lookups(&mut self, l: &BTreeMap<String, spec::CellFile>) -> Result<Vars, String> {
        let mut out = Vars::new();
        for (name, cell) in l {
            let t = self.table(&cell.table)?;
            let v = t
                .find(&cell.key)
                .and_then(|i| t.number(i, &cell.column))
                .map_err(|e| format!("[lookup] {name}: {e}"))?;
            out.insert(name.clone(), v);
        }
        Ok(out)
    }

    fn series(&mut self, s: &spec::SeriesFile) -> Result<Series, String> {
        let table = self.table(&s.table).map_err(|e| format!("[series]: {e}"))?;
        table
            .require_column(&s.key)
            .map_err(|e| format!("[series] key: {e}"))?;
        let keys: Vec<String> = table.rows.iter().map(|r| r[&s.key].clone()).collect();
        for (i, k) in keys.iter().enumerate() {
            if keys[..i].contains(k) {
                return Err(format!("[series]: key `{k}` appears twice in {}", s.table));
            }
        }
        let series = Series {
            table,
            key: s.key.clone(),
            keys,
        };
        if let Some(rows) = &s.rows {
            series.check_keys("[series] rows", rows)?;
        }
        Ok(series)
    }

    fn runs(
        &self,
        f: &CaseSpecFile,
        series: Option<&Series>,
        tiers: &BTreeMap<Tier, TierConfig>,
    ) -> Result<Vec<RunDef>, String> {
        for (t, tc) in tiers {
            let top = |k: &String| k.split('.').next().unwrap_or("").to_string();
            if let Some(k) = tc
                .set
                .keys()
                .find(|k| ["gauges", "vegetation"].contains(&top(k).as_str()))
            {
                return Err(format!(
                    "[tier.{t}] set `{k}`: gauges and vegetation may not change with the tier \
                     (override them per run)"
                ));
            }
        }
        let mut runs: Vec<RunDef> = Vec::new();
        for r in &f.runs {
            let ctx = format!("run `{}`", r.name);
            if runs.iter().any(|x| x.name == r.name) {
                return Err(format!("{ctx}: a second run of that name"));
            }
            let rows = run_rows(r, series).map_err(|e| format!("{ctx}: {e}"))?;
            let base = r.base.clone().unwrap_or_else(|| f.base.clone());
            let base_value = self.base_case(&base).map_err(|e| format!("{ctx}: {e}"))?;
            let case = overridden(&base_value, &r.set, &["gauges", "vegetation"])
                .map_err(|e| format!("{ctx}: {e}"))?;
            let gauges = gauges_of(&case).map_err(|e| format!("{ctx}: {e}"))?;
            let patches = case
                .get("vegetation")
                .and_then(|v| v.as_array())
                .map_or(0, |a| a.len());
            runs.push(RunDef {
                name: r.name.clone(),
                base,
                set: r.set.clone(),
                rows,
                tiers: r.tiers.clone().unwrap_or_else(|| Tier::ALL.to_vec()),
                gauges,
                patches,
            });
        }
        if runs.is_empty() {
            return Err("no [[runs]]".into());
        }
        Ok(runs)
    }

    fn base_case(&self, base: &str) -> Result<toml::Value, String> {
        let p = self.dir.join(base);
        let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        toml::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))
    }

    /// The check(s) of `[[checks]]` entry `i`: one, or one per row of its `for_each` table.
    fn checks(
        &mut self,
        scope: &Scope,
        i: usize,
        raw: &toml::Value,
    ) -> Result<Vec<CheckDef>, String> {
        let label = raw
            .get("label")
            .and_then(|l| l.as_str())
            .map(|l| format!(" `{l}`"))
            .unwrap_or_default();
        let ctx = format!("check {}{label}", i + 1);
        let Some(each) = raw.get("for_each") else {
            let c = CheckFile::parse(raw.clone()).map_err(|e| format!("{ctx}: {e}"))?;
            return Ok(vec![scope
                .check(&c, None)
                .map_err(|e| format!("{ctx}: {e}"))?]);
        };
        let each: spec::ForEachFile = each
            .clone()
            .try_into()
            .map_err(|e: toml::de::Error| format!("{ctx}: for_each: {}", e.message()))?;
        let table = self
            .table(&each.table)
            .map_err(|e| format!("{ctx}: for_each: {e}"))?;
        let mut out = Vec::new();
        for row in 0..table.rows.len() {
            let text = substitute(raw, &table.rows[row]);
            let c = CheckFile::parse(text).map_err(|e| format!("{ctx}: {e}"))?;
            let rctx = format!("{ctx} (row {} of {})", row + 1, table.path);
            out.push(
                scope
                    .check(&c, Some((&table, row)))
                    .map_err(|e| format!("{rctx}: {e}"))?,
            );
        }
        Ok(out)
    }
}

impl Series {
    fn check_keys(&self, what: &str, keys: &[String]) -> Result<(), String> {
        for k in keys {
            if !self.keys.contains(k) {
                return Err(format!(
                    "{what}: `{k}` is not a key of {} (keys: {})",
                    self.table.path,
                    self.keys.join(", ")
                ));
            }
        }
        Ok(())
    }
}

fn run_rows(r: &spec::RunFile, series: Option<&Series>) -> Result<Option<Vec<String>>, String> {
    let Some(s) = series else {
        if r.rows.is_some() || !r.except_rows.is_empty() {
            return Err("rows / except_rows need a [series]".into());
        }
        return Ok(None);
    };
    s.check_keys("except_rows", &r.except_rows)?;
    match &r.rows {
        Some(_) if !r.except_rows.is_empty() => Err("give rows or except_rows, not both".into()),
        Some(rows) => {
            s.check_keys("rows", rows)?;
            Ok(Some(rows.clone()))
        }
        None if r.except_rows.is_empty() => Ok(None),
        None => Ok(Some(
            s.keys
                .iter()
                .filter(|k| !r.except_rows.contains(k))
                .cloned()
                .collect(),
        )),
    }
}

/// Both tiers' configurations: overrides, the merged analysis, the rows.
fn tiers(f: &CaseSpecFile, series: Option<&Series>) -> Result<BTreeMap<Tier, TierConfig>, String> {
    let base =
        analysis(&f.analysis, &f.gauge_sets, None).map_err(|e| format!("[analysis]: {e}"))?;
    let mut out = BTreeMap::new();
    for t in Tier::ALL {
        let tf = f.tier.get(t).cloned().unwrap_or_default();
        let analysis = match &tf.analysis {
            Some(a) => {
                analysis(a, &f.gauge_sets, Some(&base)).map_err(|e| format!("[tier.{t}]: {e}"))?
            }
            None => base.clone(),
        };
        let rows = match (series, &tf.rows) {
            (None, Some(_)) => return Err(format!("[tier.{t}] rows: the case has no [series]")),
            (None, None) => None,
            (Some(s), Some(r)) => {
                s.check_keys(&format!("[tier.{t}] rows"), r)?;
                Some(in_table_order(s, r))
            }
            (Some(s), None) => Some(match &f.series.as_ref().and_then(|x| x.rows.clone()) {
                Some(r) => in_table_order(s, r),
                None => s.keys.clone(),
            }),
        };
        out.insert(
            t,
            TierConfig {
                set: tf.set.clone(),
                analysis,
                rows,
            },
        );
    }
    Ok(out)
}

fn in_table_order(s: &Series, rows: &[String]) -> Vec<String> {
    s.keys
        .iter()
        .filter(|k| rows.contains(k))
        .cloned()
        .collect()
}

/// `a` over `base` (field by field; `arrays` replaced when given), checked.
fn analysis(
    a: &AnalysisFile,
    sets: &BTreeMap<String, Vec<String>>,
    base: Option<&Analysis>,
) -> Result<Analysis, String> {
    let b = base.cloned().unwrap_or_default();
    let mut arrays = BTreeMap::new();
    for (g, list) in &a.arrays {
        arrays.insert(g.clone(), expand_list(list, sets)?);
    }
    let out = Analysis {
        t_start: a.t_start.or(b.t_start),
        t_end: a.t_end.or(b.t_end),
        f_lo: a.f_lo.or(b.f_lo),
        f_hi: a.f_hi.or(b.f_hi),
        segment: a.segment.or(b.segment),
        arrays: if arrays.is_empty() { b.arrays } else { arrays },
    };
    let positive = |name: &str, v: Option<f64>, zero_ok: bool| match v {
        Some(x) if !(x.is_finite() && (x > 0.0 || (zero_ok && x == 0.0))) => Err(format!(
            "{name} = {x}: must be a finite number {}",
            if zero_ok { ">= 0" } else { "> 0" }
        )),
        _ => Ok(()),
    };
    positive("t_start", out.t_start, true)?;
    positive("t_end", out.t_end, false)?;
    positive("f_lo", out.f_lo, true)?;
    positive("f_hi", out.f_hi, false)?;
    positive("segment", out.segment, false)?;
    if let (Some(a), Some(b)) = (out.t_start, out.t_end) {
        if b <= a {
            return Err(format!("t_end = {b}: must be > t_start = {a}"));
        }
    }
    if let (Some(a), Some(b)) = (out.f_lo, out.f_hi) {
        if b <= a {
            return Err(format!("f_hi = {b}: must be > f_lo = {a}"));
        }
    }
    Ok(out)
}

fn expand_list(
    list: &GaugeList,
    sets: &BTreeMap<String, Vec<String>>,
) -> Result<Vec<String>, String> {
    match list {
        GaugeList::Names(v) => Ok(v.clone()),
        GaugeList::Set(s) => sets.get(s).cloned().ok_or_else(|| {
            format!(
                "unknown gauge set `{s}` (sets: {})",
                sets.keys().cloned().collect::<Vec<_>>().join(", ")
            )
        }),
    }
}

/// `base` with the overrides of `set` below the top-level keys `sections` (unresolved: enough to
/// count and name what they hold).
fn overridden(
    base: &toml::Value,
    set: &BTreeMap<String, toml::Value>,
    sections: &[&str],
) -> Result<toml::Value, String> {
    let mut v = base.clone();
    for (path, value) in set {
        let top = path.split('.').next().unwrap_or("");
        if sections.contains(&top) {
            assemble::set_path(&mut v, path, value.clone()).map_err(|e| e.to_string())?;
        }
    }
    Ok(v)
}

/// The gauges of a case's TOML.
fn gauges_of(case: &toml::Value) -> Result<Vec<GaugeInfo>, String> {
    let Some(list) = case.get("gauges").and_then(|g| g.as_array()) else {
        return Ok(Vec::new());
    };
    list.iter()
        .enumerate()
        .map(|(i, g)| {
            let name = g
                .get("name")
                .and_then(|n| n.as_str())
                .ok_or_else(|| format!("gauges[{i}] has no name"))?;
            let x = g
                .get("x")
                .and_then(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)));
            let velocity = matches!(
                g.get("kind").and_then(|k| k.as_str()),
                Some("velocity" | "drag_power")
            );
            Ok(GaugeInfo {
                name: name.to_string(),
                x,
                velocity,
            })
        })
        .collect()
}

fn gauge_positions(r: &RunDef) -> String {
    r.gauges
        .iter()
        .map(|g| match g.x {
            Some(x) => format!("{} at {x} m", g.name),
            None => g.name.clone(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// `{column}` in every string of `v` replaced by the row's text, `{column:.N}` by its number
/// rounded to N decimals (for labels: a digitised 3.25e-16 reads as 0.00); other braces are kept.
fn substitute(v: &toml::Value, row: &BTreeMap<String, String>) -> toml::Value {
    match v {
        toml::Value::String(s) => {
            let mut out = s.clone();
            for (c, text) in row {
                out = out.replace(&format!("{{{c}}}"), text);
                out = rounded(&out, c, text);
            }
            toml::Value::String(out)
        }
        toml::Value::Array(a) => toml::Value::Array(a.iter().map(|x| substitute(x, row)).collect()),
        toml::Value::Table(t) => toml::Value::Table(
            t.iter()
                .map(|(k, x)| {
                    let x = if k == "for_each" {
                        x.clone()
                    } else {
                        substitute(x, row)
                    };
                    (k.clone(), x)
                })
                .collect(),
        ),
        other => other.clone(),
    }
}

/// Every `{column:.N}` of `s` (N one or two digits) replaced by `text` as a number with N
/// decimals; left as it is when `text` is not a number.
fn rounded(s: &str, column: &str, text: &str) -> String {
    let open = format!("{{{column}:.");
    let Ok(x) = text.trim().parse::<f64>() else {
        return s.to_string();
    };
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find(&open) {
        let after = &rest[i + open.len()..];
        let digits = after.bytes().take_while(u8::is_ascii_digit).count();
        match (
            after[..digits].parse::<usize>(),
            after[digits..].starts_with('}'),
        ) {
            (Ok(n), true) if (1..=2).contains(&digits) => {
                // -0.00 would read as a sign the data do not have
                let v = format!("{x:.n$}");
                let v = if v.trim_start_matches(['-', '0', '.']).is_empty() {
                    v.trim_start_matches('-').to_string()
                } else {
                    v
                };
                out.push_str(&rest[..i]);
                out.push_str(&v);
                rest = &after[digits + 1..];
            }
            _ => {
                out.push_str(&rest[..i + open.len()]);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

fn unique_labels(checks: &[CheckDef]) -> Result<(), String> {
    for (i, c) in checks.iter().enumerate() {
        if checks[..i].iter().any(|d| d.label == c.label) {
            return Err(format!(
                "two checks have the label `{}` (labels name the checks in the reports and the \
                 baseline; give one a different `label`)",
                c.label
            ));
        }
    }
    Ok(())
}

/// What names in a check or calibration are checked against.
struct Scope<'a> {
    /// Where `data/` tables are read from.
    repo_root: &'a Path,
    /// The names of the calibrated variables.
    calibrations: Vec<String>,
    /// The runs, with their gauges.
    runs: &'a [RunDef],
    /// `[gauge_sets]`.
    sets: &'a BTreeMap<String, Vec<String>>,
    /// The series table, if any.
    series: Option<&'a Series>,
    /// `[lookup]` values.
    lookups: &'a Vars,
    /// Both tiers (their rows and analyses).
    tiers: &'a BTreeMap<Tier, TierConfig>,
}

impl Scope<'_> {
    fn run(&self, name: &str) -> Result<&RunDef, String> {
        self.runs.iter().find(|r| r.name == name).ok_or_else(|| {
            format!(
                "unknown run `{name}` (runs: {})",
                self.runs
                    .iter()
                    .map(|r| r.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
    }

    /// Lookups, calibrations and series columns share the variables' namespace: no name twice.
    fn check_variable_names(&self) -> Result<(), String> {
        let columns: &[String] = self.series.map_or(&[], |s| &s.table.columns);
        for (i, c) in self.calibrations.iter().enumerate() {
            if self.calibrations[..i].contains(c) {
                return Err(format!("[[calibrations]]: two are called `{c}`"));
            }
        }
        for name in self.lookups.keys() {
            if columns.contains(name) || self.calibrations.contains(name) {
                return Err(format!(
                    "[lookup] {name}: a series column or calibration has that name"
                ));
            }
        }
        Ok(())
    }

    /// A gauge set is not empty and its name is no gauge's (a string in a gauge-list field is a
    /// set name); its gauges are checked against the run where the set is used.
    fn check_sets(&self) -> Result<(), String> {
        for (name, list) in self.sets {
            if self
                .runs
                .iter()
                .any(|r| r.gauges.iter().any(|g| &g.name == name))
            {
                return Err(format!(
                    "[gauge_sets] {name}: a gauge has that name; give the set another one"
                ));
            }
            if list.is_empty() {
                return Err(format!("[gauge_sets] {name}: empty"));
            }
        }
        Ok(())
    }

    /// The gauge `at` names in `run`, checked to be an elevation gauge of it.
    fn gauge(&self, run: &str, at: &GaugeAt) -> Result<String, String> {
        let r = self.run(run)?;
        let name = match at {
            GaugeAt::Name(n) => n.clone(),
            GaugeAt::Offset { x, from } => {
                let x0 = self.gauge_x(r, from)?;
                r.gauges
                    .iter()
                    .find(|g| g.x.is_some_and(|gx| (gx - (x0 + x)).abs() <= 1e-6))
                    .map(|g| g.name.clone())
                    .ok_or_else(|| {
                        format!(
                            "no gauge of run `{run}` at x = {} m ({x} m from `{from}`; gauges: {})",
                            x0 + x,
                            gauge_positions(r)
                        )
                    })?
            }
        };
        let g = r.gauges.iter().find(|g| g.name == name).ok_or_else(|| {
            format!(
                "unknown gauge `{name}` in run `{run}` (gauges: {})",
                r.gauges
                    .iter()
                    .map(|g| g.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })?;
        if g.velocity {
            return Err(format!(
                "gauge `{name}` of run `{run}` is not an elevation gauge (a velocity probe or drag power); this needs one"
            ));
        }
        Ok(name)
    }

    fn gauge_x(&self, r: &RunDef, name: &str) -> Result<f64, String> {
        r.gauges
            .iter()
            .find(|g| g.name == name)
            .and_then(|g| g.x)
            .ok_or_else(|| format!("gauge `{name}` of run `{}` has no position", r.name))
    }

    fn gauges(&self, run: &str, list: &GaugeList) -> Result<Vec<String>, String> {
        let names = expand_list(list, self.sets)?;
        if names.is_empty() {
            return Err("an empty gauge list".into());
        }
        names
            .iter()
            .map(|n| self.gauge(run, &GaugeAt::Name(n.clone())))
            .collect()
    }

    /// `at` or `mean_over` (exactly one).
    fn at(
        &self,
        kind: &str,
        run: &str,
        at: &Option<GaugeAt>,
        mean_over: &Option<GaugeList>,
    ) -> Result<Gauges, String> {
        match (at, mean_over) {
            (Some(a), None) => Ok(Gauges::One(self.gauge(run, a)?)),
            (None, Some(m)) => Ok(Gauges::Mean(self.gauges(run, m)?)),
            _ => Err(format!(
                "quantity `{kind}` needs one of `at` (a gauge) or `mean_over` (gauges averaged)"
            )),
        }
    }

    /// A height at a gauge: for `incident`, every tier's analysis must give the gauge an array
    /// of gauges of the run.
    fn height_at(&self, run: &str, gauge: &str, h: Height) -> Result<(), String> {
        self.gauge(run, &GaugeAt::Name(gauge.into()))?;
        if h != Height::Incident {
            return Ok(());
        }
        for (t, tc) in self.tiers {
            let arr =
                tc.analysis.arrays.get(gauge).ok_or_else(|| {
                    format!(
                    "height = \"incident\" at gauge `{gauge}`: no array for it in the {t} tier's \
                     [analysis.arrays] (arrays: {})",
                    tc.analysis.arrays.keys().cloned().collect::<Vec<_>>().join(", ")
                )
                })?;
            for g in arr {
                self.gauge(run, &GaugeAt::Name(g.clone()))?;
            }
        }
        Ok(())
    }

    fn quantity(&self, q: &QuantityFile) -> Result<Quantity, String> {
        use QuantityFile as F;
        Ok(match q {
            F::Hm0(o) => self
                .one("hm0", o)
                .map(|(run, at)| Quantity::Hm0 { run, at })?,
            F::Hm0Realised(o) => self
                .one("hm0_realised", o)
                .map(|(run, at)| Quantity::Hm0Realised { run, at })?,
            F::Tp(o) => self
                .one("tp", o)
                .map(|(run, at)| Quantity::Tp { run, at })?,
            F::Hrms(o) => self
                .one("hrms", o)
                .map(|(run, at)| Quantity::Hrms { run, at })?,
            F::H13(o) => self
                .one("h13", o)
                .map(|(run, at)| Quantity::H13 { run, at })?,
            F::Harmonic1(o) => self
                .one("harmonic1", o)
                .map(|(run, at)| Quantity::Harmonic1 { run, at })?,
            F::Harmonic2(o) => self
                .one("harmonic2", o)
                .map(|(run, at)| Quantity::Harmonic2 { run, at })?,
            F::Kr(g) => self.kr(g)?,
            F::Harmonic2Spread(g) => Quantity::Harmonic2Spread {
                gauges: self.gauges(&g.run, &g.gauges)?,
                run: g.run.clone(),
            },
            F::DecayBeta(d) => self.decay_beta(d)?,
            F::Attenuation(a) => self.attenuation(a)?,
            F::LowFreqVariance(l) | F::FreeLongWaveVariance(l) => self.low_freq(q, l)?,
            F::IncidentFreeLongWaveVariance(i) => Quantity::IncidentFreeLongWaveVariance {
                gauges: self.gauges(&i.run, &i.gauges)?,
                run: i.run.clone(),
                f_cut: positive("f_cut", i.f_cut)?,
                f_lo: i.f_lo.map(|f| positive("f_lo", f)).transpose()?,
                bound: i.bound,
            },
            F::Ratio(r) => Quantity::Ratio {
                num: Box::new(self.quantity(&r.num)?),
                den: Box::new(self.quantity(&r.den)?),
            },
            F::RmsRelError(r) => self.rms_rel_error(r)?,
        })
    }

    /// The run and gauge(s) of a one-gauge quantity of kind `kind`.
    fn one(&self, kind: &str, o: &OneGaugeFile) -> Result<(String, Gauges), String> {
        Ok((o.run.clone(), self.at(kind, &o.run, &o.at, &o.mean_over)?))
    }

    fn kr(&self, g: &GaugesFile) -> Result<Quantity, String> {
        let names = self.gauges(&g.run, &g.gauges)?;
        let pair = <[String; 2]>::try_from(names.clone()).map_err(|_| {
            format!(
                "kr needs exactly two gauges, not {}: {}",
                names.len(),
                names.join(", ")
            )
        })?;
        Ok(Quantity::Kr {
            run: g.run.clone(),
            pair,
        })
    }

    fn decay_beta(&self, d: &DecayFile) -> Result<Quantity, String> {
        let g = self.gauges(&d.run, &d.gauges)?;
        for r in std::iter::once(&d.run).chain(&d.normalise) {
            for x in &g {
                self.height_at(r, x, d.height)?;
            }
        }
        Ok(Quantity::DecayBeta {
            run: d.run.clone(),
            gauges: g,
            normalise: d.normalise.clone(),
            height: d.height,
        })
    }

    fn attenuation(&self, a: &AttenuationFile) -> Result<Quantity, String> {
        for r in std::iter::once(&a.run).chain(&a.normalise) {
            self.height_at(r, &a.from, a.height)?;
            self.height_at(r, &a.to, a.height)?;
        }
        Ok(Quantity::Attenuation {
            run: a.run.clone(),
            from: a.from.clone(),
            to: a.to.clone(),
            normalise: a.normalise.clone(),
            height: a.height,
        })
    }

    /// `low_freq_variance` or `free_long_wave_variance` (`q`), from their common fields.
    fn low_freq(&self, q: &QuantityFile, l: &LowFreqFile) -> Result<Quantity, String> {
        let free = matches!(q, QuantityFile::FreeLongWaveVariance(_));
        let kind = if free {
            "free_long_wave_variance"
        } else {
            "low_freq_variance"
        };
        let at = self.at(kind, &l.run, &l.at, &l.mean_over)?;
        let (run, f_cut) = (l.run.clone(), positive("f_cut", l.f_cut)?);
        Ok(match (free, l.bound) {
            (true, bound) => Quantity::FreeLongWaveVariance {
                run,
                at,
                f_cut,
                bound: bound.unwrap_or_default(),
            },
            (false, None) => Quantity::LowFreqVariance { run, at, f_cut },
            (false, Some(_)) => {
                return Err("low_freq_variance: `bound` is for free_long_wave_variance".into())
            }
        })
    }

    fn rms_rel_error(&self, r: &RmsFile) -> Result<Quantity, String> {
        let s = self
            .series
            .ok_or("rms_rel_error aggregates over the rows of a [series]; the case has none")?;
        s.check_keys("rms_rel_error exclude", &r.exclude)?;
        let of = self.quantity(&r.of)?;
        if of.is_aggregate() {
            return Err("rms_rel_error of an aggregate".into());
        }
        Ok(Quantity::RmsRelError {
            of: Box::new(of),
            reference: Box::new(self.reference(&r.reference, None)?),
            exclude: r.exclude.clone(),
        })
    }
}

fn positive(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{name} = {v}: must be a finite number > 0 Hz"))
    }
}

/// The row a reference's `column` is read from when a check is loaded: its `for_each` row.
type TableRow<'a> = Option<(&'a Table, usize)>;

impl Scope<'_> {
    /// The variables an expression may use: numeric series columns, calibrations, lookups.
    fn known_vars(&self, calibrations: &[String]) -> Vec<String> {
        let mut v: Vec<String> = self.lookups.keys().cloned().collect();
        if let Some(s) = self.series {
            v.extend(
                s.table
                    .columns
                    .iter()
                    .filter(|c| (0..s.keys.len()).all(|i| s.table.number(i, c).is_ok()))
                    .cloned(),
            );
        }
        v.extend(calibrations.iter().cloned());
        v
    }

    fn expr(&self, expr: &str, calibrations: &[String]) -> Result<(), String> {
        let known = self.known_vars(calibrations);
        for name in assemble::expr_vars(expr).map_err(|e| e.to_string())? {
            if !known.contains(&name) {
                return Err(format!(
                    "expression `{expr}`: unknown variable `{name}` (known: {})",
                    known.join(", ")
                ));
            }
        }
        Ok(())
    }

    fn series_column(&self, column: &str) -> Result<(), String> {
        let s = self.series.ok_or_else(|| {
            format!("reference column `{column}`: the check has no for_each table and the case no [series]")
        })?;
        for i in 0..s.keys.len() {
            s.table.number(i, column)?;
        }
        Ok(())
    }

    /// A reference; `row`: the check's `for_each` row, whose cells `column` reads.
    fn reference(&self, r: &ReferenceFile, row: TableRow) -> Result<Reference, String> {
        let kinds = [
            r.value.is_some(),
            r.column.is_some() && r.table.is_none(),
            r.table.is_some(),
            r.expr.is_some(),
            r.theory.is_some(),
            r.measured.is_some(),
        ];
        if kinds.iter().filter(|k| **k).count() != 1 {
            return Err(
                "a reference needs exactly one of value, column, table (with key and \
                        column), expr, theory, measured"
                    .into(),
            );
        }
        if r.scale.is_some() && (r.column.is_none() || r.table.is_some()) {
            return Err("reference scale: only with column".into());
        }
        if let Some(v) = r.value {
            return Ok(Reference::Value(v));
        }
        if let Some(t) = &r.table {
            return self.cell(t, r);
        }
        if let Some(c) = &r.column {
            let scale = r.scale.unwrap_or(1.0);
            return match row {
                Some((t, i)) => Ok(Reference::Value(t.number(i, c)? * scale)),
                None => {
                    self.series_column(c)?;
                    Ok(Reference::Column {
                        column: c.clone(),
                        scale,
                    })
                }
            };
        }
        if let Some(e) = &r.expr {
            self.expr(e, &self.calibrations)?;
            return Ok(Reference::Expr(e.clone()));
        }
        if let Some(t) = &r.theory {
            return Ok(Reference::Theory(self.theory(t)?));
        }
        let q = r.measured.as_ref().expect("one kind");
        Ok(Reference::Measured(Box::new(self.quantity(q)?)))
    }

    fn cell(&self, table: &str, r: &ReferenceFile) -> Result<Reference, String> {
        let (Some(key), Some(column)) = (&r.key, &r.column) else {
            return Err(format!(
                "reference table `{table}`: needs key = {{ … }} and column"
            ));
        };
        let t = Table::read(self.repo_root, table)?;
        let i = t.find(key)?;
        Ok(Reference::Value(t.number(i, column)?))
    }

    fn theory(&self, t: &TheoryFile) -> Result<Theory, String> {
        use TheoryFile as F;
        let list =
            |run: &str, m: &Option<GaugeList>| m.as_ref().map(|m| self.gauges(run, m)).transpose();
        Ok(match t {
            F::TargetHeight { run } => Theory::TargetHeight {
                run: self.run(run)?.name.clone(),
            },
            F::TargetPeriod { run } => Theory::TargetPeriod {
                run: self.run(run)?.name.clone(),
            },
            F::Dalrymple {
                run,
                at,
                patch,
                height,
            } => {
                // Dalrymple's H is the regular wave's height; Hm0 = 4√m0 of a sinusoid is √2 H.
                theory_height(
                    "dalrymple",
                    *height,
                    &[Height::Hrms, Height::SpectralHrms, Height::Incident],
                    "Dalrymple's H is the wave's height",
                )?;
                let at = self.h0_at(run, at, *patch, *height)?;
                Theory::Dalrymple {
                    run: run.clone(),
                    at,
                    patch: *patch,
                    height: *height,
                }
            }
            F::DalrympleStream {
                run,
                at,
                gauges,
                patch,
                height,
            } => {
                theory_height(
                    "dalrymple_stream",
                    *height,
                    &[Height::Incident, Height::Hrms],
                    "a crest-to-trough height of the regular wave",
                )?;
                let at = self.h0_at(run, at, *patch, *height)?;
                Theory::DalrympleStream {
                    gauges: self.gauges(run, gauges)?,
                    run: run.clone(),
                    at,
                    patch: *patch,
                    height: *height,
                }
            }
            F::MendezLosada {
                run,
                at,
                patch,
                height,
            } => {
                // Mendez & Losada's H0 is an Hrms (their E = ρ g Hrms²/8).
                theory_height(
                    "mendez_losada",
                    *height,
                    &[Height::Hrms, Height::SpectralHrms],
                    "Mendez & Losada's H0 is an Hrms",
                )?;
                let at = self.h0_at(run, at, *patch, *height)?;
                Theory::MendezLosada {
                    run: run.clone(),
                    at,
                    patch: *patch,
                    height: *height,
                }
            }
            F::Stokes2 { run, mean_over } => Theory::Stokes2 {
                mean_over: list(run, mean_over)?,
                run: run.clone(),
            },
            F::Stream2 { run, mean_over } => Theory::Stream2 {
                mean_over: list(run, mean_over)?,
                run: run.clone(),
            },
            F::Stream1 { run } => Theory::Stream1 { run: run.clone() },
            F::BoundLongWave { run, at } => Theory::BoundLongWave {
                at: self.gauge(run, at)?,
                run: run.clone(),
            },
        })
    }

    /// The H0 gauge of a vegetation theory, and its patch index checked against the base case.
    fn h0_at(&self, run: &str, at: &GaugeAt, patch: usize, h: Height) -> Result<String, String> {
        let g = self.gauge(run, at)?;
        self.height_at(run, &g, h)?;
        let patches = self.run(run)?.patches;
        if patch >= patches {
            return Err(format!(
                "patch = {patch}: run `{run}` has {patches} vegetation patch(es)"
            ));
        }
        Ok(g)
    }

    fn tol(&self, t: &TolFile) -> Result<Tol, String> {
        let bound = |b: &Option<BoundFile>| -> Result<Option<f64>, String> {
            match b {
                None => Ok(None),
                Some(BoundFile::Value(v)) => Ok(Some(*v)),
                Some(BoundFile::Lookup(s)) => {
                    let name = s
                        .strip_prefix('{')
                        .and_then(|x| x.strip_suffix('}'))
                        .ok_or_else(|| {
                            format!("bound \"{s}\": must be a number or \"{{name}}\"")
                        })?;
                    self.lookups.get(name).copied().map(Some).ok_or_else(|| {
                        format!(
                            "bound \"{s}\": `{name}` is not a [lookup] entry (lookups: {})",
                            self.lookups.keys().cloned().collect::<Vec<_>>().join(", ")
                        )
                    })
                }
            }
        };
        let tol = Tol {
            rel: t.rel,
            abs: t.abs,
            min: bound(&t.min)?,
            max: bound(&t.max)?,
        };
        for (n, v) in [("rel", tol.rel), ("abs", tol.abs)] {
            if v.is_some_and(|v| !(v.is_finite() && v >= 0.0)) {
                return Err(format!(
                    "tolerance {n} = {}: must be a finite number >= 0",
                    v.unwrap_or(0.0)
                ));
            }
        }
        if tol.rel.is_some() && tol.abs.is_some() {
            return Err("tolerance: give rel or abs, not both".into());
        }
        if tol == Tol::default() {
            return Err("tolerance: needs rel, abs, min or max".into());
        }
        Ok(tol)
    }
}

impl Scope<'_> {
    /// One check (a `for_each` row's, if `row` is given).
    fn check(&self, c: &CheckFile, row: TableRow) -> Result<CheckDef, String> {
        let quantity = self.quantity(&c.quantity)?;
        let reference = c
            .reference
            .as_ref()
            .map(|r| self.reference(r, row))
            .transpose()
            .map_err(|e| format!("reference: {e}"))?;
        let label = c.label.clone().unwrap_or_else(|| quantity.label());
        if let Some(open) = label.find('{') {
            return Err(format!(
                "label `{label}`: `{}` is not a column of the for_each table",
                &label[open..=label[open..].find('}').map_or(open, |e| open + e)]
            ));
        }
        let binding = self.binding(c.row.as_deref(), &quantity)?;
        let mut tolerance = PerTier::default();
        for t in Tier::ALL {
            let Some(tf) = c.tolerance.get(t) else {
                continue;
            };
            let tol = self.tol(tf).map_err(|e| format!("tolerance.{t}: {e}"))?;
            if tol.needs_reference() && reference.is_none() {
                return Err(format!("tolerance.{t}: rel/abs need a reference"));
            }
            match t {
                Tier::Quick => tolerance.quick = Some(tol),
                Tier::Full => tolerance.full = Some(tol),
            }
        }
        let def = CheckDef {
            label,
            binding,
            quantity,
            reference,
            tolerance,
            source: c.source.clone(),
        };
        self.check_tiers(&def)?;
        Ok(def)
    }

    fn binding(&self, row: Option<&str>, q: &Quantity) -> Result<Binding, String> {
        match (self.series, row) {
            (None, Some(r)) => Err(format!("row = \"{r}\": the case has no [series]")),
            (None, None) => Ok(Binding::Once),
            (Some(_), None) if q.is_aggregate() => Ok(Binding::Once),
            (Some(_), Some(_)) if q.is_aggregate() => {
                Err("row: an aggregate (rms_rel_error) is over all rows".into())
            }
            (Some(_), None) => Ok(Binding::EveryRow),
            (Some(s), Some(r)) => {
                s.check_keys("row", &[r.to_string()])?;
                Ok(Binding::Row(r.to_string()))
            }
        }
    }

    /// In every tier the check has a tolerance for, the runs it reads exist (for its row, or for
    /// at least one row of the tier).
    fn check_tiers(&self, c: &CheckDef) -> Result<(), String> {
        let runs = c.runs();
        for t in Tier::ALL
            .into_iter()
            .filter(|t| c.tolerance.get(*t).is_some())
        {
            let rows: Vec<Option<String>> = match (&c.binding, &self.tiers[&t].rows) {
                (Binding::Row(r), Some(tier_rows)) => {
                    if !tier_rows.contains(r) {
                        return Err(format!(
                            "tolerance.{t}: row `{r}` is not among the {t} tier's rows ({})",
                            tier_rows.join(", ")
                        ));
                    }
                    vec![Some(r.clone())]
                }
                (_, Some(tier_rows)) => tier_rows.iter().cloned().map(Some).collect(),
                (_, None) => vec![None],
            };
            let exists = |row: &Option<String>| {
                runs.iter()
                    .all(|r| self.run(r).is_ok_and(|d| d.exists(t, row.as_deref())))
            };
            // A row-bound check needs its row; a per-row check or an aggregate some row.
            let ok = match c.binding {
                Binding::Row(_) => rows.iter().all(exists),
                _ => rows.iter().any(exists),
            };
            if !ok {
                return Err(format!(
                    "tolerance.{t}: run(s) {} are not made in the {t} tier{} (see their tiers / rows)",
                    runs.join(", "),
                    match &c.binding {
                        Binding::Row(r) => format!(" for row `{r}`"),
                        _ => String::new(),
                    }
                ));
            }
        }
        Ok(())
    }

    /// Calibration `i` of `[[calibrations]]`.
    fn calibration(&self, i: usize, raw: &toml::Value) -> Result<CalibrationDef, String> {
        let ctx = format!(
            "calibration {}{}",
            i + 1,
            raw.get("name")
                .and_then(|n| n.as_str())
                .map(|n| format!(" `{n}`"))
                .unwrap_or_default()
        );
        let c = CalibrationFile::parse(raw.clone()).map_err(|e| format!("{ctx}: {e}"))?;
        self.calibration_def(&c).map_err(|e| format!("{ctx}: {e}"))
    }

    fn calibration_def(&self, c: &CalibrationFile) -> Result<CalibrationDef, String> {
        let run_index = self
            .runs
            .iter()
            .position(|r| r.name == c.run)
            .ok_or_else(|| self.run(&c.run).err().unwrap_or_default())?;
        if let Some(s) = self.series {
            if s.table.columns.contains(&c.name) {
                return Err(format!("name `{}` is a column of the series table", c.name));
            }
        }
        match (self.series, &c.row) {
            (None, Some(r)) => return Err(format!("row = \"{r}\": the case has no [series]")),
            (Some(s), Some(r)) => s.check_keys("row", std::slice::from_ref(r))?,
            _ => {}
        }
        let quantity = self.quantity(&c.quantity)?;
        for r in quantity.runs() {
            if self.runs[..=run_index].iter().all(|d| d.name != r) {
                return Err(format!(
                    "quantity reads run `{r}`, which is not made before run `{}`",
                    c.run
                ));
            }
        }
        let target = self
            .reference(&c.target, None)
            .map_err(|e| format!("target: {e}"))?;
        match &c.initial {
            toml::Value::Float(_) | toml::Value::Integer(_) => {}
            toml::Value::String(s) => self.expr(s, &[])?,
            other => {
                return Err(format!(
                    "initial = {other}: must be a number or \"{{expr}}\""
                ))
            }
        }
        Ok(CalibrationDef {
            name: c.name.clone(),
            run: c.run.clone(),
            row: c.row.clone(),
            quantity,
            target,
            initial: c.initial.clone(),
            power: c.power,
        })
    }

    /// Every `"{…}"` override of the runs and tiers names known variables, and a calibrated
    /// variable only in runs after the one it is measured on.
    fn check_placeholders(&self, cals: &[CalibrationDef]) -> Result<(), String> {
        let names: Vec<String> = cals.iter().map(|c| c.name.clone()).collect();
        for (t, tc) in self.tiers {
            for (path, v) in &tc.set {
                for e in assemble::expressions(v) {
                    self.expr(e, &[])
                        .map_err(|m| format!("[tier.{t}] set `{path}`: {m}"))?;
                }
            }
        }
        for (j, run) in self.runs.iter().enumerate() {
            for (path, v) in &run.set {
                for e in assemble::expressions(v) {
                    let ctx = format!("run `{}`: set `{path}`", run.name);
                    self.expr(e, &names).map_err(|m| format!("{ctx}: {m}"))?;
                    for var in assemble::expr_vars(e).map_err(|m| m.to_string())? {
                        let Some(c) = cals.iter().find(|c| c.name == var) else {
                            continue;
                        };
                        let i = self.runs.iter().position(|r| r.name == c.run).unwrap_or(0);
                        if i >= j {
                            return Err(format!(
                                "{ctx}: `{var}` is calibrated on run `{}`, which is not made before it",
                                c.run
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// A closed-form theory's H0 must be one of the heights it is defined for: the error names the
/// theory, the allowed `height` values, why, and the value given.
fn theory_height(theory: &str, h: Height, allowed: &[Height], why: &str) -> Result<(), String> {
    if allowed.contains(&h) {
        return Ok(());
    }
    let names: Vec<String> = allowed.iter().map(|a| format!("`{}`", a.name())).collect();
    Err(format!(
        "{theory}: `height` must be one of {} ({why}), not `{}`",
        names.join(", "),
        h.name()
    ))
}

#[cfg(test)]
mod tests {
    use super::rounded;

    #[test]
    fn a_rounded_column_reads_as_a_number_with_its_decimals() {
        let s = "H/H0 at x = {x_m:.2} m, raw {x_m}";
        assert_eq!(
            rounded(s, "x_m", "3.25014394173217e-16"),
            "H/H0 at x = 0.00 m, raw {x_m}"
        );
        assert_eq!(rounded(s, "x_m", "-1e-9"), "H/H0 at x = 0.00 m, raw {x_m}");
        assert_eq!(
            rounded("{x_m:.1}/{x_m:.3}", "x_m", "3.9016688"),
            "3.9/3.902"
        );
        // not a number, another column, or no digits: left alone
        assert_eq!(rounded(s, "x_m", "g5"), s);
        assert_eq!(rounded(s, "case", "14"), s);
        assert_eq!(rounded("{x_m:.}", "x_m", "1.5"), "{x_m:.}");
    }
}

//! `checks.toml` as written: the serde types of the file (unknown keys are errors). Nothing here
//! knows the case's runs, gauges or tables; [`super::config`] checks every name against them and
//! builds the validated [`super::config::CaseConfig`].
//!
//! `[[checks]]` and `[[calibrations]]` are read one at a time ([`CheckFile::parse`]), so that an
//! error names the check; `validation/README.md` documents every key.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeMap;

/// The two tiers: `quick` (coarse and short: what `cargo test` runs) and `full` (the reported
/// results).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Tier {
    /// Coarse and short.
    Quick,
    /// The reported resolution and record length.
    Full,
}

impl Tier {
    /// Both tiers, quick first.
    pub const ALL: [Tier; 2] = [Tier::Quick, Tier::Full];

    /// `quick` or `full`.
    pub fn name(self) -> &'static str {
        match self {
            Tier::Quick => "quick",
            Tier::Full => "full",
        }
    }
}

impl std::fmt::Display for Tier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Tier {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "quick" => Ok(Tier::Quick),
            "full" => Ok(Tier::Full),
            _ => Err(format!("`{s}` is not a tier (allowed: quick, full)")),
        }
    }
}

/// One value per tier (`{ quick = …, full = … }`); a tier may be absent.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerTier<T> {
    /// The quick tier's.
    #[serde(default = "none")]
    pub quick: Option<T>,
    /// The full tier's.
    #[serde(default = "none")]
    pub full: Option<T>,
}

fn none<T>() -> Option<T> {
    None
}

impl<T> Default for PerTier<T> {
    fn default() -> Self {
        Self {
            quick: None,
            full: None,
        }
    }
}

impl<T> PerTier<T> {
    /// The value of `tier`, if given.
    pub fn get(&self, tier: Tier) -> Option<&T> {
        match tier {
            Tier::Quick => self.quick.as_ref(),
            Tier::Full => self.full.as_ref(),
        }
    }
}

/// The whole `checks.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpecFile {
    /// One-line description (goes into SUMMARY.md).
    #[serde(default)]
    pub description: String,
    /// The base case file, relative to the folder (default `case.toml`).
    #[serde(default = "default_base")]
    pub base: String,
    /// The analysis window and band shared by every quantity of the case.
    #[serde(default)]
    pub analysis: AnalysisFile,
    /// Named gauge lists (`along = ["x2", "x3"]`), usable wherever a list of gauges is asked for.
    #[serde(default)]
    pub gauge_sets: BTreeMap<String, Vec<String>>,
    /// Named numbers read from a cell of a `data/` table, usable as `"{name}"` in tolerance bounds
    /// and expressions.
    #[serde(default)]
    pub lookup: BTreeMap<String, CellFile>,
    /// Runs made from the base case (each a set of overrides).
    pub runs: Vec<RunFile>,
    /// A table whose rows each instantiate every run (e.g. Anderson & Smith's 14 cases).
    #[serde(default)]
    pub series: Option<SeriesFile>,
    /// Values measured on one run and used by later runs; read one by one
    /// ([`CalibrationFile`]).
    #[serde(default)]
    pub calibrations: Vec<toml::Value>,
    /// Tier overrides: `[tier.quick]`, `[tier.full]`.
    #[serde(default)]
    pub tier: PerTier<TierFile>,
    /// The checks; read one by one ([`CheckFile`]).
    pub checks: Vec<toml::Value>,
}

fn default_base() -> String {
    "case.toml".into()
}

/// `[analysis]`: the window and band of every quantity.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisFile {
    /// Discard the record before this time \[s\] (ramp + travel to the last gauge).
    #[serde(default)]
    pub t_start: Option<f64>,
    /// Discard the record after this time \[s\].
    #[serde(default)]
    pub t_end: Option<f64>,
    /// Lower band limit for spectral quantities \[Hz\] (default: the wavemaker's f_min).
    #[serde(default)]
    pub f_lo: Option<f64>,
    /// Upper band limit \[Hz\] (default: the wavemaker's f_max).
    #[serde(default)]
    pub f_hi: Option<f64>,
    /// Welch segment length \[s\] (default: max(window/8, 8 peak periods)).
    #[serde(default)]
    pub segment: Option<f64>,
    /// Gauge arrays for `height = "incident"`: the gauge a height is asked at → the gauges
    /// (itself included) whose records are separated into incident and reflected waves.
    #[serde(default)]
    pub arrays: BTreeMap<String, GaugeList>,
}

/// One `[[runs]]` entry: the base case plus overrides.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    /// Run name (folder under `reports/<case>/`; with a series, `<name>_<key>`).
    pub name: String,
    /// Another base file for this run (default: the case's `base`).
    #[serde(default)]
    pub base: Option<String>,
    /// Dotted-path overrides, e.g. `"wavemaker.order" = 1`, `"vegetation" = []`,
    /// `"vegetation.0.cd" = "{cd_star}"` (a `"{…}"` string is a product of variables and numbers).
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    /// Only for these series keys (default: every row).
    #[serde(default)]
    pub rows: Option<Vec<String>>,
    /// For every series key but these.
    #[serde(default)]
    pub except_rows: Vec<String>,
    /// Only in these tiers (default: both).
    #[serde(default)]
    pub tiers: Option<Vec<Tier>>,
}

/// `[series]`: a table driving the runs.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesFile {
    /// CSV file relative to the repository root (`#` lines are comments).
    pub table: String,
    /// Column naming the row (its value becomes the run-name suffix).
    pub key: String,
    /// Rows to use (default: all).
    #[serde(default)]
    pub rows: Option<Vec<String>>,
}

/// `[tier.<name>]`: overrides applied to every run, and the rows of a series to run.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TierFile {
    /// Dotted-path overrides for every run (e.g. `"particles.dp" = 0.05`).
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    /// Analysis window overrides.
    #[serde(default)]
    pub analysis: Option<AnalysisFile>,
    /// Series rows to run in this tier (default: the series' rows).
    #[serde(default)]
    pub rows: Option<Vec<String>>,
}

/// A cell of a `data/` table: `{ table = "data/x.csv", key = { gauge = 1 }, column = "Hm0" }`,
/// the one row whose `key` columns hold those values.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellFile {
    /// CSV file relative to the repository root.
    pub table: String,
    /// Column → value that select exactly one row.
    pub key: BTreeMap<String, toml::Value>,
    /// The column read.
    pub column: String,
}

/// `for_each = { table = "data/x.csv" }`: the check is repeated for every row of the table;
/// `{column}` in its strings takes the row's text, `reference = { column = … }` its number.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForEachFile {
    /// CSV file relative to the repository root.
    pub table: String,
}

/// A list of gauges: the names, or the name of a `[gauge_sets]` entry.
#[derive(Debug, Clone, PartialEq)]
pub enum GaugeList {
    /// Gauge names.
    Names(Vec<String>),
    /// A `[gauge_sets]` name.
    Set(String),
}

impl<'de> Deserialize<'de> for GaugeList {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match toml::Value::deserialize(d)? {
            toml::Value::String(s) => Ok(GaugeList::Set(s)),
            toml::Value::Array(a) => a
                .into_iter()
                .map(|v| match v {
                    toml::Value::String(s) => Ok(s),
                    other => Err(D::Error::custom(format!(
                        "gauge list entry {other} is not a gauge name (a string)"
                    ))),
                })
                .collect::<Result<_, _>>()
                .map(GaugeList::Names),
            other => Err(D::Error::custom(format!(
                "{other} is not a gauge list (a list of names, or the name of a [gauge_sets] entry)"
            ))),
        }
    }
}

/// One gauge: its name, or `{ x = 0.5, from = "e0" }`, the gauge `x` metres beyond gauge `from`
/// (how a table that gives positions, not names, picks meadow's gauge).
#[derive(Debug, Clone, PartialEq)]
pub enum GaugeAt {
    /// A gauge name.
    Name(String),
    /// The gauge at `x` \[m\] from gauge `from`.
    Offset {
        /// Distance \[m\] (a number, or a number's text from a `for_each` row).
        x: f64,
        /// The gauge it is measured from.
        from: String,
    },
}

impl<'de> Deserialize<'de> for GaugeAt {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = toml::Value::deserialize(d)?;
        let toml::Value::Table(mut t) = v else {
            return match v {
                toml::Value::String(s) => Ok(GaugeAt::Name(s)),
                other => Err(D::Error::custom(format!(
                    "{other} is not a gauge (a name, or {{ x = <m>, from = \"<gauge>\" }})"
                ))),
            };
        };
        let x = match t.remove("x") {
            Some(toml::Value::Float(x)) => x,
            Some(toml::Value::Integer(i)) => i as f64,
            Some(toml::Value::String(s)) => s.trim().parse().map_err(|_| {
                D::Error::custom(format!("gauge offset x = \"{s}\" is not a number"))
            })?,
            _ => return Err(D::Error::custom("a gauge offset needs x = <m>")),
        };
        let Some(toml::Value::String(from)) = t.remove("from") else {
            return Err(D::Error::custom(
                "a gauge offset needs from = \"<gauge name>\"",
            ));
        };
        if let Some(k) = t.keys().next() {
            return Err(D::Error::custom(format!(
                "unknown field `{k}` in a gauge offset (allowed: x, from)"
            )));
        }
        Ok(GaugeAt::Offset { x, from })
    }
}

/// Which wave height a decay, attenuation or theory H0 uses.
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Height {
    /// Zero-down-crossing Hrms (default).
    #[default]
    Hrms,
    /// Spectral Hm0 = 4√m0.
    Hm0,
    /// Spectral Hrms = √(8 m0) = Hm0/√2 over the analysis band: the Hrms of a Rayleigh sea with
    /// the record's variance, so `E = ρ g Hrms²/8` is the measured energy exactly. This is the
    /// Hrms of the energy-balance models (Mendez & Losada 2004, whose E = ρ g Hrms²/8;
    /// CSHORE's `Hrms = √8 σ_η`, Kobayashi et al. 2007) and, unlike the zero-crossing Hrms of a
    /// record of a few tens of waves, does not change when dispersion reshuffles the waves'
    /// phases between two gauges. Serialised `spectral_hrms`.
    #[serde(rename = "spectral_hrms")]
    SpectralHrms,
    /// Regular waves only: the incident wave's height `2|Z_I|` at the fundamental, separated
    /// from the reflected one by least squares over the gauge's array in `[analysis.arrays]`
    /// ([`crate::analysis::reflection::separate_regular`]; Mansard & Funke 1980).
    Incident,
}

impl Height {
    /// The name a `checks.toml` writes (`height = "…"`).
    pub fn name(self) -> &'static str {
        match self {
            Height::Hrms => "hrms",
            Height::Hm0 => "hm0",
            Height::SpectralHrms => "spectral_hrms",
            Height::Incident => "incident",
        }
    }
}

/// Which bound long wave the free long-wave quantities subtract.
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum BoundWave {
    /// The wavemaker target's, propagated to the gauge by linear theory (default).
    #[default]
    Target,
    /// The one of the short waves measured at the gauge: follows their numerical damping along
    /// the flume.
    Local,
}

/// A quantity as written (`kind = …`). Quantities read at one gauge take `at = "g"` or, averaged
/// over several, `mean_over = ["g1", "g2"]` (or a gauge-set name); quantities that use several
/// gauges together (a fit, a separation, a spread) take `gauges`. `validation/README.md` defines
/// each kind.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum QuantityFile {
    /// Spectral Hm0 = 4√m0 over the analysis band \[m\].
    Hm0(OneGaugeFile),
    /// Spectral Hm0 of an irregular run scaled by the realisation factor of the analysis
    /// window: `Hm0 · Hs / Hm0_target`, with `Hm0_target` the same estimate (window, segments,
    /// band) of the paddle's linear target elevation at the gauge \[m\].
    Hm0Realised(OneGaugeFile),
    /// Peak period 1/f_peak of the Welch spectrum \[s\].
    Tp(OneGaugeFile),
    /// Zero-down-crossing Hrms \[m\].
    Hrms(OneGaugeFile),
    /// Zero-down-crossing H1/3 \[m\].
    H13(OneGaugeFile),
    /// Height 2a₁ of the first harmonic of a regular wave \[m\].
    Harmonic1(OneGaugeFile),
    /// Amplitude of the 2f harmonic of a regular wave \[m\].
    Harmonic2(OneGaugeFile),
    /// Goda–Suzuki reflection coefficient from two gauges.
    Kr(GaugesFile),
    /// `(max − min)/mean` of the 2f amplitude over the gauges.
    Harmonic2Spread(GaugesFile),
    /// β of `H0/H − 1 = β (x − x0)` along the gauges [1/m].
    DecayBeta(DecayFile),
    /// `1 − H(to)/H(from)`, optionally divided by the same ratio of the `normalise` run.
    Attenuation(AttenuationFile),
    /// Elevation variance below `f_cut` \[m²\].
    LowFreqVariance(LowFreqFile),
    /// Variance below `f_cut` \[m²\] of the record minus the bound long wave.
    FreeLongWaveVariance(LowFreqFile),
    /// Variance \[m²\] below `f_cut` of the incident free long wave over the gauges.
    IncidentFreeLongWaveVariance(IncidentFile),
    /// Ratio of two quantities.
    Ratio(RatioFile),
    /// Series aggregate: `√(mean ((q − ref)/ref)²)` over the rows (minus `exclude`).
    RmsRelError(RmsFile),
}

/// A quantity at one gauge (`at`) or averaged over several (`mean_over`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OneGaugeFile {
    /// The run.
    pub run: String,
    /// One gauge.
    #[serde(default)]
    pub at: Option<GaugeAt>,
    /// Gauges the quantity is averaged over.
    #[serde(default)]
    pub mean_over: Option<GaugeList>,
}

/// A quantity of several gauges together.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugesFile {
    /// The run.
    pub run: String,
    /// The gauges.
    pub gauges: GaugeList,
}

/// `decay_beta`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DecayFile {
    /// The run.
    pub run: String,
    /// The gauges fitted, the first at the leading edge.
    pub gauges: GaugeList,
    /// The run whose heights at the same gauges divide these (numerical damping removed).
    #[serde(default)]
    pub normalise: Option<String>,
    /// The height measure.
    #[serde(default)]
    pub height: Height,
}

/// `attenuation`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttenuationFile {
    /// The run.
    pub run: String,
    /// Upstream gauge.
    pub from: String,
    /// Downstream gauge.
    pub to: String,
    /// The run whose ratio divides this one's.
    #[serde(default)]
    pub normalise: Option<String>,
    /// The height measure.
    #[serde(default)]
    pub height: Height,
}

/// `low_freq_variance`, `free_long_wave_variance`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LowFreqFile {
    /// The run.
    pub run: String,
    /// One gauge.
    #[serde(default)]
    pub at: Option<GaugeAt>,
    /// Gauges the quantity is averaged over.
    #[serde(default)]
    pub mean_over: Option<GaugeList>,
    /// Upper frequency \[Hz\].
    pub f_cut: f64,
    /// `free_long_wave_variance` only: which bound wave is subtracted (default the target's).
    #[serde(default)]
    pub bound: Option<BoundWave>,
}

/// `incident_free_long_wave_variance`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IncidentFile {
    /// The run.
    pub run: String,
    /// The gauges separated over.
    pub gauges: GaugeList,
    /// Upper frequency \[Hz\].
    pub f_cut: f64,
    /// Lower frequency \[Hz\] (default: the lowest bin the separation accepts).
    #[serde(default)]
    pub f_lo: Option<f64>,
    /// Which bound wave is subtracted.
    #[serde(default)]
    pub bound: BoundWave,
}

/// `ratio`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatioFile {
    /// Numerator.
    pub num: Box<QuantityFile>,
    /// Denominator.
    pub den: Box<QuantityFile>,
}

/// `rms_rel_error`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RmsFile {
    /// The per-row quantity.
    pub of: Box<QuantityFile>,
    /// Its per-row reference.
    pub reference: Box<ReferenceFile>,
    /// Rows left out.
    #[serde(default)]
    pub exclude: Vec<String>,
}

/// A reference as written: exactly one of `value`, `column` (with optional `scale`), a table
/// cell (`table`, `key`, `column`), `expr`, `theory` or `measured`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceFile {
    /// A number.
    #[serde(default)]
    pub value: Option<f64>,
    /// A column: of the check's `for_each` row, else of the series row (or of `table`'s row).
    #[serde(default)]
    pub column: Option<String>,
    /// Scale factor of a `column` reference.
    #[serde(default)]
    pub scale: Option<f64>,
    /// With `key` and `column`: a cell of this `data/` table.
    #[serde(default)]
    pub table: Option<String>,
    /// The row of `table`.
    #[serde(default)]
    pub key: Option<BTreeMap<String, toml::Value>>,
    /// A product of variables and numbers, `"{Hrms_incident_m}*1.41"`.
    #[serde(default)]
    pub expr: Option<String>,
    /// A closed-form prediction.
    #[serde(default)]
    pub theory: Option<TheoryFile>,
    /// A quantity measured on another run.
    #[serde(default)]
    pub measured: Option<Box<QuantityFile>>,
}

/// Closed-form references as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "name", rename_all = "snake_case", deny_unknown_fields)]
pub enum TheoryFile {
    /// The wavemaker's target `hs` (irregular) or `height` (regular).
    TargetHeight { run: String },
    /// The wavemaker's target `tp` (irregular) or `period` (regular).
    TargetPeriod { run: String },
    /// Dalrymple et al. (1984) α̃ with H0 measured `at`.
    Dalrymple {
        run: String,
        at: GaugeAt,
        #[serde(default)]
        patch: usize,
        #[serde(default)]
        height: Height,
    },
    /// Dalrymple et al.'s (1984) energy balance with Fenton's (1988) stream-function wave,
    /// integrated from H0 measured `at` and fitted at the positions of `gauges`.
    DalrympleStream {
        run: String,
        at: GaugeAt,
        gauges: GaugeList,
        #[serde(default)]
        patch: usize,
        #[serde(default)]
        height: Height,
    },
    /// Mendez & Losada (2004) β̃ with Hrms0 measured `at`, k from the target Tp.
    MendezLosada {
        run: String,
        at: GaugeAt,
        #[serde(default)]
        patch: usize,
        #[serde(default)]
        height: Height,
    },
    /// Stokes' bound second harmonic of the target height, or with `mean_over` the mean over
    /// those gauges of the one of the fundamental measured there.
    Stokes2 {
        run: String,
        #[serde(default)]
        mean_over: Option<GaugeList>,
    },
    /// The second harmonic of Fenton's (1988) stream-function wave of the target height, or with
    /// `mean_over` of the member with each gauge's measured fundamental.
    Stream2 {
        run: String,
        #[serde(default)]
        mean_over: Option<GaugeList>,
    },
    /// The first-harmonic height 2E₁ of Fenton's (1988) stream-function wave of the target
    /// height.
    Stream1 { run: String },
    /// Variance of the bound long wave of the wavemaker target `at` the gauge \[m²\].
    BoundLongWave { run: String, at: GaugeAt },
}

/// A tolerance bound: a number or `"{name}"` of a `[lookup]` entry.
#[derive(Debug, Clone, PartialEq)]
pub enum BoundFile {
    /// A number.
    Value(f64),
    /// `"{name}"`.
    Lookup(String),
}

impl<'de> Deserialize<'de> for BoundFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match toml::Value::deserialize(d)? {
            toml::Value::Float(x) => Ok(BoundFile::Value(x)),
            toml::Value::Integer(i) => Ok(BoundFile::Value(i as f64)),
            toml::Value::String(s) => Ok(BoundFile::Lookup(s)),
            other => Err(D::Error::custom(format!(
                "bound {other} is neither a number nor \"{{lookup name}}\""
            ))),
        }
    }
}

/// A tolerance of one tier as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TolFile {
    /// Relative: |value − ref| ≤ rel·|ref|.
    #[serde(default)]
    pub rel: Option<f64>,
    /// Absolute: |value − ref| ≤ abs.
    #[serde(default)]
    pub abs: Option<f64>,
    /// Bound: value ≥ min.
    #[serde(default)]
    pub min: Option<BoundFile>,
    /// Bound: value ≤ max.
    #[serde(default)]
    pub max: Option<BoundFile>,
}

/// One `[[checks]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckFile {
    /// Short label (default: derived from the quantity); unique within the case.
    #[serde(default)]
    pub label: Option<String>,
    /// Repeat the check for every row of a `data/` table.
    #[serde(default)]
    pub for_each: Option<ForEachFile>,
    /// With a series: evaluate on this row only (default: every row the check's runs have).
    #[serde(default)]
    pub row: Option<String>,
    /// What is measured.
    pub quantity: QuantityFile,
    /// Against what (omit for pure bound checks).
    #[serde(default)]
    pub reference: Option<ReferenceFile>,
    /// Tolerance per tier; a tier without one does not evaluate the check.
    pub tolerance: PerTier<TolFile>,
    /// Citation of the reference: a paper, a data file or the theory.
    pub source: String,
}

/// One `[[calibrations]]` entry: `value = initial · (target/measured)^power`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationFile {
    /// Variable name (`{name}` in later runs' overrides and in references).
    pub name: String,
    /// The run it is measured on.
    pub run: String,
    /// With a series: the one row it is calibrated on (the value is then shared by every row);
    /// without: each row calibrates its own value.
    #[serde(default)]
    pub row: Option<String>,
    /// What is measured.
    pub quantity: QuantityFile,
    /// What it should have been.
    pub target: ReferenceFile,
    /// The parameter value the run used (number or `"{expr}"`).
    pub initial: toml::Value,
    /// Exponent of the correction (default 1).
    #[serde(default = "one")]
    pub power: f64,
}

fn one() -> f64 {
    1.0
}

impl CheckFile {
    /// Read one check from its TOML table.
    pub fn parse(v: toml::Value) -> Result<Self, String> {
        v.try_into()
            .map_err(|e: toml::de::Error| e.message().to_string())
    }
}

impl CalibrationFile {
    /// Read one calibration from its TOML table.
    pub fn parse(v: toml::Value) -> Result<Self, String> {
        v.try_into()
            .map_err(|e: toml::de::Error| e.message().to_string())
    }
}

//! `[wavemaker]`: the piston wavemaker's waves — regular (Biésel first order, Madsen 1971 second
//! order) or irregular (JONSWAP, Pierson–Moskowitz or a table spectrum; Schäffer 1996
//! progressive-mode second order) — its start-up ramp and its stroke and velocity limits.
//!
//! ```toml
//! [wavemaker]
//! kind = "irregular"        # "regular" | "irregular"
//! order = 2                 # 1 (Biésel) | 2 (Madsen 1971 regular; Schäffer 1996 irregular); default 1
//! # regular:  height = 0.05, period = 1.5
//! spectrum = "jonswap"      # "jonswap" (default) | "pm" | "table"
//! hs = 0.05                 # target Hm0 [m] (table: optional, default the table's own Hm0 over the band)
//! tp = 1.5                  # peak period [s] (table: optional, default the table's peak)
//! gamma = 3.3               # JONSWAP peak enhancement, 1 … 20 (default 3.3)
//! # table = "spectrum.csv"  # columns f [Hz], S [m²/Hz]; path relative to the case file
//! f_min = 0.33              # default 0.5 fp [Hz]
//! f_max = 2.0               # default 3 fp [Hz]
//! components = 200          # default 200 (10 … 20000): Δf = (f_max − f_min)/N, T_r = 1/Δf
//! # repeat_period = 600.0   # alternative to components: Δf = 1/T_r
//! seed = 1                  # phases: rand_pcg::Pcg64 seeded with this
//! amplitudes = "deterministic"   # | "random" (Rayleigh)
//! sub_cutoff = 0.0          # leave out difference pairs with |fn − fm| below this [Hz]
//! ramp = 3.0                # half-cosine ramp ½(1 − cos πt/T_ramp) [s]; default 2 T or 2 Tp
//! max_stroke = 0.5          # optional: error if max |X| exceeds it [m]
//! max_velocity = 1.0        # optional: error if max |Ẋ| exceeds it [m/s]
//!
//! [wavemaker.absorption]    # optional: active absorption at the piston (see `Absorption`)
//! # gauge_x = 0.3           # probe distance from the piston [m]; default 2h + max|X| + 2 dp
//! # start = 3.0             # [s], default the end of the ramp
//! # engage = 1.5            # half-cosine engagement [s], default T or Tp
//! # drift_time = 30.0       # drift-correction time constant [s], default 20 T or 20 Tp
//! # mean_time = 3.0         # running mean taken off the error [s], default 2 T or 2 Tp
//! # max_correction = 0.1    # stop if the correction stroke exceeds it [m]; default 0.2 depth
//! ```
//!
//! Table paths are resolved against `base_dir` in [`WavemakerFile::validate_in`]
//! ([`super::load`] passes the case file's directory); [`WavemakerFile::validate`] resolves them
//! against the working directory.

use super::{check_positive, check_range, CaseError};
use crate::wavemaker::discretise::{discretise, Amplitudes, Components, Resolution};
use crate::wavemaker::spectrum::{table_m0, table_peak, Density, Spectrum};
use serde::Deserialize;
use std::path::Path;

/// Fewest components accepted for an irregular sea (fewer is not a random sea: the group
/// statistics and the Gaussian character are lost).
pub const MIN_COMPONENTS: usize = 10;
/// Most components accepted (the second order costs N² pair evaluations).
pub const MAX_COMPONENTS: usize = 20_000;
/// Default number of components.
pub const DEFAULT_COMPONENTS: usize = 200;

/// Regular or irregular waves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KindName {
    /// Monochromatic waves.
    Regular,
    /// A spectrum.
    Irregular,
}

/// Spectrum shape names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpectrumName {
    /// JONSWAP.
    Jonswap,
    /// Pierson–Moskowitz.
    Pm,
    /// A CSV table.
    Table,
}

/// Amplitude law names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AmplitudesName {
    /// `a = √(2SΔf)`.
    Deterministic,
    /// Rayleigh amplitudes.
    Random,
}

/// `[wavemaker]` as written (see the module doc for every key).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavemakerFile {
    /// `regular` | `irregular`.
    pub kind: KindName,
    /// 1 or 2 (default 1).
    #[serde(default)]
    pub order: Option<i64>,
    /// Regular: wave height \[m\].
    #[serde(default)]
    pub height: Option<f64>,
    /// Regular: period \[s\].
    #[serde(default)]
    pub period: Option<f64>,
    /// Irregular: spectrum shape (default jonswap).
    #[serde(default)]
    pub spectrum: Option<SpectrumName>,
    /// Irregular: target Hm0 \[m\].
    #[serde(default)]
    pub hs: Option<f64>,
    /// Irregular: peak period \[s\].
    #[serde(default)]
    pub tp: Option<f64>,
    /// JONSWAP γ (default 3.3).
    #[serde(default)]
    pub gamma: Option<f64>,
    /// Table spectrum CSV (f \[Hz\], S [m²/Hz]), relative to the case file.
    #[serde(default)]
    pub table: Option<String>,
    /// Lower band limit \[Hz\] (default 0.5 fp).
    #[serde(default)]
    pub f_min: Option<f64>,
    /// Upper band limit \[Hz\] (default 3 fp).
    #[serde(default)]
    pub f_max: Option<f64>,
    /// Number of components (default 200).
    #[serde(default)]
    pub components: Option<i64>,
    /// Repeat period T_r \[s\] (alternative to `components`).
    #[serde(default)]
    pub repeat_period: Option<f64>,
    /// Phase seed (default 1).
    #[serde(default)]
    pub seed: Option<u64>,
    /// Amplitude law (default deterministic).
    #[serde(default)]
    pub amplitudes: Option<AmplitudesName>,
    /// Difference-frequency cut-off \[Hz\] (default 0).
    #[serde(default)]
    pub sub_cutoff: Option<f64>,
    /// Ramp duration \[s\] (default 2 T or 2 Tp).
    #[serde(default)]
    pub ramp: Option<f64>,
    /// Stroke limit max |X| \[m\].
    #[serde(default)]
    pub max_stroke: Option<f64>,
    /// Velocity limit max |Ẋ| [m/s].
    #[serde(default)]
    pub max_velocity: Option<f64>,
    /// Active wave absorption at the piston (`[wavemaker.absorption]`, off when absent).
    #[serde(default)]
    pub absorption: Option<AbsorptionFile>,
}

/// `[wavemaker.absorption]` as written: active absorption of the waves coming back to the
/// piston (see [`Absorption`]).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AbsorptionFile {
    /// Distance of the elevation probe from the piston's rest position \[m\] (default: clear of
    /// the piston's kernel, `2h + max |X| + 2 dp`, set by the flume).
    #[serde(default)]
    pub gauge_x: Option<f64>,
    /// Time the correction starts to engage \[s\] (default: the end of the ramp).
    #[serde(default)]
    pub start: Option<f64>,
    /// Half-cosine engagement time of the correction \[s\] (default T or Tp).
    #[serde(default)]
    pub engage: Option<f64>,
    /// Time constant of the drift correction that pulls the accumulated correction stroke back
    /// to zero \[s\] (default 20 T or 20 Tp).
    #[serde(default)]
    pub drift_time: Option<f64>,
    /// Time constant of the running mean taken off the elevation error before it drives the
    /// piston \[s\] (default 2 T or 2 Tp): the SWL probe's reading under waves carries a slowly
    /// varying offset of a few hundredths of dp that would otherwise walk the piston away.
    #[serde(default)]
    pub mean_time: Option<f64>,
    /// The run stops if the accumulated correction stroke exceeds this \[m\] (default 0.2 depth).
    #[serde(default)]
    pub max_correction: Option<f64>,
}

/// Active wave absorption at the piston, linear shallow-water form (Schäffer & Klopman 2000,
/// "Review of multidirectional active wave absorption methods", J. Waterway Port Coastal Ocean
/// Eng. 126(2); as DualSPHysics' AWAS, Altomare et al. 2017, Coastal Eng. 127): the piston
/// velocity is the target's plus
/// `ΔU = √(g/h) (η_T − η_M)`, η_T the target elevation and η_M the measured one at a probe just
/// in front of the piston. Exact for long waves (kh → 0), under-correcting (never over-) for
/// shorter ones, whose reflection the damping zone handles. The error's running mean (time
/// constant τ_m, a first-order high-pass at `1/(2πτ_m)`: waves up to periods of about `2πτ_m`
/// are absorbed) is taken off first, and a drift term `−X_c/τ` keeps the accumulated correction
/// stroke `X_c` bounded. The controller that applies it: [`crate::wavemaker::Absorber`].
#[derive(Debug, Clone, PartialEq)]
pub struct Absorption {
    /// Probe distance from the piston's rest position \[m\] (`None`: the flume's default).
    pub gauge_x: Option<f64>,
    /// Start \[s\].
    pub start: f64,
    /// Engagement time \[s\].
    pub engage: f64,
    /// Drift time constant τ \[s\].
    pub drift_time: f64,
    /// Time constant τ_m of the running mean removed from the error \[s\].
    pub mean_time: f64,
    /// Stroke limit of the correction \[m\].
    pub max_correction: f64,
}

/// A validated irregular sea state.
#[derive(Debug, Clone, PartialEq)]
pub struct IrregularSea {
    /// The spectrum (for a table: the table itself).
    pub spectrum: Spectrum,
    /// Target Hm0 of the discretised set \[m\].
    pub hs: f64,
    /// Peak period \[s\].
    pub tp: f64,
    /// Band `[f_min, f_max)` \[Hz\].
    pub f_min: f64,
    /// Upper band limit \[Hz\].
    pub f_max: f64,
    /// Components or repeat period.
    pub resolution: Resolution,
    /// Phase seed.
    pub seed: u64,
    /// Amplitude law.
    pub amplitudes: Amplitudes,
    /// Difference-frequency cut-off \[Hz\].
    pub sub_cutoff: f64,
}

/// Regular or irregular waves, validated.
#[derive(Debug, Clone, PartialEq)]
pub enum Waves {
    /// Regular waves of height `height` \[m\] and period `period` \[s\].
    Regular {
        /// Wave height H \[m\].
        height: f64,
        /// Period T \[s\].
        period: f64,
    },
    /// An irregular sea.
    Irregular(IrregularSea),
}

/// The validated wavemaker.
#[derive(Debug, Clone, PartialEq)]
pub struct Wavemaker {
    /// The waves.
    pub waves: Waves,
    /// Generation order, 1 or 2.
    pub order: u8,
    /// Half-cosine ramp duration \[s\].
    pub ramp: f64,
    /// Stroke limit \[m\].
    pub max_stroke: Option<f64>,
    /// Velocity limit [m/s].
    pub max_velocity: Option<f64>,
    /// Active absorption at the piston (`None`: off).
    pub absorption: Option<Absorption>,
}

impl Wavemaker {
    /// Regular-wave height H \[m\] (`None` for irregular waves).
    pub fn height(&self) -> Option<f64> {
        match &self.waves {
            Waves::Regular { height, .. } => Some(*height),
            Waves::Irregular(_) => None,
        }
    }

    /// Regular-wave period T \[s\] (`None` for irregular waves).
    pub fn period(&self) -> Option<f64> {
        match &self.waves {
            Waves::Regular { period, .. } => Some(*period),
            Waves::Irregular(_) => None,
        }
    }

    /// Irregular target Hm0 \[m\] (`None` for regular waves).
    pub fn hs(&self) -> Option<f64> {
        match &self.waves {
            Waves::Irregular(s) => Some(s.hs),
            Waves::Regular { .. } => None,
        }
    }

    /// Irregular peak period Tp \[s\] (`None` for regular waves).
    pub fn tp(&self) -> Option<f64> {
        match &self.waves {
            Waves::Irregular(s) => Some(s.tp),
            Waves::Regular { .. } => None,
        }
    }

    /// Representative incident conditions `(height, period)`: `(H, T)` for regular waves and
    /// `(Hrms, Tp)` for irregular ones, with `Hrms = Hm0/√2` (Rayleigh-distributed heights of a
    /// narrow-band sea, `Hrms = 2√(2 m0)`; Longuet-Higgins 1952) — the inputs of the
    /// Mendez & Losada (2004) irregular-wave damping law.
    pub fn representative(&self) -> (f64, f64) {
        match &self.waves {
            Waves::Regular { height, period } => (*height, *period),
            Waves::Irregular(s) => (s.hs / std::f64::consts::SQRT_2, s.tp),
        }
    }

    /// The target variance density S(f) [m²/Hz] of an irregular sea (JONSWAP, Pierson–Moskowitz
    /// or the table) at the frequencies `f`, scaled as the discrete amplitudes are
    /// ([`crate::wavemaker::discretise::discretise`]: the deterministic set's Hm0 is `hs`), so
    /// that it is the curve a measured spectrum of the generated sea should follow in the band;
    /// `None` for regular waves.
    pub fn target_density(&self, depth: f64, f: &[f64]) -> Option<Vec<f64>> {
        let Waves::Irregular(sea) = &self.waves else {
            return None;
        };
        let d = Density::new(sea.spectrum.clone());
        let comps = self.components(depth);
        let m0: f64 = comps.f.iter().map(|&f| d.at(f) * comps.df).sum();
        let scale = if m0 > 0.0 {
            sea.hs * sea.hs / 16.0 / m0
        } else {
            0.0
        };
        Some(f.iter().map(|&f| scale * d.at(f)).collect())
    }

    /// The linear components in depth `depth` \[m\] (regular: one component, phase 0).
    pub fn components(&self, depth: f64) -> Components {
        match &self.waves {
            Waves::Regular { height, period } => Components::regular(*height, *period, depth),
            Waves::Irregular(s) => discretise(
                &Density::new(s.spectrum.clone()),
                s.hs,
                s.f_min,
                s.f_max,
                s.resolution,
                s.amplitudes,
                s.seed,
                depth,
            ),
        }
    }
}

fn forbid(field: &str, v: Option<f64>, kind: &str) -> Result<(), CaseError> {
    match v {
        Some(v) => Err(CaseError::new(
            format!("wavemaker.{field}"),
            v,
            format!("not used for kind = \"{kind}\"; remove it"),
        )),
        None => Ok(()),
    }
}

fn required(field: &str, v: Option<f64>, kind: &str) -> Result<f64, CaseError> {
    let name = format!("wavemaker.{field}");
    match v {
        Some(v) => check_positive(&name, v),
        None => Err(CaseError::new(
            name,
            "(missing)",
            format!("required for kind = \"{kind}\"; must be a finite number > 0"),
        )),
    }
}

/// A spectrum table: frequencies f [Hz] and densities S [m²/Hz].
type SpectrumTable = (Vec<f64>, Vec<f64>);

/// Read a two-column CSV table (f [Hz], S [m²/Hz]); `#` comments and one header row allowed.
fn read_table(path: &Path, field: &str) -> Result<SpectrumTable, CaseError> {
    let shown = path.display().to_string();
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_path(path)
        .map_err(|e| CaseError::new(field, &shown, format!("cannot read the table: {e}")))?;
    let (mut f, mut s) = (Vec::new(), Vec::new());
    for (i, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| CaseError::new(field, &shown, format!("bad CSV: {e}")))?;
        if rec.len() < 2 {
            return Err(CaseError::new(
                field,
                &shown,
                format!("row {}: needs two columns f, S", i + 1),
            ));
        }
        let (a, b) = (rec[0].parse::<f64>(), rec[1].parse::<f64>());
        match (a, b) {
            (Ok(a), Ok(b)) => {
                f.push(a);
                s.push(b);
            }
            _ if i == 0 => continue, // header row
            _ => {
                return Err(CaseError::new(
                    field,
                    &shown,
                    format!(
                        "row {}: `{}`, `{}` are not numbers",
                        i + 1,
                        &rec[0],
                        &rec[1]
                    ),
                ))
            }
        }
    }
    if f.len() < 2 {
        return Err(CaseError::new(
            field,
            &shown,
            "the table needs at least two rows (f, S)",
        ));
    }
    for i in 0..f.len() {
        if !(f[i].is_finite() && f[i] >= 0.0 && s[i].is_finite() && s[i] >= 0.0) {
            return Err(CaseError::new(
                field,
                &shown,
                format!(
                    "row f = {}, S = {}: need finite f ≥ 0 and S ≥ 0",
                    f[i], s[i]
                ),
            ));
        }
        if i > 0 && f[i] <= f[i - 1] {
            return Err(CaseError::new(
                field,
                &shown,
                format!(
                    "frequencies must increase strictly (f = {} after {})",
                    f[i],
                    f[i - 1]
                ),
            ));
        }
    }
    Ok((f, s))
}

impl AbsorptionFile {
    /// Check the absorption settings; defaults from the ramp, the natural period (T or Tp) and
    /// the depth.
    fn validate(&self, ramp: f64, natural: f64, depth: f64) -> Result<Absorption, CaseError> {
        let a = self;
        let gauge_x = a
            .gauge_x
            .map(|v| check_positive("wavemaker.absorption.gauge_x", v))
            .transpose()?;
        let start = match a.start {
            Some(v) if !(v.is_finite() && v >= 0.0) => {
                return Err(CaseError::new(
                    "wavemaker.absorption.start",
                    v,
                    "must be a finite time ≥ 0 s",
                ))
            }
            Some(v) => v,
            None => ramp,
        };
        let engage = match a.engage {
            Some(v) => check_positive("wavemaker.absorption.engage", v)?,
            None => natural,
        };
        let drift_time = match a.drift_time {
            Some(v) => check_positive("wavemaker.absorption.drift_time", v)?,
            None => 20.0 * natural,
        };
        let mean_time = match a.mean_time {
            Some(v) => check_positive("wavemaker.absorption.mean_time", v)?,
            None => 2.0 * natural,
        };
        let max_correction = match a.max_correction {
            Some(v) => check_positive("wavemaker.absorption.max_correction", v)?,
            None => 0.2 * depth,
        };
        Ok(Absorption {
            gauge_x,
            start,
            engage,
            drift_time,
            mean_time,
            max_correction,
        })
    }
}

impl WavemakerFile {
    /// Check the wavemaker against the still-water depth at the paddle; table paths relative to
    /// the working directory.
    pub fn validate(&self, depth: f64) -> Result<Wavemaker, CaseError> {
        self.validate_in(depth, None)
    }

    /// Check the wavemaker; a relative `table` path is resolved against `base_dir` (the case
    /// file's directory) when given.
    pub fn validate_in(&self, depth: f64, base_dir: Option<&Path>) -> Result<Wavemaker, CaseError> {
        check_positive("flume.depth", depth)?;
        let order = match self.order.unwrap_or(1) {
            1 => 1u8,
            2 => 2u8,
            o => {
                return Err(CaseError::new(
                    "wavemaker.order",
                    o,
                    "must be 1 (Biésel) or 2 (Madsen / Schäffer)",
                ))
            }
        };
        let (waves, natural) = match self.kind {
            KindName::Regular => {
                let (height, period) = self.regular()?;
                (Waves::Regular { height, period }, period)
            }
            KindName::Irregular => {
                forbid("height", self.height, "irregular")?;
                forbid("period", self.period, "irregular")?;
                let sea = self.irregular(base_dir)?;
                let tp = sea.tp;
                (Waves::Irregular(sea), tp)
            }
        };
        let ramp = match self.ramp {
            Some(r) => check_positive("wavemaker.ramp", r)?,
            None => 2.0 * natural,
        };
        let max_stroke = self
            .max_stroke
            .map(|v| check_positive("wavemaker.max_stroke", v))
            .transpose()?;
        let max_velocity = self
            .max_velocity
            .map(|v| check_positive("wavemaker.max_velocity", v))
            .transpose()?;
        let absorption = self
            .absorption
            .as_ref()
            .map(|a| a.validate(ramp, natural, depth))
            .transpose()?;
        Ok(Wavemaker {
            waves,
            order,
            ramp,
            max_stroke,
            max_velocity,
            absorption,
        })
    }

    /// Height and period of regular waves (the irregular keys refused).
    fn regular(&self) -> Result<(f64, f64), CaseError> {
        for (n, v) in [("hs", self.hs), ("tp", self.tp), ("gamma", self.gamma)] {
            forbid(n, v, "regular")?;
        }
        if self.spectrum.is_some() || self.table.is_some() || self.components.is_some() {
            return Err(CaseError::new(
                "wavemaker.spectrum/table/components",
                "(given)",
                "not used for kind = \"regular\"; remove them",
            ));
        }
        let height = required("height", self.height, "regular")?;
        let period = required("period", self.period, "regular")?;
        Ok((height, period))
    }

    fn irregular(&self, base_dir: Option<&Path>) -> Result<IrregularSea, CaseError> {
        let name = self.spectrum.unwrap_or(SpectrumName::Jonswap);
        if name != SpectrumName::Jonswap {
            forbid(
                "gamma",
                self.gamma,
                "irregular with spectrum other than jonswap",
            )?;
        }
        let table = self.spectrum_table(name, base_dir)?;
        let tp = match (&table, self.tp) {
            (_, Some(tp)) => check_positive("wavemaker.tp", tp)?,
            (Some((f, s)), None) => {
                let fp = table_peak(f, s);
                check_positive("wavemaker.tp (from the table's peak, 1/f)", 1.0 / fp)?
            }
            (None, None) => required("tp", None, "irregular")?,
        };
        let fp = 1.0 / tp;
        let f_min = check_positive("wavemaker.f_min", self.f_min.unwrap_or(0.5 * fp))?;
        let f_max = self.f_max.unwrap_or(3.0 * fp);
        if !(f_max.is_finite() && f_max > f_min) {
            return Err(CaseError::new(
                "wavemaker.f_max",
                f_max,
                format!("must be > f_min = {f_min} Hz"),
            ));
        }
        let resolution = self.resolution(f_min, f_max)?;
        let (spectrum, hs) = self.spectrum_and_hs(name, table, tp, f_min, f_max)?;
        let sub_cutoff = match self.sub_cutoff {
            Some(c) if !(c.is_finite() && c >= 0.0) => {
                return Err(CaseError::new(
                    "wavemaker.sub_cutoff",
                    c,
                    "must be a finite number ≥ 0 Hz",
                ))
            }
            Some(c) => c,
            None => 0.0,
        };
        Ok(IrregularSea {
            spectrum,
            hs,
            tp,
            f_min,
            f_max,
            resolution,
            seed: self.seed.unwrap_or(1),
            amplitudes: match self.amplitudes.unwrap_or(AmplitudesName::Deterministic) {
                AmplitudesName::Deterministic => Amplitudes::Deterministic,
                AmplitudesName::Random => Amplitudes::Random,
            },
            sub_cutoff,
        })
    }

    /// The table of `spectrum = "table"` (read, relative to `base_dir`), `None` otherwise.
    fn spectrum_table(
        &self,
        name: SpectrumName,
        base_dir: Option<&Path>,
    ) -> Result<Option<SpectrumTable>, CaseError> {
        if name == SpectrumName::Table {
            let Some(rel) = &self.table else {
                return Err(CaseError::new(
                    "wavemaker.table",
                    "(missing)",
                    "required for spectrum = \"table\": a CSV path (f [Hz], S [m²/Hz])",
                ));
            };
            let p = Path::new(rel);
            let full = match base_dir {
                Some(b) if p.is_relative() => b.join(p),
                _ => p.to_path_buf(),
            };
            return Ok(Some(read_table(&full, "wavemaker.table")?));
        } else if let Some(t) = &self.table {
            return Err(CaseError::new(
                "wavemaker.table",
                t,
                "only used with spectrum = \"table\"",
            ));
        }
        Ok(None)
    }

    /// `components = N` or `repeat_period = T_r` (default 200 components) on `[f_min, f_max)`.
    fn resolution(&self, f_min: f64, f_max: f64) -> Result<Resolution, CaseError> {
        Ok(match (self.components, self.repeat_period) {
            (Some(_), Some(_)) => {
                return Err(CaseError::new(
                    "wavemaker.components/repeat_period",
                    "(both given)",
                    "give one of them: components = N or repeat_period = T_r",
                ))
            }
            (Some(n), None) => {
                check_range(
                    "wavemaker.components",
                    n as f64,
                    MIN_COMPONENTS as f64,
                    MAX_COMPONENTS as f64,
                    "",
                )?;
                Resolution::Components(n as usize)
            }
            (None, Some(tr)) => {
                let tr = check_positive("wavemaker.repeat_period", tr)?;
                let n =
                    crate::wavemaker::discretise::grid(f_min, f_max, Resolution::RepeatPeriod(tr))
                        .1
                        .len();
                if !(MIN_COMPONENTS..=MAX_COMPONENTS).contains(&n) {
                    return Err(CaseError::new(
                        "wavemaker.repeat_period",
                        tr,
                        format!(
                            "gives {n} components in [f_min, f_max) = [{f_min}, {f_max}) Hz; \
                             need {MIN_COMPONENTS} … {MAX_COMPONENTS}"
                        ),
                    ));
                }
                Resolution::RepeatPeriod(tr)
            }
            (None, None) => Resolution::Components(DEFAULT_COMPONENTS),
        })
    }

    /// The spectrum and the target Hm0 (a table's own over the band if not given).
    fn spectrum_and_hs(
        &self,
        name: SpectrumName,
        table: Option<SpectrumTable>,
        tp: f64,
        f_min: f64,
        f_max: f64,
    ) -> Result<(Spectrum, f64), CaseError> {
        Ok(match name {
            SpectrumName::Jonswap => {
                let gamma =
                    check_range("wavemaker.gamma", self.gamma.unwrap_or(3.3), 1.0, 20.0, "")?;
                let hs = required("hs", self.hs, "irregular")?;
                (Spectrum::Jonswap { hs, tp, gamma }, hs)
            }
            SpectrumName::Pm => {
                let hs = required("hs", self.hs, "irregular")?;
                (Spectrum::PiersonMoskowitz { hs, tp }, hs)
            }
            SpectrumName::Table => {
                let (f, s) = table.expect("read above");
                let hs = match self.hs {
                    Some(h) => check_positive("wavemaker.hs", h)?,
                    None => {
                        let m0 = table_m0(&f, &s, f_min, f_max);
                        check_positive(
                            "wavemaker.hs (4√m0 of the table over [f_min, f_max])",
                            4.0 * m0.sqrt(),
                        )?
                    }
                };
                (Spectrum::Table { f, s }, hs)
            }
        })
    }
}

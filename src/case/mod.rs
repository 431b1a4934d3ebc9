//! Case files: the TOML a user writes (`CaseFile`, deserialised with `deny_unknown_fields`) and
//! the validated [`Case`] the solver and the wavemaker work from (ripgrep's low-/high-level args
//! split). Every check names the field, the value and the allowed range ([`CaseError`]).
//!
//! Sections, one file each, each with a raw `…File` type and a validated type:
//!
//! | TOML | file | validated |
//! |---|---|---|
//! | `[flume]`, `[particles]`, `[numerics]`, `[output]`, `[run]` | [`flume`] | [`flume::Flume`] … |
//! | `[wavemaker]` | [`wavemaker`] | [`wavemaker::Wavemaker`] |
//! | `[[gauges]]` | [`gauges`] | [`gauges::Gauge`] |
//! | `[[vegetation]]` | [`vegetation`] | [`vegetation::Patch`] |

pub mod flume;
pub mod gauges;
pub mod limits;
pub mod vegetation;
pub mod wavemaker;

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A case-file value outside its allowed range (or otherwise unusable). Displays as
/// ``case field `wavemaker.tp` = -1: must be > 0``.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("case field `{field}` = {value}: {allowed}")]
pub struct CaseError {
    /// Dotted path of the field, e.g. `wavemaker.tp` or `gauges[2].x`.
    pub field: String,
    /// The offending value, as the user wrote it (or as it was computed from it).
    pub value: String,
    /// What is allowed, e.g. `must be > 0` or `must lie in [0.01, 10] m`.
    pub allowed: String,
}

impl CaseError {
    /// A new error for `field` holding `value`, with the allowed range `allowed`.
    pub fn new(field: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// `value` must be finite and strictly positive.
pub fn check_positive(field: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CaseError::new(field, value, "must be a finite number > 0"))
    }
}

/// `value` must be finite and in `[lo, hi]`; `unit` is appended to the message (may be empty).
pub fn check_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<f64, CaseError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        Err(CaseError::new(
            field,
            value,
            format!("must lie in [{lo}, {hi}]{unit}"),
        ))
    }
}

/// The case file as written (TOML). Unknown keys are errors.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// A name for the case (defaults to the file stem).
    #[serde(default)]
    pub name: Option<String>,
    /// The flume geometry.
    pub flume: flume::FlumeFile,
    /// Particle resolution.
    #[serde(default)]
    pub particles: flume::ParticlesFile,
    /// Numerical parameters of the SPH scheme.
    #[serde(default)]
    pub numerics: flume::NumericsFile,
    /// The piston wavemaker.
    pub wavemaker: wavemaker::WavemakerFile,
    /// Elevation and velocity gauges.
    #[serde(default)]
    pub gauges: Vec<gauges::GaugeFile>,
    /// Vegetation patches.
    #[serde(default)]
    pub vegetation: Vec<vegetation::PatchFile>,
    /// Outputs (gauge interval, snapshots).
    #[serde(default)]
    pub output: flume::OutputFile,
    /// Duration and run control.
    #[serde(default)]
    pub run: flume::RunFile,
    /// Directory that relative paths in the case (e.g. `wavemaker.table`) are resolved against;
    /// set by [`load`] to the case file's directory (not a TOML key).
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
}

/// A validated case: every field checked, derived quantities computed.
#[derive(Debug, Clone)]
pub struct Case {
    /// Case name.
    pub name: String,
    /// Flume geometry.
    pub flume: flume::Flume,
    /// Particles, numerics, outputs and run control.
    pub particles: flume::Particles,
    /// Numerical parameters.
    pub numerics: flume::Numerics,
    /// The wavemaker.
    pub wavemaker: wavemaker::Wavemaker,
    /// Gauges.
    pub gauges: Vec<gauges::Gauge>,
    /// Vegetation patches.
    pub vegetation: Vec<vegetation::Patch>,
    /// Outputs.
    pub output: flume::Output,
    /// Run control.
    pub run: flume::Run,
    /// What runs but badly ([`limits`]: a wave too short for dp, a gauge in the damping zone).
    pub warnings: Vec<String>,
}

/// Errors of [`load`]: the file cannot be read, is not valid TOML for a case, or a value is out
/// of range.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("cannot read case file {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// TOML syntax or an unknown/missing key.
    #[error("case file {path}: {message}")]
    Parse {
        /// The path.
        path: String,
        /// The parser's message (names the key and line).
        message: String,
    },
    /// A value is out of range.
    #[error("case file {path}: {source}")]
    Invalid {
        /// The path.
        path: String,
        /// The range error.
        source: CaseError,
    },
}

impl CaseFile {
    /// Parse a case from TOML text.
    pub fn from_toml(text: &str) -> Result<Self, toml::de::Error> {
        toml::from_str(text)
    }

    /// Validate every section; `default_name` is used when the file gives no `name`.
    pub fn validate(&self, default_name: &str) -> Result<Case, CaseError> {
        let flume = self.flume.validate()?;
        let numerics = self.numerics.validate()?;
        let particles = self.particles.validate(&flume, &numerics)?;
        let wavemaker = self
            .wavemaker
            .validate_in(flume.depth, self.base_dir.as_deref())?;
        // Incident conditions for Cd relations and effective heights: H and T for regular
        // waves, Hrms = Hm0/√2 and Tp for irregular seas (`Wavemaker::representative`).
        let (height_rms, period) = wavemaker.representative();
        let incident = vegetation::IncidentWaves { height_rms, period };
        let gauges = self
            .gauges
            .iter()
            .enumerate()
            .map(|(i, g)| g.validate(i, &flume, self.vegetation.len()))
            .collect::<Result<Vec<_>, _>>()?;
        let vegetation = self
            .vegetation
            .iter()
            .enumerate()
            .map(|(i, p)| p.validate(i, &flume, Some(incident)))
            .collect::<Result<Vec<_>, _>>()?;
        let output = self.output.validate()?;
        let run = self.run.validate()?;
        let mut case = Case {
            name: self
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            flume,
            particles,
            numerics,
            wavemaker,
            gauges,
            vegetation,
            output,
            run,
            warnings: Vec::new(),
        };
        case.warnings = limits::check(&case)?;
        Ok(case)
    }
}

/// Read, parse and validate a case file.
pub fn load(path: &Path) -> Result<Case, LoadError> {
    let p = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: p.clone(),
        source,
    })?;
    let mut file = CaseFile::from_toml(&text).map_err(|e| LoadError::Parse {
        path: p.clone(),
        message: e.to_string(),
    })?;
    file.base_dir = path.parent().map(Path::to_path_buf);
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "case".into());
    file.validate(&stem)
        .map_err(|source| LoadError::Invalid { path: p, source })
}

//! Wave analysis of saved surface-elevation records (never of particles).
//!
//! One file per tool, each following one stated reference (`docs/wave-theory.md` §8–§11):
//!
//! * [`welch`](mod@welch) — the Welch (1967) power spectral density, bit-for-bit the definition of
//!   `scipy.signal.welch(x, fs, window='hann', nperseg, noverlap, detrend='constant',
//!   scaling='density', return_onesided=True)`, plus Welch's equivalent degrees of freedom;
//! * [`moments`] — spectral moments by the rectangle rule (f = 0 excluded), Hm0, the mean periods,
//!   Tp three ways and a chi-square confidence interval of Hm0;
//! * [`zero_crossing`] — wave-by-wave statistics from zero up- (or down-) crossings;
//! * [`reflection`] — incident/reflected separation, Goda & Suzuki (1976) for two gauges and
//!   Mansard & Funke (1980) for three;
//! * [`decay`] — least-squares fits of the vegetation decay laws `H0/H = 1 + βx` (Dalrymple et al.
//!   1984; Mendez & Losada 2004) and `H = H0 e^(−k x)`;
//! * [`front`] — dam-break surge-front records `Z*(T*)`: interpolation, the front speed fitted
//!   over a range of `Z*`, and the lead of one record over another.
//!
//! Every fallible function returns [`AnalysisError`], whose message names the problem and the value.
//! All sums run in a fixed order, so results are bitwise reproducible whatever the thread count.

pub mod decay;
pub mod front;
pub mod harmonics;
pub mod moments;
pub mod reflection;
pub mod welch;
pub mod zero_crossing;

pub use welch::{welch, Spectrum, WelchPlan};

use moments::SpectralStats;
use zero_crossing::{Crossing, ZeroCrossingStats};

/// Options of a full record analysis ([`analyse`]); `None` picks the documented default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyseOptions {
    /// Welch segment length (default [`welch::default_nperseg`]).
    pub nperseg: Option<usize>,
    /// Welch overlap (default `nperseg / 2`).
    pub noverlap: Option<usize>,
    /// Lower band limit of the moments \[Hz\].
    pub fmin: Option<f64>,
    /// Upper band limit of the moments \[Hz\].
    pub fmax: Option<f64>,
    /// Confidence level of the Hm0 interval.
    pub confidence: f64,
    /// Up- or down-crossing waves.
    pub crossing: Crossing,
}

impl Default for AnalyseOptions {
    fn default() -> Self {
        Self {
            nperseg: None,
            noverlap: None,
            fmin: None,
            fmax: None,
            confidence: moments::DEFAULT_CONFIDENCE,
            crossing: Crossing::Up,
        }
    }
}

/// Spectral and wave-by-wave statistics of one record.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordAnalysis {
    /// The Welch spectrum.
    pub spectrum: Spectrum,
    /// Moments, Hm0 and its interval, periods.
    pub spectral: SpectralStats,
    /// The band actually used for the moments.
    pub band: moments::BandInfo,
    /// Zero-crossing statistics.
    pub waves: ZeroCrossingStats,
}

/// Analyse one record `x` sampled at `fs` \[Hz\]: Welch spectrum, moments and zero crossings — what
/// `meadow analyse` prints for each column.
pub fn analyse(x: &[f64], fs: f64, opts: &AnalyseOptions) -> Result<RecordAnalysis, AnalysisError> {
    let nperseg = match opts.nperseg {
        Some(n) => n,
        None => welch::default_nperseg(x.len())?,
    };
    let noverlap = opts.noverlap.unwrap_or(nperseg / 2);
    let spectrum = welch(x, fs, nperseg, noverlap)?;
    let (spectral, band) =
        SpectralStats::with_confidence(&spectrum, opts.fmin, opts.fmax, opts.confidence)?;
    let waves = zero_crossing::stats(x, 1.0 / fs, opts.crossing)?;
    Ok(RecordAnalysis {
        spectrum,
        spectral,
        band,
        waves,
    })
}

/// Everything that can go wrong in the analysis toolkit. Each variant carries the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The sampling frequency (or interval) is not a finite positive number.
    #[error("sampling `{name}` = {value}: must be a finite number > 0")]
    BadSampling {
        /// `fs` or `dt`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} of `{what}` is {value}: all samples must be finite")]
    NonFinite {
        /// Which series.
        what: String,
        /// Zero-based sample index.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// `nperseg` is zero or longer than the record.
    #[error("nperseg = {nperseg}: must lie in [2, {len}] (the record has {len} samples)")]
    NpersegOutOfRange {
        /// Requested segment length.
        nperseg: usize,
        /// Record length.
        len: usize,
    },
    /// `nperseg` below 2.
    #[error("nperseg = {0}: must be at least 2")]
    NpersegTooSmall(usize),
    /// `noverlap` is not smaller than `nperseg`.
    #[error("noverlap = {noverlap}: must be < nperseg = {nperseg}")]
    NoverlapOutOfRange {
        /// Requested overlap.
        noverlap: usize,
        /// Segment length.
        nperseg: usize,
    },
    /// The record is too short for the requested analysis.
    #[error("record of {len} samples is too short: {needed}")]
    TooShort {
        /// Record length.
        len: usize,
        /// What would be needed, in words.
        needed: String,
    },
    /// A frequency band limit is unusable.
    #[error("frequency band `{name}` = {value}: {allowed}")]
    BadBand {
        /// `fmin` or `fmax`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// No spectral bin with f > 0 lies in the band.
    #[error("no spectral bin with f > 0 in the band [{fmin}, {fmax}] Hz (bin width {df} Hz)")]
    EmptyBand {
        /// Lower band limit \[Hz\].
        fmin: f64,
        /// Upper band limit \[Hz\].
        fmax: f64,
        /// Bin width \[Hz\].
        df: f64,
    },
    /// The confidence level is not in (0, 1).
    #[error("confidence = {0}: must lie in (0, 1)")]
    BadConfidence(f64),
    /// The water depth is not a finite positive number.
    #[error("depth = {0} m: must be a finite number > 0")]
    BadDepth(f64),
    /// Wrong number of gauges for the separation methods.
    #[error(
        "{n} gauges given: reflection analysis needs 2 (Goda & Suzuki) or 3 (Mansard & Funke)"
    )]
    GaugeCount {
        /// Number of gauges (or positions) given.
        n: usize,
    },
    /// Two gauge positions coincide (or the positions are not finite).
    #[error("gauges {i} and {j} at x = {xi} m and x = {xj} m coincide: positions must be distinct and finite")]
    CoincidingGauges {
        /// First gauge index.
        i: usize,
        /// Second gauge index.
        j: usize,
        /// Its position.
        xi: f64,
        /// Its position.
        xj: f64,
    },
    /// Input series (or positions) of different lengths.
    #[error("length mismatch: {what} has {got} values, expected {expected}")]
    LengthMismatch {
        /// Which input.
        what: String,
        /// Its length.
        got: usize,
        /// The length expected.
        expected: usize,
    },
    /// Every bin in the band violates the spacing rules of the separation method.
    #[error(
        "gauge spacing {spacing} m leaves no valid bin in [{fmin}, {fmax}] Hz at depth {depth} m \
         ({excluded} bins excluded; {rule})"
    )]
    NoValidBins {
        /// The gauge spacings, as written.
        spacing: String,
        /// Band low limit \[Hz\].
        fmin: f64,
        /// Band high limit \[Hz\].
        fmax: f64,
        /// Depth \[m\].
        depth: f64,
        /// Bins excluded.
        excluded: usize,
        /// The rule applied.
        rule: String,
    },
    /// A single-frequency separation whose gauge array cannot tell incident from reflected.
    #[error(
        "gauges at x = {positions} m cannot separate incident and reflected waves of wavelength \
         {wavelength:.4} m: least-squares condition number {kappa:.1} > {max:.1} (Goda & Suzuki's \
         at spacing/L = 0.05); move a gauge so that no two are near a multiple of L/2 apart"
    )]
    IllConditionedArray {
        /// The positions, as written.
        positions: String,
        /// Wavelength at the analysed frequency \[m\].
        wavelength: f64,
        /// Condition number of the normal matrix.
        kappa: f64,
        /// Largest admitted.
        max: f64,
    },
    /// A wave height in a decay table is not positive (or not finite).
    #[error("height {index} = {value} m: decay fits need finite heights > 0")]
    BadHeight {
        /// Row index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A value asked of a record lies outside what the record covers.
    #[error("{what} = {value}: outside the record, which covers [{lo}, {hi}]")]
    NotCovered {
        /// What was asked (e.g. `T*`, `Z* level`).
        what: String,
        /// The value asked.
        value: f64,
        /// Smallest value the record covers.
        lo: f64,
        /// Largest value the record covers.
        hi: f64,
    },
    /// Too few points for a fit.
    #[error("{n} points: the decay fit needs at least {needed} with distinct x")]
    TooFewPoints {
        /// Points given.
        n: usize,
        /// Points needed.
        needed: usize,
    },
}

/// Check that every sample of `x` is finite; `what` names the series in the error.
pub fn check_finite(what: &str, x: &[f64]) -> Result<(), AnalysisError> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(AnalysisError::NonFinite {
            what: what.to_string(),
            index,
            value: x[index],
        }),
    }
}

/// Check a sampling frequency or interval (`name` is `fs` or `dt`).
pub fn check_sampling(name: &'static str, value: f64) -> Result<f64, AnalysisError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AnalysisError::BadSampling { name, value })
    }
}

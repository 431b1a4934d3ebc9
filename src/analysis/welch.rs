//! The Welch (1967) averaged-periodogram power spectral density, exactly as `scipy.signal.welch`
//! defines it (`docs/wave-theory.md` §8), and Welch's equivalent degrees of freedom.
//!
//! With the **periodic** Hann window `w[n] = 0.5 − 0.5 cos(2πn/N_s)` (scipy's
//! `get_window('hann', N_s, fftbins=True)`), step `N_s − noverlap` and
//! `K = ⌊(N − noverlap)/(N_s − noverlap)⌋` segments (leftover samples ignored):
//!
//! ```text
//! P(f_k) = (1/K) Σ_s |FFT(w · (seg_s − mean(seg_s)))_k|² / (fs Σ w²),  ×2 for 0 < f_k < fs/2
//! f_k = k fs / N_s,   k = 0 … ⌊N_s/2⌋
//! ```
//!
//! i.e. `detrend='constant'` (per-segment mean removal), `scaling='density'`,
//! `return_onesided=True`, `average='mean'`: the DC bin and (for even `N_s`) the Nyquist bin are not
//! doubled. The FFT is realfft's (sign `e^{−2πikn/N}`, as numpy); a [`WelchPlan`] holds the planned
//! transform, window and buffers so that repeated calls do not re-plan.

use super::{check_finite, check_sampling, AnalysisError};
use realfft::{RealFftPlanner, RealToComplex};
use std::f64::consts::PI;
use std::sync::Arc;

/// A one-sided power spectral density `s` [m²/Hz] at frequencies `f` \[Hz\] (`f[0] = 0`, uniform
/// spacing `fs/nperseg`), with the Welch parameters that produced it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Spectrum {
    /// Bin frequencies \[Hz\], `f[k] = k fs/nperseg`.
    pub f: Vec<f64>,
    /// One-sided PSD [unit²/Hz].
    pub s: Vec<f64>,
    /// Sampling frequency \[Hz\].
    pub fs: f64,
    /// Segment length.
    pub nperseg: usize,
    /// Overlap between segments.
    pub noverlap: usize,
    /// Number of averaged segments `K`.
    pub n_segments: usize,
    /// Welch's equivalent degrees of freedom of each interior bin ([`equivalent_dof`]).
    pub dof: f64,
}

impl Spectrum {
    /// Bin width `fs/nperseg` \[Hz\].
    pub fn df(&self) -> f64 {
        self.fs / self.nperseg as f64
    }
}

/// The periodic ("DFT-even", Harris 1978, Proc. IEEE 66(1) 51–83) Hann window of length `n`, as
/// scipy's `get_window('hann', n)` (`fftbins=True`): `w[j] = 0.5 − 0.5 cos(2πj/n)`.
pub fn hann_periodic(n: usize) -> Vec<f64> {
    (0..n)
        .map(|j| 0.5 - 0.5 * (2.0 * PI * j as f64 / n as f64).cos())
        .collect()
}

/// Number of Welch segments `⌊(N − noverlap)/(nperseg − noverlap)⌋` (scipy's count; leftover samples
/// after the last full segment are ignored).
pub fn segment_count(len: usize, nperseg: usize, noverlap: usize) -> usize {
    if len < nperseg || noverlap >= nperseg {
        return 0;
    }
    (len - noverlap) / (nperseg - noverlap)
}

/// Welch's equivalent degrees of freedom of an averaged, overlapped periodogram for a Gaussian
/// process whose spectrum is locally flat: Welch (1967, IEEE Trans. Audio Electroacoust. AU-15(2)
/// 70–73) gives the variance of the averaged estimate as `P²/K · [1 + 2 Σ (1 − m/K) ρ(m)²]`, and
/// `ν = 2 P²/Var` (the same "equivalent degrees of freedom" of WOSA in Percival & Walden 1993,
/// *Spectral Analysis for Physical Applications*; equation numbers not checked here):
///
/// ```text
/// ν = 2K / (1 + 2 Σ_{m=1}^{K−1} (1 − m/K) ρ(m)²),   ρ(m) = Σ_n w[n] w[n + m·step] / Σ_n w[n]²
/// ```
///
/// For the periodic Hann window at 50 % overlap `ρ(1) = 1/6` exactly and `ρ(m ≥ 2) = 0`, so
/// `ν = 2K / (1 + (1 − 1/K)/18)` (→ 36K/19 for large K). It holds for interior bins; the DC and
/// Nyquist bins are real and carry half as many.
pub fn equivalent_dof(window: &[f64], noverlap: usize, n_segments: usize) -> f64 {
    let n = window.len();
    if n_segments == 0 || noverlap >= n {
        return f64::NAN;
    }
    let step = n - noverlap;
    let sw2: f64 = window.iter().map(|w| w * w).sum();
    let k = n_segments as f64;
    let mut sum = 0.0;
    for m in 1..n_segments {
        let shift = m * step;
        if shift >= n {
            break;
        }
        let rho: f64 = (0..n - shift)
            .map(|j| window[j] * window[j + shift])
            .sum::<f64>()
            / sw2;
        sum += (1.0 - m as f64 / k) * rho * rho;
    }
    2.0 * k / (1.0 + 2.0 * sum)
}

/// A planned Welch estimator for one `(nperseg, noverlap)`: the real FFT plan, the window and the
/// work buffers. Reuse it across records of any length (and across gauges) to avoid re-planning.
pub struct WelchPlan {
    nperseg: usize,
    noverlap: usize,
    window: Vec<f64>,
    window_sq_sum: f64,
    fft: Arc<dyn RealToComplex<f64>>,
    input: Vec<f64>,
    output: Vec<realfft::num_complex::Complex<f64>>,
    scratch: Vec<realfft::num_complex::Complex<f64>>,
}

impl std::fmt::Debug for WelchPlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WelchPlan")
            .field("nperseg", &self.nperseg)
            .field("noverlap", &self.noverlap)
            .finish()
    }
}

impl WelchPlan {
    /// Plan a Welch estimator. `nperseg ≥ 2`, `noverlap < nperseg`.
    pub fn new(nperseg: usize, noverlap: usize) -> Result<Self, AnalysisError> {
        if nperseg < 2 {
            return Err(AnalysisError::NpersegTooSmall(nperseg));
        }
        if noverlap >= nperseg {
            return Err(AnalysisError::NoverlapOutOfRange { noverlap, nperseg });
        }
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(nperseg);
        let window = hann_periodic(nperseg);
        let window_sq_sum = window.iter().map(|w| w * w).sum();
        Ok(Self {
            nperseg,
            noverlap,
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            window,
            window_sq_sum,
            fft,
        })
    }

    /// Segment length.
    pub fn nperseg(&self) -> usize {
        self.nperseg
    }

    /// Overlap.
    pub fn noverlap(&self) -> usize {
        self.noverlap
    }

    /// The Welch PSD of `x` sampled at `fs` \[Hz\] (see the module doc for the definition).
    ///
    /// Errors: `fs` not finite and positive; a non-finite sample; `nperseg` longer than `x`.
    pub fn compute(&mut self, x: &[f64], fs: f64) -> Result<Spectrum, AnalysisError> {
        check_sampling("fs", fs)?;
        if self.nperseg > x.len() {
            return Err(AnalysisError::NpersegOutOfRange {
                nperseg: self.nperseg,
                len: x.len(),
            });
        }
        check_finite("record", x)?;
        let ns = self.nperseg;
        let step = ns - self.noverlap;
        let k = segment_count(x.len(), ns, self.noverlap);
        let nf = ns / 2 + 1;
        let mut acc = vec![0.0; nf];
        for seg in 0..k {
            let chunk = &x[seg * step..seg * step + ns];
            let mean = chunk.iter().sum::<f64>() / ns as f64;
            for ((dst, &v), &w) in self.input.iter_mut().zip(chunk).zip(&self.window) {
                *dst = w * (v - mean);
            }
            self.fft
                .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
                .expect("realfft buffers are sized by the plan");
            for (a, c) in acc.iter_mut().zip(&self.output) {
                *a += c.norm_sqr();
            }
        }
        let scale = 1.0 / (fs * self.window_sq_sum * k as f64);
        let has_nyquist = ns.is_multiple_of(2);
        let s: Vec<f64> = acc
            .iter()
            .enumerate()
            .map(|(j, &a)| {
                let one_sided = if j == 0 || (has_nyquist && j == nf - 1) {
                    1.0
                } else {
                    2.0
                };
                a * scale * one_sided
            })
            .collect();
        let f = (0..nf).map(|j| j as f64 * fs / ns as f64).collect();
        Ok(Spectrum {
            f,
            s,
            fs,
            nperseg: ns,
            noverlap: self.noverlap,
            n_segments: k,
            dof: equivalent_dof(&self.window, self.noverlap, k),
        })
    }
}

/// The Welch PSD of `x` sampled at `fs` \[Hz\] with Hann segments of `nperseg` samples overlapping by
/// `noverlap` (one-off convenience; plan a [`WelchPlan`] to analyse many records).
pub fn welch(
    x: &[f64],
    fs: f64,
    nperseg: usize,
    noverlap: usize,
) -> Result<Spectrum, AnalysisError> {
    if nperseg >= 2 && nperseg > x.len() {
        return Err(AnalysisError::NpersegOutOfRange {
            nperseg,
            len: x.len(),
        });
    }
    WelchPlan::new(nperseg, noverlap)?.compute(x, fs)
}

/// Largest segment length meadow picks by default.
pub const DEFAULT_NPERSEG_CAP: usize = 4096;
/// Smallest default segment length (below it the record is too short for a default choice).
pub const DEFAULT_NPERSEG_MIN: usize = 16;

/// meadow's default `nperseg` for a record of `len` samples: the largest power of two that gives at
/// least 8 segments at 50 % overlap (`N_s ≤ 2N/9`), capped at [`DEFAULT_NPERSEG_CAP`] = 4096.
///
/// Why: 8 half-overlapped Hann segments give ν ≈ 15 equivalent degrees of freedom per bin (a ±30 %
/// 90 % interval on each bin, much less on Hm0, which sums many bins); the cap keeps averaging
/// improving with record length once the resolution is fine enough — at the flume's typical 50–100 Hz
/// sampling 4096 samples give Δf = 0.012–0.024 Hz, i.e. 40–80 bins below a 1 Hz peak. Powers of two
/// keep the FFT on its fastest path. Error if the record is shorter than `9 · 16 / 2 = 72` samples.
pub fn default_nperseg(len: usize) -> Result<usize, AnalysisError> {
    let limit = 2 * len / 9;
    if limit < DEFAULT_NPERSEG_MIN {
        return Err(AnalysisError::TooShort {
            len,
            needed: format!(
                "the default nperseg needs at least 72 samples (8 segments of {DEFAULT_NPERSEG_MIN}); \
                 give nperseg explicitly"
            ),
        });
    }
    let mut n = DEFAULT_NPERSEG_MIN;
    while n * 2 <= limit && n * 2 <= DEFAULT_NPERSEG_CAP {
        n *= 2;
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parseval for one segment: `Σ_k P_k Δf = Σ (w x)² / Σ w²`, which for a cosine of amplitude
    /// `a` on an interior bin is `a²/2` exactly (the window's square has no component at twice the
    /// tone's frequency); the periodic Hann window leaks the tone into the two neighbouring bins
    /// with amplitude ratio 1/2 (its DFT is `[−1/4, 1/2, −1/4]`), i.e. power ratio 1/4.
    #[test]
    fn density_integrates_to_windowed_variance_for_a_pure_tone() {
        let n = 64;
        let a = 0.3;
        let fs = 8.0;
        let x: Vec<f64> = (0..n)
            .map(|j| a * (2.0 * PI * 8.0 * j as f64 / n as f64).cos())
            .collect();
        let sp = welch(&x, fs, n, 0).unwrap();
        let m0: f64 = sp.s.iter().sum::<f64>() * sp.df();
        assert!((m0 - a * a / 2.0).abs() < 1e-14, "{m0}");
        // The bin ratios of the Hann leakage: |W(±1)|/|W(0)| = 1/2 → power 1/4.
        assert!((sp.s[7] / sp.s[8] - 0.25).abs() < 1e-12);
        assert!((sp.s[9] / sp.s[8] - 0.25).abs() < 1e-12);
    }

    /// ρ(1) = 1/6 for the periodic Hann at 50 % overlap gives ν = 2K/(1 + (1 − 1/K)/18).
    #[test]
    fn hann_half_overlap_dof_closed_form() {
        let w = hann_periodic(256);
        for k in [1usize, 2, 8, 100] {
            let nu = equivalent_dof(&w, 128, k);
            let kf = k as f64;
            let expect = 2.0 * kf / (1.0 + (1.0 - 1.0 / kf) / 18.0);
            assert!(
                (nu - expect).abs() < 1e-12 * expect,
                "K={k}: {nu} vs {expect}"
            );
        }
        // No overlap: independent segments, ν = 2K.
        assert!((equivalent_dof(&w, 0, 5) - 10.0).abs() < 1e-12);
    }

    #[test]
    fn segment_count_matches_scipy_rule() {
        assert_eq!(segment_count(1000, 128, 64), 14);
        assert_eq!(segment_count(128, 128, 64), 1);
        assert_eq!(segment_count(100, 128, 64), 0);
        assert_eq!(segment_count(1000, 75, 30), 21);
    }

    #[test]
    fn default_nperseg_rule() {
        assert_eq!(default_nperseg(72).unwrap(), 16);
        assert_eq!(default_nperseg(9 * 512).unwrap(), 1024);
        assert_eq!(default_nperseg(9 * 512 - 1).unwrap(), 512);
        assert_eq!(default_nperseg(1_000_000).unwrap(), 4096);
        assert!(matches!(
            default_nperseg(71),
            Err(AnalysisError::TooShort { len: 71, .. })
        ));
    }
}

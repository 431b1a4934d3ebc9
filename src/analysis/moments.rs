//! Spectral moments and the parameters derived from them (`docs/wave-theory.md` §9).
//!
//! * Moments `m_n = ∫ f^n S(f) df` by the **rectangle rule** over the one-sided bins,
//!   `m_n = Σ_k f_k^n S_k Δf`, with the `f = 0` bin excluded and, optionally, only the bins with
//!   `fmin ≤ f_k ≤ fmax`. This is MHKiT's `frequency_moment` rule; wavespectra's tail term
//!   and WAFO's Simpson rule are not used.
//! * `Hm0 = 4√m0`, `Tm01 = m0/m1`, `Tm02 = √(m0/m2)`, `Tm−1,0 = m−1/m0`.
//! * Tp three ways: the discrete peak bin `1/f_k*`; the vertex of the parabola through the peak bin
//!   and its two neighbours (the three-point formula of wavespectra's `tps`, computed in f64; NaN when the peak is
//!   at an edge of the band or not a strict local maximum); and the S⁴-weighted period
//!   `Σ S⁴ / Σ f S⁴` (Young 1995, "The determination of confidence limits associated with estimates
//!   of the spectral peak frequency", Ocean Eng. 22(7) 669–686; WAFO's `Tp1`; equation number
//!   not checked here). The bin width cancels.
//! * A confidence interval of Hm0 from the chi-square distribution: `ν m̂0/m0 ~ χ²_ν` with ν
//!   Welch's equivalent degrees of freedom of the spectrum (see [`super::welch::equivalent_dof`];
//!   the chi-square interval of a smoothed spectral estimate, e.g. Jenkins & Watts 1968, *Spectral
//!   Analysis and its Applications*, and Bendat & Piersol 2010, *Random Data*, ch. 8; section
//!   numbers not checked here), so
//!   `Hm0 ∈ [Hm0 √(ν/χ²_{ν,(1+c)/2}), Hm0 √(ν/χ²_{ν,(1−c)/2})]`. The interval uses the per-bin ν,
//!   as spectral-analysis texts do; for Hm0, which sums many bins, it is conservative (wide).

use super::{AnalysisError, Spectrum};
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Default confidence level of the Hm0 interval.
pub const DEFAULT_CONFIDENCE: f64 = 0.90;

/// Spectral statistics of one record. Field names are the JSON keys of `meadow analyse --json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpectralStats {
    /// `m−1` [m² s].
    pub m_1: f64,
    /// `m0` \[m²\].
    pub m0: f64,
    /// `m1` [m²/s].
    pub m1: f64,
    /// `m2` [m²/s²].
    pub m2: f64,
    /// `m4` [m²/s⁴].
    pub m4: f64,
    /// `4√m0` \[m\].
    pub hm0: f64,
    /// Lower end of the Hm0 confidence interval \[m\].
    pub hm0_ci_low: f64,
    /// Upper end of the Hm0 confidence interval \[m\].
    pub hm0_ci_high: f64,
    /// Peak period of the discrete peak bin \[s\].
    pub tp: f64,
    /// Peak period of the three-point parabolic vertex \[s\] (NaN → `null` at an edge).
    pub tp_parabolic: f64,
    /// S⁴-weighted peak period (Young 1995) \[s\].
    pub tp_s4: f64,
    /// `m0/m1` \[s\].
    pub tm01: f64,
    /// `√(m0/m2)` \[s\].
    pub tm02: f64,
    /// `m−1/m0` (energy period) \[s\].
    pub tm_10: f64,
}

/// The band limits, confidence and degrees of freedom used for a [`SpectralStats`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BandInfo {
    /// Lowest bin frequency used \[Hz\].
    pub f_lo: f64,
    /// Highest bin frequency used \[Hz\].
    pub f_hi: f64,
    /// Number of bins used.
    pub n_bins: usize,
    /// Degrees of freedom of the interval.
    pub dof: f64,
    /// Confidence level of the interval.
    pub confidence: f64,
}

/// The band limits `[fmin, fmax]` with `None` meaning no limit (0 and ∞), checked: `fmin` finite
/// and ≥ 0, `fmax > fmin`. Errors name the offending limit and value.
pub fn band_limits(fmin: Option<f64>, fmax: Option<f64>) -> Result<(f64, f64), AnalysisError> {
    let lo = fmin.unwrap_or(0.0);
    let hi = fmax.unwrap_or(f64::INFINITY);
    if !(lo.is_finite() && lo >= 0.0) {
        return Err(AnalysisError::BadBand {
            name: "fmin",
            value: lo,
            allowed: "must be a finite number ≥ 0".into(),
        });
    }
    if hi.is_nan() || hi <= lo {
        return Err(AnalysisError::BadBand {
            name: "fmax",
            value: hi,
            allowed: format!("must be > fmin = {lo}"),
        });
    }
    Ok((lo, hi))
}

/// Indices of the bins with `f > 0` and `fmin ≤ f ≤ fmax` (`None` = no limit), after checking the
/// limits. Errors name the offending limit and value, or the empty band.
pub fn band_bins(
    f: &[f64],
    fmin: Option<f64>,
    fmax: Option<f64>,
) -> Result<Vec<usize>, AnalysisError> {
    let (lo, hi) = band_limits(fmin, fmax)?;
    let idx: Vec<usize> = (0..f.len())
        .filter(|&k| f[k] > 0.0 && f[k] >= lo && f[k] <= hi)
        .collect();
    if idx.is_empty() {
        let df = if f.len() > 1 { f[1] - f[0] } else { f64::NAN };
        return Err(AnalysisError::EmptyBand {
            fmin: lo,
            fmax: hi,
            df,
        });
    }
    Ok(idx)
}

/// Vertex abscissa of the parabola through `(f1,e1)`, `(f2,e2)`, `(f3,e3)` (wavespectra `tps`:
/// `q12 = (e1−e2)/(f1−f2)`, `q13 = (e1−e3)/(f1−f3)`, `qa = (q13−q12)/(f3−f2)`,
/// `f* = ((f1+f2) − q12/qa)/2`).
pub fn parabola_vertex(f1: f64, e1: f64, f2: f64, e2: f64, f3: f64, e3: f64) -> f64 {
    let q12 = (e1 - e2) / (f1 - f2);
    let q13 = (e1 - e3) / (f1 - f3);
    let qa = (q13 - q12) / (f3 - f2);
    ((f1 + f2) - q12 / qa) / 2.0
}

/// The `p` quantile of a chi-square distribution. statrs' `inverse_cdf` stops its search at a
/// relative accuracy of about 1e-5; a few Newton steps on its (accurate) CDF and PDF polish the
/// result to rounding level.
fn chi_square_quantile(chi: &ChiSquared, p: f64) -> f64 {
    use statrs::distribution::Continuous;
    let mut q = chi.inverse_cdf(p);
    for _ in 0..8 {
        let d = chi.pdf(q);
        if d <= 0.0 || d.is_nan() {
            break;
        }
        let step = (chi.cdf(q) - p) / d;
        q -= step;
        if step.abs() <= 1e-15 * q {
            break;
        }
    }
    q
}

/// The Hm0 confidence interval `[Hm0 √(ν/χ²_{ν,(1+c)/2}), Hm0 √(ν/χ²_{ν,(1−c)/2})]` at level
/// `confidence` with `dof` degrees of freedom (module doc). NaN bounds if `dof` is not positive.
pub fn hm0_interval(hm0: f64, dof: f64, confidence: f64) -> Result<(f64, f64), AnalysisError> {
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(AnalysisError::BadConfidence(confidence));
    }
    let Ok(chi) = ChiSquared::new(dof) else {
        return Ok((f64::NAN, f64::NAN));
    };
    let upper_q = chi_square_quantile(&chi, 0.5 * (1.0 + confidence));
    let lower_q = chi_square_quantile(&chi, 0.5 * (1.0 - confidence));
    Ok((hm0 * (dof / upper_q).sqrt(), hm0 * (dof / lower_q).sqrt()))
}

impl SpectralStats {
    /// Statistics of `spec` over the band `[fmin, fmax]` (`None` = unlimited; `f = 0` always
    /// excluded), with the Hm0 interval at the default 90 % confidence.
    pub fn from_spectrum(
        spec: &Spectrum,
        fmin: Option<f64>,
        fmax: Option<f64>,
    ) -> Result<Self, AnalysisError> {
        Self::with_confidence(spec, fmin, fmax, DEFAULT_CONFIDENCE).map(|(s, _)| s)
    }

    /// As [`Self::from_spectrum`] at a given confidence level in (0, 1); also returns the band used.
    pub fn with_confidence(
        spec: &Spectrum,
        fmin: Option<f64>,
        fmax: Option<f64>,
        confidence: f64,
    ) -> Result<(Self, BandInfo), AnalysisError> {
        if !(confidence > 0.0 && confidence < 1.0) {
            return Err(AnalysisError::BadConfidence(confidence));
        }
        let idx = band_bins(&spec.f, fmin, fmax)?;
        let df = spec.df();
        let (f, s) = (&spec.f, &spec.s);
        let (mut m_1, mut m0, mut m1, mut m2, mut m4) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for &k in &idx {
            let (fk, sk) = (f[k], s[k] * df);
            m_1 += sk / fk;
            m0 += sk;
            m1 += sk * fk;
            m2 += sk * fk * fk;
            m4 += sk * fk * fk * fk * fk;
        }
        // Discrete peak: first maximum in frequency order.
        let mut ip = 0;
        for (j, &k) in idx.iter().enumerate() {
            if s[k] > s[idx[ip]] {
                ip = j;
            }
        }
        let kp = idx[ip];
        let tp = 1.0 / f[kp];
        let tp_parabolic = if ip > 0 && ip + 1 < idx.len() {
            let (a, c) = (idx[ip - 1], idx[ip + 1]);
            if s[kp] > s[a] && s[kp] > s[c] {
                1.0 / parabola_vertex(f[a], s[a], f[kp], s[kp], f[c], s[c])
            } else {
                f64::NAN
            }
        } else {
            f64::NAN
        };
        // S⁴ weighting, normalised by the peak to avoid under/overflow (the ratio is unchanged).
        let smax = s[kp];
        let (mut num, mut den) = (0.0, 0.0);
        for &k in &idx {
            let r = s[k] / smax;
            let w = r * r * r * r;
            num += w;
            den += w * f[k];
        }
        let tp_s4 = if smax > 0.0 { num / den } else { f64::NAN };
        let hm0 = 4.0 * m0.sqrt();
        let (hm0_ci_low, hm0_ci_high) = hm0_interval(hm0, spec.dof, confidence)?;
        let stats = SpectralStats {
            m_1,
            m0,
            m1,
            m2,
            m4,
            hm0,
            hm0_ci_low,
            hm0_ci_high,
            tp,
            tp_parabolic,
            tp_s4,
            tm01: m0 / m1,
            tm02: (m0 / m2).sqrt(),
            tm_10: m_1 / m0,
        };
        let band = BandInfo {
            f_lo: f[idx[0]],
            f_hi: f[idx[idx.len() - 1]],
            n_bins: idx.len(),
            dof: spec.dof,
            confidence,
        };
        Ok((stats, band))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectrum(f: Vec<f64>, s: Vec<f64>, dof: f64) -> Spectrum {
        let nperseg = 2 * (f.len() - 1);
        let fs = f[1] * nperseg as f64;
        Spectrum {
            f,
            s,
            fs,
            nperseg,
            noverlap: 0,
            n_segments: 1,
            dof,
        }
    }

    /// Moments of a hand-made spectrum against the rectangle-rule sums written out by hand.
    #[test]
    fn rectangle_rule_by_hand() {
        let f = vec![0.0, 0.5, 1.0, 1.5, 2.0];
        let s = vec![9.0, 1.0, 4.0, 2.0, 0.0];
        let st = SpectralStats::from_spectrum(&spectrum(f, s, 2.0), None, None).unwrap();
        // Δf = 0.5; DC (9.0) excluded.
        assert_eq!(st.m0, 0.5 * (1.0 + 4.0 + 2.0));
        assert_eq!(st.m_1, 0.5 * (1.0 / 0.5 + 4.0 / 1.0 + 2.0 / 1.5));
        assert_eq!(st.m1, 0.5 * (0.5 + 4.0 + 3.0));
        assert_eq!(st.tp, 1.0);
        // Parabola through (0.5,1), (1,4), (1.5,2): vertex at 1 + 0.5·(1−2)/(2(1−8+2)) = 1.05.
        assert!((1.0 / st.tp_parabolic - 1.05).abs() < 1e-14);
        // S⁴: (1 + 256 + 16)/(0.5 + 256 + 24).
        assert!((st.tp_s4 - 273.0 / 280.5).abs() < 1e-14);
    }

    /// A parabolic peak sampled exactly has its vertex recovered exactly.
    #[test]
    fn parabola_vertex_exact() {
        let c = 0.6137;
        let e = |f: f64| 3.0 - 7.0 * (f - c) * (f - c);
        let v = parabola_vertex(0.5, e(0.5), 0.6, e(0.6), 0.7, e(0.7));
        assert!((v - c).abs() < 1e-13, "{v}");
    }

    /// Peak at the band edge → NaN parabolic Tp (and `null` in JSON).
    #[test]
    fn parabolic_tp_nan_at_edge() {
        let f = vec![0.0, 0.5, 1.0, 1.5];
        let s = vec![0.0, 5.0, 4.0, 2.0];
        let st = SpectralStats::from_spectrum(&spectrum(f, s, 2.0), None, None).unwrap();
        assert!(st.tp_parabolic.is_nan());
        assert_eq!(st.tp, 2.0);
    }

    /// ν = 2: `χ²_{2,p} = −2 ln(1 − p)` in closed form.
    #[test]
    fn chi_square_interval_two_dof_closed_form() {
        let (lo, hi) = hm0_interval(1.0, 2.0, 0.9).unwrap();
        let q_hi = -2.0 * (1.0f64 - 0.95).ln();
        let q_lo = -2.0 * (1.0f64 - 0.05).ln();
        assert!((lo - (2.0 / q_hi).sqrt()).abs() < 1e-13, "{lo}");
        assert!((hi - (2.0 / q_lo).sqrt()).abs() < 1e-12, "{hi}");
    }

    #[test]
    fn bad_band_and_confidence_are_named() {
        let sp = spectrum(vec![0.0, 0.5, 1.0], vec![0.0, 1.0, 1.0], 2.0);
        let e = SpectralStats::from_spectrum(&sp, Some(-1.0), None).unwrap_err();
        assert!(
            e.to_string().contains("fmin") && e.to_string().contains("-1"),
            "{e}"
        );
        let e = SpectralStats::from_spectrum(&sp, Some(0.7), Some(0.8)).unwrap_err();
        assert!(matches!(e, AnalysisError::EmptyBand { .. }), "{e}");
        let e = SpectralStats::with_confidence(&sp, None, None, 1.5).unwrap_err();
        assert!(e.to_string().contains("1.5"), "{e}");
    }
}

//! Incident/reflected wave separation from fixed gauges in a flume
//! (`docs/wave-theory.md` §11).
//!
//! Per Fourier bin the gauge records are modelled as
//! `η_p = Re{(Z_I e^{−ik x_p} + Z_R e^{+ik x_p}) e^{iωt}}`, positions measured from the first
//! gauge, `k` from linear dispersion ([`crate::theory::dispersion::wavenumber`]). The complex
//! amplitudes come from a **full-record FFT with no window** (realfft, the `e^{−iωt}`-kernel forward
//! transform of numpy): `B_p = 2 X_p[k]/N` is exactly the bracket above, so the incident wave is
//! the `e^{−ikx}` term. The published closed forms are written for the opposite Fourier sign
//! (`e^{−iωt}` time dependence), under which incident and reflected swap; the forms below are those
//! rewritten for ours (checked against a generic least-squares solve in the tests).
//!
//! * **Goda & Suzuki (1976)**, Proc. 15th ICCE, two gauges, `β = k Δl`:
//!   `Z_I = (B1 e^{iβ} − B2)/(2i sin β)`, `Z_R = (B2 − B1 e^{−iβ})/(2i sin β)`. Their validity
//!   range `0.05 ≤ Δl/L ≤ 0.45` is applied bin by bin.
//! * **Mansard & Funke (1980)**, Proc. 17th ICCE, three gauges, least squares: with `b = k x12`,
//!   `c = k x13`, `D = 2[sin²b + sin²c + sin²(c−b)]`, `R1 = sin²b + sin²c`, `Q1 = sin b cos b +
//!   sin c cos c`, `R2 = sin c sin(c−b)`, `Q2 = sin c cos(c−b) − 2 sin b`, `R3 = −sin b sin(c−b)`,
//!   `Q3 = sin b cos(c−b) − 2 sin c`: `Z_I = Σ B_p (R_p − iQ_p)/D`, `Z_R = Σ B_p (R_p + iQ_p)/D`.
//!   Mansard & Funke's spacing advice (`x12 ≈ L/10`, `L/6 < x13 < L/3`, …) is for one design
//!   frequency; per bin meadow applies the rule that reduces to Goda & Suzuki's for two gauges:
//!   the least-squares normal matrix `[[n, s],[s̄, n]]`, `s = Σ_p e^{2ik x_p}`, must have condition
//!   number `(n + |s|)/(n − |s|)` at most its value at `Δl/L = 0.05` for two gauges,
//!   `(1 + cos 0.1π)/(1 − cos 0.1π) ≈ 39.9` (for two gauges `|s| = 2|cos β|`, so the rule is
//!   exactly `|sin β| ≥ sin 0.1π`). It excludes the singular spacings (`D = 0`) and their
//!   neighbourhoods.
//!
//! Only bins with `0 < f < fs/2` inside `[fmin, fmax]` are analysed; the Nyquist bin is left out
//! (its phase is undefined). Spectra are `S = |Z|²/(2Δf)` with `Δf = 1/(N dt)`, heights
//! `Hm0 = 4√(Σ|Z|²/2)` over the bins used, `Kr = Hm0,R/Hm0,I`.

use super::{check_finite, check_sampling, AnalysisError};
use crate::theory::dispersion::wavenumber;
use realfft::num_complex::Complex64;
use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// The separation method (chosen by the number of gauges).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Method {
    /// Goda & Suzuki (1976), two gauges.
    #[serde(rename = "goda-suzuki-1976")]
    GodaSuzuki,
    /// Mansard & Funke (1980), three gauges.
    #[serde(rename = "mansard-funke-1980")]
    MansardFunke,
}

impl Method {
    /// The name used in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Method::GodaSuzuki => "goda-suzuki-1976",
            Method::MansardFunke => "mansard-funke-1980",
        }
    }
}

/// Lower limit of Goda & Suzuki's `Δl/L` range.
pub const GS_MIN_SPACING: f64 = 0.05;
/// Upper limit of Goda & Suzuki's `Δl/L` range.
pub const GS_MAX_SPACING: f64 = 0.45;

/// Largest admitted condition number of the least-squares normal matrix (module doc).
pub fn max_condition() -> f64 {
    let c = (2.0 * PI * GS_MIN_SPACING).cos();
    (1.0 + c) / (1.0 - c)
}

/// The result of a separation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Reflection {
    /// Method used.
    pub method: Method,
    /// Frequencies of the bins used \[Hz\].
    pub f: Vec<f64>,
    /// Incident spectrum at `f` [m²/Hz].
    pub s_incident: Vec<f64>,
    /// Reflected spectrum at `f` [m²/Hz].
    pub s_reflected: Vec<f64>,
    /// Complex incident amplitudes at `f` (at the first gauge) \[m\].
    #[serde(skip)]
    pub z_incident: Vec<Complex64>,
    /// Complex reflected amplitudes at `f` (at the first gauge) \[m\].
    #[serde(skip)]
    pub z_reflected: Vec<Complex64>,
    /// `4√(Σ|Z_I|²/2)` \[m\].
    pub hm0_incident: f64,
    /// `4√(Σ|Z_R|²/2)` \[m\].
    pub hm0_reflected: f64,
    /// `Hm0,R / Hm0,I`.
    pub kr: f64,
    /// Bins in the band that satisfied the spacing rule.
    pub n_bins_used: usize,
    /// Bins in the band that the spacing rule excluded.
    pub n_bins_excluded: usize,
    /// Bin width `1/(N dt)` \[Hz\].
    pub df: f64,
}

/// Check the gauge positions: 2 or 3, finite, pairwise distinct.
fn check_positions(x: &[f64]) -> Result<Method, AnalysisError> {
    let method = match x.len() {
        2 => Method::GodaSuzuki,
        3 => Method::MansardFunke,
        n => return Err(AnalysisError::GaugeCount { n }),
    };
    check_distinct(x)?;
    Ok(method)
}

/// Gauge positions finite and pairwise distinct.
fn check_distinct(x: &[f64]) -> Result<(), AnalysisError> {
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let scale = x[i].abs().max(x[j].abs()).max(1.0);
            if !x[i].is_finite() || !x[j].is_finite() || (x[i] - x[j]).abs() <= 1e-12 * scale {
                return Err(AnalysisError::CoincidingGauges {
                    i,
                    j,
                    xi: x[i],
                    xj: x[j],
                });
            }
        }
    }
    Ok(())
}

/// One record per gauge, all of the same length and finite; returns the length.
fn check_records(eta: &[&[f64]], gauges: usize) -> Result<usize, AnalysisError> {
    if eta.len() != gauges {
        return Err(AnalysisError::LengthMismatch {
            what: "gauge records".into(),
            got: eta.len(),
            expected: gauges,
        });
    }
    let n = eta[0].len();
    for (p, e) in eta.iter().enumerate() {
        if e.len() != n {
            return Err(AnalysisError::LengthMismatch {
                what: format!("gauge {p} record"),
                got: e.len(),
                expected: n,
            });
        }
        check_finite(&format!("gauge {p}"), e)?;
    }
    Ok(n)
}

/// Separate the incident and reflected waves recorded by gauges `eta[p]` at positions `x[p]` \[m\]
/// (2 gauges: Goda & Suzuki; 3: Mansard & Funke), in depth `depth` \[m\], sampled every `dt` \[s\],
/// over the band `[fmin, fmax]` Hz (`None` = unlimited).
///
/// Errors name the value: depth ≤ 0, `dt` ≤ 0, not 2 or 3 gauges, coinciding gauges, records of
/// different lengths or with non-finite samples, an empty band, and a spacing that leaves no bin
/// satisfying the rule of the module doc.
pub fn separate(
    eta: &[&[f64]],
    x: &[f64],
    depth: f64,
    dt: f64,
    fmin: Option<f64>,
    fmax: Option<f64>,
) -> Result<Reflection, AnalysisError> {
    if !(depth.is_finite() && depth > 0.0) {
        return Err(AnalysisError::BadDepth(depth));
    }
    check_sampling("dt", dt)?;
    let method = check_positions(x)?;
    let n = check_records(eta, x.len())?;
    if n < 4 {
        return Err(AnalysisError::TooShort {
            len: n,
            needed: "at least 4 samples".into(),
        });
    }
    let df = 1.0 / (n as f64 * dt);
    let (lo, hi) = super::moments::band_limits(fmin, fmax)?;
    // Interior bins 0 < k < N/2 within the band.
    let bins: Vec<usize> = (1..n.div_ceil(2))
        .filter(|&k| {
            let f = k as f64 * df;
            f >= lo && f <= hi
        })
        .collect();
    if bins.is_empty() {
        return Err(AnalysisError::EmptyBand {
            fmin: lo,
            fmax: hi,
            df,
        });
    }
    // Full-record FFT, no window: B_p[k] = 2 X_p[k] / N.
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input = fft.make_input_vec();
    let mut scratch = fft.make_scratch_vec();
    let mut spectra = Vec::with_capacity(eta.len());
    for e in eta {
        input.copy_from_slice(e);
        let mut out = fft.make_output_vec();
        fft.process_with_scratch(&mut input, &mut out, &mut scratch)
            .expect("realfft buffers are sized by the plan");
        let scale = 2.0 / n as f64;
        spectra.push(out.into_iter().map(|c| c * scale).collect::<Vec<_>>());
    }
    let rel: Vec<f64> = x.iter().map(|&xp| xp - x[0]).collect();
    let kappa_max = max_condition();
    let mut res = Reflection {
        method,
        f: Vec::new(),
        s_incident: Vec::new(),
        s_reflected: Vec::new(),
        z_incident: Vec::new(),
        z_reflected: Vec::new(),
        hm0_incident: f64::NAN,
        hm0_reflected: f64::NAN,
        kr: f64::NAN,
        n_bins_used: 0,
        n_bins_excluded: 0,
        df,
    };
    let (mut e_i, mut e_r) = (0.0, 0.0);
    for &kb in &bins {
        let f = kb as f64 * df;
        let k = wavenumber(2.0 * PI * f, depth);
        let b: Vec<Complex64> = spectra.iter().map(|s| s[kb]).collect();
        let pair = match method {
            Method::GodaSuzuki => goda_suzuki(k, rel[1], b[0], b[1]),
            Method::MansardFunke => mansard_funke(k, rel[1], rel[2], &b, kappa_max),
        };
        let Some((zi, zr)) = pair else {
            res.n_bins_excluded += 1;
            continue;
        };
        e_i += zi.norm_sqr() / 2.0;
        e_r += zr.norm_sqr() / 2.0;
        res.f.push(f);
        res.s_incident.push(zi.norm_sqr() / (2.0 * df));
        res.s_reflected.push(zr.norm_sqr() / (2.0 * df));
        res.z_incident.push(zi);
        res.z_reflected.push(zr);
        res.n_bins_used += 1;
    }
    if res.n_bins_used == 0 {
        let spacing = rel[1..]
            .iter()
            .map(|d| format!("{d}"))
            .collect::<Vec<_>>()
            .join(", ");
        let rule = match method {
            Method::GodaSuzuki => "Goda & Suzuki need 0.05 ≤ Δl/L ≤ 0.45".to_string(),
            Method::MansardFunke => format!(
                "least-squares condition number must be ≤ {:.1} (Goda & Suzuki's at Δl/L = 0.05)",
                kappa_max
            ),
        };
        return Err(AnalysisError::NoValidBins {
            spacing,
            fmin: bins[0] as f64 * df,
            fmax: bins[bins.len() - 1] as f64 * df,
            depth,
            excluded: res.n_bins_excluded,
            rule,
        });
    }
    res.hm0_incident = 4.0 * e_i.sqrt();
    res.hm0_reflected = 4.0 * e_r.sqrt();
    res.kr = res.hm0_reflected / res.hm0_incident;
    Ok(res)
}

/// Incident and reflected complex amplitudes of a **regular** wave of period `period` \[s\]
/// recorded by any number (≥ 2) of gauges at `x[p]` \[m\], in depth `depth` \[m\], sampled every
/// `dt` \[s\].
///
/// The amplitude of the fundamental at each gauge is a direct DFT at `ω = 2π/T` over the
/// largest whole number of periods in the record, `B_p = (2/N) Σ_n η_p[n] e^{−iω n dt}` (no
/// window: over whole periods the fundamental is exactly on a bin). The model is the one of the
/// module doc, `B_p = Z_I e^{−ik(x_p − x_0)} + Z_R e^{+ik(x_p − x_0)}`, `k` from linear dispersion,
/// solved in the least-squares sense as Mansard & Funke (1980) do for three gauges; for two or
/// three gauges this is their solution (and Goda & Suzuki's for two), for more it is the same
/// estimator with more equations. With `A = [e^{−ikx_p}, e^{+ikx_p}]` the normal matrix is
/// `[[n, s], [s̄, n]]`, `s = Σ e^{2ikx_p}`, and
/// `Z_I = (n u_1 − s u_2)/(n² − |s|²)`, `Z_R = (n u_2 − s̄ u_1)/(n² − |s|²)` with
/// `u_1 = Σ e^{+ikx_p} B_p`, `u_2 = Σ e^{−ikx_p} B_p`. The array must pass the condition rule of
/// the module doc ([`max_condition`]), else an error names the positions and the wavelength.
///
/// Used where a partial standing wave (a reflection from the far end) modulates the local height
/// along the flume: `2|Z_I|` is the progressive wave's height, free of the `L/2` modulation. An
/// incident wave that decays across the array is returned at about the array's centre when the
/// array is symmetric (first order in the decay over the array).
///
/// Returns `(Z_I, Z_R)` referred to `x[0]`.
pub fn separate_regular(
    eta: &[&[f64]],
    x: &[f64],
    depth: f64,
    dt: f64,
    period: f64,
) -> Result<(Complex64, Complex64), AnalysisError> {
    if !(depth.is_finite() && depth > 0.0) {
        return Err(AnalysisError::BadDepth(depth));
    }
    check_sampling("dt", dt)?;
    check_sampling("period", period)?;
    if x.len() < 2 {
        return Err(AnalysisError::GaugeCount { n: x.len() });
    }
    check_distinct(x)?;
    let len = check_records(eta, x.len())?;
    let periods = (len as f64 * dt / period).floor();
    let n = ((periods * period / dt).round() as usize).min(len);
    if periods < 1.0 || n < 4 {
        return Err(AnalysisError::TooShort {
            len,
            needed: format!("at least one wave period ({period} s) of samples at dt = {dt} s"),
        });
    }
    let omega = 2.0 * PI / period;
    let k = wavenumber(omega, depth);
    let b: Vec<Complex64> = eta
        .iter()
        .map(|e| {
            let mean = e[..n].iter().sum::<f64>() / n as f64;
            let mut acc = Complex64::new(0.0, 0.0);
            for (i, v) in e[..n].iter().enumerate() {
                acc += Complex64::from_polar(v - mean, -omega * i as f64 * dt);
            }
            acc * (2.0 / n as f64)
        })
        .collect();
    let np = x.len() as f64;
    let mut s = Complex64::new(0.0, 0.0);
    let (mut u1, mut u2) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
    for (p, &xp) in x.iter().enumerate() {
        let kx = k * (xp - x[0]);
        s += Complex64::from_polar(1.0, 2.0 * kx);
        u1 += Complex64::from_polar(1.0, kx) * b[p];
        u2 += Complex64::from_polar(1.0, -kx) * b[p];
    }
    let kappa = (np + s.norm()) / (np - s.norm());
    if kappa.is_nan() || kappa > max_condition() {
        return Err(AnalysisError::IllConditionedArray {
            positions: x
                .iter()
                .map(|v| format!("{v}"))
                .collect::<Vec<_>>()
                .join(", "),
            wavelength: 2.0 * PI / k,
            kappa,
            max: max_condition(),
        });
    }
    let det = np * np - s.norm_sqr();
    let zi = (u1 * np - s * u2) / det;
    let zr = (u2 * np - s.conj() * u1) / det;
    Ok((zi, zr))
}

/// Goda & Suzuki (1976) for one bin, or `None` outside `0.05 ≤ |Δl|/L ≤ 0.45`.
fn goda_suzuki(k: f64, dl: f64, b1: Complex64, b2: Complex64) -> Option<(Complex64, Complex64)> {
    let ratio = (k * dl).abs() / (2.0 * PI);
    if !(GS_MIN_SPACING..=GS_MAX_SPACING).contains(&ratio) {
        return None;
    }
    let beta = k * dl;
    let denom = Complex64::new(0.0, 2.0 * beta.sin());
    let e = Complex64::from_polar(1.0, beta);
    let zi = (b1 * e - b2) / denom;
    let zr = (b2 - b1 * e.conj()) / denom;
    Some((zi, zr))
}

/// Mansard & Funke (1980) for one bin (numpy sign convention), or `None` if the normal matrix is
/// too ill-conditioned (module doc).
fn mansard_funke(
    k: f64,
    x12: f64,
    x13: f64,
    b: &[Complex64],
    kappa_max: f64,
) -> Option<(Complex64, Complex64)> {
    let s = Complex64::new(1.0, 0.0)
        + Complex64::from_polar(1.0, 2.0 * k * x12)
        + Complex64::from_polar(1.0, 2.0 * k * x13);
    let kappa = (3.0 + s.norm()) / (3.0 - s.norm());
    if kappa.is_nan() || kappa > kappa_max {
        return None;
    }
    let (bb, cc) = (k * x12, k * x13);
    let (sb, cb, sc, ccos) = (bb.sin(), bb.cos(), cc.sin(), cc.cos());
    let (scb, ccb) = ((cc - bb).sin(), (cc - bb).cos());
    let d = 2.0 * (sb * sb + sc * sc + scb * scb);
    let r = [sb * sb + sc * sc, sc * scb, -sb * scb];
    let q = [
        sb * cb + sc * ccos,
        sc * ccb - 2.0 * sb,
        sb * ccb - 2.0 * sc,
    ];
    let mut zi = Complex64::new(0.0, 0.0);
    let mut zr = Complex64::new(0.0, 0.0);
    for p in 0..3 {
        zi += b[p] * Complex64::new(r[p], -q[p]) / d;
        zr += b[p] * Complex64::new(r[p], q[p]) / d;
    }
    Some((zi, zr))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn condition_rule_equals_goda_suzuki_range_for_two_gauges() {
        // |s| = 2|cos β| for two gauges; κ = (2 + |s|)/(2 − |s|) equals κ_max at Δl/L = 0.05.
        let beta = 2.0 * PI * 0.05;
        let s = 2.0 * beta.cos().abs();
        assert!(((2.0 + s) / (2.0 - s) - max_condition()).abs() < 1e-9 * max_condition());
    }

    /// Synthetic partial standing wave: incident H 0.08 m, reflected 0.1 of it with a phase,
    /// plus a 2nd harmonic (off-frequency, so it must not leak into the fundamental).
    fn synthetic(
        x: &[f64],
        zi: Complex64,
        zr: Complex64,
        period: f64,
        depth: f64,
        dt: f64,
        n: usize,
    ) -> Vec<Vec<f64>> {
        let w = 2.0 * PI / period;
        let k = wavenumber(w, depth);
        x.iter()
            .map(|&xp| {
                (0..n)
                    .map(|i| {
                        let t = i as f64 * dt;
                        let z = zi * Complex64::from_polar(1.0, -k * (xp - x[0]))
                            + zr * Complex64::from_polar(1.0, k * (xp - x[0]));
                        (z * Complex64::from_polar(1.0, w * t)).re
                            + 0.004 * (2.0 * w * t - 2.0 * k * xp).cos()
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn regular_separation_recovers_incident_and_reflected_amplitudes() {
        let (period, depth, dt) = (1.6, 0.4, 0.02);
        let zi = Complex64::from_polar(0.04, 0.3);
        let zr = Complex64::from_polar(0.004, -1.1);
        // 25.3 periods of record: the DFT must use whole periods only.
        let n = (25.3 * period / dt) as usize;
        for x in [
            vec![3.0, 3.7],
            vec![2.65, 3.0, 3.35],
            vec![2.0, 2.4, 3.1, 3.9, 4.6],
        ] {
            let rec = synthetic(&x, zi, zr, period, depth, dt, n);
            let refs: Vec<&[f64]> = rec.iter().map(|v| v.as_slice()).collect();
            let (gi, gr) = separate_regular(&refs, &x, depth, dt, period).unwrap();
            assert!((gi - zi).norm() < 1e-3 * zi.norm(), "{x:?}: {gi} vs {zi}");
            assert!((gr - zr).norm() < 1e-2 * zr.norm(), "{x:?}: {gr} vs {zr}");
        }
        // Gauges half a wavelength apart cannot separate: the error says so.
        let l = 2.0 * PI / wavenumber(2.0 * PI / period, depth);
        let x = [3.0, 3.0 + l / 2.0];
        let rec = synthetic(&x, zi, zr, period, depth, dt, n);
        let refs: Vec<&[f64]> = rec.iter().map(|v| v.as_slice()).collect();
        let e = separate_regular(&refs, &x, depth, dt, period).unwrap_err();
        assert!(e.to_string().contains("condition number"), "{e}");
        assert!(matches!(
            separate_regular(&refs[..1], &x[..1], depth, dt, period),
            Err(AnalysisError::GaugeCount { n: 1 })
        ));
    }

    #[test]
    fn positions_checked() {
        assert!(matches!(
            check_positions(&[1.0]),
            Err(AnalysisError::GaugeCount { n: 1 })
        ));
        let e = check_positions(&[0.0, 0.5, 0.5]).unwrap_err();
        assert!(
            e.to_string().contains("0.5") && e.to_string().contains("coincide"),
            "{e}"
        );
        assert_eq!(check_positions(&[0.0, 0.3]).unwrap(), Method::GodaSuzuki);
    }
}

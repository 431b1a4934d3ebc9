//! Amplitudes of given frequencies in a record by a direct discrete Fourier sum.
//!
//! * [`harmonic`]: the n-th harmonic of a regular wave of known period — the sum over the largest
//!   whole number of periods inside the record, so that the harmonic falls exactly on a DFT bin
//!   and leaks nowhere (`a = 2|Σ (η − η̄) e^{−iωt}|/N`, ω = 2πn/T, η̄ the record's mean over the
//!   same samples).
//! * [`lines`]: complex amplitudes `A_j = (2/N) Σ (η(t_i) − η̄) e^{−iω_j t_i}` of a record at
//!   given angular frequencies, on the record's own clock `t_i` (phases relative to t = 0, not to
//!   the first sample). Exact for frequencies on the record's bins, i.e. when the record spans a
//!   whole number of their common period.
//!
//! Both sums run in index order, so the results are bitwise reproducible.

use realfft::num_complex::Complex64;
use std::f64::consts::PI;

/// Amplitude of the `order`-th harmonic (frequency `order/period`) of the regular-wave record `x`
/// sampled at `fs` Hz from t = 0 (module doc). `x` must hold at least one period.
pub fn harmonic(x: &[f64], fs: f64, period: f64, order: u32) -> f64 {
    let n_per = ((x.len() as f64 / fs) / period).floor();
    let n = ((n_per * period * fs).round() as usize).min(x.len());
    let mean = x[..n].iter().sum::<f64>() / n as f64;
    let w = 2.0 * PI * f64::from(order) / period;
    let (mut c, mut s) = (0.0, 0.0);
    for (i, v) in x[..n].iter().enumerate() {
        let t = i as f64 / fs;
        c += (v - mean) * (w * t).cos();
        s += (v - mean) * (w * t).sin();
    }
    2.0 * (c * c + s * s).sqrt() / n as f64
}

/// Complex amplitudes of `eta` (samples at times `t`, same length) at the angular frequencies
/// `omega` [rad/s] (module doc), the mean of `eta` removed first.
pub fn lines(eta: &[f64], t: &[f64], omega: &[f64]) -> Vec<Complex64> {
    let n = eta.len().min(t.len());
    let mean = eta[..n].iter().sum::<f64>() / n as f64;
    omega
        .iter()
        .map(|&w| {
            let mut s = Complex64::new(0.0, 0.0);
            for i in 0..n {
                s += (eta[i] - mean) * Complex64::from_polar(1.0, -w * t[i]);
            }
            s * (2.0 / n as f64)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record of two harmonics plus a mean gives each amplitude back, whatever the phase.
    #[test]
    fn harmonics_of_a_two_component_record() {
        let fs = 25.0;
        let x: Vec<f64> = (0..1012)
            .map(|i| {
                let t = i as f64 / fs;
                0.3 + 0.05 * (PI * t + 0.4).cos() + 0.004 * (2.0 * PI * t - 1.0).cos()
            })
            .collect();
        assert!((harmonic(&x, fs, 2.0, 1) - 0.05).abs() < 1e-12);
        assert!((harmonic(&x, fs, 2.0, 2) - 0.004).abs() < 1e-12);
    }

    /// Complex amplitudes on the record's clock: phase relative to t = 0.
    #[test]
    fn line_phases_are_on_the_record_clock() {
        let t: Vec<f64> = (0..400).map(|i| 10.0 + i as f64 * 0.05).collect();
        let w = 2.0 * PI * 0.5;
        let eta: Vec<f64> = t.iter().map(|&t| 0.02 * (w * t + 0.7).cos()).collect();
        let a = lines(&eta, &t, &[w])[0];
        assert!(
            (a.norm() - 0.02).abs() < 1e-12 && (a.arg() - 0.7).abs() < 1e-9,
            "{a}"
        );
    }
}

//! Linear (Airy) dispersion and the Biésel piston transfer function.
//!
//! * Dispersion relation `ω² = g k tanh(kh)` (e.g. Dean & Dalrymple 1991, eq. 4.19), solved by
//!   Newton's method from the explicit approximation of Guo (2002, Coastal Eng. 45, eq. 18):
//!   `kh ≈ x² (1 − exp(−x^β))^(−1/β)`, `x = ω√(h/g)`, `β = 2.4908` (error ≤ 0.75 %), so that two to
//!   four iterations reach machine precision (`docs/wave-theory.md` §4).
//! * Biésel (Biésel & Suquet 1951) piston ratio of wave height to stroke,
//!   `H/S = 2(cosh 2kh − 1)/(sinh 2kh + 2kh)` (`docs/wave-theory.md` §5), → kh in shallow water and
//!   → 2 in deep water.

use crate::G;
use std::f64::consts::PI;

/// Wavenumber `k` [1/m] of a linear wave of angular frequency `omega` [rad/s] in depth `h` \[m\].
///
/// Solves `ω² = g k tanh(kh)` by Newton's method started from Guo (2002). Returns `0` for
/// `omega == 0`. `omega` and `h` must be finite and `h > 0` (checked by the callers that take user
/// input; here a debug assertion).
pub fn wavenumber(omega: f64, h: f64) -> f64 {
    debug_assert!(
        h > 0.0 && omega.is_finite(),
        "wavenumber: h = {h}, omega = {omega}"
    );
    let omega = omega.abs();
    if omega == 0.0 {
        return 0.0;
    }
    let x = omega * (h / G).sqrt();
    let beta = 2.4908_f64;
    let mut kh = x * x * (1.0 - (-x.powf(beta)).exp()).powf(-1.0 / beta);
    // Newton on f(kh) = kh tanh(kh) − ω²h/g, f' = tanh(kh) + kh sech²(kh).
    let target = omega * omega * h / G;
    for _ in 0..50 {
        let t = kh.tanh();
        let f = kh * t - target;
        let fp = t + kh * (1.0 - t * t);
        let step = f / fp;
        kh -= step;
        if step.abs() <= 1e-16 * kh {
            break;
        }
    }
    kh / h
}

/// Biésel piston transfer function `H/S = 2(cosh 2kh − 1)/(sinh 2kh + 2kh)` (Biésel & Suquet
/// 1951; `docs/wave-theory.md` §5). For large kh the form `4 sinh² kh/(sinh 2kh + 2kh)` would
/// overflow; beyond kh = 20 the ratio equals 2 to machine precision.
pub fn biesel(kh: f64) -> f64 {
    if kh > 20.0 {
        return 2.0;
    }
    if kh < 1e-4 {
        // Series: c = kh (1 − kh²/6 …) avoids cancellation in cosh 2kh − 1.
        return kh * (1.0 - kh * kh / 6.0);
    }
    let s = kh.sinh();
    4.0 * s * s / ((2.0 * kh).sinh() + 2.0 * kh)
}

/// Linear-wave quantities of one frequency in one depth.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Dispersion {
    /// Wavenumber [1/m].
    pub k: f64,
    /// Wavelength `2π/k` \[m\].
    pub wavelength: f64,
    /// Phase celerity `ω/k` [m/s].
    pub celerity: f64,
    /// Group velocity `c/2 · (1 + 2kh/sinh 2kh)` [m/s] (Dean & Dalrymple 1991, eq. 4.67).
    pub group_velocity: f64,
    /// Relative depth `kh`.
    pub kh: f64,
    /// Biésel piston ratio H/S.
    pub biesel: f64,
}

impl Dispersion {
    /// Linear-wave quantities for wave period `period` \[s\] in depth `h` \[m\].
    pub fn from_period(period: f64, h: f64) -> Self {
        Self::from_omega(2.0 * PI / period, h)
    }

    /// Linear-wave quantities for angular frequency `omega` [rad/s] in depth `h` \[m\].
    pub fn from_omega(omega: f64, h: f64) -> Self {
        let k = wavenumber(omega, h);
        let kh = k * h;
        let celerity = omega / k;
        let n = if kh > 350.0 {
            0.5
        } else {
            0.5 * (1.0 + 2.0 * kh / (2.0 * kh).sinh())
        };
        Self {
            k,
            wavelength: 2.0 * PI / k,
            celerity,
            group_velocity: n * celerity,
            kh,
            biesel: biesel(kh),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference values of `docs/wave-theory.md` §4 (17 digits, computed independently of this code).
    #[test]
    fn reference_table() {
        let rows = [
            (0.5, 1.0, 4.1528452520722601, 1.7142259333685),
            (0.5, 2.0, 1.5489459872399538, 0.7689691023974),
            (1.0, 1.5, 1.8747723538629102, 1.6217468809802),
            (1.0, 10.0, 0.20196214243187599, 0.2019547335143),
            (10.0, 8.0, 0.088622444620979846, 0.8758237467864),
        ];
        for (h, t, k, hs) in rows {
            let d = Dispersion::from_period(t, h);
            assert!((d.k - k).abs() / k < 1e-14, "h={h} T={t}: {} vs {k}", d.k);
            assert!(
                (d.biesel - hs).abs() < 1e-12,
                "h={h} T={t}: {} vs {hs}",
                d.biesel
            );
        }
    }

    /// The residual of ω² = g k tanh(kh) is at machine precision over h/L = 0.01 … 2.
    #[test]
    fn residual_over_range() {
        let h = 1.0;
        for i in 0..=400 {
            let h_over_l = 0.01 * (200.0f64).powf(i as f64 / 400.0);
            let k = 2.0 * PI * h_over_l / h;
            let omega = (G * k * (k * h).tanh()).sqrt();
            let kk = wavenumber(omega, h);
            let res = (G * kk * (kk * h).tanh() - omega * omega) / (omega * omega);
            assert!(res.abs() < 1e-12, "h/L={h_over_l}: residual {res}");
            assert!((kk - k).abs() / k < 1e-12);
        }
    }

    #[test]
    fn biesel_limits() {
        assert!((biesel(1e-3) / 1e-3 - 1.0).abs() < 1e-6);
        assert!((biesel(0.01) / 0.01 - 1.0).abs() < 1e-4);
        assert!((biesel(15.0) - 2.0).abs() < 1e-10);
        assert!((biesel(19.999) - 2.0).abs() < 1e-15);
        assert_eq!(biesel(30.0), 2.0);
    }
}

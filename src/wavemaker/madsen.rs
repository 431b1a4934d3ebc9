//! Madsen (1971) second-order piston signal for regular waves (J. Geophys. Res. 76(36),
//! 8672–8683), in the form of `docs/wave-theory.md` §6:
//!
//! `X(t) = (S₀/2) sin(ωt + δ) + o₂ sin(2ωt + 2δ)`, `S₀ = H/m₁`, `m₁ = c(kh)` (Biésel),
//! `o₂ = H²/(32h) · (3 cosh kh / sinh³ kh − 2/m₁)`,
//! validity (as used with it): Ursell number `H L²/h³ < 8π²/3 ≈ 26.32`.
//!
//! Madsen's term is a depth-integrated flux match (the long-wave form of "no free second
//! harmonic"); it equals the progressive-mode projection `½a²F⁺ₙₙ` of Schäffer (1996) only as
//! kh → 0 (`docs/wave-theory.md` §6; 20 % apart at kh = 0.77). The OpenFOAM piston branch that omits the
//! `sin 2ωt` factor (trap 10) is *not* followed: the second harmonic here oscillates.

use crate::theory::dispersion::Dispersion;
use std::f64::consts::PI;

/// The Ursell limit `8π²/3` used with Madsen's theory (`docs/wave-theory.md` §6).
pub const URSELL_LIMIT: f64 = 8.0 * PI * PI / 3.0;

/// Madsen (1971) regular second-order piston quantities.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Madsen {
    /// First-order stroke `S₀ = H/m₁` (peak to peak) \[m\].
    pub stroke: f64,
    /// Second-harmonic amplitude `o₂` \[m\] (signed: `X₂ = o₂ sin(2ωt + 2δ)`).
    pub second_harmonic: f64,
    /// Ursell number `H L²/h³`.
    pub ursell: f64,
    /// `ursell < 8π²/3`.
    pub valid: bool,
    /// Relative depth kh.
    pub kh: f64,
    /// Biésel ratio `m₁ = H/S`.
    pub biesel: f64,
}

/// Madsen (1971) quantities for wave height `height` \[m\], period `period` \[s\], depth `depth` \[m\].
pub fn madsen(height: f64, period: f64, depth: f64) -> Madsen {
    let d = Dispersion::from_period(period, depth);
    let kh = d.kh;
    let m1 = d.biesel;
    let s = kh.sinh();
    let o2 = height * height / (32.0 * depth) * (3.0 * kh.cosh() / (s * s * s) - 2.0 / m1);
    let ursell = height * d.wavelength * d.wavelength / depth.powi(3);
    Madsen {
        stroke: height / m1,
        second_harmonic: o2,
        ursell,
        valid: ursell < URSELL_LIMIT,
        kh,
        biesel: m1,
    }
}

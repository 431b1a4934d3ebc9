//! Stokes' (1847) second-order theory of a regular wave on finite depth: the amplitude of the
//! bound second harmonic.
//!
//! To second order in the wave steepness the surface of a progressive regular wave of first-
//! harmonic amplitude `a` and wavenumber `k` (linear dispersion) in depth `h` is
//! `η = a cos θ + a₂ cos 2θ` with
//! `a₂ = (k a²/4) cosh kh (2 + cosh 2kh) / sinh³ kh`
//! (Dean & Dalrymple 1991, *Water Wave Mechanics for Engineers and Scientists*, ch. 11). In deep
//! water `a₂ → k a²/2`; in shallow water it grows as `3a²/(4k²h³)`, which is why the Ursell number
//! bounds where the expansion holds. The harmonic is *bound*: it travels with the fundamental's
//! celerity, so a wavemaker that generates it correctly (Madsen 1971) leaves it uniform along a
//! flat flume.

use super::Dispersion;

/// Bound second-harmonic amplitude `a₂` \[m\] of a regular wave of height `height` = 2a \[m\] and
/// period `period` \[s\] in depth `depth` \[m\] (module doc).
pub fn second_harmonic(height: f64, period: f64, depth: f64) -> f64 {
    let d = Dispersion::from_period(period, depth);
    let (k, kh) = (d.k, d.kh);
    let a = height / 2.0;
    k * a * a / 4.0 * kh.cosh() * (2.0 + (2.0 * kh).cosh()) / kh.sinh().powi(3)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The deep-water limit `a₂ = k a²/2` with `k = ω²/g`.
    #[test]
    fn deep_water_limit() {
        let (h, t, depth) = (0.02, 1.0, 50.0);
        let k = (2.0 * std::f64::consts::PI / t).powi(2) / crate::G;
        let a = h / 2.0;
        let a2 = second_harmonic(h, t, depth);
        assert!((a2 / (k * a * a / 2.0) - 1.0).abs() < 1e-9, "{a2}");
    }
}

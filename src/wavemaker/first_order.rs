//! First-order (Biésel) piston signal and target elevation as spectral lines.
//!
//! With `η₁(x,t) = Σ a cos(ωt − kx + θ)` (`docs/wave-theory.md` §1) the piston moves
//! `X₁(t) = Σ (a/c) sin(ωt + θ)`, `c = c(kh)` the Biésel (Biésel & Suquet 1951) ratio H/S (`docs/wave-theory.md` §5)
//! (`crate::theory::dispersion::biesel`). In complex form `X₁ = Re Σ X e^{iωt}` with
//! `X = −i a e^{iθ}/c`, so the surface at the paddle is in phase with the paddle *velocity*.

use super::discretise::Components;
use super::synth::Lines;
use rustfft::num_complex::Complex64;

/// Complex amplitude `A = a e^{iθ}` of each component.
pub fn complex_amplitudes(c: &Components) -> Vec<Complex64> {
    c.a.iter()
        .zip(&c.theta)
        .map(|(&a, &th)| Complex64::from_polar(a, th))
        .collect()
}

/// Lines of the first-order paddle displacement `X₁(t)` (`docs/wave-theory.md` §1, §5).
pub fn paddle_lines(c: &Components) -> Lines {
    let amp = complex_amplitudes(c);
    let mut lines = Lines::zeros(c.df, c.j.last().copied().unwrap_or(0));
    for (n, a) in amp.iter().enumerate() {
        lines.coef[c.j[n]] += Complex64::new(0.0, -1.0) * a / c.c[n];
    }
    lines
}

/// Lines of the first-order target elevation `η₁(x, t)` at position `x` (`docs/wave-theory.md` §1).
pub fn elevation_lines(c: &Components, x: f64) -> Lines {
    let amp = complex_amplitudes(c);
    let mut lines = Lines::zeros(c.df, c.j.last().copied().unwrap_or(0));
    for (n, a) in amp.iter().enumerate() {
        lines.coef[c.j[n]] += a * Complex64::from_polar(1.0, -c.k[n] * x);
    }
    lines
}

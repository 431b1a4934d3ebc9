//! Target variance spectra S(f) (one-sided, m²/Hz): JONSWAP, Pierson–Moskowitz and a user table.
//!
//! * JONSWAP (Hasselmann et al. 1973, Dtsch. Hydrogr. Z. A8(12), the peak-enhanced form with
//!   σa = 0.07 for f ≤ fp and σb = 0.09 for f > fp) in the Hs–Tp form of
//!   `docs/wave-theory.md` §2:
//!   `S(f) = C(γ) Hs² fp⁴ f⁻⁵ exp[−(5/4)(fp/f)⁴] γ^r(f)`, `r = exp[−(f − fp)²/(2σ²fp²)]`.
//! * Pierson–Moskowitz (Pierson & Moskowitz 1964) / Bretschneider in Hs–Tp form: the same with
//!   γ = 1 and `C = 5/16` (`I(1) = 1/5` exactly).
//!
//! Normalisation (`docs/wave-theory.md` §2): we use the *exact* constant `C(γ) = 1/(16 I(γ))` with
//! `I(γ) = ∫_0^∞ u⁻⁵ e^{−1.25 u⁻⁴} γ^{r(u)} du` (u = f/fp), computed here by quadrature, so that
//! the continuous spectrum over 0…∞ has Hm0 = Hs. The DNV `1 − 0.287 ln γ` and Goda β_J forms are
//! deliberately not used (they miss Hs by 0.1 % and 3.4 % at γ = 3.3). The discretised component
//! set is then rescaled so that its own Hm0 equals Hs exactly ([`super::discretise`]), which also
//! absorbs the truncation of the band.
//!
//! A table spectrum (measured lab spectra) is interpolated linearly in f and is zero outside the
//! table's frequency range.

/// σ of the JONSWAP peak below and at the peak (Hasselmann et al. 1973).
pub const SIGMA_A: f64 = 0.07;
/// σ of the JONSWAP peak above the peak (Hasselmann et al. 1973).
pub const SIGMA_B: f64 = 0.09;

/// A target spectrum shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Spectrum {
    /// JONSWAP with significant height `hs` \[m\], peak period `tp` \[s\], peak enhancement `gamma`.
    Jonswap {
        /// Hm0 \[m\].
        hs: f64,
        /// Peak period \[s\].
        tp: f64,
        /// Peak enhancement factor γ ≥ 1.
        gamma: f64,
    },
    /// Pierson–Moskowitz (JONSWAP with γ = 1).
    PiersonMoskowitz {
        /// Hm0 \[m\].
        hs: f64,
        /// Peak period \[s\].
        tp: f64,
    },
    /// A tabulated spectrum: frequencies `f` \[Hz\] (strictly increasing) and densities `s` [m²/Hz].
    Table {
        /// Frequencies \[Hz\].
        f: Vec<f64>,
        /// Variance densities [m²/Hz].
        s: Vec<f64>,
    },
}

/// The JONSWAP peak-enhancement exponent `r(u) = exp[−(u − 1)²/(2σ²)]`, `u = f/fp`, σ = 0.07 for
/// u ≤ 1 and 0.09 above (Hasselmann et al. 1973).
fn peak_exponent(u: f64) -> f64 {
    let sigma = if u <= 1.0 { SIGMA_A } else { SIGMA_B };
    (-(u - 1.0) * (u - 1.0) / (2.0 * sigma * sigma)).exp()
}

/// The non-dimensional JONSWAP shape `u⁻⁵ exp(−1.25 u⁻⁴) γ^r(u)`, u = f/fp.
fn shape(u: f64, gamma: f64) -> f64 {
    if u <= 0.0 {
        return 0.0;
    }
    let u4 = u * u * u * u;
    let base = (-1.25 / u4).exp() / (u4 * u);
    if gamma == 1.0 {
        base
    } else {
        base * gamma.powf(peak_exponent(u))
    }
}

/// Composite Simpson rule of `f` on `[a, b]` with `n` (even) intervals; the sum is taken in index
/// order (deterministic).
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + i as f64 * h);
    }
    s * h / 3.0
}

/// `I(γ) = ∫_0^∞ u⁻⁵ e^{−1.25u⁻⁴} γ^{r(u)} du` (`docs/wave-theory.md` §2; `I(1) = 1/5`,
/// `I(3.3) = 0.304989721934257`).
///
/// Quadrature: the integral is split at the kink of σ at u = 1. On (0, 1] composite Simpson in u
/// (the integrand vanishes faster than any power at u → 0); on [1, ∞) the substitution v = 1/u
/// gives `∫_0^1 v³ e^{−1.25 v⁴} γ^{r(1/v)} dv`, smooth on [0, 1]. 40 000 intervals per piece
/// resolve the σ = 0.07 peak to ~1e-15.
pub fn jonswap_integral(gamma: f64) -> f64 {
    let n = 40_000;
    let low = simpson(|u| shape(u, gamma), 0.0, 1.0, n);
    let high = simpson(
        |v: f64| {
            if v <= 0.0 {
                0.0
            } else {
                let g = if gamma == 1.0 {
                    1.0
                } else {
                    gamma.powf(peak_exponent(1.0 / v))
                };
                v * v * v * (-1.25 * v * v * v * v).exp() * g
            }
        },
        0.0,
        1.0,
        n,
    );
    low + high
}

/// The exact Hs–Tp JONSWAP constant `C(γ) = 1/(16 I(γ))` (`docs/wave-theory.md` §2;
/// `C(3.3) = 0.204924938465540`, `C(1) = 5/16`).
pub fn jonswap_constant(gamma: f64) -> f64 {
    1.0 / (16.0 * jonswap_integral(gamma))
}

/// A spectrum ready for evaluation (the JONSWAP constant computed once).
#[derive(Debug, Clone)]
pub struct Density {
    spectrum: Spectrum,
    c: f64,
}

impl Density {
    /// Prepare `spectrum` for evaluation.
    pub fn new(spectrum: Spectrum) -> Self {
        let c = match &spectrum {
            Spectrum::Jonswap { gamma, .. } => jonswap_constant(*gamma),
            Spectrum::PiersonMoskowitz { .. } => 5.0 / 16.0,
            Spectrum::Table { .. } => 1.0,
        };
        Self { spectrum, c }
    }

    /// The spectrum.
    pub fn spectrum(&self) -> &Spectrum {
        &self.spectrum
    }

    /// `S(f)` [m²/Hz], one-sided.
    pub fn at(&self, f: f64) -> f64 {
        match &self.spectrum {
            Spectrum::Jonswap { hs, tp, gamma } => {
                let fp = 1.0 / tp;
                self.c * hs * hs / fp * shape(f / fp, *gamma)
            }
            Spectrum::PiersonMoskowitz { hs, tp } => {
                let fp = 1.0 / tp;
                self.c * hs * hs / fp * shape(f / fp, 1.0)
            }
            Spectrum::Table { f: ft, s } => table_interp(ft, s, f),
        }
    }
}

/// Linear interpolation in a table (f strictly increasing), zero outside `[f_0, f_last]`.
pub fn table_interp(ft: &[f64], s: &[f64], f: f64) -> f64 {
    if ft.is_empty() || f < ft[0] || f > ft[ft.len() - 1] {
        return 0.0;
    }
    // First index with ft[i] >= f.
    let i = ft.partition_point(|&x| x < f);
    if i == 0 {
        return s[0];
    }
    let (f0, f1, s0, s1) = (ft[i - 1], ft[i], s[i - 1], s[i]);
    s0 + (s1 - s0) * (f - f0) / (f1 - f0)
}

/// Peak frequency of a table (first maximum) \[Hz\].
pub fn table_peak(ft: &[f64], s: &[f64]) -> f64 {
    let mut best = 0;
    for i in 1..s.len() {
        if s[i] > s[best] {
            best = i;
        }
    }
    ft[best]
}

/// Zeroth moment of a table by the trapezoid rule over `[lo, hi]` (clipped to the table).
pub fn table_m0(ft: &[f64], s: &[f64], lo: f64, hi: f64) -> f64 {
    let mut xs: Vec<f64> = vec![lo.max(ft[0])];
    xs.extend(ft.iter().copied().filter(|&x| x > lo && x < hi));
    xs.push(hi.min(ft[ft.len() - 1]));
    let mut m0 = 0.0;
    for w in xs.windows(2) {
        if w[1] > w[0] {
            m0 += 0.5 * (table_interp(ft, s, w[0]) + table_interp(ft, s, w[1])) * (w[1] - w[0]);
        }
    }
    m0
}

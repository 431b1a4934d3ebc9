//! Discretisation of a target spectrum into linear components on an equal-Δf grid
//! (`docs/wave-theory.md` §3).
//!
//! **Grid.** Every component sits on a multiple of Δf, `f_j = j Δf`, so the whole first- and
//! second-order signal repeats after `T_r = 1/Δf` and every sum and difference frequency
//! `(j_n ± j_m) Δf` lands on the same grid (one inverse FFT synthesises it, [`super::synth`]).
//!
//! * `components = N` given: `Δf = (f_max − f_min)/N`, and the N components are
//!   `j = j₀ … j₀ + N − 1` with `j₀ = ⌈f_min/Δf⌉`: all lie in `[f_min, f_max)`, and
//!   `T_r = N/(f_max − f_min)`.
//! * `repeat_period = T_r` given: `Δf = 1/T_r`, and the components are all `j` with
//!   `f_min ≤ jΔf < f_max`.
//!
//! **Amplitudes.** Deterministic ("DSA"): `a_j = √(2 S(f_j) Δf)`; random ("NSA", Tucker,
//! Challenor & Carter 1984): `a_j = √(2 S(f_j) Δf) · √(−ln u_j)`, u_j uniform on (0, 1], i.e.
//! Rayleigh amplitudes with `E[a_j²] = 2SΔf`. Phases `θ_j` uniform on [0, 2π). Both from one
//! `rand_pcg::Pcg64` seeded with `seed`, drawn in component order (θ_j then, for random amplitudes,
//! u_j), so the same seed gives the same bits on every machine.
//!
//! **Normalisation.** The deterministic amplitudes are scaled by one factor so that the discrete
//! set has `Hm0 = 4√(Σ a_j²/2) = Hs` exactly (`docs/wave-theory.md` §2); random amplitudes get the *same*
//! factor (so their expected Hm0 is Hs and their sampling variability is kept).

use super::spectrum::Density;
use crate::theory::dispersion::{biesel, wavenumber};
use rand::{Rng, SeedableRng};
use std::f64::consts::PI;

/// How the band is resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolution {
    /// N components over `[f_min, f_max)`.
    Components(usize),
    /// Repeat period T_r \[s\]: Δf = 1/T_r.
    RepeatPeriod(f64),
}

/// Deterministic or Rayleigh-distributed amplitudes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Amplitudes {
    /// `a = √(2SΔf)` (reproduces the target spectrum exactly).
    Deterministic,
    /// Rayleigh amplitudes with `E[a²] = 2SΔf`.
    Random,
}

/// A set of linear components on the grid `f = jΔf` in depth `depth`.
///
/// The first-order target elevation is `η₁(x, t) = Σ a cos(ωt − kx + θ)` (`docs/wave-theory.md` §1).
#[derive(Debug, Clone, PartialEq)]
pub struct Components {
    /// Grid spacing Δf \[Hz\]; the signal repeats after `1/Δf`.
    pub df: f64,
    /// Grid index of each component (`f = j Δf`).
    pub j: Vec<usize>,
    /// Frequencies \[Hz\].
    pub f: Vec<f64>,
    /// Angular frequencies [rad/s].
    pub omega: Vec<f64>,
    /// Amplitudes \[m\].
    pub a: Vec<f64>,
    /// Phases \[rad\].
    pub theta: Vec<f64>,
    /// Wavenumbers [1/m].
    pub k: Vec<f64>,
    /// Biésel ratios H/S = c(kh).
    pub c: Vec<f64>,
    /// Still-water depth \[m\].
    pub depth: f64,
}

impl Components {
    /// Build from grid indices, amplitudes and phases (computes ω, k and the Biésel ratio).
    pub fn new(df: f64, j: Vec<usize>, a: Vec<f64>, theta: Vec<f64>, depth: f64) -> Self {
        let f: Vec<f64> = j.iter().map(|&j| j as f64 * df).collect();
        let omega: Vec<f64> = f.iter().map(|f| 2.0 * PI * f).collect();
        let k: Vec<f64> = omega.iter().map(|&w| wavenumber(w, depth)).collect();
        let c = k.iter().map(|k| biesel(k * depth)).collect();
        Self {
            df,
            j,
            f,
            omega,
            a,
            theta,
            k,
            c,
            depth,
        }
    }

    /// One regular wave of height `height` and period `period`, phase 0 (`η₁(0,t) = (H/2) cos ωt`,
    /// `X₁ = (H/2c) sin ωt`, so `X₁(0) = 0`); Δf = 1/T.
    pub fn regular(height: f64, period: f64, depth: f64) -> Self {
        Self::new(1.0 / period, vec![1], vec![0.5 * height], vec![0.0], depth)
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.j.len()
    }

    /// `true` if there are no components.
    pub fn is_empty(&self) -> bool {
        self.j.is_empty()
    }

    /// Repeat period `1/Δf` \[s\].
    pub fn repeat_period(&self) -> f64 {
        1.0 / self.df
    }

    /// `Hm0 = 4√(Σ a²/2)` of the discrete set (sum in component order).
    pub fn hm0(&self) -> f64 {
        let m0: f64 = self.a.iter().map(|a| 0.5 * a * a).sum();
        4.0 * m0.sqrt()
    }
}

/// Grid spacing and indices for the band `[f_min, f_max)` (see the module doc).
pub fn grid(f_min: f64, f_max: f64, resolution: Resolution) -> (f64, Vec<usize>) {
    match resolution {
        Resolution::Components(n) => {
            let df = (f_max - f_min) / n as f64;
            // Guard against f_min/df landing a rounding error above an integer.
            let j0 = ((f_min / df) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            (df, (j0..j0 + n).collect())
        }
        Resolution::RepeatPeriod(tr) => {
            let df = 1.0 / tr;
            let j0 = ((f_min / df) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            let j1 = ((f_max / df) * (1.0 - 1e-12)).ceil() as usize; // exclusive
            (df, (j0..j1.max(j0)).collect())
        }
    }
}

/// Discretise `density` on `[f_min, f_max)` with the given resolution, amplitude law and seed,
/// scaled so that the deterministic set has `Hm0 = hs` exactly (module doc).
#[allow(clippy::too_many_arguments)]
pub fn discretise(
    density: &Density,
    hs: f64,
    f_min: f64,
    f_max: f64,
    resolution: Resolution,
    amplitudes: Amplitudes,
    seed: u64,
    depth: f64,
) -> Components {
    let (df, j) = grid(f_min, f_max, resolution);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut a_det = Vec::with_capacity(j.len());
    let mut a = Vec::with_capacity(j.len());
    let mut theta = Vec::with_capacity(j.len());
    for &jj in &j {
        let s = density.at(jj as f64 * df);
        let ad = (2.0 * s * df).sqrt();
        let th: f64 = 2.0 * PI * rng.gen::<f64>();
        theta.push(th);
        let ar = match amplitudes {
            Amplitudes::Deterministic => ad,
            Amplitudes::Random => {
                // u in (0, 1]: 1 − U[0, 1).
                let u = 1.0 - rng.gen::<f64>();
                ad * (-u.ln()).sqrt()
            }
        };
        a_det.push(ad);
        a.push(ar);
    }
    let m0: f64 = a_det.iter().map(|a| 0.5 * a * a).sum();
    let scale = if m0 > 0.0 {
        hs / (4.0 * m0.sqrt())
    } else {
        0.0
    };
    for x in a.iter_mut() {
        *x *= scale;
    }
    Components::new(df, j, a, theta, depth)
}

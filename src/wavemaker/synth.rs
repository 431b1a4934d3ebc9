//! Synthesis of periodic signals given as spectral lines on the equal-Δf grid, and their cheap
//! evaluation at arbitrary times.
//!
//! A [`Lines`] value is `s(t) = Re Σ_p B_p e^{i 2π p Δf t}` (p = 0 … p_max), which repeats after
//! `T_r = 1/Δf`. A [`Signal`] evaluates it in one of two ways:
//!
//! * **Direct** (≤ [`DIRECT_MAX_LINES`] non-zero lines, e.g. regular waves): the sum of sines
//!   itself, exact.
//! * **Grid**: one inverse FFT (rustfft's *scalar* planner, so no run-time choice of SIMD kernels
//!   changes the bits between machines) gives `s` and `ṡ` at `M` uniform samples over one period,
//!   `M` the power of two ≥ 64 p_max (≥ 64 samples per period of the highest line). Between
//!   samples, cubic Hermite interpolation with the exact derivative samples; the derivative of the
//!   same cubic is returned as `ṡ`, so value and derivative are exactly consistent. The error of
//!   cubic Hermite interpolation is bounded by `h⁴/384 · max|s⁗|` (e.g. de Boor 1978, *A
//!   Practical Guide to Splines*, ch. II) ≤ `h⁴/384 · Σ|B_p| ω_p⁴`, i.e. at 64 samples per period
//!   of the top line ≤ 2.4e-7 of that line's amplitude ([`Signal::error_bound`], tested).
//!
//! Evaluation costs a floor, four loads and a cubic — independent of the number of components.

use rustfft::num_complex::Complex64;
use std::f64::consts::PI;

/// Signals with at most this many non-zero lines are summed directly.
pub const DIRECT_MAX_LINES: usize = 16;

/// Spectral lines `s(t) = Re Σ_p coef[p] e^{i 2π p df t}`.
#[derive(Debug, Clone, PartialEq)]
pub struct Lines {
    /// Grid spacing \[Hz\].
    pub df: f64,
    /// Complex coefficient of line p (dense, index = p).
    pub coef: Vec<Complex64>,
}

impl Lines {
    /// All-zero lines p = 0 … p_max.
    pub fn zeros(df: f64, p_max: usize) -> Self {
        Self {
            df,
            coef: vec![Complex64::new(0.0, 0.0); p_max + 1],
        }
    }

    /// Sum of two line sets on the same grid.
    pub fn add(&self, other: &Lines) -> Lines {
        let n = self.coef.len().max(other.coef.len());
        let mut out = Lines::zeros(self.df, n.saturating_sub(1));
        for (p, c) in self.coef.iter().enumerate() {
            out.coef[p] += c;
        }
        for (p, c) in other.coef.iter().enumerate() {
            out.coef[p] += c;
        }
        out
    }

    /// Highest index with a non-zero coefficient (0 if none).
    pub fn p_top(&self) -> usize {
        self.coef
            .iter()
            .rposition(|c| c.re != 0.0 || c.im != 0.0)
            .unwrap_or(0)
    }

    /// Direct evaluation of `s(t)` (sum over lines in index order).
    pub fn eval(&self, t: f64) -> f64 {
        let mut s = 0.0;
        for (p, c) in self.coef.iter().enumerate() {
            if c.re != 0.0 || c.im != 0.0 {
                let ph = 2.0 * PI * p as f64 * self.df * t;
                s += c.re * ph.cos() - c.im * ph.sin();
            }
        }
        s
    }

    /// Direct evaluation of `ṡ(t)`.
    pub fn eval_derivative(&self, t: f64) -> f64 {
        let mut s = 0.0;
        for (p, c) in self.coef.iter().enumerate() {
            if c.re != 0.0 || c.im != 0.0 {
                let w = 2.0 * PI * p as f64 * self.df;
                let ph = w * t;
                s -= w * (c.re * ph.sin() + c.im * ph.cos());
            }
        }
        s
    }
}

#[derive(Debug, Clone)]
enum Repr {
    Direct(Lines),
    Grid {
        dt: f64,
        period: f64,
        pos: Vec<f64>,
        vel: Vec<f64>,
    },
}

/// A periodic signal ready for cheap evaluation (module doc).
#[derive(Debug, Clone)]
pub struct Signal {
    repr: Repr,
    bound: f64,
}

fn ifft_real(spec: &[Complex64], m: usize) -> Vec<f64> {
    let mut buf = vec![Complex64::new(0.0, 0.0); m];
    buf[..spec.len()].copy_from_slice(spec);
    let mut planner = rustfft::FftPlannerScalar::<f64>::new();
    planner.plan_fft_inverse(m).process(&mut buf);
    buf.iter().map(|c| c.re).collect()
}

impl Signal {
    /// Direct evaluation for few lines, the FFT grid otherwise.
    pub fn new(lines: &Lines) -> Self {
        let nonzero = lines
            .coef
            .iter()
            .filter(|c| c.re != 0.0 || c.im != 0.0)
            .count();
        if nonzero <= DIRECT_MAX_LINES {
            Self::direct(lines)
        } else {
            Self::grid(lines)
        }
    }

    /// Exact evaluation by the sum of sines.
    pub fn direct(lines: &Lines) -> Self {
        Self {
            repr: Repr::Direct(lines.clone()),
            bound: 0.0,
        }
    }

    /// FFT grid + cubic Hermite interpolation (module doc).
    pub fn grid(lines: &Lines) -> Self {
        let p_top = lines.p_top().max(1);
        let m = (64 * p_top).next_power_of_two().max(256);
        let period = 1.0 / lines.df;
        let dt = period / m as f64;
        let n = p_top + 1;
        let pos = ifft_real(&lines.coef[..n], m);
        let dspec: Vec<Complex64> = lines.coef[..n]
            .iter()
            .enumerate()
            .map(|(p, c)| c * Complex64::new(0.0, 2.0 * PI * p as f64 * lines.df))
            .collect();
        let vel = ifft_real(&dspec, m);
        // h⁴/384 Σ|B| ω⁴.
        let mut s4 = 0.0;
        for (p, c) in lines.coef.iter().enumerate() {
            let w = 2.0 * PI * p as f64 * lines.df;
            s4 += c.norm() * w.powi(4);
        }
        Self {
            repr: Repr::Grid {
                dt,
                period,
                pos,
                vel,
            },
            bound: dt.powi(4) / 384.0 * s4,
        }
    }

    /// Upper bound of the interpolation error of [`Signal::value`] (0 for direct evaluation).
    pub fn error_bound(&self) -> f64 {
        self.bound
    }

    /// Grid step \[s\] (`None` for direct evaluation).
    pub fn grid_step(&self) -> Option<f64> {
        match &self.repr {
            Repr::Direct(_) => None,
            Repr::Grid { dt, .. } => Some(*dt),
        }
    }

    /// `(s(t), ṡ(t))`.
    #[inline]
    pub fn value_and_derivative(&self, t: f64) -> (f64, f64) {
        match &self.repr {
            Repr::Direct(lines) => (lines.eval(t), lines.eval_derivative(t)),
            Repr::Grid {
                dt,
                period,
                pos,
                vel,
            } => {
                let m = pos.len();
                let tau = t - period * (t / period).floor();
                let x = tau / dt;
                let mut i = x.floor() as usize;
                let mut s = x - i as f64;
                if i >= m {
                    // tau rounded up to the period itself.
                    i = m - 1;
                    s = 1.0;
                }
                let i1 = if i + 1 == m { 0 } else { i + 1 };
                let (p0, p1, v0, v1) = (pos[i], pos[i1], vel[i] * dt, vel[i1] * dt);
                let s2 = s * s;
                let s3 = s2 * s;
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                let value = h00 * p0 + h10 * v0 + h01 * p1 + h11 * v1;
                let d00 = 6.0 * s2 - 6.0 * s;
                let d10 = 3.0 * s2 - 4.0 * s + 1.0;
                let d01 = -6.0 * s2 + 6.0 * s;
                let d11 = 3.0 * s2 - 2.0 * s;
                let deriv = (d00 * p0 + d10 * v0 + d01 * p1 + d11 * v1) / dt;
                (value, deriv)
            }
        }
    }

    /// `s(t)`.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.value_and_derivative(t).0
    }

    /// The samples on the grid, if any: `(dt, values)` over one period.
    pub fn samples(&self) -> Option<(f64, &[f64])> {
        match &self.repr {
            Repr::Direct(_) => None,
            Repr::Grid { dt, pos, .. } => Some((*dt, pos.as_slice())),
        }
    }
}

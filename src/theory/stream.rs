//! Steady nonlinear periodic waves on a flat bed by the Fourier-approximation ("stream-function")
//! method: Rienecker & Fenton (1981, J. Fluid Mech. 104, 119–137), in the formulation of Fenton
//! (1988, "The numerical solution of steady water wave problems", Computers & Geosciences 14,
//! 357–368). It is the nonlinear regular-wave reference a wave flume is judged against
//! (DualSPHysics' and SWASH's validations use Fenton's program for the same purpose): the
//! crest-to-trough height, the harmonics of the surface and the velocity field of a regular wave
//! of given height, period and depth, beyond Stokes' expansions.
//!
//! # Formulation (Fenton 1988, §2–3)
//!
//! In the frame moving with the wave (celerity `c`), with `X = x − ct` and `Y` measured up from
//! the bed, the stream function is expanded as (Fenton 1988, §2)
//!
//! `ψ(X, Y) = −Ū Y + Σ_{j=1}^{N} B_j sinh(jkY)/cosh(jkh) cos(jkX)`,
//!
//! which satisfies Laplace's equation, the bed condition (ψ = 0 at Y = 0) and periodicity. `Ū` is
//! the mean fluid speed in the moving frame. At the `N + 1` surface points `X_m = mπ/(Nk)`,
//! `m = 0…N` (crest to trough), with surface heights `Y_m`, two conditions hold:
//!
//! * kinematic: `ψ(X_m, Y_m) = −Q` (the surface is a streamline; `Q` the volume flux under it);
//! * dynamic (Bernoulli): `½[(∂ψ/∂Y)² + (∂ψ/∂X)²] + g Y_m = R`;
//!
//! closed by the mean depth (trapezoidal mean of `Y_m` over the half wavelength = h), the
//! height (`Y_0 − Y_N = H`), the period (`c = L/T = 2π/(kT)`) and the current:
//! either Stokes' first definition, the time-mean Eulerian velocity at a fixed point
//! `ū_E = c − Ū`, or the second, the depth-mean mass-transport velocity `ū₂ = c − Q/h`. A closed
//! laboratory flume has no net mass flux: `ū₂ = 0` ([`Current::MassTransport`]`(0.0)`), and then
//! the Eulerian mean current is the return flow of the Stokes drift, `ū_E < 0`.
//!
//! The `2N + 5` equations in the `2N + 5` unknowns (k, Y_0…Y_N, B_1…B_N, Ū, Q, R) are solved by
//! Newton's method in units of h and √(gh), starting from linear theory and raising the height
//! in steps of at most 0.01 in H/L (Fenton 1988, §4: height stepping with extrapolation), each
//! step from the linear extrapolation of the two before.
//!
//! # Lab-frame fields
//!
//! With phase `θ = kx − ωt` (crest at θ = 0) and `z` measured up from the still-water level
//! (bed at `z = −h`), `u = ū_E + Σ jk B_j cosh(jk(z+h))/cosh(jkh) cos jθ`,
//! `w = Σ jk B_j sinh(jk(z+h))/cosh(jkh) sin jθ`, and the surface `η(θ) = Σ E_j cos jθ` with the
//! `E_j` the discrete cosine transform of the `Y_m`.
//!
//! The papers' equation numbers were not at hand to check, so each equation is written out here
//! and in the functions' docs; the tests check the solution against Stokes' expansions, not
//! against the papers' tables.

use crate::G;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use std::f64::consts::PI;

/// The mean current a steady wave rides on (Fenton 1988, §2: Stokes' two definitions of celerity).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Current {
    /// Stokes' first definition: the time-mean horizontal velocity at a fixed point below the
    /// trough, `ū_E` [m/s]. `Eulerian(0.0)` is the classical Stokes-wave celerity.
    Eulerian(f64),
    /// Stokes' second definition: the depth-mean mass-transport velocity `ū₂ = c − Q/h` [m/s].
    /// `MassTransport(0.0)` is a closed wave flume (no net flux of water).
    MassTransport(f64),
}

impl Current {
    /// The current's value [m/s].
    pub fn value(&self) -> f64 {
        match *self {
            Current::Eulerian(v) | Current::MassTransport(v) => v,
        }
    }

    /// The same definition with the value multiplied by `f` (to and from units of √(gh)).
    fn scaled(&self, f: f64) -> Current {
        match *self {
            Current::Eulerian(v) => Current::Eulerian(v * f),
            Current::MassTransport(v) => Current::MassTransport(v * f),
        }
    }
}

/// Why a stream-function solution was not found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StreamError {
    /// An input outside its range: the field, the value and the allowed range.
    #[error("stream-function wave: `{field}` = {value}: {allowed}")]
    Input {
        field: &'static str,
        value: f64,
        allowed: String,
    },
    /// Newton's method did not converge at some stage of the height stepping.
    #[error(
        "stream-function wave: no converged solution at H = {height} m (step {step} of {steps}; \
         residual {residual:.1e}); the highest steady wave of this depth and period is about \
         H = {highest:.4} m (Fenton 1990); more Fourier modes may help below it"
    )]
    NoConvergence {
        height: f64,
        step: usize,
        steps: usize,
        residual: f64,
        highest: f64,
    },
}

/// A converged steady wave (SI units; z up from the still-water level, bed at z = −depth).
#[derive(Debug, Clone, Serialize)]
pub struct StreamWave {
    /// Still-water (mean) depth h \[m\].
    pub depth: f64,
    /// Crest-to-trough height H \[m\].
    pub height: f64,
    /// Period T \[s\] in the fixed (laboratory) frame.
    pub period: f64,
    /// The current condition the wave was solved with.
    pub current: Current,
    /// Number of Fourier modes N.
    pub modes: usize,
    /// Wavenumber k [1/m] (differs from linear dispersion by the amplitude dispersion).
    pub k: f64,
    /// Wavelength 2π/k \[m\].
    pub wavelength: f64,
    /// Celerity c = L/T [m/s].
    pub celerity: f64,
    /// Time-mean Eulerian velocity at a fixed point below the trough, ū_E [m/s].
    pub mean_eulerian: f64,
    /// Depth-mean mass-transport velocity ū₂ = c − Q/h [m/s].
    pub mass_transport: f64,
    /// Crest elevation above the still-water level \[m\].
    pub crest: f64,
    /// Trough elevation (negative) \[m\].
    pub trough: f64,
    /// Volume flux under the surface in the moving frame, Q [m²/s].
    pub q: f64,
    /// Bernoulli constant R [m²/s²] (with Y measured from the bed).
    pub r: f64,
    /// B_1…B_N [m²/s] (index 0 is B_1).
    b: Vec<f64>,
    /// Cosine coefficients E_0…E_N of the surface elevation above the still-water level [m].
    e: Vec<f64>,
    /// Newton's converged dimensionless vector, to start a neighbouring height from.
    #[serde(skip)]
    state: Vec<f64>,
}

/// Dimensionless unknowns (units h, √(gh)): the layout of Newton's vector.
struct Layout {
    n: usize,
}

impl Layout {
    fn len(&self) -> usize {
        2 * self.n + 5
    }
    fn k(&self) -> usize {
        0
    }
    fn y(&self, m: usize) -> usize {
        1 + m
    }
    fn b(&self, j: usize) -> usize {
        // j = 1..=n
        self.n + 1 + j
    }
    fn ubar(&self) -> usize {
        2 * self.n + 2
    }
    fn q(&self) -> usize {
        2 * self.n + 3
    }
    fn r(&self) -> usize {
        2 * self.n + 4
    }
}

/// `sinh(a y)/cosh(a)` and `cosh(a y)/cosh(a)` for `a > 0`, `y ≥ 0`, without overflow at large `a`.
fn sh_ch(a: f64, y: f64) -> (f64, f64) {
    let d = 1.0 + (-2.0 * a).exp();
    let p = (a * (y - 1.0)).exp();
    let m = (-a * (y + 1.0)).exp();
    ((p - m) / d, (p + m) / d)
}

/// The highest steady wave of depth `h` and wavelength `l` (Fenton 1990, "Nonlinear wave
/// theories", The Sea 9A; a rational fit to Williams' 1981 computations, quoted to within 0.1 %;
/// its limits, Michell's H/L = 0.1411 in deep water and the solitary wave's H/h = 0.833, are
/// tested).
pub fn highest_wave(h: f64, l: f64) -> f64 {
    let lam = l / h;
    h * (0.141063 * lam + 0.0095721 * lam * lam + 0.0077829 * lam.powi(3))
        / (1.0 + 0.0788340 * lam + 0.0317567 * lam * lam + 0.0093407 * lam.powi(3))
}

/// The residuals of the module doc's equations (kinematic and Bernoulli at each point, mean depth,
/// height, current) for the dimensionless unknowns `z`.
fn residuals(
    z: &DVector<f64>,
    lay: &Layout,
    height: f64,
    period: f64,
    current: Current,
) -> DVector<f64> {
    let n = lay.n;
    let k = z[lay.k()];
    let ubar = z[lay.ubar()];
    let q = z[lay.q()];
    let r = z[lay.r()];
    let mut f = DVector::zeros(lay.len());
    for m in 0..=n {
        let y = z[lay.y(m)];
        let mut psi = -ubar * y;
        let mut u = -ubar;
        let mut w = 0.0;
        for j in 1..=n {
            let jf = j as f64;
            let (s, c) = sh_ch(jf * k, y);
            let arg = jf * m as f64 * PI / n as f64;
            let bj = z[lay.b(j)];
            psi += bj * s * arg.cos();
            u += jf * k * bj * c * arg.cos();
            w += jf * k * bj * s * arg.sin();
        }
        f[m] = psi + q;
        f[n + 1 + m] = 0.5 * (u * u + w * w) + y - r;
    }
    let mut mean = 0.5 * (z[lay.y(0)] + z[lay.y(n)]);
    for m in 1..n {
        mean += z[lay.y(m)];
    }
    f[2 * n + 2] = mean / n as f64 - 1.0;
    f[2 * n + 3] = z[lay.y(0)] - z[lay.y(n)] - height;
    let c = 2.0 * PI / (k * period);
    f[2 * n + 4] = match current {
        Current::Eulerian(ue) => c - ubar - ue,
        Current::MassTransport(u2) => c - q - u2,
    };
    f
}

/// Newton's method with a central-difference Jacobian; returns the final max-norm residual.
fn newton(z: &mut DVector<f64>, lay: &Layout, height: f64, period: f64, current: Current) -> f64 {
    let len = lay.len();
    let mut res = residuals(z, lay, height, period, current);
    let mut norm = res.amax();
    for _ in 0..40 {
        if norm < 1e-13 {
            break;
        }
        let mut jac = DMatrix::zeros(len, len);
        for i in 0..len {
            let dz = 1e-7 * z[i].abs().max(1e-3);
            let mut zp = z.clone();
            zp[i] += dz;
            let mut zm = z.clone();
            zm[i] -= dz;
            let col = (residuals(&zp, lay, height, period, current)
                - residuals(&zm, lay, height, period, current))
                / (2.0 * dz);
            jac.set_column(i, &col);
        }
        let Some(step) = jac.lu().solve(&(-&res)) else {
            return f64::INFINITY;
        };
        *z += step;
        if !z.iter().all(|v| v.is_finite()) || z[lay.k()] <= 0.0 {
            return f64::INFINITY;
        }
        res = residuals(z, lay, height, period, current);
        let new_norm = res.amax();
        if new_norm >= norm && new_norm < 1e-11 {
            // At round-off: further steps only exchange rounding.
            norm = new_norm;
            break;
        }
        norm = new_norm;
    }
    norm
}

impl StreamWave {
    /// Solve for the steady wave of crest-to-trough `height` \[m\] and fixed-frame `period` \[s\] in
    /// still-water `depth` \[m\] on the given mean `current`, with `modes` Fourier modes (N; 16 to
    /// 32 cover everything short of the highest waves, Fenton 1988 §5).
    pub fn solve(
        depth: f64,
        height: f64,
        period: f64,
        current: Current,
        modes: usize,
    ) -> Result<StreamWave, StreamError> {
        let finite_pos = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(StreamError::Input {
                    field,
                    value: v,
                    allowed: "must be a finite number > 0".into(),
                })
            }
        };
        finite_pos("depth", depth)?;
        finite_pos("height", height)?;
        finite_pos("period", period)?;
        if !(4..=128).contains(&modes) {
            return Err(StreamError::Input {
                field: "modes",
                value: modes as f64,
                allowed: "must be an integer in [4, 128]".into(),
            });
        }
        let cur_value = current.value();
        if !cur_value.is_finite() {
            return Err(StreamError::Input {
                field: "current",
                value: cur_value,
                allowed: "must be finite".into(),
            });
        }
        let omega = 2.0 * PI / period;
        let l_lin = 2.0 * PI / crate::theory::wavenumber(omega, depth);
        let highest = highest_wave(depth, l_lin);
        // Dimensionless (h = 1, g = 1).
        let vel = (G * depth).sqrt();
        let h_nd = height / depth;
        let t_nd = period * (G / depth).sqrt();
        let cur_nd = current.scaled(1.0 / vel);
        let lay = Layout { n: modes };
        // Linear first guess at a vanishing height: k from ω² = g k tanh(kh) on the current.
        let k0 = crate::theory::wavenumber(omega, depth) * depth;
        let mut z = DVector::zeros(lay.len());
        let c0 = 2.0 * PI / (k0 * t_nd);
        z[lay.k()] = k0;
        for m in 0..=modes {
            z[lay.y(m)] = 1.0;
        }
        z[lay.ubar()] = c0 - cur_value / vel;
        z[lay.q()] = z[lay.ubar()];
        z[lay.r()] = 1.0 + 0.5 * z[lay.ubar()] * z[lay.ubar()];
        let steps = ((height / l_lin) / 0.01).ceil().max(1.0) as usize;
        // Converged solutions of the last two height steps, for the extrapolated guess.
        let mut last: Option<DVector<f64>> = None;
        let mut before: Option<DVector<f64>> = None;
        for s in 1..=steps {
            let hs = h_nd * s as f64 / steps as f64;
            let mut trial = match (&last, &before) {
                (Some(l), Some(b)) => 2.0 * l - b,
                (Some(l), None) => l.clone(),
                _ => {
                    // Linear wave of height hs: Y_m = 1 + a cos(mπ/N), B_1 = a c / tanh(kh).
                    let mut g = z.clone();
                    let a = 0.5 * hs;
                    for m in 0..=modes {
                        g[lay.y(m)] = 1.0 + a * (m as f64 * PI / modes as f64).cos();
                    }
                    g[lay.b(1)] = a * c0 / k0.tanh();
                    g
                }
            };
            let resid = newton(&mut trial, &lay, hs, t_nd, cur_nd);
            if resid.is_nan() || resid >= 1e-10 {
                return Err(StreamError::NoConvergence {
                    height: hs * depth,
                    step: s,
                    steps,
                    residual: resid,
                    highest,
                });
            }
            before = last.take();
            last = Some(trial);
        }
        let z = last.expect("at least one height step");
        Ok(Self::from_state(depth, height, period, current, modes, z))
    }

    /// The member of the same depth, period, current and modes at another `height`, by Newton's
    /// method started from this solution (one step of the height continuation of
    /// [`Self::solve`]); falls back to [`Self::solve`] if that does not converge.
    pub fn solve_near(&self, height: f64) -> Result<StreamWave, StreamError> {
        if !(height.is_finite() && height > 0.0) {
            return Err(StreamError::Input {
                field: "height",
                value: height,
                allowed: "must be a finite number > 0".into(),
            });
        }
        let lay = Layout { n: self.modes };
        let t_nd = self.period * (G / self.depth).sqrt();
        let vel = (G * self.depth).sqrt();
        let cur_nd = self.current.scaled(1.0 / vel);
        let mut z = DVector::from_vec(self.state.clone());
        // Scale the wave part of the guess by the height ratio (exact to first order).
        let ratio = height / self.height;
        for m in 0..=self.modes {
            z[lay.y(m)] = 1.0 + (z[lay.y(m)] - 1.0) * ratio;
        }
        for j in 1..=self.modes {
            z[lay.b(j)] *= ratio;
        }
        let resid = newton(&mut z, &lay, height / self.depth, t_nd, cur_nd);
        if resid.is_nan() || resid >= 1e-10 {
            return Self::solve(self.depth, height, self.period, self.current, self.modes);
        }
        Ok(Self::from_state(
            self.depth,
            height,
            self.period,
            self.current,
            self.modes,
            z,
        ))
    }

    /// The dimensional wave from Newton's converged dimensionless vector.
    fn from_state(
        depth: f64,
        height: f64,
        period: f64,
        current: Current,
        modes: usize,
        z: DVector<f64>,
    ) -> StreamWave {
        let lay = Layout { n: modes };
        let vel = (G * depth).sqrt();
        let t_nd = period * (G / depth).sqrt();
        let n = modes;
        let k_nd = z[lay.k()];
        let ubar = z[lay.ubar()];
        let q = z[lay.q()];
        let c = 2.0 * PI / (k_nd * t_nd);
        // Surface cosine coefficients of Y − 1 (elevation above the SWL): the discrete cosine
        // transform over the N + 1 points, end points halved.
        let mut e = vec![0.0; n + 1];
        for (j, ej) in e.iter_mut().enumerate() {
            let mut sum =
                0.5 * (z[lay.y(0)] - 1.0) + 0.5 * (z[lay.y(n)] - 1.0) * (j as f64 * PI).cos();
            for m in 1..n {
                sum += (z[lay.y(m)] - 1.0) * (j as f64 * m as f64 * PI / n as f64).cos();
            }
            let mut v = 2.0 * sum / n as f64;
            if j == 0 || j == n {
                v *= 0.5;
            }
            *ej = v * depth;
        }
        StreamWave {
            depth,
            height,
            period,
            current,
            modes,
            k: k_nd / depth,
            wavelength: 2.0 * PI * depth / k_nd,
            celerity: c * vel,
            mean_eulerian: (c - ubar) * vel,
            mass_transport: (c - q) * vel,
            crest: (z[lay.y(0)] - 1.0) * depth,
            trough: (z[lay.y(n)] - 1.0) * depth,
            q: q * vel * depth,
            r: z[lay.r()] * vel * vel,
            b: (1..=n).map(|j| z[lay.b(j)] * vel * depth).collect(),
            e,
            state: z.iter().copied().collect(),
        }
    }

    /// Amplitude of the j-th harmonic of the surface elevation, `E_j` \[m\] (j ≥ 1; `E_1` is the
    /// fundamental's amplitude, which is not H/2 for a nonlinear wave).
    pub fn eta_harmonic(&self, j: usize) -> f64 {
        self.e.get(j).copied().unwrap_or(0.0)
    }

    /// Surface elevation above the still-water level at phase θ = kx − ωt \[m\].
    pub fn eta(&self, theta: f64) -> f64 {
        self.e
            .iter()
            .enumerate()
            .map(|(j, e)| e * (j as f64 * theta).cos())
            .sum()
    }

    /// Amplitude of the j-th harmonic of the horizontal velocity at a fixed point `z` (up from the
    /// still-water level, below the trough) [m/s]: `jk B_j cosh(jk(z+h))/cosh(jkh)`.
    pub fn u_harmonic(&self, j: usize, z: f64) -> f64 {
        if j == 0 {
            return self.mean_eulerian;
        }
        let Some(bj) = self.b.get(j - 1) else {
            return 0.0;
        };
        let jk = j as f64 * self.k * self.depth;
        let (_, c) = sh_ch(jk, (z + self.depth) / self.depth);
        j as f64 * self.k * bj * c
    }

    /// Horizontal and vertical velocity (u, w) at phase θ and height z above the SWL [m/s].
    pub fn velocity(&self, theta: f64, z: f64) -> (f64, f64) {
        let y = (z + self.depth) / self.depth;
        let mut u = self.mean_eulerian;
        let mut w = 0.0;
        for (i, bj) in self.b.iter().enumerate() {
            let jf = (i + 1) as f64;
            let (s, c) = sh_ch(jf * self.k * self.depth, y);
            u += jf * self.k * bj * c * (jf * theta).cos();
            w += jf * self.k * bj * s * (jf * theta).sin();
        }
        (u, w)
    }

    /// The Bernoulli and kinematic surface residuals at `samples` phases between the collocation
    /// points, relative to g·H and c·H: how well the N-mode solution satisfies the surface
    /// conditions away from the points it was fitted at (Fenton 1988, §5's accuracy check).
    pub fn surface_residual(&self, samples: usize) -> f64 {
        let mut worst: f64 = 0.0;
        for i in 0..samples {
            let theta = PI * (i as f64 + 0.5) / samples as f64;
            let eta = self.eta(theta);
            let (u, w) = self.velocity(theta, eta);
            let (uf, wf) = (u - self.celerity, w);
            // Bernoulli in the moving frame with Y from the bed: ½|v|² + gY = R.
            let bern = 0.5 * (uf * uf + wf * wf) + G * (eta + self.depth) - self.r;
            // Kinematic: the moving-frame flow is tangent to the surface, w = u dη/dX.
            let deta: f64 = self
                .e
                .iter()
                .enumerate()
                .map(|(j, e)| -(j as f64) * self.k * e * (j as f64 * theta).sin())
                .sum();
            let kin = wf - uf * deta;
            worst = worst
                .max(bern.abs() / (G * self.height))
                .max(kin.abs() / (self.celerity * self.height * self.k));
        }
        worst
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on the Legendre polynomial from the
/// Chebyshev guess; Abramowitz & Stegun 25.4.29), for the depth integrals below.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for m in 2..=n {
                let p2 = ((2 * m - 1) as f64 * x * p1 - (m - 1) as f64 * p0) / m as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// Phases (trapezoidal over one period, spectrally accurate for the periodic integrands) and
/// depth points (Gauss–Legendre) of the phase-and-depth averages below.
const PHASES: usize = 256;
const DEPTH_POINTS: usize = 48;

impl StreamWave {
    /// Time-mean energy flux per unit crest width [W/m] in the fixed frame, from its definition
    /// `F = ⟨∫_{−h}^{η} (p + ½ρ(u² + w²) + ρ g z) u dz⟩` (e.g. Dean & Dalrymple 1991 §10.2), the
    /// pressure from Bernoulli in the
    /// moving frame, `p/ρ = R − g(z + h) − ½((u − c)² + w²)`, and the time mean at a fixed x equal
    /// to the phase mean over a wavelength (the wave is steady in its own frame). Tends to
    /// `E c_g = ρ g H² c_g/8` as H → 0.
    pub fn energy_flux(&self, rho: f64) -> f64 {
        let gl = gauss_legendre(DEPTH_POINTS);
        let mut f = 0.0;
        for i in 0..PHASES {
            let theta = 2.0 * PI * i as f64 / PHASES as f64;
            let eta = self.eta(theta);
            let half = 0.5 * (eta + self.depth);
            let mid = 0.5 * (eta - self.depth);
            let mut col = 0.0;
            for &(x, wgt) in &gl {
                let z = mid + half * x;
                let (u, w) = self.velocity(theta, z);
                let uf = u - self.celerity;
                let p = rho * (self.r - G * (z + self.depth) - 0.5 * (uf * uf + w * w));
                col += wgt * half * (p + 0.5 * rho * (u * u + w * w) + rho * G * z) * u;
            }
            f += col;
        }
        f / PHASES as f64
    }

    /// Time-mean work of the bulk drag `½ρ Cd a u|u|` (the horizontal Morison drag of the
    /// vegetation term, `docs/vegetation-theory.md` §1) per unit bed area [W/m²] on a canopy from the
    /// bed to `canopy` above it (clipped at the instantaneous surface for an emergent canopy),
    /// with this wave's velocities: `⟨∫ ½ρ Cd a |u|³ dz⟩`. As H → 0 it tends to Dalrymple et al.'s
    /// (1984) linear `ε_v` (`theory::vegetation`).
    pub fn drag_dissipation(&self, rho: f64, cd: f64, a: f64, canopy: f64) -> f64 {
        let gl = gauss_legendre(DEPTH_POINTS);
        let mut d = 0.0;
        for i in 0..PHASES {
            let theta = 2.0 * PI * i as f64 / PHASES as f64;
            let top = (canopy - self.depth).min(self.eta(theta));
            let half = 0.5 * (top + self.depth);
            let mid = 0.5 * (top - self.depth);
            for &(x, wgt) in &gl {
                let (u, _) = self.velocity(theta, mid + half * x);
                d += wgt * half * 0.5 * rho * cd * a * u.abs().powi(3);
            }
        }
        d / PHASES as f64
    }
}

/// Which wave height a decay comparison measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum HeightMeasure {
    /// Twice the fundamental's amplitude, `H₁ = 2E₁` (a harmonic fit or an incident/reflected
    /// separation at the wave frequency).
    Fundamental,
    /// Crest to trough (a zero-crossing height of a regular wave).
    CrestToTrough,
}

/// The result of [`WaveFamily::dalrymple_factor`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DalrympleFactor {
    /// Nonlinear decay rate over Dalrymple's at the same measured height (1 for H → 0).
    pub factor: f64,
    /// Crest-to-trough height of the steady wave compared \[m\].
    pub height: f64,
    /// Its fundamental height 2E₁ \[m\].
    pub fundamental: f64,
}

/// The steady waves of one depth, period and current, which differ only in height: what a
/// slowly decaying regular wave train passes through (each station is locally the steady wave of
/// its local height).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveFamily {
    /// Still-water depth h \[m\].
    pub depth: f64,
    /// Period T \[s\].
    pub period: f64,
    /// The mean current (a closed flume: `MassTransport(0.0)`).
    pub current: Current,
    /// Fourier modes N.
    pub modes: usize,
}

/// A uniform bottom-mounted canopy of rigid stems for the drag work (`docs/vegetation-theory.md` §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Canopy {
    /// Height above the bed \[m\].
    pub height: f64,
    /// Bulk drag coefficient.
    pub cd: f64,
    /// Frontal area per unit volume a = N b [1/m].
    pub a: f64,
}

const RHO: f64 = 1000.0;

impl WaveFamily {
    /// The waves of a closed wave flume (no net mass flux, `MassTransport(0.0)`) of `depth` and
    /// `period`, with 24 Fourier modes (ample short of the highest waves).
    pub fn closed_flume(depth: f64, period: f64) -> Self {
        Self {
            depth,
            period,
            current: Current::MassTransport(0.0),
            modes: 24,
        }
    }

    /// The member of crest-to-trough `height`.
    pub fn wave(&self, height: f64) -> Result<StreamWave, StreamError> {
        StreamWave::solve(self.depth, height, self.period, self.current, self.modes)
    }

    /// The crest-to-trough height of the member whose fundamental height is `h1` = 2E₁ (fixed
    /// point `H ← H·h1/(2E₁(H))`, which converges because 2E₁/H varies slowly with H).
    pub fn height_for_fundamental(&self, h1: f64) -> Result<f64, StreamError> {
        Ok(self.member_with_fundamental(h1)?.height)
    }

    /// The member whose fundamental height is `h1` (see [`Self::height_for_fundamental`]).
    pub fn member_with_fundamental(&self, h1: f64) -> Result<StreamWave, StreamError> {
        let mut w = self.wave(h1)?;
        for _ in 0..30 {
            let next = w.height * h1 / (2.0 * w.eta_harmonic(1));
            if (next - w.height).abs() <= 1e-13 * w.height {
                break;
            }
            w = w.solve_near(next)?;
        }
        Ok(w)
    }

    /// The member whose `measure` is `measured`.
    fn member(&self, measured: f64, measure: HeightMeasure) -> Result<StreamWave, StreamError> {
        match measure {
            HeightMeasure::Fundamental => self.member_with_fundamental(measured),
            HeightMeasure::CrestToTrough => self.wave(measured),
        }
    }

    /// `dH_m/dx` [-] of the measured height `H_m` over the canopy by the energy balance
    /// `dF/dx = −ε` (Dalrymple et al. 1984's energy balance) with this family's flux `F(H)`
    /// ([`StreamWave::energy_flux`]; `dF/dH_m` by central differences in H) and drag work
    /// ([`StreamWave::drag_dissipation`]): `dH_m/dx = −ε/(dF/dH_m)`.
    pub fn decay_slope(
        &self,
        measured: f64,
        measure: HeightMeasure,
        canopy: &Canopy,
    ) -> Result<f64, StreamError> {
        Self::slope_of(&self.member(measured, measure)?, measure, canopy)
    }

    /// [`Self::decay_slope`] at the member `w0`.
    fn slope_of(
        w0: &StreamWave,
        measure: HeightMeasure,
        canopy: &Canopy,
    ) -> Result<f64, StreamError> {
        let dh = 1e-3 * w0.height;
        let (wp, wm) = (
            w0.solve_near(w0.height + dh)?,
            w0.solve_near(w0.height - dh)?,
        );
        let dhm = match measure {
            HeightMeasure::Fundamental => 2.0 * (wp.eta_harmonic(1) - wm.eta_harmonic(1)),
            HeightMeasure::CrestToTrough => 2.0 * dh,
        };
        let dfdh = (wp.energy_flux(RHO) - wm.energy_flux(RHO)) / dhm;
        Ok(-w0.drag_dissipation(RHO, canopy.cd, canopy.a, canopy.height) / dfdh)
    }

    /// How much faster (> 1) or slower (< 1) the measured height of this family's wave of
    /// measured height `measured` decays over `canopy` than Dalrymple et al. (1984) predict for a
    /// linear wave of the same measured height: the ratio of the local rates `−(1/H_m²) dH_m/dx`
    /// ([`Self::decay_slope`] against linear theory's `ε_v/(ρgH_m c_g/4)`, which is α̃/H₀ for
    /// Dalrymple's hyperbola `H₀/H = 1 + α̃x`). The factor tends to 1 as H → 0.
    pub fn dalrymple_factor(
        &self,
        measured: f64,
        measure: HeightMeasure,
        canopy: &Canopy,
    ) -> Result<DalrympleFactor, StreamError> {
        let w = self.member(measured, measure)?;
        let slope = Self::slope_of(&w, measure, canopy)?;
        let lin = crate::theory::Dispersion::from_period(self.period, self.depth);
        let layer = crate::theory::vegetation::CanopyLayer::bottom_mounted(
            canopy.height,
            canopy.cd,
            canopy.a,
        );
        let eps = crate::theory::vegetation::dissipation_regular(
            RHO,
            lin.k,
            self.depth,
            measured,
            &[layer],
        );
        let slope_lin = -eps / (0.25 * RHO * G * measured * lin.group_velocity);
        Ok(DalrympleFactor {
            factor: slope / slope_lin,
            height: w.height,
            fundamental: 2.0 * w.eta_harmonic(1),
        })
    }

    /// The measured height along the canopy at distances `xs` \[m\] (≥ 0) from its leading edge,
    /// where it is `h0`: the energy balance of [`Self::decay_slope`] integrated by RK4 in steps of
    /// at most 0.25 m. Fitting `H₀/H = 1 + βx` to these points the way a flume's gauges are
    /// fitted gives the β this nonlinear energy balance predicts for them (the local rate
    /// relaxes towards Dalrymple's as the wave decays, so it is not α̃ × the factor at H₀).
    pub fn decay_heights(
        &self,
        h0: f64,
        measure: HeightMeasure,
        canopy: &Canopy,
        xs: &[f64],
    ) -> Result<Vec<f64>, StreamError> {
        let rhs = |h: f64| self.decay_slope(h, measure, canopy);
        let mut order: Vec<usize> = (0..xs.len()).collect();
        order.sort_by(|&i, &j| xs[i].total_cmp(&xs[j]));
        let mut out = vec![0.0; xs.len()];
        let (mut x, mut h) = (0.0_f64, h0);
        for i in order {
            let target = xs[i].max(0.0);
            while x < target {
                let dx = (target - x).min(0.25);
                let k1 = rhs(h)?;
                let k2 = rhs(h + 0.5 * dx * k1)?;
                let k3 = rhs(h + 0.5 * dx * k2)?;
                let k4 = rhs(h + dx * k3)?;
                h += dx / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                x += dx;
            }
            out[i] = h;
        }
        Ok(out)
    }
}

//! The piston signal the flume uses: `X(t) = r(t) [X₁(t) + X₂⁺(t) + X₂⁻(t)]`.
//!
//! * X₁: Biésel first order ([`super::first_order`]); X₂: Madsen (1971) for regular waves
//!   ([`super::madsen`]), the progressive-mode Schäffer (1996) F± for irregular ones
//!   ([`super::second_order`]).
//! * Ramp `r(t) = ½(1 − cos(πt/T_ramp))` for `t < T_ramp`, 1 after (half-cosine: r′ is
//!   zero at both ends of the ramp, so X(0) = 0, Ẋ(0) = 0 and Ẋ is continuous); `X = 0` for t ≤ 0.
//! * No drift of the mean: the signal has no zero-frequency line (F⁻ₙₙ := 0) and repeats exactly
//!   after T_r = 1/Δf.
//! * Evaluation: few lines (regular waves) are summed directly (exact); otherwise the lines are
//!   synthesised once on a uniform grid by inverse FFT and interpolated by cubic Hermite with the
//!   exact derivative samples ([`super::synth`]); `velocity` is the exact derivative of the
//!   interpolated (ramped) `position`. The interpolation error bound is
//!   [`Paddle::interpolation_error_bound`] (≈1e-7 of the top line's amplitude; tested).
//! * Limits: `max |X|` and `max |Ẋ|` are found by sampling [0, min(duration, T_ramp + T_r)]
//!   (after the ramp the signal is periodic) at the grid step or 1/64 of the shortest period.

use super::discretise::Components;
use super::second_order::PairFilter;
use super::synth::{Lines, Signal};
use super::target::Target;
use super::{first_order, madsen, second_order};
use crate::case::wavemaker::{Wavemaker, Waves};
use crate::case::CaseError;
use rustfft::num_complex::Complex64;
use std::f64::consts::PI;

/// Why a paddle signal cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PaddleError {
    /// An input out of range (depth, duration).
    #[error(transparent)]
    Case(#[from] CaseError),
    /// The stroke exceeds `wavemaker.max_stroke`.
    #[error("paddle stroke max |X| = {max:.6} m (at t = {t:.3} s) exceeds wavemaker.max_stroke = {limit} m")]
    Stroke {
        /// Largest |X| found \[m\].
        max: f64,
        /// Where \[s\].
        t: f64,
        /// The limit \[m\].
        limit: f64,
    },
    /// The velocity exceeds `wavemaker.max_velocity`.
    #[error("paddle velocity max |dX/dt| = {max:.6} m/s (at t = {t:.3} s) exceeds wavemaker.max_velocity = {limit} m/s")]
    Velocity {
        /// Largest |Ẋ| found [m/s].
        max: f64,
        /// Where \[s\].
        t: f64,
        /// The limit [m/s].
        limit: f64,
    },
}

/// The piston motion (module doc).
#[derive(Debug, Clone)]
pub struct Paddle {
    components: Components,
    filter: PairFilter,
    ramp: f64,
    duration: f64,
    total: Signal,
    x1: Signal,
    x2_super: Signal,
    x2_sub: Signal,
    max_stroke: (f64, f64),
    max_velocity: (f64, f64),
}

/// Half-cosine ramp `½(1 − cos(πt/T))` on `[0, T]` (0 before, 1 after) and its derivative.
#[inline]
pub(crate) fn ramp(t: f64, tr: f64) -> (f64, f64) {
    if t >= tr {
        (1.0, 0.0)
    } else if t <= 0.0 {
        (0.0, 0.0)
    } else {
        let a = PI * t / tr;
        (0.5 * (1.0 - a.cos()), 0.5 * PI / tr * a.sin())
    }
}

impl Paddle {
    /// Build the paddle motion for a validated wavemaker in still-water depth `depth` \[m\], valid
    /// for t in [0, duration]; checks `max_stroke` / `max_velocity` (module doc).
    pub fn new(wm: &Wavemaker, depth: f64, duration: f64) -> Result<Paddle, PaddleError> {
        crate::case::check_positive("flume.depth", depth)?;
        crate::case::check_positive("duration", duration)?;
        let components = wm.components(depth);
        let filter = PairFilter {
            sub_cutoff: match &wm.waves {
                Waves::Irregular(s) => s.sub_cutoff,
                Waves::Regular { .. } => 0.0,
            },
        };
        let l1 = first_order::paddle_lines(&components);
        let (l2p, l2m) = if wm.order < 2 {
            (
                Lines::zeros(components.df, 0),
                Lines::zeros(components.df, 0),
            )
        } else {
            match &wm.waves {
                Waves::Regular { height, period } => {
                    // X₂ = o₂ sin(2ωt + 2δ), δ = 0: the line −i o₂ at 2ω (Madsen 1971).
                    let o2 = madsen::madsen(*height, *period, depth).second_harmonic;
                    let mut l = Lines::zeros(components.df, 2);
                    l.coef[2] = Complex64::new(0.0, -o2);
                    (l, Lines::zeros(components.df, 0))
                }
                Waves::Irregular(_) => (
                    second_order::paddle_super_lines(&components),
                    second_order::paddle_sub_lines(&components, filter),
                ),
            }
        };
        let total = Signal::new(&l1.add(&l2p).add(&l2m));
        let mut p = Paddle {
            filter,
            ramp: wm.ramp,
            duration,
            x1: Signal::new(&l1),
            x2_super: Signal::new(&l2p),
            x2_sub: Signal::new(&l2m),
            total,
            components,
            max_stroke: (0.0, 0.0),
            max_velocity: (0.0, 0.0),
        };
        p.scan();
        if let Some(limit) = wm.max_stroke {
            if p.max_stroke.0 > limit {
                return Err(PaddleError::Stroke {
                    max: p.max_stroke.0,
                    t: p.max_stroke.1,
                    limit,
                });
            }
        }
        if let Some(limit) = wm.max_velocity {
            if p.max_velocity.0 > limit {
                return Err(PaddleError::Velocity {
                    max: p.max_velocity.0,
                    t: p.max_velocity.1,
                    limit,
                });
            }
        }
        Ok(p)
    }

    fn scan(&mut self) {
        let f_top = 2.0 * self.components.f.iter().copied().fold(0.0, f64::max);
        let mut step = 1.0 / (64.0 * f_top.max(1e-9));
        if let Some(dt) = self.total.grid_step() {
            step = step.min(dt);
        }
        let end = self
            .duration
            .min(self.ramp + self.components.repeat_period());
        let n = (end / step).ceil() as usize;
        let (mut xs, mut vs) = ((0.0f64, 0.0f64), (0.0f64, 0.0f64));
        for i in 0..=n {
            let t = (i as f64 * step).min(end);
            let (x, v) = self.position_velocity(t);
            if x.abs() > xs.0 {
                xs = (x.abs(), t);
            }
            if v.abs() > vs.0 {
                vs = (v.abs(), t);
            }
        }
        self.max_stroke = xs;
        self.max_velocity = vs;
    }

    /// `(X(t), Ẋ(t))`.
    #[inline]
    pub fn position_velocity(&self, t: f64) -> (f64, f64) {
        if t <= 0.0 {
            return (0.0, 0.0);
        }
        let (r, dr) = ramp(t, self.ramp);
        let (x, v) = self.total.value_and_derivative(t);
        (r * x, r * v + dr * x)
    }

    /// X(t) \[m\]: X(0) = 0, ramped, no drift of the mean.
    #[inline]
    pub fn position(&self, t: f64) -> f64 {
        self.position_velocity(t).0
    }

    /// dX/dt [m/s], the exact derivative of [`Paddle::position`].
    #[inline]
    pub fn velocity(&self, t: f64) -> f64 {
        self.position_velocity(t).1
    }

    /// Ramped parts `(X₁, X₂⁺, X₂⁻)` at t (their sum is X to the interpolation error).
    pub fn parts(&self, t: f64) -> (f64, f64, f64) {
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let r = ramp(t, self.ramp).0;
        (
            r * self.x1.value(t),
            r * self.x2_super.value(t),
            r * self.x2_sub.value(t),
        )
    }

    /// Target first- and second-order (bound) elevation at `x` for each time in `t` (steady,
    /// un-ramped target; see [`super::target`]).
    pub fn target_elevation(&self, x: f64, t: &[f64]) -> (Vec<f64>, Vec<f64>) {
        self.target(x).series(t)
    }

    /// The target at `x` as a reusable evaluator.
    pub fn target(&self, x: f64) -> Target {
        Target::new(&self.components, x, self.filter)
    }

    /// The linear components.
    pub fn components(&self) -> &Components {
        &self.components
    }

    /// Repeat period T_r = 1/Δf \[s\].
    pub fn repeat_period(&self) -> f64 {
        self.components.repeat_period()
    }

    /// Ramp duration \[s\].
    pub fn ramp_duration(&self) -> f64 {
        self.ramp
    }

    /// `(max |X| [m], at t [s])` over [0, duration].
    pub fn max_stroke(&self) -> (f64, f64) {
        self.max_stroke
    }

    /// `(max |Ẋ| [m/s], at t [s])` over [0, duration].
    pub fn max_velocity(&self) -> (f64, f64) {
        self.max_velocity
    }

    /// Upper bound of the interpolation error of the un-ramped X (0 if summed directly) \[m\].
    pub fn interpolation_error_bound(&self) -> f64 {
        self.total.error_bound()
    }
}

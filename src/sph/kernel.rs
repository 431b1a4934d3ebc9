//! The Wendland C2 ("quintic") kernel in 2D (Wendland 1995; as DualSPHysics, Domínguez et al.
//! 2022, eq. 3):
//!
//! `W(r, h) = α_D (1 − q/2)⁴ (2q + 1)`, `q = r/h ∈ [0, 2]`, `α_D = 7 / (4π h²)`,
//!
//! and its gradient `∇_a W_ab = r_ab F(r)`, with `F = (1/r) dW/dr = −5 α_D (1 − q/2)³ / h²`
//! (differentiating: `dW/dq = −5 q α_D (1 − q/2)³`).
use super::lanes::Real;
use std::f64::consts::PI;

/// Wendland C2 kernel for a fixed smoothing length.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Wendland {
    /// Smoothing length h \[m\].
    pub h: f64,
    /// Normalisation α_D = 7/(4πh²).
    pub alpha_d: f64,
    /// Gradient constant −5 α_D / h².
    pub bgrad: f64,
    /// Support radius squared (2h)².
    pub support2: f64,
    /// 1/(2h), so that `1 − q/2 = 1 − r/(2h)` needs no division.
    pub inv_2h: f64,
}

impl Wendland {
    /// The kernel for smoothing length `h`.
    pub fn new(h: f64) -> Self {
        let alpha_d = 7.0 / (4.0 * PI * h * h);
        Self {
            h,
            alpha_d,
            bgrad: -5.0 * alpha_d / (h * h),
            support2: 4.0 * h * h,
            inv_2h: 0.5 / h,
        }
    }

    /// `W(r)`; zero beyond `2h`.
    #[inline(always)]
    pub fn w<T: Real>(&self, r: T) -> T {
        let s = T::splat;
        let q = r / s(self.h);
        let t = s(1.0) - s(0.5) * q;
        let t2 = t * t;
        (s(self.alpha_d) * t2 * t2 * (s(2.0) * q + s(1.0))).zero_where_at_least(q, 2.0)
    }

    /// `F(r) = (1/r) dW/dr` for `r < 2h` (the caller has checked the support), so that
    /// `∇_a W_ab = (x_a − x_b) F`.
    #[inline(always)]
    pub fn f<T: Real>(&self, r: T) -> T {
        let t = T::splat(1.0) - r * T::splat(self.inv_2h);
        T::splat(self.bgrad) * t * t * t
    }
}

//! Tait equation of state (Monaghan 1994; Batchelor 1967), as DualSPHysics (Domínguez et al.
//! 2022, eq. 8): `p = B [(ρ/ρ0)^γ − 1]`, `B = c0² ρ0 / γ`, `γ = 7`; and its inverse
//! `ρ = ρ0 (1 + p/B)^{1/γ}` used for the hydrostatic initial state.

/// The polytropic exponent γ of the Tait equation.
pub const GAMMA: f64 = 7.0;

/// Tait equation of state with reference density `rho0` and sound speed `c0`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tait {
    /// Reference density ρ0 [kg/m³].
    pub rho0: f64,
    /// Reference sound speed c0 [m/s].
    pub c0: f64,
    /// B = c0² ρ0 / γ \[Pa\].
    pub b: f64,
}

impl Tait {
    /// The EOS for `rho0` and `c0`.
    pub fn new(rho0: f64, c0: f64) -> Self {
        Self {
            rho0,
            c0,
            b: c0 * c0 * rho0 / GAMMA,
        }
    }

    /// Pressure `p(ρ) = B [(ρ/ρ0)^7 − 1]` (γ = 7 by three multiplications).
    #[inline(always)]
    pub fn pressure(&self, rho: f64) -> f64 {
        let r = rho / self.rho0;
        let r2 = r * r;
        let r3 = r2 * r;
        self.b * (r3 * r3 * r - 1.0)
    }

    /// Density from pressure, `ρ = ρ0 (1 + p/B)^{1/γ}`.
    pub fn density(&self, p: f64) -> f64 {
        self.rho0 * (1.0 + p / self.b).powf(1.0 / GAMMA)
    }

    /// Sound speed `c = c0 (ρ/ρ0)^{(γ−1)/2}`.
    pub fn sound_speed(&self, rho: f64) -> f64 {
        self.c0 * (rho / self.rho0).powf(0.5 * (GAMMA - 1.0))
    }
}

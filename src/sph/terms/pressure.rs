//! Pressure gradient of the momentum equation (DualSPHysics form, Domínguez et al. 2022, eq. 5;
//! Monaghan 1992):
//!
//! `dv_a/dt |_p = − Σ_b m_b (p_a + p_b)/(ρ_a ρ_b) ∇_a W_ab`.
//!
//! The symmetric form conserves linear momentum exactly (the pair force is antisymmetric).
use crate::sph::lanes::Real;

/// `−m (p_a + p_b)/(ρ_a ρ_b)`, which times `F r_ab` is the pair's acceleration of `a`.
/// Arguments: `m_inv_ra = m/ρ_a` (per particle `a`), `inv_rb = 1/ρ_b`.
#[inline(always)]
pub fn pair<T: Real>(m_inv_ra: T, p_a: T, p_b: T, inv_rb: T) -> T {
    -m_inv_ra * (p_a + p_b) * inv_rb
}

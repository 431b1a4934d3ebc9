//! Continuity equation (Domínguez et al. 2022, eq. 4; Monaghan 1992):
//!
//! `dρ_a/dt = ρ_a Σ_b (m_b/ρ_b) v_ab · ∇_a W_ab`.
//!
//! For dynamic boundary particles (Crespo et al. 2007) the same sum runs over fluid neighbours.
use crate::sph::lanes::Real;

/// `ρ_a m/ρ_b v_ab·r_ab`, which times `F` is the pair's contribution. Arguments:
/// `rho_a_m = ρ_a m` (per particle `a`), `inv_rb = 1/ρ_b`, `dot = v_ab·r_ab`.
#[inline(always)]
pub fn pair<T: Real>(rho_a_m: T, inv_rb: T, dot: T) -> T {
    rho_a_m * inv_rb * dot
}

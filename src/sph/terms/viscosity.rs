//! Monaghan (1992) artificial viscosity, as DualSPHysics applies it (Domínguez et al. 2022,
//! eq. 6; Monaghan 1992, eq. 4.1) between fluid–fluid and fluid–boundary pairs:
//!
//! `Π_ab = −α c̄ μ_ab / ρ̄_ab` if `v_ab·r_ab < 0`, else 0, with
//! `μ_ab = h v_ab·r_ab / (r_ab² + η²)`, `η² = 0.01 h²`, `c̄ = c0`, `ρ̄_ab = (ρ_a + ρ_b)/2`,
//!
//! added to the momentum equation as `− Σ_b m_b Π_ab ∇_a W_ab`. The same `μ_ab` bounds the
//! viscous time step (Monaghan & Kos 1999).
use crate::sph::lanes::Real;

/// `−m Π_ab`, which times `F r_ab` is the pair's viscous acceleration of `a`; zero for
/// separating pairs (branch-free through `min(dot, 0)`). Arguments: `cv = 2 α c0 h m`,
/// `dot = v_ab·r_ab`, `inv = 1/(r² + η²)`. (`−m Π = m α c0 h dot inv / ρ̄ = cv dot inv/(ρ_a+ρ_b)`.)
#[inline(always)]
pub fn pair<T: Real>(cv: T, dot: T, inv: T, rho_a: T, rho_b: T) -> T {
    cv * dot.neg_part() * inv / (rho_a + rho_b)
}

/// The kinematic viscosity the term acts as in 2D, `ν = α h c0 / (2(d + 2)) = α h c0 / 8`
/// (Monaghan 2005, Rep. Prog. Phys. 68, 1703) [m²/s].
pub fn equivalent_nu(alpha: f64, h: f64, c0: f64) -> f64 {
    alpha * h * c0 / 8.0
}

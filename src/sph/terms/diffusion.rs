//! Density diffusion in the continuity equation: the δ-SPH term of Molteni & Colagrossi (2009,
//! eq. 8) and its correction by Fourtakas et al. (2019, eqs. 19–21), which subtracts the
//! hydrostatic density difference so that the term does not diffuse the hydrostatic
//! stratification (the point of Fourtakas: without it, the term drives a spurious flow near the
//! bed of a tank at rest):
//!
//! `D_a = 2 δ h c0 Σ_b (ρ_b − ρ_a − ρ^H_ba) (r_ba · ∇_a W_ab)/(r_ab² + η²) V_b`, `V_b = m_b/ρ_b`,
//!
//! with `ρ^H_ba = 0` for Molteni–Colagrossi. Note `r_ba·∇_a W_ab = −r² F ≥ 0`, so the term
//! pulls `ρ_a` towards `ρ_b`. Fourtakas et al. give the hydrostatic difference as
//! `ρ^H_ba = ρ0 [(1 + ρ0 g (z_a − z_b)/B)^{1/γ} − 1]`; we use its first-order form
//! `ρ^H_ba = ρ0 g (z_a − z_b) / c0²` (since `ρ0/(γB) = 1/c0²`). Over a kernel support
//! `ρ0 g |z_ab|/B ≤ 2h·g·γ/c0² ≈ 10⁻⁴` at coefsound = 20, so the two differ by ~10⁻⁴ of a quantity
//! that is itself ~10⁻⁴ ρ0 — far below round-off of the density sums — and the pair loop is
//! spared a `powf`. As DualSPHysics' Fourtakas option ("DDT2"), the term acts between fluid
//! particles only. [`antuono_pair`] is the alternative correction of Antuono et al. (2010).

/// `k m (ρ_b − ρ_a − ρ^H_ba) (−r²)/(r² + η²) / ρ_b`, which times `F` is the pair's contribution
/// to `dρ_a/dt`. Arguments: `km = 2 δ h c0 m` (0 switches the term off), `inv_rb = 1/ρ_b`,
/// `rh_ba = ρ^H_ba`, `inv = 1/(r² + η²)`.
#[inline(always)]
pub fn pair(km: f64, rho_a: f64, rho_b: f64, inv_rb: f64, rh_ba: f64, r2: f64, inv: f64) -> f64 {
    km * ((rho_b - rho_a) - rh_ba) * (-r2) * inv * inv_rb
}

/// The correction of Antuono, Colagrossi, Marrone & Molteni (2010, Comput. Phys. Commun. 181,
/// 532–549, eqs. 2–3) to the Molteni–Colagrossi term: with `ψ_ab = 2(ρ_b − ρ_a) r_ba/r² −
/// (∇ρ_a^L + ∇ρ_b^L)`, `D_a = δ h c0 Σ_b ψ_ab·∇_a W_ab V_b`, the first part is [`pair`] (with
/// `ρ^H = 0`) and this is the second, `−δ h c0 (∇ρ_a^L + ∇ρ_b^L)·r_ab V_b`, which times `F` is
/// the pair's contribution. `∇ρ^L` is the renormalised density gradient
/// `∇ρ_a^L = Σ_b (ρ_b − ρ_a) L_a ∇_a W_ab V_b`, `L_a = [Σ_b r_ba ⊗ ∇_a W_ab V_b]⁻¹` (Randles &
/// Libersky 1996): exact for a linear field even where the kernel is truncated, so the term
/// vanishes for any linear density field — the hydrostatic one and, at the free surface, the
/// wave's dynamic one — and diffuses only the higher-order (noise) part. Arguments:
/// `km = 2 δ h c0 m`, `inv_rb = 1/ρ_b`, `gdot = (∇ρ_a^L + ∇ρ_b^L)·r_ab`.
#[inline(always)]
pub fn antuono_pair(km: f64, inv_rb: f64, gdot: f64) -> f64 {
    -0.5 * km * gdot * inv_rb
}

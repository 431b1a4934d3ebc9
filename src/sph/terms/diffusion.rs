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
//!
//! **Not in the free-surface band** (`numerics.diffusion_surface`, default [`DIVR_SURFACE`];
//! 0 applies the term everywhere, as DualSPHysics does). A particle whose divergence of position
//! `∇·r_a = −Σ_b V_b r_ab·∇_a W_ab` (Lee et al. 2008, J. Comput. Phys. 227, 8417–8436; 2 in a full
//! 2D support, about 1 on the surface; summed over fluid and wall neighbours in the same pass as
//! the term) is below [`DIVR_SURFACE`] (`numerics.diffusion_surface`) gets no diffusion. There the
//! kernel is truncated and the sum above is not a Laplacian: Fourtakas' correction removes the
//! hydrostatic difference, but a wave's dynamic density `ρ0 g η cosh kz / (c0² cosh kh)` varies
//! across the support too, and the truncated sum relaxes it at a rate of order `δ c0 ∂ρ/∂z` —
//! a term in phase with the surface velocity, i.e. a damper on the wave (Antuono et al. 2010
//! on the inconsistency of the Molteni–Colagrossi term at a free surface; Antuono's own
//! correction, renormalised gradients, removes only part of it here). This switch is meadow's,
//! chosen on the measurements below, not a published scheme; the interior, where the term does
//! its job of smoothing the pressure, keeps it.
//!
//! **The guard for thin sheets.** Without it, the quick tier's Løvås–Tørum run (h/dp 10, a 1:30
//! beach) stopped at t = 30.5 s on a particle in the swash near the shoreline (x = 25.8 m,
//! z = 0.27 m, density 660 kg/m³ below the 700 limit): a thin sheet of water is all surface band,
//! and without diffusion nothing keeps its densities from drifting as it stretches. The guard of
//! [`surface_weight`] gives such a particle its diffusion back as soon as its density strays from
//! ρ0 by more than the band's hydrostatic range allows (it leaves the standing-wave figures below
//! unchanged to the digits shown); with it that run goes through its 45 s (g1 Hm0 0.1367 m
//! against the lab's 0.1374 m; 0.1413 m with diffusion everywhere), and the whole quick tier
//! passes (11 of 11 checks).
//!
//! **Cost.** The divergence of position is summed in the same pass (three products per pair) and
//! the diffusion kept apart: on the validation benchmark case (`meadow bench --preset
//! validation`, 7,884 particles, 1 thread) callgrind counts 1.107 × the instructions of the term
//! everywhere (20,900 against 18,900 per particle-step, set-up included).
//!
//! **Measured** (`examples/standing_wave.rs`, [`crate::sph::standing_wave`]: a linear standing
//! wave a 0.02 m, T 1.2 s, h 0.5 m (kh 1.54, λ = 49 dp at h/dp 12) in a closed tank one wavelength
//! long, 10 periods, mDBC free slip, coefh 2, coefsound 10, α 0.001; the decay rate of the modal
//! velocity as the loss a progressive wave would have, %/m; Lamb's viscous decay of α's
//! `ν = α h c0/8` is 0.57 %/m at h/dp 12):
//!
//! | diffusion | h/dp 8 | h/dp 12 | h/dp 16 |
//! |---|---|---|---|
//! | Fourtakas δ 0.1 everywhere (the earlier default) | 3.03 | 2.02 | 1.40 |
//! | Fourtakas δ 0.05 / 0.02 / 0.01 everywhere | | 1.51 / 1.29 / 0.95 | |
//! | Antuono δ 0.1 everywhere | | 1.46 | |
//! | none | | 0.76 | 0.33 |
//! | none, α 0 | | 0.14 | |
//! | Fourtakas δ 0.1, off below ∇·r 1.5 / 1.8 / 1.85 | | 1.89 / 1.00 / 0.96 | |
//! | **Fourtakas δ 0.1, off below ∇·r 1.9** (the default) | 0.74 | 0.54 | 0.43 |
//! | Fourtakas δ 0.1, off below ∇·r 1.95 | | 0.67 | |
//! | off below 1.8, α 0 | | 0.49 | |
//!
//! A T 2 s wave in 0.4 m (kh 0.72, λ = 105 dp): 0.46 %/m everywhere, 0.16 off below 1.9, 0.21
//! without diffusion. In the bare flume (`examples/flume_accuracy.rs`, second-order paddle, 12 m
//! flume damped from 8 m, h/dp 12, mass-column gauges), the T 1.2 s wave (H 0.04 m) at 0.5, 1,
//! 2, 3, 4, 5, 6, 7 m, 2a₁/H − 1 over 12–21.6 s: everywhere +1.8, −0.4, −2.3, −4.7, −6.9, −8.9,
//! −11.1, −12.5 %; off below 1.9 +1.9, +0.9, −0.7, −1.5, −2.2, −2.1, −3.6, −3.0 %. The T 2 s wave
//! (H 0.06 m, 8–16 s, incident and reflected waves separated at 1–7 m): incident at the paddle
//! −0.84 → −0.75 %, loss 0.45 → 0.29 %/m.
use crate::sph::lanes::Real;

/// The default free-surface threshold of the term: particles with a smaller divergence of
/// position get no diffusion (see the module doc for how it was chosen).
pub const DIVR_SURFACE: f64 = 1.9;

/// The weight of a particle's density diffusion with the free-surface option: 1 in the
/// interior (`divr ≥ threshold`), 0 in the free-surface band — unless the particle's density
/// strays from ρ0 by more than `guard` (`dev = ρ_a − ρ0`). `guard = 2 ρ0 g (2h)/c0²` is twice the
/// hydrostatic density range of a band one kernel support deep, so a wave's surface particles
/// stay inside it, while a thin sheet stretching in a swash leaves it at once and gets the term
/// back.
#[inline(always)]
pub fn surface_weight(divr: f64, threshold: f64, dev: f64, guard: f64) -> f64 {
    if divr >= threshold || dev.abs() > guard {
        1.0
    } else {
        0.0
    }
}

/// `k m (ρ_b − ρ_a − ρ^H_ba) (−r²)/(r² + η²) / ρ_b`, which times `F` is the pair's contribution
/// to `dρ_a/dt`. Arguments: `km = 2 δ h c0 m` (0 switches the term off), `inv_rb = 1/ρ_b`,
/// `rh_ba = ρ^H_ba`, `inv = 1/(r² + η²)`.
#[inline(always)]
pub fn pair<T: Real>(km: T, rho_a: T, rho_b: T, inv_rb: T, rh_ba: T, r2: T, inv: T) -> T {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The guard's scale: a particle 2h below a resting surface (h/dp 12 in 0.5 m, coefh 2,
    /// coefsound 10) sits at half the guard, so the band's own hydrostatic range never trips
    /// it; a stretched sheet at −1 % does.
    #[test]
    fn surface_weight_keeps_the_term_in_the_interior_and_for_straying_densities() {
        let (rho0, g, c0) = (1000.0, crate::G, 10.0 * (crate::G * 0.5).sqrt());
        let h = 2.0 * std::f64::consts::SQRT_2 * 0.5 / 12.0;
        let guard = 2.0 * rho0 * g * 2.0 * h / (c0 * c0);
        let band_bottom = rho0 * g * 2.0 * h / (c0 * c0);
        assert_eq!(surface_weight(1.95, DIVR_SURFACE, 0.0, guard), 1.0);
        assert_eq!(surface_weight(1.2, DIVR_SURFACE, band_bottom, guard), 0.0);
        assert_eq!(surface_weight(1.2, DIVR_SURFACE, -0.01 * rho0, guard), 1.0);
        assert!(guard < 0.01 * rho0, "guard {guard} kg/m³");
    }
}

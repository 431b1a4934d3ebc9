//! Monaghan (1992) artificial viscosity, as DualSPHysics applies it (Domínguez et al. 2022,
//! eq. 6; Monaghan 1992, eq. 4.1) between fluid–fluid and fluid–boundary pairs:
//!
//! `Π_ab = −α c̄ μ_ab / ρ̄_ab` if `v_ab·r_ab < 0`, else 0, with
//! `μ_ab = h v_ab·r_ab / (r_ab² + η²)`, `η² = 0.01 h²`, `c̄ = c0`, `ρ̄_ab = (ρ_a + ρ_b)/2`,
//!
//! added to the momentum equation as `− Σ_b m_b Π_ab ∇_a W_ab`. The same `μ_ab` bounds the
//! viscous time step (Monaghan & Kos 1999).
//!
//! **Reconstructed form** (`[numerics] viscosity_form = "reconstructed"`; off by default). The
//! term above acts on the whole approach velocity of a pair, so on a smooth wave's orbital
//! motion as much as on particle noise: it damps a wave as a kinematic viscosity `α h c0 / 8`
//! would (Lamb's `2νk²`; `docs/studies/artificial_viscosity/`). Rosswog (2015, MNRAS 448,
//! 3628–3664) and Frontiere, Raskin & Owen (2017, J. Comput. Phys. 332, 160–209, CRKSPH) let the
//! dissipative terms see only what a slope-limited linear reconstruction of the velocity to the
//! pair's midpoint leaves of the jump. meadow applies that idea to the projected approach:
//! with `S` the symmetric part of a particle's renormalised velocity gradient (fluid neighbours;
//! the gradient renormalisation of Randles & Libersky 1996, CMAME 139, 375–408: `G = g M⁻¹`, `g = Σ_b V_b (v_b − v_a) ⊗ ∇_a W_ab`, `M = Σ_b V_b r_ba ⊗ ∇_a W_ab`, exact for a
//! linear field, as Antuono's density gradients of [`super::diffusion`]), each side predicts the
//! pair's approach `q_a = r_ab·S_a r_ab`, `q_b = r_ab·S_b r_ab` (for a linear field both equal
//! `v_ab·r_ab`), and the van Leer (1974) limiter of the two slopes, `φ = 4 q_a q_b/(q_a + q_b)²`
//! (0 where they disagree in sign), gives the smooth part `H_ab = ½ φ (q_a + q_b) = 2 q_a q_b /
//! (q_a + q_b)`, their harmonic mean ([`reconstructed`]). The viscous term then takes
//! `v_ab·r_ab − min(H_ab, 0)` in place of `v_ab·r_ab`: the part of an approach the smooth field
//! does not explain. It stays symmetric in a, b (momentum is conserved) and dissipative: it
//! acts only on approaching pairs and never on more than their whole approach. A fluid–wall
//! pair takes the fluid particle's prediction alone, `H_ab = q_a` ([`reconstructed_wall`]; the
//! wall's velocity, its own or its free-slip mirror of the fluid's, has no gradient of its own).
//! This pair form is meadow's; the two papers reconstruct each velocity component in their
//! Riemann-type dissipation.
use crate::sph::lanes::Real;

/// `−m Π_ab`, which times `F r_ab` is the pair's viscous acceleration of `a`; zero for
/// separating pairs (branch-free through `min(dot, 0)`). Arguments: `cv = 2 α c0 h m`,
/// `dot = v_ab·r_ab`, `inv = 1/(r² + η²)`. (`−m Π = m α c0 h dot inv / ρ̄ = cv dot inv/(ρ_a+ρ_b)`.)
#[inline(always)]
pub fn pair<T: Real>(cv: T, dot: T, inv: T, rho_a: T, rho_b: T) -> T {
    cv * dot.neg_part() * inv / (rho_a + rho_b)
}

/// The approach `q = r_ab·S r_ab` that a velocity-gradient symmetric part `S` = (xx, xz, zz)
/// predicts for `r_ab = (dx, dz)`: `S_xx dx² + S_xz (2 dx dz) + S_zz dz²` (in this order in
/// every path, so that the lanes give the bits of the scalar loop).
#[inline(always)]
pub fn projected<T: Real>(s: [T; 3], dx: T, dz: T) -> T {
    s[0] * (dx * dx) + s[1] * (T::splat(2.0) * dx * dz) + s[2] * (dz * dz)
}

/// The van Leer-limited mean of the two sides' predictions: `2 q_a q_b/(q_a + q_b)` where they
/// agree in sign, else 0, written without a branch as
/// `2 max(q_a q_b, 0) (q_a + q_b) / ((q_a + q_b)² + 10⁻³⁰)` (the `10⁻³⁰` m⁴/s² only keeps
/// `0/0` out where both are 0 or they cancel; against `(q_a + q_b)²` of a flow it is nothing).
#[inline(always)]
pub fn harmonic<T: Real>(qa: T, qb: T) -> T {
    let p = qa * qb;
    let pos = p - p.neg_part();
    let sum = qa + qb;
    T::splat(2.0) * pos * sum / (sum * sum + T::splat(1e-30))
}

/// The smooth part `H_ab` of a pair's approach `v_ab·r_ab` under the reconstructed form (module
/// doc): [`harmonic`] of the approaches [`projected`] from the two particles' velocity-gradient
/// symmetric parts `sa`, `sb` = (xx, xz, zz) for `r_ab = (dx, dz)`.
#[inline(always)]
pub fn reconstructed<T: Real>(sa: [T; 3], sb: [T; 3], dx: T, dz: T) -> T {
    harmonic(projected(sa, dx, dz), projected(sb, dx, dz))
}

/// The smooth part of a fluid–wall pair's approach under the reconstructed form: the fluid
/// particle's prediction `q_a = r_ab·S_a r_ab` ([`projected`]; module doc).
#[inline(always)]
pub fn reconstructed_wall<T: Real>(sa: [T; 3], dx: T, dz: T) -> T {
    projected(sa, dx, dz)
}

/// A neighbour's terms of the renormalised velocity gradient's sums (module doc): with
/// `fv = F_ab V_b` (`∇_a W_ab = F r_ab`), `r_ab = (dx, dz)` and `(du, dw) = (v_b − v_a) fv`, the
/// terms of `M = −Σ F V r_ab ⊗ r_ab` (xx, xz, zz) and of `g_ij = Σ (v_b − v_a)_i F V r_ab,j` (xx,
/// xz, zx, zz); written once for the scalar loop and the lanes.
#[inline(always)]
pub fn gradient_terms<T: Real>(fv: T, dx: T, dz: T, du: T, dw: T) -> [T; 7] {
    [
        -(fv * dx * dx),
        -(fv * dx * dz),
        -(fv * dz * dz),
        du * dx,
        du * dz,
        dw * dx,
        dw * dz,
    ]
}

/// The symmetric part (xx, xz, zz) of `G = g M⁻¹` from the sums of [`gradient_terms`]
/// (`M⁻¹ = [[M_zz, −M_xz], [−M_xz, M_xx]] / det M`); zero where `M` is singular
/// (`det M ≤ 10⁻⁶ (tr M)²`: an isolated particle), which leaves the plain term there.
pub fn symmetric_gradient(sums: [f64; 7]) -> [f64; 3] {
    let [mxx, mxz, mzz, gxx, gxz, gzx, gzz] = sums;
    let det = mxx * mzz - mxz * mxz;
    if det <= 1e-6 * (mxx + mzz) * (mxx + mzz) {
        return [0.0; 3];
    }
    let (ixx, ixz, izz) = (mzz / det, -mxz / det, mxx / det);
    let g_xx = gxx * ixx + gxz * ixz;
    let g_xz = gxx * ixz + gxz * izz;
    let g_zx = gzx * ixx + gzz * ixz;
    let g_zz = gzx * ixz + gzz * izz;
    [g_xx, 0.5 * (g_xz + g_zx), g_zz]
}

/// The kinematic viscosity the term acts as in 2D, `ν = α h c0 / (2(d + 2)) = α h c0 / 8`
/// (Monaghan 2005, Rep. Prog. Phys. 68, 1703) [m²/s].
pub fn equivalent_nu(alpha: f64, h: f64, c0: f64) -> f64 {
    alpha * h * c0 / 8.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear velocity field `v = G x` (any G): both sides predict the pair's approach exactly,
    /// so the smooth part is the whole of `v_ab·r_ab` and the reconstructed term sees nothing.
    #[test]
    fn a_linear_field_is_all_smooth() {
        let g = [[0.3, -1.1], [0.7, -0.2]];
        let s = [g[0][0], 0.5 * (g[0][1] + g[1][0]), g[1][1]];
        for (xa, xb) in [([0.1, 0.2], [0.13, 0.18]), ([0.0, 0.0], [-0.02, 0.05])] {
            let v = |x: [f64; 2]| {
                [
                    g[0][0] * x[0] + g[0][1] * x[1],
                    g[1][0] * x[0] + g[1][1] * x[1],
                ]
            };
            let (va, vb) = (v(xa), v(xb));
            let (dx, dz) = (xa[0] - xb[0], xa[1] - xb[1]);
            let dot = (va[0] - vb[0]) * dx + (va[1] - vb[1]) * dz;
            let h: f64 = reconstructed(s, s, dx, dz);
            assert!((h - dot).abs() <= 1e-14 * dot.abs(), "{h} {dot}");
        }
    }

    /// Symmetric in the two particles, zero when their predictions disagree in sign, and
    /// between the smaller prediction and twice it when they agree (a harmonic mean).
    #[test]
    fn limiter_is_symmetric_and_bounded() {
        let (sa, sb) = ([1.0, 0.2, -0.3], [0.4, -0.1, 0.5]);
        for (dx, dz) in [(0.01, 0.0), (0.0, 0.01), (0.007, -0.007), (0.003, 0.009)] {
            let (h1, h2): (f64, f64) =
                (reconstructed(sa, sb, dx, dz), reconstructed(sb, sa, dx, dz));
            assert_eq!(h1, h2);
            let q = |s: [f64; 3]| s[0] * dx * dx + 2.0 * s[1] * dx * dz + s[2] * dz * dz;
            let (qa, qb) = (q(sa), q(sb));
            if qa * qb <= 0.0 {
                assert_eq!(h1, 0.0);
            } else {
                let m = qa.abs().min(qb.abs());
                assert!(h1.signum() == qa.signum() && h1.abs() >= m && h1.abs() <= 2.0 * m);
            }
        }
        // dz-only pair: qa = -0.3e-4, qb = 0.5e-4 disagree.
        assert_eq!(reconstructed(sa, sb, 0.0f64, 0.01), 0.0);
        // Both predictions zero (a fluid at rest), or cancelling: 0, not NaN.
        assert_eq!(harmonic(0.0f64, 0.0), 0.0);
        assert_eq!(harmonic(1e-3f64, -1e-3), 0.0);
    }
}

//! Modified dynamic boundary conditions (mDBC; English, Domínguez, Vacondio, Crespo, Stansby,
//! Lind, Chiapponi & Gómez-Gesteira 2022, Comp. Part. Mech. 9, 1–15, §3), for the bed, the piston
//! and the end wall.
//!
//! With the original dynamic boundary (DBC; Crespo et al. 2007) a boundary particle's density
//! evolves by the continuity equation over its fluid neighbours, so it can only push once the
//! fluid has been compressed against it: a gap of order h opens between wall and fluid, the wall
//! acts at an ill-defined position, and (its density being clamped at ρ0) it can never hold the
//! fluid back by suction. mDBC instead places the wall (the *interface*) dp/2 in front of the
//! first boundary layer and gives each boundary particle `b` the density the fluid would have at
//! its position, from the fluid around its **ghost node** `r_g = r_b + n_b`, the mirror image of
//! `r_b` across the interface (`n_b` from the geometry; at a corner the mirror through the corner
//! point).
//!
//! At the ghost node the fluid density `ρ_g` comes from the first-order consistent kernel
//! interpolation of Liu & Liu (2006, Appl. Numer. Math. 56, 19–36; English et al. 2022,
//! eqs. 7–9): with `dr_j = r_g − r_j`, `V_j = m_j/ρ_j` and `∇W = ∇_g W(r_g − r_j)`,
//!
//! ```text
//! | Σ V W      Σ V dx W      Σ V dz W    | |  ρ_g   |   | Σ m W   |
//! | Σ V ∂xW    Σ V dx ∂xW    Σ V dz ∂xW  | | −∂xρ_g | = | Σ m ∂xW |
//! | Σ V ∂zW    Σ V dx ∂zW    Σ V dz ∂zW  | | −∂zρ_g |   | Σ m ∂zW |
//! ```
//!
//! (the Taylor expansion `ρ_j = ρ_g − ∇ρ_g·dr_j` inserted into the three kernel sums). Where the
//! matrix is near-singular (`|det A| < 10⁻³`: too few fluid neighbours, or fluid on one side of
//! the support only — a ghost node near the free surface, behind the piston or in a corner) or
//! ill conditioned (`dp² ‖A‖∞ ‖A⁻¹‖∞ > 50`) the zeroth-order Shepard value `Σ m W / Σ V W` is
//! used, and where the ghost node sees hardly any fluid (`Σ V W < 0.1`) that value is floored at
//! ρ0, so that a wall above the water never pulls fluid up. (The condition-number guard is
//! DualSPHysics'. On lattice supports cut by a straight edge or a corner, scanned at coefh 2 for
//! edge distances 0.5–5 dp, it never acts before the other two — the condition number passes 50
//! only where `Σ V W` is already below 0.1 — so it guards irregular particle clouds only; the
//! pressure cloning below is what keeps the deep layers bounded.)
//!
//! The boundary particle then gets the ghost's pressure plus the pressure difference the fluid's
//! own momentum balance puts between the two points, **pressure cloning**
//! `p_b = p_g + ρ0 (g − a_w)·(r_b − r_g)` with `a_w` the wall's acceleration (Marrone, Antuono,
//! Colagrossi, Colicchio, Le Touzé & Graziani 2011, CMAME 200, 1526–1542, for their fixed ghost
//! particles), i.e. `ρ_b = ρ_g + ρ0 (g − a_w)·(r_b − r_g)/c0²` with the EOS linearised at ρ0. This
//! is what DualSPHysics 5.4's second-generation mDBC does (its `Mdbc2PressClone`, with the same
//! determinant, condition-number and kernel-sum thresholds), and it replaces English et al.'s
//! extrapolation `ρ_b = ρ_g + ∇ρ_g·(r_b − r_g)`: a boundary layer filling 2h puts the deepest
//! ghost nodes ~4h from their particles, where the extrapolated gradient multiplies the noise of
//! the interpolation (the density of a bed particle behind the piston or under a beach's
//! shoreline ran out of bounds within 2 s), while the momentum balance is exact for a fluid at
//! rest and needs no gradient. The density is *set* at every force evaluation, not integrated,
//! and may fall below ρ0: the wall can hold the water back by suction as a piston does.
//!
//! The velocity a fluid particle sees in a boundary neighbour is the wall's own (fixed: 0; piston:
//! its velocity) in the continuity equation. In the viscous term it is the wall's velocity
//! (`slip = "no-slip"`, the artificial viscosity then shears the fluid against the wall, as DBC)
//! or, with `slip = "free-slip"`, the Shepard-interpolated fluid velocity at the ghost node with
//! its normal component reflected about the wall's, `v_b = v_g − 2((v_g − v_w)·n̂) n̂` (no
//! tangential shear; the normal relative motion is kept, so that the viscous term still damps
//! approach to the wall). Free slip is the right wall for wave flumes at the resolutions SPH can
//! afford: a laboratory bed's boundary layer is ~1 mm thick (√(2ν/ω) for water), far below dp,
//! and a no-slip wall resolved by a few particles dissipates orders of magnitude more.
use super::lanes::Real;
use crate::case::flume::Flume;

use super::particles::PISTON;

/// Ghost-node offsets `n_b = r_g − r_b` of the boundary particles `(x, z, kind)` of `flume`:
/// piston particles mirror across the piston face `x = 0` at rest (the offset moves with the
/// piston); the end wall's across `x = length`; bed particles across the nearest point of the bed
/// line (extended flat behind the paddle) or, beyond the end wall, through the corner.
pub fn ghost_offsets(flume: &Flume, x: &[f64], z: &[f64], kind: &[u8]) -> (Vec<f64>, Vec<f64>) {
    let l = flume.length;
    let zl = flume.bed_z(l);
    // The fluid domain's lower boundary: bed vertices from far behind the paddle to the end wall,
    // then up the end wall.
    let mut poly: Vec<(f64, f64)> = vec![(-1.0e6, flume.bed_z(0.0))];
    poly.extend(flume.bed.iter().copied().filter(|v| v.0 > 0.0 && v.0 < l));
    poly.push((0.0, flume.bed_z(0.0)));
    poly.sort_by(|a, b| a.0.total_cmp(&b.0));
    poly.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    poly.push((l, zl));
    poly.push((l, zl + 1.0e6));
    let mut gdx = Vec::with_capacity(x.len());
    let mut gdz = Vec::with_capacity(x.len());
    for i in 0..x.len() {
        let (xb, zb) = (x[i], z[i]);
        if kind[i] == PISTON {
            gdx.push(-2.0 * xb);
            gdz.push(0.0);
            continue;
        }
        let (cx, cz) = nearest_on_polyline(&poly, xb, zb);
        gdx.push(2.0 * (cx - xb));
        gdz.push(2.0 * (cz - zb));
    }
    (gdx, gdz)
}

/// The point of the polyline nearest to `(x, z)` (the first of equals, in vertex order).
fn nearest_on_polyline(poly: &[(f64, f64)], x: f64, z: f64) -> (f64, f64) {
    let mut best = (f64::INFINITY, (x, z));
    for w in poly.windows(2) {
        let ((x0, z0), (x1, z1)) = (w[0], w[1]);
        let (ex, ez) = (x1 - x0, z1 - z0);
        let len2 = ex * ex + ez * ez;
        let s = if len2 > 0.0 {
            (((x - x0) * ex + (z - z0) * ez) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (px, pz) = (x0 + s * ex, z0 + s * ez);
        let d2 = (x - px) * (x - px) + (z - pz) * (z - pz);
        if d2 < best.0 - 1e-15 {
            best = (d2, (px, pz));
        }
    }
    best.1
}

/// Kernel sums over the fluid around a ghost node (accumulated by the caller, in index order).
/// `repr(C)`: 14 `f64` in the order of [`GhostSums::terms`], which the AVX2 gather adds to four
/// at a time.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct GhostSums {
    /// The matrix `A` of the module doc (row-major).
    pub a: [[f64; 3]; 3],
    /// `(Σ m W, Σ m ∂xW, Σ m ∂zW)`.
    pub b: [f64; 3],
    /// `Σ V W u`, `Σ V W w` (Shepard velocity numerators; the denominator is `a[0][0]`).
    pub vu: f64,
    /// See `vu`.
    pub vw: f64,
}

impl GhostSums {
    /// Add fluid particle `j`: `dr = r_g − r_j`, `wk = W`, `f = F` (so `∇W = dr F`), mass `m`,
    /// density `rho`, velocity `(u, w)`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn add(&mut self, dx: f64, dz: f64, wk: f64, f: f64, m: f64, rho: f64, u: f64, w: f64) {
        self.add_terms(&Self::terms(dx, dz, wk, f, m, rho, u, w));
    }

    /// What fluid particle `j` adds (the arguments of [`GhostSums::add`]), in the order of
    /// [`GhostSums::add_terms`]: `a` row by row, `b`, `vu`, `vw`. Written once for one particle
    /// (`f64`) and for four in AVX2 lanes.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn terms<T: Real>(dx: T, dz: T, wk: T, f: T, m: T, rho: T, u: T, w: T) -> [T; 14] {
        let v = m / rho;
        let (gx, gz) = (f * dx, f * dz);
        let (vw, vgx, vgz) = (v * wk, v * gx, v * gz);
        [
            vw,
            dx * vw,
            dz * vw,
            vgx,
            dx * vgx,
            dz * vgx,
            vgz,
            dx * vgz,
            dz * vgz,
            m * wk,
            m * gx,
            m * gz,
            vw * u,
            vw * w,
        ]
    }

    /// Add one particle's [`GhostSums::terms`].
    #[inline(always)]
    pub fn add_terms(&mut self, t: &[f64; 14]) {
        for (i, row) in self.a.iter_mut().enumerate() {
            for (k, v) in row.iter_mut().enumerate() {
                *v += t[3 * i + k];
            }
        }
        for (k, v) in self.b.iter_mut().enumerate() {
            *v += t[9 + k];
        }
        self.vu += t[12];
        self.vw += t[13];
    }

    /// The fluid density at the ghost node (module doc): the first-order value `ρ_g` where the
    /// matrix is invertible (`|det A| ≥ 10⁻³`) and well conditioned (scaled condition number
    /// `dp² ‖A‖∞ ‖A⁻¹‖∞ ≤ 50`), else the Shepard value `Σ m W / Σ V W`, floored at `rho0` where
    /// the ghost sees hardly any fluid (`Σ V W < 0.1`); `rho0` where it sees none.
    pub fn ghost_density(&self, dp: f64, rho0: f64) -> f64 {
        let a = &self.a;
        if a[0][0] <= 0.0 {
            return rho0;
        }
        let shepard = self.b[0] / a[0][0];
        if a[0][0] < 0.1 {
            return shepard.max(rho0);
        }
        let minor = |i: usize, j: usize| -> f64 {
            let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
            let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
            a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]
        };
        let det = a[0][0] * minor(0, 0) + a[0][1] * minor(0, 1) + a[0][2] * minor(0, 2);
        if det.abs() < 1e-3 {
            return shepard;
        }
        // A⁻¹ = adj(A)ᵀ / det (cyclic cofactors carry their sign).
        let inv = |i: usize, j: usize| minor(j, i) / det;
        let norm = |m: &dyn Fn(usize, usize) -> f64| -> f64 {
            (0..3)
                .map(|i| (0..3).map(|j| m(i, j).abs()).sum::<f64>())
                .fold(0.0, f64::max)
        };
        let cond = dp * dp * norm(&|i, j| a[i][j]) * norm(&inv);
        if cond > 50.0 {
            return shepard;
        }
        // First row of A⁻¹ b: ρ_g.
        (0..3).map(|k| inv(0, k) * self.b[k]).sum()
    }

    /// The Shepard fluid velocity at the ghost node (`None` if it sees no fluid).
    pub fn velocity(&self) -> Option<(f64, f64)> {
        (self.a[0][0] > 0.0).then(|| (self.vu / self.a[0][0], self.vw / self.a[0][0]))
    }
}

/// The boundary particle's density by pressure cloning (module doc): the ghost's density
/// `rho_g` plus the hydrostatic and wall-acceleration pressure difference from the ghost node
/// to the particle, `ρ_b = ρ_g + ρ0 (g − a_w)·(r_b − r_g) / c0²` (the EOS linearised at ρ0).
/// `(gdx, gdz) = r_g − r_b`; `(fx, fz) = g − a_w` [m/s²]; `rho0`, `c0` of the EOS.
#[inline]
pub fn cloned_density(rho_g: f64, gdx: f64, gdz: f64, fx: f64, fz: f64, rho0: f64, c0: f64) -> f64 {
    rho_g - rho0 * (fx * gdx + fz * gdz) / (c0 * c0)
}

/// The free-slip velocity of a boundary particle: the ghost's fluid velocity `(ug, wg)` with its
/// normal component reflected about the wall's `(uw, ww)`; `n = (gdx, gdz)` (any length).
#[inline]
pub fn free_slip(ug: f64, wg: f64, uw: f64, ww: f64, gdx: f64, gdz: f64) -> (f64, f64) {
    let n2 = gdx * gdx + gdz * gdz;
    if n2 == 0.0 {
        return (uw, ww);
    }
    let vn = ((ug - uw) * gdx + (wg - ww) * gdz) / n2;
    (ug - 2.0 * vn * gdx, wg - 2.0 * vn * gdz)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::kernel::Wendland;
    use crate::sph::particles::FIXED;

    fn flume(bed: Vec<(f64, f64)>) -> Flume {
        Flume {
            length: 4.0,
            depth: 0.4,
            wall_height: 0.6,
            bed,
            damping: None,
        }
    }

    /// A flat bed mirrors each layer across z = 0, the piston across x = 0, the end wall across
    /// x = length, and a particle below the bed beyond the end wall through the corner.
    #[test]
    fn ghost_offsets_mirror_across_the_walls() {
        let f = flume(vec![(0.0, 0.0)]);
        let dp = 0.02;
        let x = [1.0, 1.0, -0.5 * dp, 4.0 + 0.5 * dp, 4.0 + 0.5 * dp];
        let z = [-0.5 * dp, -2.5 * dp, 0.2, 0.2, -0.5 * dp];
        let kind = [FIXED, FIXED, PISTON, FIXED, FIXED];
        let (gx, gz) = ghost_offsets(&f, &x, &z, &kind);
        let want = [(0.0, dp), (0.0, 5.0 * dp), (dp, 0.0), (-dp, 0.0), (-dp, dp)];
        for (i, w) in want.iter().enumerate() {
            assert!(
                (gx[i] - w.0).abs() < 1e-12 && (gz[i] - w.1).abs() < 1e-12,
                "{i}: ({}, {})",
                gx[i],
                gz[i]
            );
        }
    }

    /// Under a 1:10 slope the offset is normal to the slope and twice the distance to it.
    #[test]
    fn ghost_offsets_are_normal_to_a_slope() {
        let f = flume(vec![(0.0, 0.0), (1.0, 0.0), (3.0, 0.2)]);
        let (xb, zb) = (2.0, 0.1 - 0.03);
        let (gx, gz) = ghost_offsets(&f, &[xb], &[zb], &[FIXED]);
        let (nx, nz) = (-0.1 / 1.01f64.sqrt(), 1.0 / 1.01f64.sqrt());
        let d = 0.03 * nz; // distance from (2, 0.07) to the line z = 0.1 (x − 1)
        assert!((gx[0] - 2.0 * d * nx).abs() < 1e-12, "{}", gx[0]);
        assert!((gz[0] - 2.0 * d * nz).abs() < 1e-12, "{}", gz[0]);
    }

    /// The first-order consistent extrapolation reproduces a linear density field exactly at the
    /// boundary particle, though the ghost node's support is cut by the wall (a closed form: Liu &
    /// Liu 2006 interpolation is exact for linear fields).
    #[test]
    fn linear_density_is_extrapolated_exactly() {
        let dp = 0.02;
        let k = Wendland::new(1.5 * std::f64::consts::SQRT_2 * dp);
        let rho = |x: f64, z: f64| 1000.0 + 30.0 * x - 70.0 * z;
        let (xb, zb) = (0.0, -0.5 * dp);
        let (gdx, gdz) = (0.0, dp);
        let (gx, gz) = (xb + gdx, zb + gdz);
        let mut s = GhostSums::default();
        let m = 1000.0 * dp * dp;
        for i in -10..=10 {
            for j in 0..8 {
                let (xj, zj) = ((i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp);
                let (dx, dz) = (gx - xj, gz - zj);
                let r = dx.hypot(dz);
                if r * r < k.support2 {
                    s.add(dx, dz, k.w(r), k.f(r), m, rho(xj, zj), 0.1, 0.0);
                }
            }
        }
        let got = s.ghost_density(dp, 1000.0);
        assert!((got - rho(gx, gz)).abs() < 1e-9, "{got} vs {}", rho(gx, gz));
        let (u, w) = s.velocity().unwrap();
        assert!((u - 0.1).abs() < 1e-12 && w.abs() < 1e-12);
    }

    /// A ghost that sees almost no fluid (a wall above the water) never falls below ρ0.
    #[test]
    fn ghost_without_fluid_keeps_rho0() {
        let s = GhostSums::default();
        assert_eq!(s.ghost_density(0.02, 1000.0), 1000.0);
        let mut s = GhostSums::default();
        s.add(0.05, 0.0, 1.0, -10.0, 0.01, 990.0, 0.0, 0.0);
        assert_eq!(s.ghost_density(0.02, 1000.0), 1000.0);
    }

    /// A ghost node that sees fluid on one side only (a sliver at the edge of its support, as
    /// behind the piston): the first-order matrix is near-singular (det 3.4e-4) and the Shepard
    /// value is used, so a density gradient in the fluid is not extrapolated across the empty
    /// part of the support.
    #[test]
    fn one_sided_support_falls_back_to_shepard() {
        let dp = 0.02;
        let k = Wendland::new(2.0 * std::f64::consts::SQRT_2 * dp);
        let rho = |x: f64, _z: f64| 1000.0 + 400.0 * x;
        let (gx, gz) = (0.0, 0.0);
        let mut s = GhostSums::default();
        let m = 1000.0 * dp * dp;
        let mut shepard = (0.0, 0.0);
        // Only a sliver of fluid at the edge of the support.
        for i in 0..2 {
            for j in -4..=4 {
                let (xj, zj) = (0.04 + i as f64 * dp, j as f64 * dp);
                let (dx, dz) = (gx - xj, gz - zj);
                let r = dx.hypot(dz);
                if r * r < k.support2 {
                    let (wk, v) = (k.w(r), m / rho(xj, zj));
                    s.add(dx, dz, wk, k.f(r), m, rho(xj, zj), 0.0, 0.0);
                    shepard.0 += m * wk;
                    shepard.1 += v * wk;
                }
            }
        }
        assert!(s.a[0][0] >= 0.1, "a00 {}", s.a[0][0]);
        let got = s.ghost_density(dp, 1000.0);
        let want = shepard.0 / shepard.1;
        assert!((got - want).abs() < 1e-9, "{got} vs Shepard {want}");
    }

    /// An invertible (det 5 × 10⁻³) but ill-conditioned matrix (dp² ‖A‖∞ ‖A⁻¹‖∞ = 400 with
    /// dp = 0.02) falls back to the Shepard value `b₀ / a₀₀`; with dp = 10⁻⁴ (condition 0.01) the
    /// same sums give the first component of `A⁻¹ b`, which an off-diagonal `a₀₁` makes differ
    /// from Shepard's: `(b₀ − a₀₁ b₁/a₁₁) / a₀₀`.
    #[test]
    fn ill_conditioned_matrix_falls_back_to_shepard() {
        let s = GhostSums {
            a: [[0.5, 1.0e-4, 0.0], [0.0, 1.0e-4, 0.0], [0.0, 0.0, 100.0]],
            b: [505.0, 1.0e-4, 0.0],
            ..GhostSums::default()
        };
        // det = 0.5 · 1e-4 · 100; ‖A‖∞ = 100; A⁻¹ rows (2, −2, 0), (0, 1e4, 0), (0, 0, 0.01).
        let shepard = 505.0 / 0.5;
        let first_order = (505.0 - 1.0e-4 * (1.0e-4 / 1.0e-4)) / 0.5;
        assert!((s.ghost_density(0.02, 1000.0) - shepard).abs() < 1e-9);
        assert!((s.ghost_density(1.0e-4, 1000.0) - first_order).abs() < 1e-9);
    }

    /// Pressure cloning: a bed particle a distance d under its ghost node gets the hydrostatic
    /// increment ρ0 g d / c0²; a piston particle accelerating into the fluid at a gets
    /// ρ0 a d / c0² more than its ghost (the fluid must be pushed).
    #[test]
    fn cloning_adds_hydrostatic_and_wall_acceleration() {
        let (rho0, c0, d) = (1000.0, 20.0, 0.05);
        let bed = cloned_density(1001.0, 0.0, d, 0.0, -9.81, rho0, c0);
        assert!((bed - (1001.0 + rho0 * 9.81 * d / (c0 * c0))).abs() < 1e-12);
        let a = 0.5;
        let piston = cloned_density(1001.0, d, 0.0, -a, -9.81, rho0, c0);
        assert!((piston - (1001.0 + rho0 * a * d / (c0 * c0))).abs() < 1e-12);
    }

    /// Free slip keeps the tangential velocity and reflects the normal one about the wall's.
    #[test]
    fn free_slip_reflects_the_normal_component() {
        // Bed (normal +z): tangential u kept, normal w reversed.
        let (u, w) = free_slip(0.3, 0.1, 0.0, 0.0, 0.0, 0.04);
        assert!((u - 0.3).abs() < 1e-15 && (w + 0.1).abs() < 1e-15);
        // Piston moving at 0.2 (normal +x): normal velocity reflected about 0.2.
        let (u, w) = free_slip(0.25, -0.1, 0.2, 0.0, 0.04, 0.0);
        assert!((u - 0.15).abs() < 1e-15 && (w + 0.1).abs() < 1e-15);
    }
}

//! Gauges evaluated on the particles, through a read-only [`View`] of them
//! ([`super::integrator::Simulation::view`]): free-surface elevation from the particles' mass
//! column (the default gauge) or by the DualSPHysics "SWL" method, and velocity probes by kernel
//! interpolation. Which gauges a case samples, when, and the
//! CSV they go to are the run driver's ([`crate::run::gauges`]).
//!
//! * Elevation at `x` (DualSPHysics `GaugeSwl`, Domínguez et al. 2022 §3): the kernel-summed
//!   fluid mass `M(z) = Σ_b m_b W(|r − r_b|)` is evaluated up the vertical from `z_bed(x) + h` in
//!   steps of dp/2; the surface is where `M` first drops below half the reference `0.5 m/dp² =
//!   0.5 ρ0` (a point on a flat free surface sees half a kernel of fluid), located by linear
//!   interpolation between the two samples around the crossing. The elevation reported is
//!   `z_surface − depth` (relative to the still-water level). To first order in the wave's
//!   steepness the crossing is the surface convolved with the kernel, so a wave of wavenumber k
//!   reads `Ŵ(k) = ∫ W(r) cos(kx) d²r` of its height: 0.973 at λ = 40 dp with coefh 2.0 (0.985
//!   with coefh 1.5; `tests/flume.rs`), 0.988 at λ = 60 dp, 0.996 at 110 dp.
//! * Surge front (dam break): the largest `x` at which the same kernel-summed fluid mass reaches
//!   half the deep-fluid value `0.5 ρ0` anywhere on the vertical — the leading edge of the
//!   connected fluid, as Colagrossi & Landrini (2003) and DualSPHysics compare it, rather than the
//!   largest particle `x` (a lone particle sums only `m W(0) = 7 ρ0 dp²/(4π h²)`, 0.28 ρ0 at
//!   h = √2 dp and less for wider kernels, so spray cannot count). For a compact block whose last column sits at `x_c` the
//!   half-mass edge is at `x_c + dp/2`, the block's material edge.
//! * Mass-column elevation at `x` (`kind = "column"`): the fluid volume of the
//!   particles, at the reference density, per unit length around `x`, minus the local still-water
//!   depth. With `C_s(x) = Σ_b (m_b/ρ0) W₁(x − x_b; s)` and `W₁` the one-dimensional Wendland C2
//!   kernel of width `s` (`W₁(q) = 5/(8s) (1 − q/2)³ (1 + 3q/2)`, `q = |x|/s ≤ 2`; Wendland 1995),
//!   which integrates to one, the gauge reads the Richardson combination `(4 C_h − C_2h)/3`: a
//!   single `C_h` is the column convolved with `W₁`, which multiplies a wave of wavenumber k by
//!   the kernel's transform `1 − (kh)² μ₂/2 + …` (`μ₂ = ∫q² W₁ dq = 8/21`), 3.4 % low for
//!   kh = 0.42 (T = 1.2 s at h/dp 12, coefh 2); the combination has a zero second moment, and its
//!   transform differs from one by O((kh)⁴): 0.2 % at kh = 0.42, 0.004 % at kh = 0.16 (T = 2 s).
//!   It is the particles' own mass balance: its time derivative is minus the x-derivative of
//!   their volume flux (exact mass conservation), whatever the arrangement of the particles at
//!   the surface. The SWL method reads the half-mass level of the kernel-summed mass instead,
//!   which depends on how the surface particles are packed: on a flowing regular wave at h/dp 12
//!   it read the fundamental 3.0 % above the mass column (DBC walls, coefh 1.5), while both read
//!   an ordered Airy particle field to 1 % (`tests/flume.rs`).
//! * Drag power of a vegetation patch (`kind = "drag_power"`): the rate at which the canopy's
//!   drag takes energy from the flow, summed over the particles as the solver applies it and
//!   integrated over the canopy from the interpolated velocity field; their ratio says whether
//!   the particles receive the drag work of the flow the canopy sees (a thin canopy, a few dp
//!   tall, is the test).
//! * Velocity at `(x, z)`: the Shepard-normalised interpolation
//!   `u(r) = Σ_b V_b u_b W_b / Σ_b V_b W_b`, `V_b = m_b/ρ_b` (Shepard 1968); NaN when no fluid
//!   particle is within 2h (a probe in air).
use super::view::View;
use crate::case::flume::Flume;

/// Kernel sum over fluid particles near `(x, z)`: `(Σ m W, Σ V W, Σ V W u, Σ V W w)`.
fn sums(v: &View, x: f64, z: f64) -> (f64, f64, f64, f64) {
    let p = v.p;
    let nb = p.nb;
    let k = &v.par.kernel;
    let m = v.par.mass;
    let st = v.fluid_starts;
    let (ranges, nr) = v.grid.ranges(x, z);
    let (mut mw, mut vw, mut vwu, mut vww) = (0.0, 0.0, 0.0, 0.0);
    for &(lo, hi) in &ranges[..nr] {
        for b in nb + st[lo] as usize..nb + st[hi + 1] as usize {
            let (dx, dz) = (x - p.x[b], z - p.z[b]);
            let r2 = dx * dx + dz * dz;
            if r2 >= k.support2 {
                continue;
            }
            let wk = k.w(r2.sqrt());
            let vol = m / p.rho[b];
            mw += m * wk;
            vw += vol * wk;
            vwu += vol * wk * p.u[b];
            vww += vol * wk * p.w[b];
        }
    }
    (mw, vw, vwu, vww)
}

/// Free-surface elevation above the still-water level at `x` \[m\] (SWL method).
pub fn elevation(v: &View, flume: &Flume, x: f64) -> f64 {
    elevation_with(v, x, flume.bed_z(x), flume.depth)
}

/// [`elevation`] with the bed height `bed_z` at `x` and the still-water level `depth` given.
pub fn elevation_with(v: &View, x: f64, bed_z: f64, depth: f64) -> f64 {
    let dz = 0.5 * v.par.dp;
    let limit = 0.5 * v.par.mass / (v.par.dp * v.par.dp);
    let z_top = v.grid.z1();
    let mut z = bed_z + v.par.h;
    let mut prev = sums(v, x, z).0;
    if prev < limit {
        return bed_z - depth;
    }
    loop {
        let zn = z + dz;
        if zn >= z_top {
            return zn - depth;
        }
        let m = sums(v, x, zn).0;
        if m < limit {
            let s = (prev - limit) / (prev - m);
            return z + s * dz - depth;
        }
        prev = m;
        z = zn;
    }
}

/// Mass-column elevation above the still-water level at `x` \[m\] (module doc). Within 4h of the
/// piston or the end wall the wider of its two kernels reaches past the wall, misses columns and
/// reads high (0.18 dp at 4h/1.7 from the wall on a lattice at rest).
pub fn column_elevation(v: &View, flume: &Flume, x: f64) -> f64 {
    column_elevation_with(v, x, flume.bed_z(x), flume.depth)
}

/// [`column_elevation`] with the bed height `bed_z` at `x` and the still-water level `depth`.
pub fn column_elevation_with(v: &View, x: f64, bed_z: f64, depth: f64) -> f64 {
    let p = v.p;
    let h = v.par.h;
    let volume = v.par.mass / v.par.eos.rho0;
    let st = v.fluid_starts;
    let g = v.grid;
    let (cx, _) = g.cell_xz(x, g.z0);
    // W₁ of width h and of width 2h, summed over the cell columns within 4h of x.
    let reach = (4.0 * h / g.size).ceil() as usize;
    let (mut s1, mut s2) = (0.0, 0.0);
    for col in cx.saturating_sub(reach)..=(cx + reach).min(g.ncx - 1) {
        let (lo, hi) = (col * g.ncz, col * g.ncz + g.ncz - 1);
        for b in p.nb + st[lo] as usize..p.nb + st[hi + 1] as usize {
            let q = (x - p.x[b]).abs() / h;
            if q < 2.0 {
                s1 += wendland_1d(q);
            }
            if q < 4.0 {
                s2 += 0.5 * wendland_1d(0.5 * q);
            }
        }
    }
    // Richardson: (4 C_h − C_2h)/3 (module doc).
    let column = volume / h * (4.0 * s1 - s2) / 3.0;
    column - (depth - bed_z)
}

/// The one-dimensional Wendland C2 kernel times h, `5/8 (1 − q/2)³ (1 + 3q/2)` for `q < 2`.
#[inline]
fn wendland_1d(q: f64) -> f64 {
    let t = 1.0 - 0.5 * q;
    0.625 * t * t * t * (1.0 + 1.5 * q)
}

/// The drag power of vegetation patch `patch` [W/m]: on the particles, and integrated over the
/// canopy from the Shepard-interpolated velocity field on a grid of step dp/4 (module doc of
/// [`crate::sph::vegetation`]). Zeros without vegetation.
pub fn drag_power(v: &View, patch: usize) -> (f64, f64) {
    let Some(veg) = v.vegetation else {
        return (0.0, 0.0);
    };
    let p = v.p;
    let nb = p.nb;
    let on_particles = veg.particle_power(
        patch,
        &p.x[nb..],
        &p.z[nb..],
        &p.u[nb..],
        &p.w[nb..],
        v.par.mass,
    );
    let field = veg.field_power(patch, v.par.eos.rho0, 0.25 * v.par.dp, |x, z| {
        velocity(v, x, z)
    });
    (on_particles, field)
}

/// Surge-front position \[m\]: the largest `x` where the kernel-summed fluid mass reaches
/// `0.5 ρ0` at some height in `[z_lo, z_hi]` (module doc). The verticals are scanned backwards
/// from beyond the foremost particle in steps of dp/4, each in steps of dp/4; the crossing is
/// located by linear interpolation of the vertical maximum between the two verticals around it.
pub fn front(v: &View, z_lo: f64, z_hi: f64) -> f64 {
    let p = v.p;
    let dp = v.par.dp;
    let limit = 0.5 * v.par.mass / (dp * dp);
    let step = 0.25 * dp;
    let colmax = |x: f64| -> f64 {
        let mut best: f64 = 0.0;
        let mut z = z_lo;
        while z <= z_hi {
            best = best.max(sums(v, x, z).0);
            z += step;
        }
        best
    };
    let xmax = (p.nb..p.len()).map(|i| p.x[i]).fold(f64::MIN, f64::max);
    let mut x = xmax + 2.0 * v.par.h;
    let mut prev = colmax(x);
    loop {
        let xn = x - step;
        let m = colmax(xn);
        if m >= limit {
            // prev < limit <= m: interpolate between xn (m) and x (prev).
            let s = (m - limit) / (m - prev);
            return xn + s * step;
        }
        if xn < v.grid.x0 {
            return f64::NAN;
        }
        prev = m;
        x = xn;
    }
}

/// Velocity `(u, w)` at `(x, z)` (z in solver coordinates) by Shepard interpolation.
pub fn velocity(v: &View, x: f64, z: f64) -> (f64, f64) {
    let (_, vw, vwu, vww) = sums(v, x, z);
    if vw > 0.0 {
        (vwu / vw, vww / vw)
    } else {
        (f64::NAN, f64::NAN)
    }
}

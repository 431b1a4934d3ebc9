//! The pair terms in single precision, eight neighbours per AVX2 register (`[numerics]
//! pair_precision = "f32"`): what DualSPHysics does on CPU and GPU (its particle state and
//! pair arithmetic are `float`; positions are kept in `double`, and `r_ab` is formed in
//! `double` and then rounded; Domínguez et al. 2022, DualSPHysics' reference paper). Here too positions stay `f64`:
//! `dx = x_a − x_b` is taken in `f64` and rounded to `f32`, so a pair's geometry is as exact as
//! in `f64` to the float's 24 bits whatever the flume's length; the neighbours' velocity,
//! density, 1/ρ and pressure are read from `f32` copies made once per force evaluation; the
//! terms themselves are those of [`super::gather`] (`pair_terms`, [`GhostSums::terms`], the
//! continuity term), written once generic over [`Real`] and here evaluated for `f32` lanes.
//!
//! Sums: each receiver keeps one `f32` partial sum per lane (lane `k` takes the candidates
//! `8i + k` of each index range, in order), and the eight partial sums are added in `f64`, lane
//! 0 first, into the receiver's `f64` sums. That order depends only on the receiver's neighbour
//! ranges, never on threads, so a run keeps its bits on any number of threads. The portable
//! lanes ([`P8`], eight `f32` in an array) do every operation as the AVX2 lanes ([`F32x8`]) do
//! (IEEE add, subtract, multiply, divide and square root, correctly rounded in both; no fused
//! multiply–add; the same `f64 → f32` rounding; `max` as `vmaxps`), so a CPU without AVX2 gives
//! the same bits (test `avx2_lanes_equal_the_portable_lanes_bit_for_bit`).
//!
//! What the precision costs: every sum of a gather within 2·10⁻⁵ of its scale of the `f64`
//! gathers (test `f32_sums_agree_with_the_f64_gathers`), and on the flume the tables of
//! `docs/validation.md` (Speed).
// Lane loops index several arrays by the same lane.
#![allow(clippy::needless_range_loop)]
use super::boundary::GhostSums;
use super::gather::{pair_terms, Consts, FluidAcc, FluidOut, Neighbour};
use super::kernel::Wendland;
use super::lanes::Real;
use super::terms;
use crate::G;
use std::ops::{Add, Div, Mul, Neg, Range, Sub};

/// Eight `f32` lanes: the pair terms' number type in single precision.
pub trait Lanes8: Real {
    /// Lanes `v[j0 .. j0 + 8]`; past the end of `v` the lanes are `+0`. (A block at the end of
    /// an index range reads the particles after it: [`Lanes8::inside`] masks those lanes out.)
    fn load(v: &[f32], j0: usize) -> Self;
    /// `(x_a − x[j], z_a − z[j])` rounded to `f32`, for `j = j0 .. j0 + 8`; past the end of the
    /// arrays `−∞`.
    fn diff(xa: f64, za: f64, x: &[f64], z: &[f64], j0: usize) -> (Self, Self);
    /// All bits set in the lanes `k < n` whose `r2` is inside the window,
    /// `!(r2 ≥ s2 || r2 < lo)` (ordered comparisons: a NaN is inside, so that it reaches the
    /// stop check), else 0.
    fn inside(r2: Self, lo: f32, s2: f32, n: usize) -> Self;
    /// Whether any lane of a mask from [`Lanes8::inside`] is set.
    fn any(mask: Self) -> bool;
    /// `self` in the lanes of `mask`, `+0` elsewhere.
    fn masked(self, mask: Self) -> Self;
    /// `self` where `self > o`, else `o` (per lane, as `vmaxps`).
    fn max(self, o: Self) -> Self;
    /// The lanes.
    fn lanes(self) -> [f32; 8];
}

/// Eight `f32` lanes in an array: the portable [`Lanes8`] (each operation per lane as
/// [`F32x8`] does it).
#[derive(Clone, Copy, Debug)]
pub struct P8(pub [f32; 8]);

macro_rules! p8_binop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for P8 {
            type Output = P8;
            #[inline(always)]
            fn $f(self, o: P8) -> P8 {
                let mut r = [0.0f32; 8];
                for k in 0..8 {
                    r[k] = self.0[k] $op o.0[k];
                }
                P8(r)
            }
        }
    };
}
p8_binop!(Add, add, +);
p8_binop!(Sub, sub, -);
p8_binop!(Mul, mul, *);
p8_binop!(Div, div, /);

impl Neg for P8 {
    type Output = P8;
    #[inline(always)]
    fn neg(self) -> P8 {
        P8(self.0.map(|v| -v))
    }
}

impl Real for P8 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        P8([v as f32; 8])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        P8(self.0.map(f32::sqrt))
    }
    #[inline(always)]
    fn neg_part(self) -> Self {
        P8(self.0.map(|v| if v < 0.0 { v } else { 0.0 }))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        P8(self.0.map(f32::abs))
    }
    #[inline(always)]
    fn zero_where_at_least(self, q: Self, limit: f64) -> Self {
        let l = limit as f32;
        let mut r = self.0;
        for k in 0..8 {
            if q.0[k] >= l {
                r[k] = 0.0;
            }
        }
        P8(r)
    }
}

impl Lanes8 for P8 {
    #[inline(always)]
    fn load(v: &[f32], j0: usize) -> Self {
        let mut r = [0.0f32; 8];
        let n = 8.min(v.len() - j0);
        r[..n].copy_from_slice(&v[j0..j0 + n]);
        P8(r)
    }
    #[inline(always)]
    fn diff(xa: f64, za: f64, x: &[f64], z: &[f64], j0: usize) -> (Self, Self) {
        let (mut dx, mut dz) = ([f32::NEG_INFINITY; 8], [f32::NEG_INFINITY; 8]);
        for k in 0..8.min(x.len() - j0) {
            dx[k] = (xa - x[j0 + k]) as f32;
            dz[k] = (za - z[j0 + k]) as f32;
        }
        (P8(dx), P8(dz))
    }
    #[inline(always)]
    fn inside(r2: Self, lo: f32, s2: f32, n: usize) -> Self {
        let mut r = [0.0f32; 8];
        for k in 0..n {
            let v = r2.0[k];
            if !(v >= s2 || v < lo) {
                r[k] = f32::from_bits(u32::MAX);
            }
        }
        P8(r)
    }
    #[inline(always)]
    fn any(mask: Self) -> bool {
        mask.0.iter().any(|v| v.to_bits() != 0)
    }
    #[inline(always)]
    fn masked(self, mask: Self) -> Self {
        let mut r = self.0;
        for k in 0..8 {
            r[k] = f32::from_bits(r[k].to_bits() & mask.0[k].to_bits());
        }
        P8(r)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        let mut r = o.0;
        for k in 0..8 {
            if self.0[k] > o.0[k] {
                r[k] = self.0[k];
            }
        }
        P8(r)
    }
    #[inline(always)]
    fn lanes(self) -> [f32; 8] {
        self.0
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::F32x8;

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{Lanes8, Real};
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// Eight `f32` lanes of an AVX register. Only made and used inside functions compiled with
    /// AVX2 on a CPU that has it (as `lanes::F64x4`).
    #[derive(Clone, Copy)]
    pub struct F32x8(__m256);

    macro_rules! binop {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for F32x8 {
                type Output = F32x8;
                #[inline(always)]
                fn $f(self, o: F32x8) -> F32x8 {
                    // SAFETY: the values exist, so the CPU has AVX.
                    F32x8(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    binop!(Add, add, _mm256_add_ps);
    binop!(Sub, sub, _mm256_sub_ps);
    binop!(Mul, mul, _mm256_mul_ps);
    binop!(Div, div, _mm256_div_ps);

    impl Neg for F32x8 {
        type Output = F32x8;
        #[inline(always)]
        fn neg(self) -> F32x8 {
            // SAFETY: as above.
            F32x8(unsafe { _mm256_xor_ps(self.0, _mm256_set1_ps(-0.0)) })
        }
    }

    impl Real for F32x8 {
        #[inline(always)]
        fn splat(v: f64) -> Self {
            // SAFETY: only called where the CPU has AVX (the type's contract).
            F32x8(unsafe { _mm256_set1_ps(v as f32) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: as above.
            F32x8(unsafe { _mm256_sqrt_ps(self.0) })
        }
        #[inline(always)]
        fn neg_part(self) -> Self {
            // SAFETY: as above.
            unsafe {
                let lt = _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, _mm256_setzero_ps());
                F32x8(_mm256_and_ps(self.0, lt))
            }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // SAFETY: as above.
            F32x8(unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0) })
        }
        #[inline(always)]
        fn zero_where_at_least(self, q: Self, limit: f64) -> Self {
            // SAFETY: as above.
            unsafe {
                let ge = _mm256_cmp_ps::<_CMP_GE_OQ>(q.0, _mm256_set1_ps(limit as f32));
                F32x8(_mm256_andnot_ps(ge, self.0))
            }
        }
    }

    impl Lanes8 for F32x8 {
        #[inline(always)]
        fn load(v: &[f32], j0: usize) -> Self {
            if j0 + 8 <= v.len() {
                // SAFETY: eight values are readable (checked); the CPU has AVX.
                F32x8(unsafe { _mm256_loadu_ps(v.as_ptr().add(j0)) })
            } else {
                let mut r = [0.0f32; 8];
                // Only the last block of the arrays comes here.
                r[..v.len() - j0].copy_from_slice(&v[j0..]);
                // SAFETY: as above.
                F32x8(unsafe { _mm256_loadu_ps(r.as_ptr()) })
            }
        }
        #[inline(always)]
        fn diff(xa: f64, za: f64, x: &[f64], z: &[f64], j0: usize) -> (Self, Self) {
            // SAFETY: eight values are readable from each array (checked); the CPU has AVX.
            unsafe {
                let (vx, vz) = if j0 + 8 <= x.len() && j0 + 8 <= z.len() {
                    let (x, z) = (&x[j0..j0 + 8], &z[j0..j0 + 8]);
                    (
                        [
                            _mm256_loadu_pd(x.as_ptr()),
                            _mm256_loadu_pd(x.as_ptr().add(4)),
                        ],
                        [
                            _mm256_loadu_pd(z.as_ptr()),
                            _mm256_loadu_pd(z.as_ptr().add(4)),
                        ],
                    )
                } else {
                    let (mut px, mut pz) = ([f64::INFINITY; 8], [f64::INFINITY; 8]);
                    let n = x.len().min(z.len()) - j0;
                    px[..n].copy_from_slice(&x[j0..j0 + n]);
                    pz[..n].copy_from_slice(&z[j0..j0 + n]);
                    (
                        [
                            _mm256_loadu_pd(px.as_ptr()),
                            _mm256_loadu_pd(px.as_ptr().add(4)),
                        ],
                        [
                            _mm256_loadu_pd(pz.as_ptr()),
                            _mm256_loadu_pd(pz.as_ptr().add(4)),
                        ],
                    )
                };
                let narrow = |a: f64, v: [__m256d; 2]| {
                    let a = _mm256_set1_pd(a);
                    let lo = _mm256_cvtpd_ps(_mm256_sub_pd(a, v[0]));
                    let hi = _mm256_cvtpd_ps(_mm256_sub_pd(a, v[1]));
                    F32x8(_mm256_insertf128_ps::<1>(_mm256_castps128_ps256(lo), hi))
                };
                (narrow(xa, vx), narrow(za, vz))
            }
        }
        #[inline(always)]
        fn inside(r2: Self, lo: f32, s2: f32, n: usize) -> Self {
            // SAFETY: as above.
            unsafe {
                let out = _mm256_or_ps(
                    _mm256_cmp_ps::<_CMP_GE_OQ>(r2.0, _mm256_set1_ps(s2)),
                    _mm256_cmp_ps::<_CMP_LT_OQ>(r2.0, _mm256_set1_ps(lo)),
                );
                // Lanes k < n: n > k as 32-bit integers.
                let lanes = _mm256_cmpgt_epi32(
                    _mm256_set1_epi32(n as i32),
                    _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
                );
                F32x8(_mm256_andnot_ps(out, _mm256_castsi256_ps(lanes)))
            }
        }
        #[inline(always)]
        fn any(mask: Self) -> bool {
            // SAFETY: as above.
            unsafe { _mm256_movemask_ps(mask.0) != 0 }
        }
        #[inline(always)]
        fn masked(self, mask: Self) -> Self {
            // SAFETY: as above.
            F32x8(unsafe { _mm256_and_ps(self.0, mask.0) })
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // vmaxps(a, b) returns a where a > b, else b.
            // SAFETY: as above.
            F32x8(unsafe { _mm256_max_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn lanes(self) -> [f32; 8] {
            let mut r = [0.0f32; 8];
            // SAFETY: as above; `r` holds eight values.
            unsafe { _mm256_storeu_ps(r.as_mut_ptr(), self.0) };
            r
        }
    }
}

/// The `f32` copies of the per-particle fields the gathers read (whole arrays, boundary
/// `0..nb` then fluid), positions staying `f64`.
#[derive(Clone, Copy)]
pub struct Fields32<'a> {
    /// x \[m\].
    pub x: &'a [f64],
    /// z \[m\].
    pub z: &'a [f64],
    /// Horizontal velocity [m/s].
    pub u: &'a [f32],
    /// Vertical velocity [m/s].
    pub w: &'a [f32],
    /// Density [kg/m³].
    pub rho: &'a [f32],
    /// 1/ρ.
    pub irho: &'a [f32],
    /// Pressure \[Pa\].
    pub pres: &'a [f32],
    /// The symmetric parts of the velocity gradients (xx, xz, zz; zero on the boundary) with
    /// the reconstructed viscosity, else empty.
    pub s: [&'a [f32]; 3],
}

/// The lanes of `s` added in `f64`, lane 0 first, onto `start`.
#[inline(always)]
fn reduce<L: Lanes8>(start: f64, s: L) -> f64 {
    let mut acc = start;
    for v in s.lanes() {
        acc += v as f64;
    }
    acc
}

// The loops below walk each index range in blocks of eight (`n = 8`; the last block `n < 8`)
// with plain `while` loops and no closures: a closure is a function of its own, which would not
// inline into the AVX2 caller and would call every lane operation.

/// The forces on a fluid receiver (`acc`: its values in `f64`) from its neighbours in `cols`
/// (per column the boundary range, then the fluid range, as [`super::gather::gather_columns`]):
/// the terms of [`super::gather::FluidWall`] from boundary neighbours (viscous velocity
/// `vu, vw`) and of [`super::gather::FluidFluid`] from fluid ones, in `f32` lanes. Neither CCSPH
/// nor Antuono's diffusion (refused with `pair_precision = "f32"`).
#[inline(always)]
pub fn fluid<L: Lanes8>(
    f: &Fields32,
    c: &Consts,
    acc: &FluidAcc,
    vu: &[f32],
    vw: &[f32],
    cols: &[(Range<usize>, Range<usize>)],
) -> FluidOut {
    let (xa, za) = acc.position();
    let s2 = c.k.support2 as f32;
    let z = L::splat(0.0);
    let (mut ax, mut az, mut drho, mut ddif) = (z, z, z, z);
    let (mut gx, mut gz, mut dv, mut visc) = (z, z, z, z);
    // The receiver's velocity-gradient symmetric part (reconstructed viscosity), in lanes.
    let sa = acc.sa.map(L::splat);
    for (rb, rf) in cols {
        for (range, wall, lo) in [(rb, true, 1e-18f32), (rf, false, f32::MIN_POSITIVE)] {
            let mut j0 = range.start;
            while j0 < range.end {
                let n = (range.end - j0).min(8);
                let (dx, dz) = L::diff(xa, za, f.x, f.z, j0);
                let r2 = dx * dx + dz * dz;
                let m = L::inside(r2, lo, s2, n);
                if !L::any(m) {
                    j0 += n;
                    continue;
                }
                let b = Neighbour {
                    u: L::load(f.u, j0),
                    w: L::load(f.w, j0),
                    rho: L::load(f.rho, j0),
                    irho: L::load(f.irho, j0),
                    pres: L::load(f.pres, j0),
                };
                let vv = if wall {
                    Some((L::load(vu, j0), L::load(vw, j0)))
                } else {
                    None
                };
                let recon = c.recon.then(|| {
                    if wall {
                        terms::viscosity::reconstructed_wall(sa, dx, dz)
                    } else {
                        let sb = f.s.map(|v| L::load(v, j0));
                        terms::viscosity::reconstructed(sa, sb, dx, dz)
                    }
                });
                let t = pair_terms(c, acc, dx, dz, r2, (dx, dz), b, vv, None, recon);
                ax = ax + t.ax.masked(m);
                az = az + t.az.masked(m);
                drho = drho + t.drho.masked(m);
                if c.surf {
                    ddif = ddif + t.ddif.masked(m);
                }
                if c.shift {
                    gx = gx + t.gx.masked(m);
                    gz = gz + t.gz.masked(m);
                    dv = dv + t.dv.masked(m);
                }
                visc = t.v.masked(m).max(visc);
                j0 += n;
            }
        }
    }
    let mut vmax = 0.0f32;
    for v in visc.lanes() {
        if v > vmax {
            vmax = v;
        }
    }
    FluidOut {
        ax: reduce(0.0, ax),
        az: reduce(-G, az),
        drho: reduce(0.0, drho),
        ddif: reduce(0.0, ddif),
        gcx: reduce(0.0, gx),
        gcz: reduce(0.0, gz),
        divr: reduce(0.0, dv),
        visc: vmax as f64,
    }
}

/// The kernel sums of a ghost node at `(gx, gz)` over the fluid `ranges` (as
/// [`super::gather::Ghost`]), in `f32` lanes.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn ghost<L: Lanes8>(
    f: &Fields32,
    k: &Wendland,
    m: f64,
    gx: f64,
    gz: f64,
    ranges: &[Range<usize>],
) -> GhostSums {
    let s2 = k.support2 as f32;
    let mut s = [L::splat(0.0); 14];
    let lm = L::splat(m);
    for range in ranges {
        let mut j0 = range.start;
        while j0 < range.end {
            let n = (range.end - j0).min(8);
            let (dx, dz) = L::diff(gx, gz, f.x, f.z, j0);
            let r2 = dx * dx + dz * dz;
            let mask = L::inside(r2, f32::NEG_INFINITY, s2, n);
            if !L::any(mask) {
                j0 += n;
                continue;
            }
            let r = r2.sqrt();
            let (rho, u, w) = (L::load(f.rho, j0), L::load(f.u, j0), L::load(f.w, j0));
            let t = GhostSums::terms(dx, dz, k.w(r), k.f(r), lm, rho, u, w);
            for i in 0..14 {
                s[i] = s[i] + t[i].masked(mask);
            }
            j0 += n;
        }
    }
    let mut flat = [0.0f64; 14];
    for i in 0..14 {
        flat[i] = reduce(0.0, s[i]);
    }
    let mut g = GhostSums::default();
    g.add_terms(&flat);
    g
}

/// The sums of a fluid particle's renormalised velocity gradient at `pos` moving at `vel`
/// over its fluid neighbours `ranges` (the receiver itself excluded), in `f32` lanes: `M`
/// (xx, xz, zz) and `g` (xx, xz, zx, zz) of [`terms::viscosity::gradient_terms`], each summed
/// per lane and the lanes added in `f64` (as [`super::gather::velocity_sums`] in `f64`).
#[inline(always)]
pub fn velocity_sums<L: Lanes8>(
    f: &Fields32,
    k: &Wendland,
    m: f64,
    pos: (f64, f64),
    vel: (f64, f64),
    ranges: &[Range<usize>],
) -> [f64; 7] {
    let s2 = k.support2 as f32;
    let mut s = [L::splat(0.0); 7];
    let (lm, ua, wa) = (L::splat(m), L::splat(vel.0), L::splat(vel.1));
    for range in ranges {
        let mut j0 = range.start;
        while j0 < range.end {
            let n = (range.end - j0).min(8);
            let (dx, dz) = L::diff(pos.0, pos.1, f.x, f.z, j0);
            let r2 = dx * dx + dz * dz;
            let mask = L::inside(r2, f32::MIN_POSITIVE, s2, n);
            if !L::any(mask) {
                j0 += n;
                continue;
            }
            let fv = k.f(r2.sqrt()) * lm * L::load(f.irho, j0);
            let du = (L::load(f.u, j0) - ua) * fv;
            let dw = (L::load(f.w, j0) - wa) * fv;
            let t = terms::viscosity::gradient_terms(fv, dx, dz, du, dw);
            for i in 0..7 {
                s[i] = s[i] + t[i].masked(mask);
            }
            j0 += n;
        }
    }
    s.map(|v| reduce(0.0, v))
}

/// The density rate of a dynamic boundary particle at `(xa, za)` moving at `(ua, wa)` with
/// `rm = m ρ_a`, over the fluid `ranges` (as [`super::gather::WallFluid`]), in `f32` lanes.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn wall<L: Lanes8>(
    f: &Fields32,
    k: &Wendland,
    (xa, za): (f64, f64),
    (ua, wa): (f64, f64),
    rm: f64,
    ranges: &[Range<usize>],
) -> f64 {
    let s2 = k.support2 as f32;
    let mut s = L::splat(0.0);
    let (lua, lwa, lrm) = (L::splat(ua), L::splat(wa), L::splat(rm));
    for range in ranges {
        let mut j0 = range.start;
        while j0 < range.end {
            let n = (range.end - j0).min(8);
            let (dx, dz) = L::diff(xa, za, f.x, f.z, j0);
            let r2 = dx * dx + dz * dz;
            let mask = L::inside(r2, 1e-18, s2, n);
            if !L::any(mask) {
                j0 += n;
                continue;
            }
            let kf = k.f(r2.sqrt());
            let dot = (lua - L::load(f.u, j0)) * dx + (lwa - L::load(f.w, j0)) * dz;
            let t = kf * terms::continuity::pair(lrm, L::load(f.irho, j0), dot);
            s = s + t.masked(mask);
            j0 += n;
        }
    }
    reduce(0.0, s)
}

/// A public `$name` that runs the generic `$generic` with the best lanes the CPU has: AVX2's
/// [`F32x8`] (through a function compiled with AVX2, into which the lanes' operations inline),
/// else the portable [`P8`] — the same bits either way.
macro_rules! best_lanes {
    ($(#[$doc:meta])* $name:ident => $generic:ident($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        $(#[$doc])*
        pub fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                #[target_feature(enable = "avx2")]
                unsafe fn go($($arg: $ty),*) -> $ret {
                    $generic::<F32x8>($($arg),*)
                }
                // SAFETY: the CPU has AVX2.
                return unsafe { go($($arg),*) };
            }
            $generic::<P8>($($arg),*)
        }
    };
}

best_lanes!(
    /// [`fluid`] with the best lanes the CPU has.
    fluid_best => fluid(
        f: &Fields32,
        c: &Consts,
        acc: &FluidAcc,
        vu: &[f32],
        vw: &[f32],
        cols: &[(Range<usize>, Range<usize>)]
    ) -> FluidOut
);

best_lanes!(
    /// [`ghost`] with the best lanes the CPU has.
    ghost_best => ghost(
        f: &Fields32,
        k: &Wendland,
        m: f64,
        gx: f64,
        gz: f64,
        ranges: &[Range<usize>]
    ) -> GhostSums
);

best_lanes!(
    /// [`velocity_sums`] with the best lanes the CPU has.
    velocity_sums_best => velocity_sums(
        f: &Fields32,
        k: &Wendland,
        m: f64,
        pos: (f64, f64),
        vel: (f64, f64),
        ranges: &[Range<usize>]
    ) -> [f64; 7]
);

best_lanes!(
    /// [`wall`] with the best lanes the CPU has.
    wall_best => wall(
        f: &Fields32,
        k: &Wendland,
        pos: (f64, f64),
        vel: (f64, f64),
        rm: f64,
        ranges: &[Range<usize>]
    ) -> f64
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::gather::tests::gradient_columns;
    use crate::sph::gather::Fields;
    use crate::sph::gather::{gather_columns, FluidFluid, FluidWall, Ghost, GhostAcc};
    use rand::{Rng, SeedableRng};

    /// Columns x, z, u, w, ρ, p, 1/ρ of a disordered patch around the origin (spacing `dp`,
    /// jittered; every 37th particle on the receiver 0's position, every 41st on the support's
    /// edge of it).
    fn patch(seed: u64, n: usize, dp: f64, h: f64) -> [Vec<f64>; 7] {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let rows: Vec<[f64; 7]> = (0..n)
            .map(|i| {
                let (x, z) = match (i % 37, i % 41) {
                    (0, _) => (0.0, 0.0),
                    (_, 1) => (2.0 * h, 0.0),
                    _ => (rng.gen_range(-6.0..6.0) * dp, rng.gen_range(-6.0..6.0) * dp),
                };
                let rho = 1000.0 + rng.gen_range(-5.0..5.0);
                let (u, w) = (rng.gen_range(-0.3..0.3), rng.gen_range(-0.3..0.3));
                // Pressures as the Tait EOS gives near rest (c0 ≈ 20 m/s): ρ − ρ0 times c0².
                [x, z, u, w, rho, (rho - 1000.0) * 400.0 + 2000.0, 1.0 / rho]
            })
            .collect();
        std::array::from_fn(|k| rows.iter().map(|v| v[k]).collect())
    }

    /// A column in `f32`, as the f32 pair arithmetic reads it.
    fn narrow(v: &[f64]) -> Vec<f32> {
        v.iter().map(|&x| x as f32).collect()
    }

    fn consts(k: Wendland, shift: bool, surf: bool) -> Consts {
        Consts {
            k,
            m: 0.4,
            cv: 2.0 * 0.001 * 10.0 * k.h * 0.4,
            km: 2.0 * 0.1 * k.h * 10.0 * 0.4,
            eta2: 0.01 * k.h * k.h,
            rhoh_per_m: 1000.0 * 9.81 / 400.0,
            shift,
            surf,
            recon: false,
        }
    }

    fn bits(o: &FluidOut) -> [u64; 8] {
        [o.ax, o.az, o.drho, o.ddif, o.gcx, o.gcz, o.divr, o.visc].map(f64::to_bits)
    }

    fn values(o: &FluidOut) -> [f64; 8] {
        [o.ax, o.az, o.drho, o.ddif, o.gcx, o.gcz, o.divr, o.visc]
    }

    /// The columns of the patch as the force pass calls them: per column a boundary range (the
    /// patch's first particles play the walls), then a fluid range; lengths of every residue
    /// modulo eight, one range empty.
    const COLS: [(Range<usize>, Range<usize>); 3] =
        [(0..9, 9..70), (70..70, 70..131), (131..134, 134..203)];

    /// Every sum of the `f32` lanes ([`fluid`], [`ghost`], [`wall`]) against the `f64` gathers of
    /// [`super::super::gather`] on the same neighbours: within 2·10⁻⁵ of the sum's scale (the
    /// largest sum of the same kind over the receivers, so that a sum that cancels to near zero
    /// is not asked a relative precision no float has). A dropped or doubled term, a lane
    /// added twice or a tail block lost moves a sum by ~10⁻² of it.
    #[test]
    fn f32_sums_agree_with_the_f64_gathers() {
        let dp = 0.02;
        let h = 2.0 * std::f64::consts::SQRT_2 * dp;
        let k = Wendland::new(h);
        for seed in 0..4u64 {
            let c = patch(seed, 203, dp, h);
            let f = Fields {
                x: &c[0],
                z: &c[1],
                u: &c[2],
                w: &c[3],
                rho: &c[4],
                pres: &c[5],
                irho: &c[6],
            };
            let (u, w, rho, pres, irho) = (
                narrow(&c[2]),
                narrow(&c[3]),
                narrow(&c[4]),
                narrow(&c[5]),
                narrow(&c[6]),
            );
            let f32s = Fields32 {
                x: &c[0],
                z: &c[1],
                u: &u,
                w: &w,
                rho: &rho,
                irho: &irho,
                pres: &pres,
                s: [&[]; 3],
            };
            // The walls' viscous velocities: the fields' own, swapped (any values will do).
            let (vu, vw) = (&c[3], &c[2]);
            let (vu32, vw32) = (narrow(vu), narrow(vw));
            // Velocity-gradient columns for the reconstructed viscosity (any values).
            let sg = gradient_columns(&c);
            let sg32 = [narrow(&sg[0]), narrow(&sg[1]), narrow(&sg[2])];
            let f32r = Fields32 {
                s: [&sg32[0], &sg32[1], &sg32[2]],
                ..f32s
            };
            for (shift, surf, recon) in [
                (false, false, false),
                (true, true, false),
                (false, false, true),
            ] {
                let cs = Consts {
                    recon,
                    ..consts(k, shift, surf)
                };
                let (f32s, vgrad): (_, [&[f64]; 3]) = if recon {
                    (f32r, [&sg[0], &sg[1], &sg[2]])
                } else {
                    (f32s, [&[]; 3])
                };
                let ff = FluidFluid {
                    f,
                    c: cs,
                    nb: 0,
                    kgc: &[],
                    grad: &[],
                    vgrad,
                };
                let fw = FluidWall {
                    f,
                    c: cs,
                    vu,
                    vw,
                    ccsph: false,
                };
                let (mut got, mut want) = (Vec::new(), Vec::new());
                for a in [0usize, 5, 17, 100, 150] {
                    let mut acc = FluidAcc::new(&f, &cs, a, [1.0, 0.0, 1.0], (0.0, 0.0));
                    acc.sa = [0.7, -0.2, 0.4];
                    let o32 = fluid::<P8>(&f32s, &cs, &acc, &vu32, &vw32, &COLS);
                    gather_columns(&fw, &ff, &mut acc, &COLS);
                    got.push(values(&o32));
                    want.push(values(&acc.o));
                }
                for s in 0..8 {
                    if (s == 3 && !surf) || ((4..7).contains(&s) && !shift) {
                        continue;
                    }
                    let scale = want.iter().map(|v| v[s].abs()).fold(0.0, f64::max);
                    assert!(scale > 0.0, "sum {s} is zero: the test would be void");
                    for (g, w) in got.iter().zip(&want) {
                        assert!(
                            (g[s] - w[s]).abs() <= 2e-5 * scale,
                            "seed {seed} sum {s}: f32 {} vs f64 {} (scale {scale})",
                            g[s],
                            w[s]
                        );
                    }
                }
            }
            // The velocity-gradient sums over the fluid ranges against the f64 loop.
            for a in [5usize, 150] {
                let (xa, za, ua, wa) = (c[0][a], c[1][a], c[2][a], c[3][a]);
                let ranges = COLS.map(|(_, r)| r);
                let want =
                    crate::sph::gather::velocity_sums(&f, &k, 0.4, (xa, za), (ua, wa), &ranges);
                let got = velocity_sums::<P8>(&f32s, &k, 0.4, (xa, za), (ua, wa), &ranges);
                let scale = want.iter().map(|v| v.abs()).fold(0.0, f64::max);
                assert!(scale > 0.0);
                for i in 0..7 {
                    assert!(
                        (got[i] - want[i]).abs() <= 2e-5 * scale,
                        "velocity sum {i}: {} vs {}",
                        got[i],
                        want[i]
                    );
                }
            }
            // Ghost sums and the DBC wall's density rate over the fluid ranges.
            let g = Ghost {
                x: &c[0],
                z: &c[1],
                u: &c[2],
                w: &c[3],
                rho: &c[4],
                k,
                m: 0.4,
            };
            let ranges = COLS.map(|(_, rf)| rf);
            for (gx, gz) in [(0.001, -0.002), (0.03, 0.01)] {
                let mut acc = GhostAcc::new(gx, gz);
                let cols = ranges.clone().map(|r| (0..0, r));
                gather_columns(&g, &g, &mut acc, &cols);
                let s32 = ghost::<P8>(&f32s, &k, 0.4, gx, gz, &ranges);
                let (a, b) = (acc.s.a.concat(), s32.a.concat());
                let want: Vec<f64> = a
                    .iter()
                    .chain(&acc.s.b)
                    .chain([&acc.s.vu, &acc.s.vw])
                    .copied()
                    .collect();
                let got: Vec<f64> = b
                    .iter()
                    .chain(&s32.b)
                    .chain([&s32.vu, &s32.vw])
                    .copied()
                    .collect();
                let scale = want.iter().map(|v| v.abs()).fold(0.0, f64::max);
                for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                    assert!((g - w).abs() <= 2e-5 * scale, "ghost sum {i}: {g} vs {w}");
                }
            }
            let a = 17;
            let want = {
                use crate::sph::gather::{Pair, WallAcc, WallFluid};
                let wf = WallFluid {
                    f,
                    c: consts(k, false, false),
                };
                let mut acc = WallAcc::new(&f, &consts(k, false, false), a);
                for r in &ranges {
                    wf.gather(&mut acc, r.clone());
                }
                acc.drho
            };
            let got = wall::<P8>(
                &f32s,
                &k,
                (c[0][a], c[1][a]),
                (c[2][a], c[3][a]),
                0.4 * c[4][a],
                &ranges,
            );
            assert!(
                (got - want).abs() <= 2e-5 * want.abs(),
                "wall rate {got} vs {want}"
            );
        }
    }

    /// The AVX2 lanes ([`F32x8`], through the `*_best` entry points) give bit for bit the sums of
    /// the portable lanes ([`P8`]): a CPU without AVX2 runs a case to the same bits. Fails if a
    /// lane operation of either differs (e.g. a fused multiply–add, another `max` on NaN or a
    /// different rounding of `f64 → f32`).
    #[test]
    fn avx2_lanes_equal_the_portable_lanes_bit_for_bit() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            let dp = 0.02;
            let h = 1.5 * std::f64::consts::SQRT_2 * dp;
            let k = Wendland::new(h);
            for seed in 10..16u64 {
                let c = patch(seed, 203, dp, h);
                let n = |i: usize| narrow(&c[i]);
                let (u, w, rho, pres, irho) = (n(2), n(3), n(4), n(5), n(6));
                let f32s = Fields32 {
                    x: &c[0],
                    z: &c[1],
                    u: &u,
                    w: &w,
                    rho: &rho,
                    irho: &irho,
                    pres: &pres,
                    s: [&[]; 3],
                };
                let f = Fields {
                    x: &c[0],
                    z: &c[1],
                    u: &c[2],
                    w: &c[3],
                    rho: &c[4],
                    pres: &c[5],
                    irho: &c[6],
                };
                let sg = gradient_columns(&c);
                let sg32 = [narrow(&sg[0]), narrow(&sg[1]), narrow(&sg[2])];
                let f32r = Fields32 {
                    s: [&sg32[0], &sg32[1], &sg32[2]],
                    ..f32s
                };
                for (shift, surf, recon) in [
                    (false, false, false),
                    (true, true, false),
                    (true, false, false),
                    (true, true, true),
                ] {
                    let cs = Consts {
                        recon,
                        ..consts(k, shift, surf)
                    };
                    let f32s = if recon { f32r } else { f32s };
                    for a in [0usize, 5, 17, 150] {
                        let mut acc = FluidAcc::new(&f, &cs, a, [1.0, 0.0, 1.0], (0.0, 0.0));
                        acc.sa = [0.7, -0.2, 0.4];
                        let p = fluid::<P8>(&f32s, &cs, &acc, &w, &u, &COLS);
                        let v = fluid_best(&f32s, &cs, &acc, &w, &u, &COLS);
                        assert_eq!(bits(&p), bits(&v), "seed {seed} a {a} recon {recon}");
                    }
                }
                let ranges = COLS.map(|(_, rf)| rf);
                let (pos, vel) = ((c[0][5], c[1][5]), (c[2][5], c[3][5]));
                let p = velocity_sums::<P8>(&f32s, &k, 0.4, pos, vel, &ranges);
                let v = velocity_sums_best(&f32s, &k, 0.4, pos, vel, &ranges);
                assert_eq!(p.map(f64::to_bits), v.map(f64::to_bits));
                let p = ghost::<P8>(&f32s, &k, 0.4, 0.001, -0.002, &ranges);
                let v = ghost_best(&f32s, &k, 0.4, 0.001, -0.002, &ranges);
                assert_eq!(format!("{p:?}"), format!("{v:?}"));
                let args = ((c[0][5], c[1][5]), (c[2][5], c[3][5]), 400.0);
                let p = wall::<P8>(&f32s, &k, args.0, args.1, args.2, &ranges);
                let v = wall_best(&f32s, &k, args.0, args.1, args.2, &ranges);
                assert_eq!(p.to_bits(), v.to_bits());
            }
        }
    }
}

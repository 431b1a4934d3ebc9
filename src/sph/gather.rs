//! The interaction loop: one gather kernel ([`Pair::gather`]) and the pair interactions as types
//! (the pattern of TrixiParticles' `interact!`: the kernel walks the neighbours, a type says what a
//! neighbour adds). Each type composes the cited pair functions of [`super::terms`] and
//! [`super::boundary`]; dispatch is static (generics, inlined), never a trait object per pair.
//!
//! | type | receives | from | terms |
//! |---|---|---|---|
//! | [`FluidFluid`] | fluid | fluid | pressure, viscosity, continuity, density diffusion |
//! | [`FluidWall`] | fluid | boundary | pressure, viscosity (wall velocity or its free-slip mirror), continuity |
//! | [`WallFluid`] | boundary (DBC) | fluid | continuity |
//! | [`Ghost`] | a ghost node (mDBC) | fluid | the kernel sums of [`super::boundary::GhostSums`] |
//!
//! Order: a receiver visits its neighbours in index order within each call of
//! [`Pair::gather`], and the caller calls it for the columns of its cells in order (boundary then
//! fluid group per column), so every sum is taken in a fixed order: the same bits on any number
//! of threads. The terms are written once, generic over [`super::lanes::Real`], and evaluated
//! for one neighbour (`f64`) or, on CPUs with AVX2, for four at once; the lanes reproduce the
//! scalar bits, so which path ran never shows in a result.
use super::boundary::GhostSums;
use super::kernel::Wendland;
use super::lanes::Real;
#[cfg(target_arch = "x86_64")]
use super::lanes::{add_columns, F64x4};
use super::terms;
use crate::G;
use std::ops::Range;

/// A pair interaction gathered by a receiving particle: the sum it fills ([`Pair::Acc`], which
/// also holds the receiver's own values) and what one neighbour `j` at `r_ab = (dx, dz)` adds.
pub trait Pair {
    /// The receiver's values and sums.
    type Acc;

    /// The neighbours' positions.
    fn positions(&self) -> (&[f64], &[f64]);

    /// The same interaction restricted to the neighbours `range`, indexed from 0: every array
    /// sliced to `range` (so that the gather indexes them all below one length).
    fn part(&self, range: Range<usize>) -> Self
    where
        Self: Sized;

    /// Squared distances `(lo, s2)` a neighbour interacts within: it does unless `r² ≥ s2` or
    /// `r² < lo` (the support, and the exclusion of the receiver itself; NaN interacts, so that
    /// it propagates to the stop check).
    fn window(&self) -> (f64, f64);

    /// Add neighbour `j` (an index of a [`Pair::part`]) at `(dx, dz) = r_a − r_j`,
    /// `r2 = |r_a − r_j|²`.
    fn add(&self, acc: &mut Self::Acc, j: usize, dx: f64, dz: f64, r2: f64);

    /// The receiver's position.
    fn at(acc: &Self::Acc) -> (f64, f64);

    /// Add the candidates `j0 + k` whose bit `k` is set in `keep` (`k < 4`, in increasing `k`),
    /// lane `k` of `dx, dz, r2` being theirs: by default [`Pair::add`] for each. A type may
    /// evaluate its terms for the four lanes at once ([`FluidFluid`]); its sums must take the
    /// lanes' values in the same order, so that the bits are those of the plain loop.
    ///
    /// # Safety
    /// Called only from [`gather_avx2`]: the CPU has AVX2, and `j0 + 4` is at most the length of
    /// the part's arrays.
    #[inline(always)]
    unsafe fn add4(
        &self,
        acc: &mut Self::Acc,
        j0: usize,
        dx: &[f64; 4],
        dz: &[f64; 4],
        r2: &[f64; 4],
        keep: u32,
    ) where
        Self: Sized,
    {
        add_each(self, acc, j0, dx, dz, r2, keep);
    }

    /// Add every neighbour in the index range `range` (one column of cells of one group), in
    /// index order. With cells of the support about two thirds of the candidates lie outside
    /// it; where the CPU has AVX2 ([`gather_avx2`]) they are tested four at a time into a bit
    /// mask, without a branch each, and the pair terms of a block of four are evaluated in AVX2
    /// lanes ([`Pair::add4`]). Either way the pairs added, their order and every sum are bit for
    /// bit those of the plain loop ([`gather_plain`]; test
    /// `avx2_gather_equals_the_plain_loop_bit_for_bit` below).
    #[inline(always)]
    fn gather(&self, acc: &mut Self::Acc, range: Range<usize>)
    where
        Self: Sized,
    {
        // Many receivers have no boundary particle in a column: nothing to set up.
        if range.is_empty() {
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2.
            unsafe { gather_avx2(self, acc, range) };
            return;
        }
        gather_plain(self, acc, range);
    }
}

/// [`Pair::gather`] over a receiver's columns of cells, in order: for each column `(rp, rq)`
/// first `p`'s neighbours in `rp`, then `q`'s in `rq` (the boundary group and the fluid group of
/// the column). The same pairs, order and bits as calling [`Pair::gather`] for each in turn; with
/// AVX2 in one call (`gather_columns_avx2`), so that what a gather sets up (the receiver's
/// values in registers, the constants) is set up once per receiver instead of once per range.
#[inline(always)]
pub fn gather_columns<P: Pair, Q: Pair<Acc = P::Acc>>(
    p: &P,
    q: &Q,
    acc: &mut P::Acc,
    cols: &[(Range<usize>, Range<usize>)],
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2.
        unsafe { gather_columns_avx2(p, q, acc, cols) };
        return;
    }
    for (rp, rq) in cols {
        p.gather(acc, rp.clone());
        q.gather(acc, rq.clone());
    }
}

/// [`gather_columns`] with AVX2.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn gather_columns_avx2<P: Pair, Q: Pair<Acc = P::Acc>>(
    p: &P,
    q: &Q,
    acc: &mut P::Acc,
    cols: &[(Range<usize>, Range<usize>)],
) {
    for (rp, rq) in cols {
        // SAFETY: the CPU has AVX2 (the caller's contract).
        unsafe {
            if !rp.is_empty() {
                gather_blocks(p, acc, rp.clone());
            }
            if !rq.is_empty() {
                gather_blocks(q, acc, rq.clone());
            }
        }
    }
}

/// The set bits `k` of a block's mask (`k < 4`), in increasing order: the order the sums take
/// the block's neighbours in.
#[inline(always)]
fn set_bits(mut keep: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (keep != 0).then(|| {
            let k = keep.trailing_zeros() as usize & 3;
            keep &= keep - 1;
            k
        })
    })
}

/// [`Pair::add`] for each set bit of a block of four ([`Pair::add4`] without lanes).
#[inline(always)]
fn add_each<P: Pair>(
    p: &P,
    acc: &mut P::Acc,
    j0: usize,
    dx: &[f64; 4],
    dz: &[f64; 4],
    r2: &[f64; 4],
    keep: u32,
) {
    for k in set_bits(keep) {
        p.add(acc, j0 + k, dx[k], dz[k], r2[k]);
    }
}

/// [`Pair::gather`] as the plain loop: each candidate in index order, tested, then added.
#[inline(always)]
pub fn gather_plain<P: Pair>(p: &P, acc: &mut P::Acc, range: Range<usize>) {
    let p = p.part(range);
    let (x, z) = p.positions();
    let z = &z[..x.len()];
    let (xa, za) = P::at(acc);
    let (lo, s2) = p.window();
    for j in 0..x.len() {
        let (dx, dz) = (xa - x[j], za - z[j]);
        let r2 = dx * dx + dz * dz;
        if !(r2 >= s2 || r2 < lo) {
            p.add(acc, j, dx, dz, r2);
        }
    }
}

/// [`Pair::gather`] with AVX2: `dx, dz, r²` of four candidates per vector operation (the same
/// IEEE operations as the plain loop, so the same bits), the window test as a mask, and the pair
/// terms of the set bits through [`Pair::add4`], summed in order.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub unsafe fn gather_avx2<P: Pair>(p: &P, acc: &mut P::Acc, range: Range<usize>) {
    // SAFETY: the CPU has AVX2 (the caller's contract).
    unsafe { gather_blocks(p, acc, range) }
}

/// The body of [`gather_avx2`], inlined into its AVX2 callers.
///
/// # Safety
/// Only called from a function compiled with AVX2, on a CPU that has it.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn gather_blocks<P: Pair>(p: &P, acc: &mut P::Acc, range: Range<usize>) {
    use std::arch::x86_64::*;
    let p = p.part(range);
    let (x, z) = p.positions();
    let n = x.len();
    let z = &z[..n];
    let (xa, za) = P::at(acc);
    let (lo, s2) = p.window();
    let (vxa, vza) = (_mm256_set1_pd(xa), _mm256_set1_pd(za));
    let (vlo, vs2) = (_mm256_set1_pd(lo), _mm256_set1_pd(s2));
    let (mut dx, mut dz, mut r2) = ([0.0; 4], [0.0; 4], [0.0; 4]);
    let blocks = n / 4;
    for c in 0..blocks {
        // SAFETY: 4c + 3 < n.
        let (vx, vz) = unsafe {
            (
                _mm256_loadu_pd(x.as_ptr().add(4 * c)),
                _mm256_loadu_pd(z.as_ptr().add(4 * c)),
            )
        };
        let vdx = _mm256_sub_pd(vxa, vx);
        let vdz = _mm256_sub_pd(vza, vz);
        let vr2 = _mm256_add_pd(_mm256_mul_pd(vdx, vdx), _mm256_mul_pd(vdz, vdz));
        let out = _mm256_or_pd(
            _mm256_cmp_pd::<_CMP_GE_OQ>(vr2, vs2),
            _mm256_cmp_pd::<_CMP_LT_OQ>(vr2, vlo),
        );
        let keep = !(_mm256_movemask_pd(out) as u32) & 0xf;
        if keep == 0 {
            continue;
        }
        // SAFETY: the arrays hold four values.
        unsafe {
            _mm256_storeu_pd(dx.as_mut_ptr(), vdx);
            _mm256_storeu_pd(dz.as_mut_ptr(), vdz);
            _mm256_storeu_pd(r2.as_mut_ptr(), vr2);
        }
        // SAFETY: the CPU has AVX2 and 4c + 4 ≤ n.
        unsafe { p.add4(acc, 4 * c, &dx, &dz, &r2, keep) };
    }
    let done = 4 * blocks;
    gather_plain(&p, acc, done..n);
}

/// The per-particle fields a gather reads (whole arrays, boundary `0..nb` then fluid).
#[derive(Clone, Copy)]
pub struct Fields<'a> {
    /// x \[m\].
    pub x: &'a [f64],
    /// z \[m\].
    pub z: &'a [f64],
    /// Horizontal velocity [m/s].
    pub u: &'a [f64],
    /// Vertical velocity [m/s].
    pub w: &'a [f64],
    /// Density [kg/m³].
    pub rho: &'a [f64],
    /// Pressure \[Pa\].
    pub pres: &'a [f64],
    /// 1/ρ.
    pub irho: &'a [f64],
}

impl Fields<'_> {
    /// The fields of the particles `r`.
    #[inline(always)]
    pub fn part(&self, r: Range<usize>) -> Self {
        Self {
            x: &self.x[r.clone()],
            z: &self.z[r.clone()],
            u: &self.u[r.clone()],
            w: &self.w[r.clone()],
            rho: &self.rho[r.clone()],
            pres: &self.pres[r.clone()],
            irho: &self.irho[r],
        }
    }

    /// Particle `j`'s values a fluid receiver's terms read.
    #[inline(always)]
    fn neighbour(&self, j: usize) -> Neighbour<f64> {
        Neighbour {
            u: self.u[j],
            w: self.w[j],
            rho: self.rho[j],
            irho: self.irho[j],
            pres: self.pres[j],
        }
    }

    /// Particles `j0..j0 + 4`'s values, one per lane.
    ///
    /// # Safety
    /// The CPU has AVX2 and `j0 + 4` is at most the arrays' length.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn neighbour4(&self, j0: usize) -> Neighbour<F64x4> {
        // SAFETY: the caller's contract.
        unsafe {
            Neighbour {
                u: F64x4::load(&self.u[j0..]),
                w: F64x4::load(&self.w[j0..]),
                rho: F64x4::load(&self.rho[j0..]),
                irho: F64x4::load(&self.irho[j0..]),
                pres: F64x4::load(&self.pres[j0..]),
            }
        }
    }
}

/// The sums of a fluid particle's renormalised velocity gradient at `pos` moving at `vel` over
/// its fluid neighbours `ranges` (the receiver itself excluded), in `f64`, one neighbour at a
/// time: [`terms::viscosity::gradient_terms`] summed ([`super::single::velocity_sums`] is the
/// same in `f32` lanes).
pub fn velocity_sums(
    f: &Fields,
    k: &Wendland,
    m: f64,
    (xa, za): (f64, f64),
    (ua, wa): (f64, f64),
    ranges: &[Range<usize>],
) -> [f64; 7] {
    let mut s = [0.0; 7];
    for r in ranges {
        for j in r.clone() {
            let (dx, dz) = (xa - f.x[j], za - f.z[j]);
            let r2 = dx * dx + dz * dz;
            if r2 >= k.support2 || r2 == 0.0 {
                continue;
            }
            let fv = k.f(r2.sqrt()) * m * f.irho[j];
            let (du, dw) = ((f.u[j] - ua) * fv, (f.w[j] - wa) * fv);
            let t = terms::viscosity::gradient_terms(fv, dx, dz, du, dw);
            for i in 0..7 {
                s[i] += t[i];
            }
        }
    }
    s
}

/// The constants the pair terms share.
#[derive(Clone, Copy)]
pub struct Consts {
    /// The kernel.
    pub k: Wendland,
    /// Particle mass m [kg/m].
    pub m: f64,
    /// `2 α c0 h m` ([`terms::viscosity::pair`]).
    pub cv: f64,
    /// `2 δ h c0 m` ([`terms::diffusion::pair`]).
    pub km: f64,
    /// η².
    pub eta2: f64,
    /// `ρ0 g / c0²` (Fourtakas), 0 otherwise.
    pub rhoh_per_m: f64,
    /// Whether the shifting sums ([`terms::shifting::pair`]) are accumulated (for shifting, and
    /// for the divergence of position that the diffusion's free-surface band needs).
    pub shift: bool,
    /// Whether density diffusion is summed apart (`FluidOut::ddif`) to be switched off in the
    /// free-surface band.
    pub surf: bool,
    /// Whether the viscous term takes the reconstructed form ([`terms::viscosity`]): fluid
    /// pairs from both particles' velocity gradients, fluid–wall pairs from the fluid
    /// particle's ([`terms::viscosity::reconstructed_wall`]).
    pub recon: bool,
}

/// Forces on a fluid particle (acceleration, density rate, viscous dt bound). `repr(C)`: the
/// AVX2 path adds to the sums four at a time (`add_lanes`) in this field order.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct FluidOut {
    /// Horizontal acceleration [m/s²].
    pub ax: f64,
    /// Vertical acceleration [m/s²].
    pub az: f64,
    /// Density rate [kg/m³/s].
    pub drho: f64,
    /// Density diffusion summed apart (only with a diffusion free-surface threshold).
    pub ddif: f64,
    /// Concentration gradient ∂C/∂x of particle shifting (0 without shifting).
    pub gcx: f64,
    /// ∂C/∂z.
    pub gcz: f64,
    /// Divergence of position ∇·r (0 without shifting or a diffusion free-surface threshold).
    pub divr: f64,
    /// `max_b |v_ab·r_ab/(r_ab² + η²)|` (Monaghan & Kos 1999).
    pub visc: f64,
}

/// A fluid receiver: its values and its sums.
pub struct FluidAcc {
    /// Index `a`.
    pub a: usize,
    xa: f64,
    za: f64,
    ua: f64,
    wa: f64,
    ra: f64,
    pa: f64,
    /// `m/ρ_a`.
    mira: f64,
    /// `m ρ_a`.
    rm: f64,
    /// The receiver's correction tensor (CCSPH; the identity without).
    ka: [f64; 3],
    /// The receiver's renormalised density gradient (Antuono; zero without).
    ga: (f64, f64),
    /// The symmetric part of the receiver's renormalised velocity gradient, (xx, xz, zz), with
    /// the reconstructed viscosity ([`terms::viscosity::reconstructed`]; zero without).
    pub sa: [f64; 3],
    /// The sums.
    pub o: FluidOut,
}

impl FluidAcc {
    /// The receiver's position.
    #[inline(always)]
    pub(super) fn position(&self) -> (f64, f64) {
        (self.xa, self.za)
    }

    /// Receiver `a` of `f`, with its correction tensor `ka` and density gradient `ga`; the sums
    /// start from gravity.
    #[inline(always)]
    pub fn new(f: &Fields, c: &Consts, a: usize, ka: [f64; 3], ga: (f64, f64)) -> Self {
        let (ra, ira) = (f.rho[a], f.irho[a]);
        Self {
            a,
            xa: f.x[a],
            za: f.z[a],
            ua: f.u[a],
            wa: f.w[a],
            ra,
            pa: f.pres[a],
            mira: c.m * ira,
            rm: c.m * ra,
            ka,
            ga,
            sa: [0.0; 3],
            o: FluidOut {
                az: -G,
                ..Default::default()
            },
        }
    }
}

/// The pair's corrected gradient direction `[½(M_a + M_b)]⁻¹ r_ab` of CCSPH (symmetric in a, b:
/// the pair force stays antisymmetric); `M = (xx, xz, zz)`.
#[inline(always)]
fn corrected(ma: [f64; 3], mb: [f64; 3], dx: f64, dz: f64) -> (f64, f64) {
    let (axx, axz, azz) = (
        0.5 * (ma[0] + mb[0]),
        0.5 * (ma[1] + mb[1]),
        0.5 * (ma[2] + mb[2]),
    );
    let id = 1.0 / (axx * azz - axz * axz);
    ((azz * dx - axz * dz) * id, (axx * dz - axz * dx) * id)
}

/// Fluid neighbours of a fluid particle: pressure ([`terms::pressure`]), artificial viscosity
/// ([`terms::viscosity`]), continuity ([`terms::continuity`]) and density diffusion
/// ([`terms::diffusion`]: Molteni–Colagrossi, Fourtakas, or with Antuono's correction); with
/// CCSPH the pressure and continuity terms take the corrected gradient direction.
pub struct FluidFluid<'a> {
    /// The fields.
    pub f: Fields<'a>,
    /// The constants.
    pub c: Consts,
    /// The index (in this view's indexing) of `kgc[0]` and `grad[0]`: the first fluid particle.
    pub nb: usize,
    /// Correction tensors of the fluid (empty without CCSPH).
    pub kgc: &'a [[f64; 3]],
    /// Renormalised density gradients of the fluid (empty without Antuono's diffusion).
    pub grad: &'a [(f64, f64)],
    /// Symmetric parts of the fluid's renormalised velocity gradients, the columns xx, xz, zz
    /// (empty without the reconstructed viscosity).
    pub vgrad: [&'a [f64]; 3],
}

/// `v[r − first]`, or `v` if it is empty (a term that is off).
#[inline(always)]
fn part_of<T>(v: &[T], r: Range<usize>, first: usize) -> &[T] {
    if v.is_empty() {
        v
    } else {
        &v[r.start - first..r.end - first]
    }
}

impl Pair for FluidFluid<'_> {
    type Acc = FluidAcc;

    #[inline(always)]
    fn part(&self, r: Range<usize>) -> Self {
        Self {
            f: self.f.part(r.clone()),
            c: self.c,
            // In the part, index 0 is `r.start`, i.e. `kgc[0]` of the part.
            nb: 0,
            kgc: part_of(self.kgc, r.clone(), self.nb),
            grad: part_of(self.grad, r.clone(), self.nb),
            vgrad: self.vgrad.map(|v| part_of(v, r.clone(), self.nb)),
        }
    }

    #[inline(always)]
    fn positions(&self) -> (&[f64], &[f64]) {
        (self.f.x, self.f.z)
    }

    /// Inside the support, except `a` itself: `r² = 0` (below the least positive number) only
    /// for `a` (no two fluid particles coincide in a valid run).
    #[inline(always)]
    fn window(&self) -> (f64, f64) {
        (f64::from_bits(1), self.c.k.support2)
    }

    #[inline(always)]
    fn at(acc: &FluidAcc) -> (f64, f64) {
        (acc.xa, acc.za)
    }

    #[inline(always)]
    fn add(&self, acc: &mut FluidAcc, j: usize, dx: f64, dz: f64, r2: f64) {
        let f = &self.f;
        let (cx, cz) = if self.kgc.is_empty() {
            (dx, dz)
        } else {
            corrected(acc.ka, self.kgc[j - self.nb], dx, dz)
        };
        let antuono = (!self.grad.is_empty()).then(|| {
            let (gb, ga) = (self.grad[j - self.nb], acc.ga);
            let gdot = (ga.0 + gb.0) * dx + (ga.1 + gb.1) * dz;
            terms::diffusion::antuono_pair(self.c.km, f.irho[j], gdot)
        });
        let recon = self.c.recon.then(|| {
            let sb = self.vgrad.map(|v| v[j - self.nb]);
            terms::viscosity::reconstructed(acc.sa, sb, dx, dz)
        });
        let t = pair_terms(
            &self.c,
            acc,
            dx,
            dz,
            r2,
            (cx, cz),
            f.neighbour(j),
            None,
            antuono,
            recon,
        );
        t.add_to(&self.c, &mut acc.o, true);
    }

    /// Without CCSPH and Antuono's term (the defaults) the four lanes' terms are evaluated at
    /// once in AVX2 lanes (`F64x4`: the same IEEE operations, so the same bits per lane), then
    /// summed lane by lane in increasing `k`, as [`Pair::add`] would.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn add4(
        &self,
        acc: &mut FluidAcc,
        j0: usize,
        dx: &[f64; 4],
        dz: &[f64; 4],
        r2: &[f64; 4],
        keep: u32,
    ) {
        if !(self.kgc.is_empty() && self.grad.is_empty()) {
            add_each(self, acc, j0, dx, dz, r2, keep);
            return;
        }
        // SAFETY: the CPU has AVX2 and j0 + 4 ≤ the arrays' length (the caller's contract).
        let (vdx, vdz, vr2, b) = unsafe {
            (
                F64x4::load(dx),
                F64x4::load(dz),
                F64x4::load(r2),
                self.f.neighbour4(j0),
            )
        };
        let recon = self.c.recon.then(|| {
            // SAFETY: as above (the gradient columns are sliced as the other arrays).
            let sb = self.vgrad.map(|v| unsafe { F64x4::load(&v[j0..]) });
            terms::viscosity::reconstructed(acc.sa.map(F64x4::splat), sb, vdx, vdz)
        });
        let t = pair_terms(
            &self.c,
            acc,
            vdx,
            vdz,
            vr2,
            (vdx, vdz),
            b,
            None,
            None,
            recon,
        );
        add_lanes(&mut acc.o, &t, keep);
    }
}

/// Add the lanes `k` of `t` whose bit is set in `keep` to the sums, in increasing `k`, as
/// [`FluidTerms::add_to`] would for each: the sums advance four at a time ([`add_columns`]), each
/// taking its lanes in the same order with the same operation. A sum `add_to` skips (diffusion
/// apart, shifting) has a term of +0 here, and adding +0 changes no sum: a sum starting at +0
/// (or −g) is never −0 in round-to-nearest.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn add_lanes(o: &mut FluidOut, t: &FluidTerms<F64x4>, keep: u32) {
    let s = (o as *mut FluidOut).cast::<f64>();
    // SAFETY: `FluidOut` is `repr(C)`, eight f64 from `ax` to `visc` in this order; a
    // `FluidTerms<F64x4>` exists only where the CPU has AVX2.
    unsafe {
        let rows = [[t.ax, t.az, t.drho, t.ddif], [t.gx, t.gz, t.dv, t.v]];
        add_columns(s, rows, None, keep, true);
    }
}

/// A neighbour's values a fluid receiver's terms read (one neighbour in `f64`, four in
/// `F64x4`).
#[derive(Clone, Copy)]
pub(super) struct Neighbour<T> {
    pub(super) u: T,
    pub(super) w: T,
    pub(super) rho: T,
    pub(super) irho: T,
    pub(super) pres: T,
}

/// What one fluid neighbour adds to each sum of [`FluidOut`] (0 for a sum that is off).
#[derive(Clone, Copy)]
pub(super) struct FluidTerms<T> {
    pub(super) ax: T,
    pub(super) az: T,
    pub(super) drho: T,
    pub(super) ddif: T,
    pub(super) gx: T,
    pub(super) gz: T,
    pub(super) dv: T,
    /// `|v_ab·r_ab|/(r_ab² + η²)` for the viscous time-step bound.
    pub(super) v: T,
}

impl FluidTerms<f64> {
    /// Add to the receiver's sums (each sum's value depends only on the order in which its own
    /// terms arrive).
    #[inline(always)]
    fn add_to(&self, c: &Consts, o: &mut FluidOut, diffusion: bool) {
        o.ax += self.ax;
        o.az += self.az;
        o.drho += self.drho;
        if diffusion && c.surf {
            o.ddif += self.ddif;
        }
        if c.shift {
            o.gcx += self.gx;
            o.gcz += self.gz;
            o.divr += self.dv;
        }
        if self.v > o.visc {
            o.visc = self.v;
        }
    }
}

/// The terms a neighbour `b` at `r_ab = (dx, dz)`, `r2 = r²` adds to a fluid receiver, with the
/// gradient direction `(cx, cz)` (`r_ab` itself without CCSPH): pressure
/// ([`terms::pressure`]) and artificial viscosity ([`terms::viscosity`]) in the acceleration,
/// continuity ([`terms::continuity`]) in the density rate, and the shifting sums
/// ([`terms::shifting`]) when on. A fluid neighbour (`wall = None`) adds density diffusion
/// ([`terms::diffusion`], with Antuono's term `antuono` if on; apart when the free-surface band
/// switches it); a boundary neighbour (`wall = Some((vu, vw))`, the velocity its viscous term
/// sees: the wall's own, or with mDBC free slip its mirror of the fluid's) adds none. With the
/// reconstructed viscosity `recon` is the pair's smooth approach `H_ab`
/// ([`terms::viscosity::reconstructed`], [`terms::viscosity::reconstructed_wall`]), and the
/// viscous term sees `v_ab·r_ab − min(H_ab, 0)` instead of `v_ab·r_ab` (the time-step bound
/// keeps `v_ab·r_ab`). Written
/// once for `f64` and `F64x4`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn pair_terms<T: Real>(
    c: &Consts,
    acc: &FluidAcc,
    dx: T,
    dz: T,
    r2: T,
    (cx, cz): (T, T),
    b: Neighbour<T>,
    wall: Option<(T, T)>,
    antuono: Option<T>,
    recon: Option<T>,
) -> FluidTerms<T> {
    let s = T::splat;
    let zero = s(0.0);
    let kf = c.k.f(r2.sqrt());
    let (ua, wa, ra) = (s(acc.ua), s(acc.wa), s(acc.ra));
    let dot = (ua - b.u) * dx + (wa - b.w) * dz;
    let dotc = (ua - b.u) * cx + (wa - b.w) * cz;
    let dotv = match (wall, recon) {
        (Some((vu, vw)), h) => {
            let d = (ua - vu) * dx + (wa - vw) * dz;
            h.map_or(d, |h| d - h.neg_part())
        }
        (None, Some(hab)) => dot - hab.neg_part(),
        (None, None) => dot,
    };
    let inv = s(1.0) / (r2 + s(c.eta2));
    let sp = kf * terms::pressure::pair(s(acc.mira), s(acc.pa), b.pres, b.irho);
    let sv = kf * terms::viscosity::pair(s(c.cv), dotv, inv, ra, b.rho);
    let cont = terms::continuity::pair(s(acc.rm), b.irho, dotc);
    let (drho, ddif) = if wall.is_some() {
        (kf * cont, zero)
    } else {
        let rh_ba = s(c.rhoh_per_m) * dz;
        let mut d = terms::diffusion::pair(s(c.km), ra, b.rho, b.irho, rh_ba, r2, inv);
        if let Some(e) = antuono {
            d = d + e;
        }
        if c.surf {
            (kf * cont, kf * d)
        } else {
            (kf * (cont + d), zero)
        }
    };
    let (gx, gz, dv) = if c.shift {
        terms::shifting::pair(s(c.m) * b.irho, kf, dx, dz, r2)
    } else {
        (zero, zero, zero)
    };
    FluidTerms {
        ax: sp * cx + sv * dx,
        az: sp * cz + sv * dz,
        drho,
        ddif,
        gx,
        gz,
        dv,
        v: (dot * inv).abs(),
    }
}

/// Boundary neighbours of a fluid particle: pressure, viscosity and continuity as
/// [`FluidFluid`] (no diffusion), the viscous term seeing the wall velocity `(vu, vw)` (the
/// wall's own, or with mDBC free slip its mirror of the fluid's), the continuity term the wall's
/// own; with CCSPH the wall takes the fluid particle's tensor.
pub struct FluidWall<'a> {
    /// The fields.
    pub f: Fields<'a>,
    /// The constants.
    pub c: Consts,
    /// The velocity the viscous term sees in each boundary particle.
    pub vu: &'a [f64],
    /// See `vu`.
    pub vw: &'a [f64],
    /// Whether CCSPH corrects the gradient.
    pub ccsph: bool,
}

impl Pair for FluidWall<'_> {
    type Acc = FluidAcc;

    #[inline(always)]
    fn part(&self, r: Range<usize>) -> Self {
        Self {
            f: self.f.part(r.clone()),
            c: self.c,
            vu: &self.vu[r.clone()],
            vw: &self.vw[r],
            ccsph: self.ccsph,
        }
    }

    #[inline(always)]
    fn positions(&self) -> (&[f64], &[f64]) {
        (self.f.x, self.f.z)
    }

    /// Inside the support and not coincident (`r² ≥ 10⁻¹⁸ m²`: a pair without direction).
    #[inline(always)]
    fn window(&self) -> (f64, f64) {
        (1e-18, self.c.k.support2)
    }

    #[inline(always)]
    fn at(acc: &FluidAcc) -> (f64, f64) {
        (acc.xa, acc.za)
    }

    #[inline(always)]
    fn add(&self, acc: &mut FluidAcc, j: usize, dx: f64, dz: f64, r2: f64) {
        let f = &self.f;
        let (cx, cz) = if self.ccsph {
            corrected(acc.ka, acc.ka, dx, dz)
        } else {
            (dx, dz)
        };
        let vw = Some((self.vu[j], self.vw[j]));
        let recon = self
            .c
            .recon
            .then(|| terms::viscosity::reconstructed_wall(acc.sa, dx, dz));
        let t = pair_terms(
            &self.c,
            acc,
            dx,
            dz,
            r2,
            (cx, cz),
            f.neighbour(j),
            vw,
            None,
            recon,
        );
        t.add_to(&self.c, &mut acc.o, false);
    }

    /// Without CCSPH (the default) the four lanes' terms at once in AVX2 lanes, summed lane by
    /// lane as [`Pair::add`] would.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn add4(
        &self,
        acc: &mut FluidAcc,
        j0: usize,
        dx: &[f64; 4],
        dz: &[f64; 4],
        r2: &[f64; 4],
        keep: u32,
    ) {
        if self.ccsph {
            add_each(self, acc, j0, dx, dz, r2, keep);
            return;
        }
        // SAFETY: the CPU has AVX2 and j0 + 4 ≤ the arrays' length (the caller's contract).
        let (vdx, vdz, vr2, b, vv) = unsafe {
            (
                F64x4::load(dx),
                F64x4::load(dz),
                F64x4::load(r2),
                self.f.neighbour4(j0),
                (F64x4::load(&self.vu[j0..]), F64x4::load(&self.vw[j0..])),
            )
        };
        let recon = self
            .c
            .recon
            .then(|| terms::viscosity::reconstructed_wall(acc.sa.map(F64x4::splat), vdx, vdz));
        let t = pair_terms(
            &self.c,
            acc,
            vdx,
            vdz,
            vr2,
            (vdx, vdz),
            b,
            Some(vv),
            None,
            recon,
        );
        add_lanes(&mut acc.o, &t, keep);
    }
}

/// A dynamic boundary particle (DBC; Crespo et al. 2007) and its density rate.
pub struct WallAcc {
    xa: f64,
    za: f64,
    ua: f64,
    wa: f64,
    /// `m ρ_a`.
    rm: f64,
    /// `dρ_a/dt`.
    pub drho: f64,
}

impl WallAcc {
    /// Boundary particle `a` of `f`.
    #[inline(always)]
    pub fn new(f: &Fields, c: &Consts, a: usize) -> Self {
        Self {
            xa: f.x[a],
            za: f.z[a],
            ua: f.u[a],
            wa: f.w[a],
            rm: c.m * f.rho[a],
            drho: 0.0,
        }
    }
}

/// Fluid neighbours of a dynamic boundary particle: the continuity equation
/// ([`terms::continuity`]).
pub struct WallFluid<'a> {
    /// The fields.
    pub f: Fields<'a>,
    /// The constants.
    pub c: Consts,
}

impl Pair for WallFluid<'_> {
    type Acc = WallAcc;

    #[inline(always)]
    fn part(&self, r: Range<usize>) -> Self {
        Self {
            f: self.f.part(r),
            c: self.c,
        }
    }

    #[inline(always)]
    fn positions(&self) -> (&[f64], &[f64]) {
        (self.f.x, self.f.z)
    }

    /// Inside the support and not coincident (`r² ≥ 10⁻¹⁸ m²`: a pair without direction).
    #[inline(always)]
    fn window(&self) -> (f64, f64) {
        (1e-18, self.c.k.support2)
    }

    #[inline(always)]
    fn at(acc: &WallAcc) -> (f64, f64) {
        (acc.xa, acc.za)
    }

    #[inline(always)]
    fn add(&self, acc: &mut WallAcc, j: usize, dx: f64, dz: f64, r2: f64) {
        let f = &self.f;
        let kf = self.c.k.f(r2.sqrt());
        let dot = (acc.ua - f.u[j]) * dx + (acc.wa - f.w[j]) * dz;
        acc.drho += kf * terms::continuity::pair(acc.rm, f.irho[j], dot);
    }
}

/// A ghost node of mDBC ([`super::boundary`]) and its kernel sums.
pub struct GhostAcc {
    gx: f64,
    gz: f64,
    /// The sums.
    pub s: GhostSums,
}

impl GhostAcc {
    /// The ghost node at `(gx, gz)`.
    #[inline(always)]
    pub fn new(gx: f64, gz: f64) -> Self {
        Self {
            gx,
            gz,
            s: GhostSums::default(),
        }
    }
}

/// Fluid neighbours of a ghost node: the first-order consistent kernel sums of English et al.
/// (2022) ([`GhostSums::add`]).
pub struct Ghost<'a> {
    /// x \[m\].
    pub x: &'a [f64],
    /// z \[m\].
    pub z: &'a [f64],
    /// Horizontal velocity [m/s].
    pub u: &'a [f64],
    /// Vertical velocity [m/s].
    pub w: &'a [f64],
    /// Density [kg/m³].
    pub rho: &'a [f64],
    /// The kernel.
    pub k: Wendland,
    /// Particle mass [kg/m].
    pub m: f64,
}

impl Pair for Ghost<'_> {
    type Acc = GhostAcc;

    #[inline(always)]
    fn part(&self, r: Range<usize>) -> Self {
        Self {
            x: &self.x[r.clone()],
            z: &self.z[r.clone()],
            u: &self.u[r.clone()],
            w: &self.w[r.clone()],
            rho: &self.rho[r],
            k: self.k,
            m: self.m,
        }
    }

    #[inline(always)]
    fn positions(&self) -> (&[f64], &[f64]) {
        (self.x, self.z)
    }

    /// Inside the support (a fluid particle on the ghost node counts).
    #[inline(always)]
    fn window(&self) -> (f64, f64) {
        (f64::NEG_INFINITY, self.k.support2)
    }

    #[inline(always)]
    fn at(acc: &GhostAcc) -> (f64, f64) {
        (acc.gx, acc.gz)
    }

    #[inline(always)]
    fn add(&self, acc: &mut GhostAcc, j: usize, dx: f64, dz: f64, r2: f64) {
        let r = r2.sqrt();
        let k = &self.k;
        acc.s.add(
            dx,
            dz,
            k.w(r),
            k.f(r),
            self.m,
            self.rho[j],
            self.u[j],
            self.w[j],
        );
    }

    /// The four lanes' terms at once in AVX2 lanes ([`GhostSums::terms`] for `F64x4`), then
    /// summed lane by lane in increasing `k`, as [`Pair::add`] would.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn add4(
        &self,
        acc: &mut GhostAcc,
        j0: usize,
        dx: &[f64; 4],
        dz: &[f64; 4],
        r2: &[f64; 4],
        keep: u32,
    ) {
        // SAFETY: the CPU has AVX2 and j0 + 4 ≤ the arrays' length (the caller's contract).
        let (vdx, vdz, vr2, rho, u, w) = unsafe {
            (
                F64x4::load(dx),
                F64x4::load(dz),
                F64x4::load(r2),
                F64x4::load(&self.rho[j0..]),
                F64x4::load(&self.u[j0..]),
                F64x4::load(&self.w[j0..]),
            )
        };
        let r = vr2.sqrt();
        let (k, m) = (&self.k, F64x4::splat(self.m));
        let t = GhostSums::terms(vdx, vdz, k.w(r), k.f(r), m, rho, u, w);
        // Summed four sums at a time, each taking the lanes in increasing order as
        // `GhostSums::add_terms` would ([`add_columns`]).
        let s = (&mut acc.s as *mut GhostSums).cast::<f64>();
        // SAFETY: `GhostSums` is `repr(C)`, 14 f64 in the order of `GhostSums::terms`.
        unsafe {
            let rows = [
                [t[0], t[1], t[2], t[3]],
                [t[4], t[5], t[6], t[7]],
                [t[8], t[9], t[10], t[11]],
            ];
            add_columns(s, rows, Some([t[12], t[13]]), keep, false);
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A disordered patch of particles around the origin (spacing `dp`, jittered, a few
    /// coincident with the receiver's position or at the support's edge) with random fields.
    fn patch(seed: u64, n: usize, dp: f64) -> Vec<[f64; 7]> {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        (0..n)
            .map(|i| {
                let (x, z) = match i % 37 {
                    0 => (0.0, 0.0),
                    1 => (2.0 * 2.0 * dp, 0.0),
                    _ => (rng.gen_range(-6.0..6.0) * dp, rng.gen_range(-6.0..6.0) * dp),
                };
                let rho = 1000.0 + rng.gen_range(-5.0..5.0);
                let u = if i % 11 == 0 {
                    0.0
                } else {
                    rng.gen_range(-0.3..0.3)
                };
                let w = if i % 13 == 0 {
                    -0.0
                } else {
                    rng.gen_range(-0.3..0.3)
                };
                [x, z, u, w, rho, rng.gen_range(-50.0..3000.0), 1.0 / rho]
            })
            .collect()
    }

    fn columns(p: &[[f64; 7]]) -> [Vec<f64>; 7] {
        std::array::from_fn(|k| p.iter().map(|v| v[k]).collect())
    }

    /// Velocity-gradient columns (xx, xz, zz) for a patch's columns `c` (any values, both
    /// signs: the pair terms' tests only need them to differ from particle to particle).
    pub(crate) fn gradient_columns(c: &[Vec<f64>; 7]) -> [Vec<f64>; 3] {
        [
            c[2].iter().map(|u| 4.0 * u).collect(),
            c[3].iter().map(|w| -3.0 * w).collect(),
            c[2].iter().zip(&c[3]).map(|(u, w)| u - 2.0 * w).collect(),
        ]
    }

    /// The bits of every fluid sum.
    fn bits(o: &FluidOut) -> [u64; 8] {
        [o.ax, o.az, o.drho, o.visc, o.gcx, o.gcz, o.divr, o.ddif].map(f64::to_bits)
    }

    /// The constants of a test with the kernel `k`, shifting and the free-surface band on or off.
    fn consts(k: Wendland, shift: bool, surf: bool) -> Consts {
        Consts {
            k,
            m: 0.4,
            cv: 2.0 * 0.001 * 10.0 * k.h * 0.4,
            km: 2.0 * 0.1 * k.h * 10.0 * 0.4,
            eta2: 0.01 * k.h * k.h,
            rhoh_per_m: if surf { 1000.0 * 9.81 / 100.0 } else { 0.0 },
            shift,
            surf,
            recon: false,
        }
    }

    /// For receiver `a`: [`gather_avx2`] equals [`gather_plain`] for the fluid–fluid and
    /// fluid–wall terms and the ghost sums, over ranges of every length modulo four.
    #[cfg(target_arch = "x86_64")]
    fn ranges_agree(ff: &FluidFluid, fw: &FluidWall, g: &Ghost, a: usize, seed: u64) {
        let (f, cs) = (&ff.f, &ff.c);
        for len in 190..203 {
            let r = 3..len;
            for pair in 0..2 {
                let mut p = FluidAcc::new(f, cs, a, [1.0, 0.0, 1.0], (0.0, 0.0));
                let mut v = FluidAcc::new(f, cs, a, [1.0, 0.0, 1.0], (0.0, 0.0));
                (p.sa, v.sa) = (RECEIVER_S, RECEIVER_S);
                if pair == 0 {
                    gather_plain(ff, &mut p, r.clone());
                    // SAFETY: the caller checked that the CPU has AVX2.
                    unsafe { gather_avx2(ff, &mut v, r.clone()) };
                } else {
                    gather_plain(fw, &mut p, r.clone());
                    // SAFETY: as above.
                    unsafe { gather_avx2(fw, &mut v, r.clone()) };
                }
                assert_eq!(bits(&p.o), bits(&v.o), "seed {seed} a {a} len {len}");
                assert!(p.o.ax != 0.0 && p.o.drho != 0.0);
            }
            let (mut p, mut v) = (GhostAcc::new(0.001, -0.002), GhostAcc::new(0.001, -0.002));
            gather_plain(g, &mut p, r.clone());
            // SAFETY: as above.
            unsafe { gather_avx2(g, &mut v, r.clone()) };
            assert_eq!(format!("{:?}", p.s), format!("{:?}", v.s));
        }
    }

    /// For receiver `a`: [`gather_columns`] over several columns (boundary then fluid range per
    /// column, some empty), as the force pass calls it, equals the plain loops in sequence.
    fn columns_agree(ff: &FluidFluid, fw: &FluidWall, a: usize, seed: u64) {
        let (f, cs) = (&ff.f, &ff.c);
        let cols = [(0..9, 9..70), (70..70, 70..131), (131..134, 134..203)];
        let mut p = FluidAcc::new(f, cs, a, [1.0, 0.0, 1.0], (0.0, 0.0));
        let mut v = FluidAcc::new(f, cs, a, [1.0, 0.0, 1.0], (0.0, 0.0));
        (p.sa, v.sa) = (RECEIVER_S, RECEIVER_S);
        for (rw, rf) in &cols {
            gather_plain(fw, &mut p, rw.clone());
            gather_plain(ff, &mut p, rf.clone());
        }
        gather_columns(fw, ff, &mut v, &cols);
        assert_eq!(bits(&p.o), bits(&v.o), "columns: seed {seed} a {a}");
    }

    /// A receiver's velocity-gradient symmetric part (read only with the reconstructed
    /// viscosity).
    const RECEIVER_S: [f64; 3] = [0.7, -0.2, 0.4];

    /// The sums [`gather_avx2`] gives (blocks of four through [`Pair::add4`], the fluid terms in
    /// AVX2 lanes) are bit for bit those of [`gather_plain`], for the fluid–fluid terms with the
    /// free-surface band and shifting on and off, with the reconstructed viscosity and without,
    /// the fluid–wall terms and the ghost sums; over ranges of every length modulo four; and
    /// [`gather_columns`] over several columns.
    #[test]
    fn avx2_gather_equals_the_plain_loop_bit_for_bit() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            let dp = 0.02;
            let k = Wendland::new(2.0 * std::f64::consts::SQRT_2 * dp);
            for seed in 0..6u64 {
                let c = columns(&patch(seed, 203, dp));
                let f = Fields {
                    x: &c[0],
                    z: &c[1],
                    u: &c[2],
                    w: &c[3],
                    rho: &c[4],
                    pres: &c[5],
                    irho: &c[6],
                };
                let g = Ghost {
                    x: &c[0],
                    z: &c[1],
                    u: &c[2],
                    w: &c[3],
                    rho: &c[4],
                    k,
                    m: 0.4,
                };
                // Velocity-gradient columns of the neighbours (any values, both signs).
                let sg = gradient_columns(&c);
                for (shift, surf, recon) in [
                    (false, false, false),
                    (true, true, false),
                    (true, false, false),
                    (false, false, true),
                    (true, true, true),
                ] {
                    let cs = Consts {
                        recon,
                        ..consts(k, shift, surf)
                    };
                    let (kgc, grad) = (&[][..], &[][..]);
                    let vgrad: [&[f64]; 3] = if recon {
                        [&sg[0], &sg[1], &sg[2]]
                    } else {
                        [&[]; 3]
                    };
                    let ff = FluidFluid {
                        f,
                        c: cs,
                        nb: 0,
                        kgc,
                        grad,
                        vgrad,
                    };
                    let (vu, vw) = (&c[3], &c[2]);
                    let fw = FluidWall {
                        f,
                        c: cs,
                        vu,
                        vw,
                        ccsph: false,
                    };
                    for a in [0usize, 5, 17] {
                        ranges_agree(&ff, &fw, &g, a, seed);
                        columns_agree(&ff, &fw, a, seed);
                    }
                }
            }
        }
    }

    /// The viscous term takes the approaching part of `v_ab·r_ab` only: zero for a receding or
    /// a resting pair (either sign of zero), the value itself when approaching.
    #[test]
    fn neg_part_is_the_approach() {
        assert_eq!(Real::neg_part(-2.0f64), -2.0);
        assert_eq!(Real::neg_part(3.0f64).to_bits(), 0.0f64.to_bits());
        assert_eq!(Real::neg_part(-0.0f64).to_bits(), 0.0f64.to_bits());
        assert_eq!(Real::neg_part(f64::NAN).to_bits(), 0.0f64.to_bits());
    }
}

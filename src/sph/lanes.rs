//! The number type of the pair terms: `f64`, or four `f64` lanes of an AVX2 register
//! (`F64x4`). The terms of [`super::terms`] and the kernel gradient are written once, generic
//! over [`Real`]; the interaction loop evaluates them for one neighbour (`f64`) or for four
//! neighbours at once (`F64x4`). Every operation of `F64x4` is the IEEE operation of `f64` in
//! each lane (add, subtract, multiply, divide and square root are correctly rounded in both;
//! negation and absolute value flip or clear the sign bit; no fused multiply–add), so a lane
//! holds exactly the bits the scalar evaluation gives: the vector path changes no result.
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A real number type the pair terms are evaluated in.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// `v` in every lane.
    fn splat(v: f64) -> Self;
    /// Square root (correctly rounded).
    fn sqrt(self) -> Self;
    /// `x` where `x < 0`, else `+0` (so `−0` and NaN give `+0`): the compressive part of an
    /// approach velocity.
    fn neg_part(self) -> Self;
    /// `|x|`.
    fn abs(self) -> Self;
    /// `+0` where `q ≥ limit` (ordered: not for NaN), else `self`.
    fn zero_where_at_least(self, q: Self, limit: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn neg_part(self) -> Self {
        if self < 0.0 {
            self
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn zero_where_at_least(self, q: Self, limit: f64) -> Self {
        if q >= limit {
            0.0
        } else {
            self
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx::{add_columns, F64x4};

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::Real;
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// Four `f64` lanes of an AVX register. Only to be made and used inside a function compiled
    /// with AVX2 (`#[target_feature(enable = "avx2")]`) on a CPU that has it: its methods inline
    /// into such a function and are unsafe to reach from anywhere else, hence every constructor is
    /// `unsafe`.
    #[derive(Clone, Copy)]
    pub(crate) struct F64x4(pub __m256d);

    impl F64x4 {
        /// Lanes `v[0..4]`.
        ///
        /// # Safety
        /// The CPU must have AVX2 and `v` at least four values.
        #[inline(always)]
        pub unsafe fn load(v: &[f64]) -> Self {
            debug_assert!(v.len() >= 4);
            // SAFETY: four values are readable (the caller's contract).
            Self(unsafe { _mm256_loadu_pd(v.as_ptr()) })
        }

        /// The lanes as an array.
        #[cfg(test)]
        #[inline(always)]
        pub fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: the value exists, so the CPU has AVX; `out` holds four values.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
    }

    /// The columns of four rows: lane `i` of column `k` is lane `k` of row `i`.
    #[inline(always)]
    fn transpose(r: [F64x4; 4]) -> [__m256d; 4] {
        // SAFETY: the values exist, so the CPU has AVX.
        unsafe {
            let t0 = _mm256_unpacklo_pd(r[0].0, r[1].0); // r0[0] r1[0] r0[2] r1[2]
            let t1 = _mm256_unpackhi_pd(r[0].0, r[1].0); // r0[1] r1[1] r0[3] r1[3]
            let t2 = _mm256_unpacklo_pd(r[2].0, r[3].0);
            let t3 = _mm256_unpackhi_pd(r[2].0, r[3].0);
            [
                _mm256_permute2f128_pd::<0x20>(t0, t2),
                _mm256_permute2f128_pd::<0x20>(t1, t3),
                _mm256_permute2f128_pd::<0x31>(t0, t2),
                _mm256_permute2f128_pd::<0x31>(t1, t3),
            ]
        }
    }

    /// The sums `s[i] += rows[i][k]` over the bits `k` set in `keep` (`k < 4`), in increasing
    /// `k`, for the `4G` sums at `s` (rows in groups of four) and, with `half`, two more after
    /// them: each sum takes its values in the order and with the operation of that plain loop,
    /// so it has its bits; the sums advance four at a time (each group's rows transposed into
    /// columns, one vector addition per group and `k`), the two of `half` in a half register.
    /// With `max_last` the last sum of the last group is a running maximum instead,
    /// `if v > s[4G − 1] { s[4G − 1] = v }` (a NaN never replaces it).
    ///
    /// # Safety
    /// The CPU must have AVX2 and `s` point to `4G` writable `f64` (`4G + 2` with `half`).
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    pub unsafe fn add_columns<const G: usize>(
        s: *mut f64,
        rows: [[F64x4; 4]; G],
        half: Option<[F64x4; 2]>,
        keep: u32,
        max_last: bool,
    ) {
        // SAFETY: the values at `s` (the caller's contract); the CPU has AVX2.
        unsafe {
            // (Plain loops: closures of `array::map` would not inline into the AVX2 caller.)
            let mut cols = [[_mm256_setzero_pd(); 4]; G];
            let mut acc = [_mm256_setzero_pd(); G];
            for g in 0..G {
                cols[g] = transpose(rows[g]);
                acc[g] = _mm256_loadu_pd(s.add(4 * g));
            }
            let mut h = None;
            let mut hacc = _mm_setzero_pd();
            if let Some([r0, r1]) = half {
                let lo = _mm256_unpacklo_pd(r0.0, r1.0); // columns 0 | 2
                let hi = _mm256_unpackhi_pd(r0.0, r1.0); // columns 1 | 3
                h = Some([
                    _mm256_castpd256_pd128(lo),
                    _mm256_castpd256_pd128(hi),
                    _mm256_extractf128_pd::<1>(lo),
                    _mm256_extractf128_pd::<1>(hi),
                ]);
                hacc = _mm_loadu_pd(s.add(4 * G));
            }
            let mut bits = keep & 0xf;
            while bits != 0 {
                let k = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                for g in 0..G {
                    let c = cols[g][k];
                    let sum = _mm256_add_pd(acc[g], c);
                    // `maxpd(c, acc)` is `c > acc ? c : acc`.
                    acc[g] = if max_last && g + 1 == G {
                        _mm256_blend_pd::<0b1000>(sum, _mm256_max_pd(c, acc[g]))
                    } else {
                        sum
                    };
                }
                if let Some(hc) = &h {
                    hacc = _mm_add_pd(hacc, hc[k]);
                }
            }
            for g in 0..G {
                _mm256_storeu_pd(s.add(4 * g), acc[g]);
            }
            if h.is_some() {
                _mm_storeu_pd(s.add(4 * G), hacc);
            }
        }
    }

    macro_rules! binop {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for F64x4 {
                type Output = F64x4;
                #[inline(always)]
                fn $f(self, o: F64x4) -> F64x4 {
                    // SAFETY: the values exist, so the CPU has AVX.
                    F64x4(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    binop!(Add, add, _mm256_add_pd);
    binop!(Sub, sub, _mm256_sub_pd);
    binop!(Mul, mul, _mm256_mul_pd);
    binop!(Div, div, _mm256_div_pd);

    impl Neg for F64x4 {
        type Output = F64x4;
        #[inline(always)]
        fn neg(self) -> F64x4 {
            // SAFETY: the value exists, so the CPU has AVX. The sign bit flipped, as `-x`.
            F64x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    impl Real for F64x4 {
        #[inline(always)]
        fn splat(v: f64) -> Self {
            // SAFETY: only called where the CPU has AVX (the type's contract).
            F64x4(unsafe { _mm256_set1_pd(v) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: as above.
            F64x4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn neg_part(self) -> Self {
            // SAFETY: as above. `x < 0` (ordered: false for NaN) selects x, else +0.
            unsafe {
                let z = _mm256_setzero_pd();
                F64x4(_mm256_and_pd(
                    _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, z),
                    self.0,
                ))
            }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // SAFETY: as above. The sign bit cleared, as `f64::abs`.
            F64x4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn zero_where_at_least(self, q: Self, limit: f64) -> Self {
            // SAFETY: as above. Lanes with `q ≥ limit` (ordered) cleared to +0.
            unsafe {
                let ge = _mm256_cmp_pd::<_CMP_GE_OQ>(q.0, _mm256_set1_pd(limit));
                F64x4(_mm256_andnot_pd(ge, self.0))
            }
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        /// The scalar operation a lane must equal.
        type ScalarOp = fn(f64, f64) -> f64;

        /// Every operation, lane by lane, gives the bits of the `f64` one, on values that include
        /// signed zeros, NaN, infinities and subnormals.
        #[test]
        fn lanes_equal_scalar_bit_for_bit() {
            if !std::arch::is_x86_feature_detected!("avx2") {
                return;
            }
            let vals = [
                0.0,
                -0.0,
                1.0,
                -2.5,
                1e-310,
                -3e-300,
                f64::NAN,
                f64::INFINITY,
                -f64::INFINITY,
                0.1,
                7.3e12,
                -1.0 / 3.0,
            ];
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            for w in vals.windows(4) {
                for o in vals.windows(4) {
                    // SAFETY: the CPU has AVX2 (checked above).
                    let (x, y) = unsafe { (F64x4::load(w), F64x4::load(o)) };
                    let ops: [(F64x4, ScalarOp); 10] = [
                        (x + y, |a, b| a + b),
                        (x - y, |a, b| a - b),
                        (x * y, |a, b| a * b),
                        (x / y, |a, b| a / b),
                        (-x, |a, _| -a),
                        (x.sqrt(), |a, _| Real::sqrt(a)),
                        (x.neg_part(), |a, _| Real::neg_part(a)),
                        (x.abs(), |a, _| Real::abs(a)),
                        (F64x4::splat(w[1]), |_, _| 0.0),
                        (x.zero_where_at_least(y, 0.1), |a, b| {
                            Real::zero_where_at_least(a, b, 0.1)
                        }),
                    ];
                    for (k, (v, f)) in ops.iter().enumerate() {
                        let v = v.to_array();
                        for l in 0..4 {
                            let want = if k == 8 { w[1] } else { f(w[l], o[l]) };
                            assert!(same(v[l], want), "op {k} lane {l}: {} vs {want}", v[l]);
                        }
                    }
                }
            }
        }

        /// [`add_columns`] gives each sum the bits of the plain loop over the set lanes in
        /// increasing order (`s += v`, and for the maximum `if v > s { s = v }`), for every mask,
        /// on values whose sums depend on the order (cancellation, signed zeros, NaN, ∞).
        #[test]
        fn add_columns_equals_the_plain_loop_bit_for_bit() {
            if !std::arch::is_x86_feature_detected!("avx2") {
                return;
            }
            let vals = [
                1e16,
                1.0,
                -1e16,
                0.1,
                -0.0,
                0.0,
                3e-310,
                f64::NAN,
                f64::INFINITY,
                -7.5,
                2.0,
                1.0 / 3.0,
                1e-3,
                -1e300,
                1e300,
                0.25,
            ];
            let pick = |i: usize| vals[(i * 7 + i / 3) % vals.len()];
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            for keep in 0..16u32 {
                for shift in 0..5 {
                    // 14 rows (3 groups and a half), then 8 rows with the running maximum.
                    let row =
                        |r: usize| -> [f64; 4] { std::array::from_fn(|l| pick(shift + 4 * r + l)) };
                    let start: Vec<f64> = (0..14).map(|i| pick(3 * i + shift) * 0.5).collect();
                    let mut want = start.clone();
                    for k in (0..4).filter(|k| keep & (1 << k) != 0) {
                        for (i, w) in want.iter_mut().enumerate() {
                            *w += row(i)[k];
                        }
                    }
                    let mut got = start.clone();
                    // SAFETY: the CPU has AVX2; `got` holds 14 values.
                    unsafe {
                        let v = |r: usize| F64x4::load(&row(r));
                        let rows = [
                            [v(0), v(1), v(2), v(3)],
                            [v(4), v(5), v(6), v(7)],
                            [v(8), v(9), v(10), v(11)],
                        ];
                        add_columns(got.as_mut_ptr(), rows, Some([v(12), v(13)]), keep, false);
                    }
                    for i in 0..14 {
                        assert!(same(got[i], want[i]), "keep {keep} sum {i}");
                    }
                    let mut want = start[..8].to_vec();
                    want[7] = want[7].abs();
                    let mut got = want.clone();
                    for k in (0..4).filter(|k| keep & (1 << k) != 0) {
                        for (i, w) in want.iter_mut().enumerate() {
                            let v = row(i)[k];
                            if i < 7 {
                                *w += v;
                            } else if v > *w {
                                *w = v;
                            }
                        }
                    }
                    // SAFETY: as above; `got` holds 8 values.
                    unsafe {
                        let v = |r: usize| F64x4::load(&row(r));
                        let rows = [[v(0), v(1), v(2), v(3)], [v(4), v(5), v(6), v(7)]];
                        add_columns(got.as_mut_ptr(), rows, None, keep, true);
                    }
                    for i in 0..8 {
                        assert!(same(got[i], want[i]), "max: keep {keep} sum {i}");
                    }
                }
            }
        }
    }
}

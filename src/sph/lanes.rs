//! The number type of the pair terms: `f64`, or four `f64` lanes of an AVX2 register
//! ([`F64x4`]). The terms of [`super::terms`] and the kernel gradient are written once, generic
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
pub(crate) use avx::F64x4;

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
        #[inline(always)]
        pub fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: the value exists, so the CPU has AVX; `out` holds four values.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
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
    }
}

//! The scalar trait the runtime and the generated controllers are generic over.
//!
//! We define our own trait instead of using `num-traits` so that the crate depends only on
//! `core` + `libm`, and so that the `f32` methods are guaranteed to be pure single precision
//! (see [`crate::f32_math`]). `f64` forwards to `libm`.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar: `f32` or `f64`.
///
/// Conventions every implementation follows:
/// - [`Real::signum`] is the mathematical sign with `signum(0) = 0` (and `signum(NaN) = 0`), unlike
///   `f64::signum`, which returns `±1` at `±0`: a switching law must be defined at σ = 0.
/// - [`Real::min`]/[`Real::max`] are one compare and a select: `a.min(b)` is `a` if `a < b`, else
///   `b` (so a NaN `a` yields `b`, a NaN `b` yields NaN). IEEE `minNum` semantics would make LLVM
///   emit calls to `fminf`/`fmaxf` on the Cortex-M4F, which has no min/max instruction.
/// - [`Real::mul_add`] is `self * a + b`, *not* fused, in both precisions: `libm::fmaf` computes in
///   `f64` on the Cortex-M4F, and `libm::fma` is a software routine (or a run-time CPU-feature
///   dispatch) on most hosts, either of which would make the "hint" far slower than two flops.
pub trait Real:
    Copy
    + PartialOrd
    + PartialEq
    + Debug
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// 1/2.
    const HALF: Self;
    /// π.
    const PI: Self;
    /// Machine epsilon (distance from 1 to the next representable number).
    const EPSILON: Self;
    /// Largest finite value.
    const MAX: Self;
    /// Smallest positive normal value.
    const MIN_POSITIVE: Self;
    /// +∞.
    const INFINITY: Self;

    /// Converts from `f64` (rounding to nearest for `f32`). Code generators write constants as
    /// `T::from_f64(0.2)`; for `f32` this is an `as` cast that the compiler folds.
    fn from_f64(x: f64) -> Self;
    /// Converts to `f64` (exact for both implementations).
    fn to_f64(self) -> f64;
    /// Absolute value (clears the sign bit).
    fn abs(self) -> Self;
    /// Square root (correctly rounded for both implementations); NaN for negative input.
    fn sqrt(self) -> Self;
    /// Sine (radians).
    fn sin(self) -> Self;
    /// Cosine (radians).
    fn cos(self) -> Self;
    /// `(sin x, cos x)` from one argument reduction, bit-identical to [`Real::sin`] and
    /// [`Real::cos`] (generated code calls it wherever a law needs both of one argument).
    fn sin_cos(self) -> (Self, Self);
    /// Tangent (radians).
    fn tan(self) -> Self;
    /// eˣ.
    fn exp(self) -> Self;
    /// eˣ − 1, accurate near 0 (used for filter coefficients `1 − e^{−Ts/τ}`).
    fn exp_m1(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// `self` raised to a real power.
    fn powf(self, y: Self) -> Self;
    /// `self` raised to an integer power (repeated squaring, exact sign for negative bases).
    fn powi(self, n: i32) -> Self;
    /// Minimum: `self` if `self < other`, else `other` (see the trait docs for NaN).
    fn min(self, other: Self) -> Self;
    /// Maximum: `self` if `self > other`, else `other` (see the trait docs for NaN).
    fn max(self, other: Self) -> Self;
    /// Sign with `signum(0) = 0`: `1` for positive, `−1` for negative, `0` for ±0 and NaN.
    fn signum(self) -> Self;
    /// True when neither NaN nor ±∞.
    fn is_finite(self) -> bool;
    /// True when NaN.
    fn is_nan(self) -> bool;
    /// `self * a + b`, evaluated as two rounded operations (see the trait docs).
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// `self as usize`: truncation towards 0, saturating (negative and NaN give 0, +∞ gives
    /// `usize::MAX`); for table and memory indices.
    fn to_index(self) -> usize;
    /// `i as Self` (exact below 2²⁴ for `f32`, 2⁵³ for `f64`).
    fn from_index(i: usize) -> Self;
}

/// The operations whose definition does not depend on precision.
macro_rules! common {
    ($t:ty, $sign_mask:expr) => {
        const ZERO: Self = 0.0;
        const ONE: Self = 1.0;
        const TWO: Self = 2.0;
        const HALF: Self = 0.5;
        const EPSILON: Self = <$t>::EPSILON;
        const MAX: Self = <$t>::MAX;
        const MIN_POSITIVE: Self = <$t>::MIN_POSITIVE;
        const INFINITY: Self = <$t>::INFINITY;

        #[inline]
        fn to_f64(self) -> f64 {
            self as f64
        }
        #[inline]
        fn abs(self) -> Self {
            // Clearing the sign bit by hand: `f32::abs` is only in `core` on recent toolchains.
            <$t>::from_bits(self.to_bits() & !$sign_mask)
        }
        #[inline]
        fn min(self, other: Self) -> Self {
            if self < other {
                self
            } else {
                other
            }
        }
        #[inline]
        fn max(self, other: Self) -> Self {
            if self > other {
                self
            } else {
                other
            }
        }
        #[inline]
        fn signum(self) -> Self {
            if self > 0.0 {
                1.0
            } else if self < 0.0 {
                -1.0
            } else {
                0.0
            }
        }
        #[inline]
        fn is_finite(self) -> bool {
            <$t>::is_finite(self)
        }
        #[inline]
        fn is_nan(self) -> bool {
            <$t>::is_nan(self)
        }
        #[inline]
        fn to_index(self) -> usize {
            self as usize
        }
        #[inline]
        fn from_index(i: usize) -> Self {
            i as $t
        }
        #[inline]
        fn powi(self, n: i32) -> Self {
            let mut base = self;
            let mut e = n.unsigned_abs();
            let mut acc: Self = 1.0;
            while e > 0 {
                if e & 1 == 1 {
                    acc *= base;
                }
                base *= base;
                e >>= 1;
            }
            if n < 0 {
                1.0 / acc
            } else {
                acc
            }
        }
    };
}

impl Real for f64 {
    common!(f64, 1u64 << 63);
    const PI: Self = core::f64::consts::PI;

    #[inline]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline]
    fn sqrt(self) -> Self {
        libm::sqrt(self)
    }
    #[inline]
    fn sin(self) -> Self {
        libm::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        libm::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        libm::sincos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        libm::tan(self)
    }
    #[inline]
    fn exp(self) -> Self {
        libm::exp(self)
    }
    #[inline]
    fn exp_m1(self) -> Self {
        libm::expm1(self)
    }
    #[inline]
    fn ln(self) -> Self {
        libm::log(self)
    }
    #[inline]
    fn powf(self, y: Self) -> Self {
        libm::pow(self, y)
    }
    #[inline]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
}

impl Real for f32 {
    common!(f32, 1u32 << 31);
    const PI: Self = core::f32::consts::PI;

    #[inline]
    fn from_f64(x: f64) -> Self {
        x as f32
    }
    #[inline]
    fn sqrt(self) -> Self {
        crate::f32_math::sqrt(self)
    }
    #[inline]
    fn sin(self) -> Self {
        crate::f32_math::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        crate::f32_math::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        crate::f32_math::sin_cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        crate::f32_math::tan(self)
    }
    #[inline]
    fn exp(self) -> Self {
        crate::f32_math::exp(self)
    }
    #[inline]
    fn exp_m1(self) -> Self {
        crate::f32_math::exp_m1(self)
    }
    #[inline]
    fn ln(self) -> Self {
        crate::f32_math::ln(self)
    }
    #[inline]
    fn powf(self, y: Self) -> Self {
        crate::f32_math::powf(self, y)
    }
    #[inline]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
}

#[cfg(test)]
mod tests {
    use super::Real;

    /// `sin_cos` is bit-identical to `sin` and `cos` (generated code may call either form, and
    /// the host, the interpreter and the M4F image must agree bit for bit), including ±0,
    /// subnormals, the huge-argument reduction and non-finite inputs.
    #[test]
    fn sin_cos_is_bit_identical_to_sin_and_cos() {
        let special = [
            0.0,
            -0.0,
            1e-310,
            -1e-300,
            1e-9,
            3.0e8,
            -7.5e15,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
        ];
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        let random = (0..200_000).map(move |k| {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            let u = (z >> 11) as f64 / (1u64 << 53) as f64;
            (2.0 * u - 1.0) * [1.0, 10.0, 1e4, 1e9][k % 4]
        });
        let same64 = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        let same32 = |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        for x in special.into_iter().chain(random) {
            let (s, c) = Real::sin_cos(x);
            assert!(
                same64(s, Real::sin(x)) && same64(c, Real::cos(x)),
                "f64 x = {x:e}"
            );
            let y = x as f32;
            let (s, c) = Real::sin_cos(y);
            assert!(
                same32(s, Real::sin(y)) && same32(c, Real::cos(y)),
                "f32 x = {y:e}"
            );
        }
    }

    fn generic_checks<T: Real>() {
        assert_eq!(T::ZERO.signum(), T::ZERO);
        assert_eq!((-T::ZERO).signum(), T::ZERO);
        assert_eq!(T::from_f64(-3.5).signum(), -T::ONE);
        assert_eq!(T::from_f64(-3.5).abs(), T::from_f64(3.5));
        assert_eq!((-T::ZERO).abs().to_f64().to_bits(), 0.0f64.to_bits());
        assert_eq!(T::ONE.min(T::TWO), T::ONE);
        assert_eq!(T::ONE.max(T::TWO), T::TWO);
        assert_eq!(T::from_f64(f64::NAN).min(T::ONE), T::ONE);
        assert_eq!(T::TWO.powi(10), T::from_f64(1024.0));
        assert_eq!(T::TWO.powi(-2), T::from_f64(0.25));
        assert_eq!(T::from_f64(-2.0).powi(3), T::from_f64(-8.0));
        assert_eq!(T::from_f64(5.0).powi(0), T::ONE);
        assert_eq!(T::HALF + T::HALF, T::ONE);
        assert_eq!(T::TWO.mul_add(T::TWO, T::ONE), T::from_f64(5.0));
        assert!((T::PI.sin()).abs() < T::from_f64(1e-6));
        assert!((T::PI.cos() + T::ONE).abs() < T::from_f64(1e-6));
        assert!((T::ONE.exp().ln() - T::ONE).abs() < T::from_f64(1e-6));
        assert!((T::from_f64(9.0).sqrt() - T::from_f64(3.0)).abs() == T::ZERO);
        assert!((T::TWO.powf(T::HALF) - T::TWO.sqrt()).abs() < T::from_f64(1e-6));
        assert!(
            (T::from_f64(0.5).tan() - T::from_f64(0.546_302_489_843_790_5)).abs()
                < T::from_f64(1e-6)
        );
        let tiny = T::from_f64(1e-10);
        assert!((tiny.exp_m1() - (tiny + tiny * tiny * T::HALF)).abs() <= tiny * T::EPSILON);
        assert!(T::MAX.is_finite() && !T::INFINITY.is_finite() && T::from_f64(f64::NAN).is_nan());
        assert!(T::EPSILON > T::ZERO && T::MIN_POSITIVE > T::ZERO);
    }

    #[test]
    fn f32_and_f64_follow_the_conventions() {
        generic_checks::<f32>();
        generic_checks::<f64>();
    }
}

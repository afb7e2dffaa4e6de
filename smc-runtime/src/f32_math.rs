//! Pure single-precision elementary functions for the `f32` implementation of [`crate::Real`].
//!
//! Why not `libm`: `libm::sinf`, `cosf`, `expf`, `logf` (and `fmaf`) evaluate in `f64` internally.
//! On a Cortex-M4F, whose FPU is single precision only, that means software double-precision
//! routines (`__aeabi_dmul` …), hundreds of cycles each and kilobytes of flash. The functions here
//! use only `f32` arithmetic and integer bit manipulation. They follow the classic Cephes
//! single-precision algorithms (Cody–Waite range reduction with a split constant, then a minimax
//! polynomial on the reduced interval).
//!
//! Measured accuracy (against `libm`'s `f64` functions, rounded error of the `f32` result measured
//! in units in the last place of the true value; the test `f32_math::tests::accuracy_report` prints
//! the current numbers with `cargo test -p smc-runtime --lib accuracy -- --nocapture`):
//!
//! | function | domain tested | bound asserted | measured (400 000 points) |
//! |---|---|---|---|
//! | [`sin`], [`cos`] | \|x\| ≤ 8192 | ≤ 2 ulp; absolute ≤ 6e-8 where \|value\| < 1e-3 | 1.49 ulp; 1.0e-10 absolute |
//! | [`tan`] | \|x\| ≤ 4 | ≤ 4 ulp | 3.23 ulp |
//! | [`tan`] | \|x\| ≤ 8192 | \|error\| ≤ 4 ulp + 1e-9·(1 + tan²x) (the reduced argument carries an absolute error ≈ 1e-10, amplified by the slope near the poles) | 0.78 of the bound |
//! | [`exp`] | −87 ≤ x ≤ 88 (normal results) | ≤ 2 ulp | 0.96 ulp |
//! | [`exp_m1`] | −20 ≤ x ≤ 20 | ≤ 3 ulp | 1.67 ulp (0.91 on [−½, ½]) |
//! | [`ln`] | all positive normal f32 | ≤ 2 ulp | 0.73 ulp |
//! | [`powf`] | x ∈ [1e-3, 1e3], \|y\| ≤ 8 | relative error ≤ (3 + \|y ln x\|)·2⁻²³ | 0.81 of the bound |
//! | [`sqrt`] | all | correctly rounded (`libm::sqrtf`: SSE on x86, an integer Goldschmidt iteration on the M4F, 64 instructions, no `f64`) | — |
//!
//! `smc-runtime/check-f32-only.sh` builds every `f32` path for `thumbv7em-none-eabihf` and fails if
//! the assembly contains an `f64` instruction or a call to `__aeabi_d*` or an `f64`-internal `libm`
//! routine; the only calls are `libm::sqrtf` and `libm::fmodf` (|x| > 8192), both integer code.
//!
//! Beyond |x| = 8192 the trigonometric argument is first reduced with the exact `f32` remainder by
//! `2π` rounded to `f32`; the result stays finite and in [−1, 1] but its absolute error grows like
//! |x|·1.4e-8 (at |x| = 8192 an `f32` input is itself only known to ±5e-4).
//! Non-finite inputs give NaN for the trigonometric functions, the IEEE results for the others.

/// |x| by clearing the sign bit (`f32::abs` is not in `core` on every supported toolchain).
#[inline]
fn fabs(x: f32) -> f32 {
    f32::from_bits(x.to_bits() & 0x7fff_ffff)
}

/// 4/π.
const FOPI: f32 = 1.273_239_5;
/// π/4 split into three parts so that `y·DP1` and `y·DP2` are exact for the reduced range.
const DP1: f32 = 0.785_156_25;
const DP2: f32 = 2.418_756_5e-4;
const DP3: f32 = 3.774_895e-8;
/// Beyond this the Cody–Waite split above loses exactness.
const TRIG_EXACT_LIMIT: f32 = 8192.0;
/// 2π rounded to `f32`, used for the coarse reduction of huge arguments.
const TWO_PI: f32 = core::f32::consts::TAU;

/// Reduces `|x|` to an octant `j ∈ {0, 2, 4, 6}` (after the Cephes even-rounding) and a remainder
/// `r ∈ [−π/4, π/4]` with `|x| = j·π/4 + r` (mod 2π).
#[inline]
fn reduce(ax: f32) -> (u32, f32) {
    let ax = if ax > TRIG_EXACT_LIMIT {
        libm::fmodf(ax, TWO_PI)
    } else {
        ax
    };
    let mut j = (ax * FOPI) as u32;
    let mut y = j as f32;
    if j & 1 == 1 {
        j += 1;
        y += 1.0;
    }
    let r = ((ax - y * DP1) - y * DP2) - y * DP3;
    (j & 7, r)
}

/// sin on [−π/4, π/4] (Cephes minimax coefficients).
#[inline]
fn sin_poly(r: f32) -> f32 {
    let z = r * r;
    ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * r + r
}

/// cos on [−π/4, π/4] (Cephes minimax coefficients).
#[inline]
fn cos_poly(r: f32) -> f32 {
    let z = r * r;
    ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0
}

/// Sine in pure `f32`. See the module docs for the error bound.
#[inline]
pub fn sin(x: f32) -> f32 {
    if !x.is_finite() {
        return f32::NAN;
    }
    let (mut j, r) = reduce(fabs(x));
    let mut negative = x < 0.0;
    if j > 3 {
        negative = !negative;
        j -= 4;
    }
    let y = if j == 2 { cos_poly(r) } else { sin_poly(r) };
    if negative {
        -y
    } else {
        y
    }
}

/// Cosine in pure `f32`. See the module docs for the error bound.
#[inline]
pub fn cos(x: f32) -> f32 {
    if !x.is_finite() {
        return f32::NAN;
    }
    let (mut j, r) = reduce(fabs(x));
    let mut negative = false;
    if j > 3 {
        j -= 4;
        negative = !negative;
    }
    if j > 1 {
        negative = !negative;
    }
    let y = if j == 2 { sin_poly(r) } else { cos_poly(r) };
    if negative {
        -y
    } else {
        y
    }
}

/// `(sin x, cos x)` from one reduction: the octant logic of [`sin`] and [`cos`] on the same
/// `(j, r)`, so both results are bit-identical to the separate calls.
#[inline]
pub fn sin_cos(x: f32) -> (f32, f32) {
    if !x.is_finite() {
        return (f32::NAN, f32::NAN);
    }
    let (mut j, r) = reduce(fabs(x));
    let (mut sin_neg, mut cos_neg) = (x < 0.0, false);
    if j > 3 {
        sin_neg = !sin_neg;
        cos_neg = !cos_neg;
        j -= 4;
    }
    if j > 1 {
        cos_neg = !cos_neg;
    }
    let (sp, cp) = (sin_poly(r), cos_poly(r));
    let (s, c) = if j == 2 { (cp, sp) } else { (sp, cp) };
    (if sin_neg { -s } else { s }, if cos_neg { -c } else { c })
}

/// Tangent in pure `f32`, as sin/cos from one shared reduction. Near the poles the cosine comes
/// from the sine polynomial of the small remainder, so the relative error stays bounded.
#[inline]
pub fn tan(x: f32) -> f32 {
    if !x.is_finite() {
        return f32::NAN;
    }
    let (mut j, r) = reduce(fabs(x));
    let mut negative = x < 0.0;
    if j > 3 {
        j -= 4;
    }
    // j ∈ {0, 2}: octant 0 is tan(r), octant 2 is −cot(r) = −cos(r)/sin(r).
    let t = if j == 2 {
        negative = !negative;
        cos_poly(r) / sin_poly(r)
    } else {
        sin_poly(r) / cos_poly(r)
    };
    if negative {
        -t
    } else {
        t
    }
}

/// ln 2 split: `LN2_HI` has 9 significant bits so `k·LN2_HI` is exact for |k| ≤ 256.
const LN2_HI: f32 = 0.693_359_4;
const LN2_LO: f32 = -2.121_944_4e-4;
const LOG2E: f32 = core::f32::consts::LOG2_E;

/// 2^k for `k ∈ [−126, 127]`, built from the exponent bits.
#[inline]
fn pow2i(k: i32) -> f32 {
    f32::from_bits(((k + 127) as u32) << 23)
}

/// eˣ in pure `f32`. Overflows to +∞ above ln(f32::MAX) ≈ 88.72, returns 0 below −103.97
/// (where even the smallest subnormal would round to 0). See the module docs for the error bound.
#[inline]
pub fn exp(x: f32) -> f32 {
    if x.is_nan() {
        return x;
    }
    if x > 88.722_84 {
        return f32::INFINITY;
    }
    if x < -103.972_08 {
        return 0.0;
    }
    let t = x * LOG2E;
    let k = if t >= 0.0 {
        (t + 0.5) as i32
    } else {
        (t - 0.5) as i32
    };
    let kf = k as f32;
    let r = (x - kf * LN2_HI) - kf * LN2_LO;
    let z = r * r;
    let p = (((((1.987_569_1e-4 * r + 1.398_199_9e-3) * r + 8.333_452e-3) * r + 4.166_579_6e-2)
        * r
        + 1.666_666_5e-1)
        * r
        + 5e-1)
        * z
        + r
        + 1.0;
    if (-126..=127).contains(&k) {
        p * pow2i(k)
    } else {
        let k1 = k / 2;
        p * pow2i(k1) * pow2i(k - k1)
    }
}

/// eˣ − 1 in pure `f32`, accurate near 0: a degree-10 Taylor polynomial for |x| < ln 2
/// (truncation error below 5e-10 relative), `exp(x) − 1` elsewhere (no cancellation there since
/// |eˣ − 1| ≥ 1/2).
#[inline]
pub fn exp_m1(x: f32) -> f32 {
    if fabs(x) < core::f32::consts::LN_2 {
        // Horner form of Σ_{n=2}^{10} x^{n-2}/n!.
        let mut p = 1.0 / 3_628_800.0;
        p = p * x + 1.0 / 362_880.0;
        p = p * x + 1.0 / 40_320.0;
        p = p * x + 1.0 / 5_040.0;
        p = p * x + 1.0 / 720.0;
        p = p * x + 1.0 / 120.0;
        p = p * x + 1.0 / 24.0;
        p = p * x + 1.0 / 6.0;
        p = p * x + 0.5;
        x + x * x * p
    } else {
        exp(x) - 1.0
    }
}

/// Natural logarithm in pure `f32`: ln(0) = −∞, ln(x < 0) = NaN, ln(+∞) = +∞, subnormals handled.
#[inline]
pub fn ln(x: f32) -> f32 {
    if x.is_nan() || x < 0.0 {
        return f32::NAN;
    }
    if x == 0.0 {
        return f32::NEG_INFINITY;
    }
    if x == f32::INFINITY {
        return x;
    }
    let mut bits = x.to_bits();
    let mut e: i32 = 0;
    if bits < 0x0080_0000 {
        // Subnormal: scale by 2^25 into the normal range first.
        bits = (x * 33_554_432.0).to_bits();
        e = -25;
    }
    // x = m · 2^e with m ∈ [0.5, 1).
    e += ((bits >> 23) as i32) - 126;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f00_0000);
    if m < core::f32::consts::FRAC_1_SQRT_2 {
        e -= 1;
        m = m + m - 1.0;
    } else {
        m -= 1.0;
    }
    let z = m * m;
    let mut y = 7.037_683_6e-2 * m - 1.151_461e-1;
    y = y * m + 1.167_699_9e-1;
    y = y * m - 1.242_014_1e-1;
    y = y * m + 1.424_932_3e-1;
    y = y * m - 1.666_805_8e-1;
    y = y * m + 2.000_071_4e-1;
    y = y * m - 2.499_999_4e-1;
    y = y * m + 3.333_333e-1;
    y *= m * z;
    let fe = e as f32;
    y += LN2_LO * fe;
    y += -0.5 * z;
    (m + y) + LN2_HI * fe
}

/// `x^y` in pure `f32` as `exp(y·ln|x|)` with the IEEE special cases: `x^0 = 1`, `1^y = 1`,
/// `0^y = 0` for `y > 0` and `+∞` for `y < 0`, negative `x` allowed only for integer `y` (NaN
/// otherwise). The relative error grows with `|y·ln x|` (module docs).
#[inline]
pub fn powf(x: f32, y: f32) -> f32 {
    if y == 0.0 || x == 1.0 {
        return 1.0;
    }
    if x.is_nan() || y.is_nan() {
        return f32::NAN;
    }
    if x > 0.0 {
        return exp(y * ln(x));
    }
    if x == 0.0 {
        return if y > 0.0 { 0.0 } else { f32::INFINITY };
    }
    // x < 0: defined only for integer y.
    let (integer, odd) = if fabs(y) >= 16_777_216.0 {
        (true, false)
    } else {
        let t = y as i32;
        (t as f32 == y, t & 1 == 1)
    };
    if !integer {
        return f32::NAN;
    }
    let r = exp(y * ln(-x));
    if odd {
        -r
    } else {
        r
    }
}

/// Square root, correctly rounded. `libm::sqrtf` uses the SSE/NEON instruction where `libm` has an
/// arch path and otherwise an integer Goldschmidt iteration on the `f32` bits (no `f64`).
#[inline]
pub fn sqrt(x: f32) -> f32 {
    libm::sqrtf(x)
}

#[cfg(test)]
mod tests;

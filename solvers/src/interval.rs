//! Sound interval arithmetic with outward rounding.
//!
//! Why: the symbolic core proves inequalities over a domain ("this gain dominates that bound for every
//! x in the box") by evaluating expressions on intervals. A claim is only as good as its enclosure, so
//! every operation here returns an interval that contains the exact real result for every point of
//! its arguments.
//!
//! # Soundness rules
//! - Every computed bound is rounded outward by one ulp (`+ − × ÷`, `sqrt` are correctly rounded in
//!   IEEE 754, so one ulp is enough). Transcendental functions (`exp`, `ln`, `sin`, `cos`, `tan`,
//!   `powf`) come from the platform libm, which is accurate to about one ulp but not correctly
//!   rounded, so their bounds are widened by [`TRANSCENDENTAL_ULPS`] ulps.
//! - Bounds that are known mathematically (`exp ≥ 0`, `|sin| ≤ 1`, `x² ≥ 0`) are clamped back after
//!   widening, so a widening never produces a spurious sign change.
//! - There is no empty interval. Where a function is undefined on the whole argument (`sqrt` or `ln`
//!   of a fully negative interval, `powf` with a non-integer exponent on a fully negative interval) or
//!   where no finite enclosure exists (division by an interval with zero strictly inside), the result
//!   is [`Interval::ENTIRE`]: "no information". A check built on it then fails instead of passing.
//! - Endpoints may be infinite (unbounded intervals); `0 × ∞` between endpoints is taken as 0 because
//!   the members of an interval are finite reals.
//! - The own `next_up`/`next_down` below are bit manipulations equal to `f64::next_up/next_down`
//!   (stable only since Rust 1.86, above the workspace MSRV of 1.85).
use core::f64::consts::PI;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// How many ulps transcendental results are widened by (libm is ≈1 ulp accurate, not correctly rounded).
pub const TRANSCENDENTAL_ULPS: u32 = 3;

/// A closed interval `[lo, hi]` of reals; `lo ≤ hi` always holds for values built by this module.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower bound (may be `-inf`).
    pub lo: f64,
    /// Upper bound (may be `+inf`).
    pub hi: f64,
}

/// Next representable f64 above `x` (`+inf` stays, NaN stays).
fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let b = x.to_bits();
    f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}

/// Next representable f64 below `x` (`-inf` stays, NaN stays).
fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// Round a computed lower bound down by `k` ulps.
fn down_k(mut x: f64, k: u32) -> f64 {
    for _ in 0..k {
        x = next_down(x);
    }
    x
}

/// Round a computed upper bound up by `k` ulps.
fn up_k(mut x: f64, k: u32) -> f64 {
    for _ in 0..k {
        x = next_up(x);
    }
    x
}

/// Product of two endpoints with the interval convention `0 × ±∞ = 0`.
fn emul(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        0.0
    } else {
        a * b
    }
}

impl Interval {
    /// The whole real line: the answer when nothing can be said.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// `[min(lo,hi), max(lo,hi)]`; a NaN end gives [`Interval::ENTIRE`] (unknown, not empty).
    pub fn new(lo: f64, hi: f64) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            return Interval::ENTIRE;
        }
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Interval { lo: hi, hi: lo }
        }
    }

    /// Bounds already computed and rounded; a NaN end is replaced by the infinite one (sound).
    fn raw(lo: f64, hi: f64) -> Interval {
        let lo = if lo.is_nan() { f64::NEG_INFINITY } else { lo };
        let hi = if hi.is_nan() { f64::INFINITY } else { hi };
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Interval::ENTIRE
        }
    }

    /// Round outward by `k` ulps on both ends.
    fn widen(lo: f64, hi: f64, k: u32) -> Interval {
        Interval::raw(down_k(lo, k), up_k(hi, k))
    }

    /// The degenerate interval `[x, x]` (NaN gives [`Interval::ENTIRE`]).
    pub fn point(x: f64) -> Interval {
        Interval::new(x, x)
    }

    /// Whether `lo ≤ x ≤ hi` (false for NaN).
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// `hi − lo`, rounded up so it never under-reports the width used as a stopping criterion.
    pub fn width(&self) -> f64 {
        next_up(self.hi - self.lo)
    }

    /// A point inside the interval used for bisection: the midpoint when finite, 0 for the
    /// entire line, ±`f64::MAX` when one end is infinite.
    pub fn mid(&self) -> f64 {
        match (self.lo.is_finite(), self.hi.is_finite()) {
            (true, true) => (0.5 * self.lo + 0.5 * self.hi).clamp(self.lo, self.hi),
            (false, false) => 0.0,
            (false, true) => {
                if self.hi >= 0.0 {
                    -f64::MAX
                } else {
                    2.0 * self.hi - 1.0
                }
            }
            (true, false) => {
                if self.lo <= 0.0 {
                    f64::MAX
                } else {
                    2.0 * self.lo + 1.0
                }
            }
        }
    }

    /// Magnitude `max |x|` over the interval.
    pub fn mag(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// Mignitude `min |x|` over the interval (0 when it contains 0).
    pub fn mig(&self) -> f64 {
        if self.lo > 0.0 {
            self.lo
        } else if self.hi < 0.0 {
            -self.hi
        } else {
            0.0
        }
    }

    /// Smallest interval containing both.
    pub fn hull(&self, o: Interval) -> Interval {
        Interval::raw(self.lo.min(o.lo), self.hi.max(o.hi))
    }

    /// Common part, `None` when disjoint.
    pub fn intersect(&self, o: Interval) -> Option<Interval> {
        let lo = self.lo.max(o.lo);
        let hi = self.hi.min(o.hi);
        (lo <= hi).then_some(Interval { lo, hi })
    }

    /// Both ends finite.
    pub fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// `{|x|}` (exact, no rounding needed).
    pub fn abs(self) -> Interval {
        Interval::raw(self.mig(), self.mag())
    }

    /// `{x²}`: tighter than `x * x` because both factors are the same variable.
    pub fn sqr(self) -> Interval {
        let (m, g) = (self.mig(), self.mag());
        Interval::raw(next_down(m * m).max(0.0), next_up(g * g))
    }

    /// `{√x : x ≥ 0}`: the negative part is cut off (the domain is the caller's business); a fully
    /// negative interval gives [`Interval::ENTIRE`].
    pub fn sqrt(self) -> Interval {
        if self.hi < 0.0 {
            return Interval::ENTIRE;
        }
        let lo = self.lo.max(0.0);
        Interval::raw(next_down(lo.sqrt()).max(0.0), next_up(self.hi.sqrt()))
    }

    /// `{1/x}`: zero strictly inside gives [`Interval::ENTIRE`]; zero as an endpoint gives a
    /// one-sided infinite interval; `[0, 0]` gives [`Interval::ENTIRE`].
    pub fn recip(self) -> Interval {
        Interval::point(1.0) / self
    }

    /// `{xⁿ}` by binary powering with outward rounding (exact extremum at 0 for even `n`);
    /// `x⁰ = 1`; a negative `n` is the reciprocal of the positive power.
    pub fn powi(self, n: i32) -> Interval {
        self.pow_int(IntExp::from_u64(u64::from(n.unsigned_abs())), n < 0)
    }

    /// `{xᵖ}`. An integer-valued `p` of any size (`2³¹`, `1e300` …) is an integer power, defined
    /// for negative `x` too, as `f64::powf` is, with the parity of `p` deciding the sign (every
    /// f64 ≥ 2⁵³ is even); otherwise only the part `x ≥ 0` is used and a fully negative interval
    /// gives [`Interval::ENTIRE`]. An infinite `p` uses `|x|` (`powf(-2, ∞) = ∞`); NaN `p` gives
    /// [`Interval::ENTIRE`].
    pub fn powf(self, p: f64) -> Interval {
        if p.is_nan() {
            return Interval::ENTIRE;
        }
        if p.is_infinite() {
            return self.abs().powf_nonneg(p);
        }
        if p.fract() == 0.0 {
            return self.pow_int(IntExp::from_f64(p.abs()), p < 0.0);
        }
        if self.hi < 0.0 {
            return Interval::ENTIRE;
        }
        self.powf_nonneg(p)
    }

    /// `{xᵖ : x ≥ 0}` through libm on the two ends (monotone in `x` for a fixed `p`).
    fn powf_nonneg(self, p: f64) -> Interval {
        let lo = self.lo.max(0.0);
        let (a, b) = if p > 0.0 {
            (lo.powf(p), self.hi.powf(p))
        } else {
            (self.hi.powf(p), lo.powf(p))
        };
        let r = Interval::widen(a, b, TRANSCENDENTAL_ULPS);
        Interval::raw(r.lo.max(0.0), r.hi)
    }

    /// `{xᵐ}` (`1/xᵐ` when `recip`) for the integer exponent `m`: even powers through `|x|`
    /// (exact 0 at a base straddling 0), odd powers monotone.
    fn pow_int(self, m: IntExp, recip: bool) -> Interval {
        let p = if m.is_zero() {
            Interval::point(1.0)
        } else if !m.is_odd() {
            pow_nonneg(Interval::raw(self.mig(), self.mag()), m)
        } else if self.lo >= 0.0 {
            pow_nonneg(self, m)
        } else if self.hi <= 0.0 {
            -pow_nonneg(-self, m)
        } else {
            let l = pow_nonneg(Interval::raw(0.0, -self.lo), m).hi;
            let h = pow_nonneg(Interval::raw(0.0, self.hi), m).hi;
            Interval::raw(-l, h)
        };
        if recip {
            p.recip()
        } else {
            p
        }
    }

    /// `{eˣ}` (monotone), clamped at 0 below.
    pub fn exp(self) -> Interval {
        let r = Interval::widen(self.lo.exp(), self.hi.exp(), TRANSCENDENTAL_ULPS);
        Interval::raw(r.lo.max(0.0), r.hi)
    }

    /// `{ln x : x ≥ 0}` (monotone; `ln 0 = −∞`); a fully negative interval gives
    /// [`Interval::ENTIRE`].
    pub fn ln(self) -> Interval {
        if self.hi < 0.0 {
            return Interval::ENTIRE;
        }
        let lo = self.lo.max(0.0);
        Interval::widen(lo.ln(), self.hi.ln(), TRANSCENDENTAL_ULPS)
    }

    /// `{sin x}`, sound for any width: extrema at π/2 + kπ are detected with a safety margin (a
    /// possibly-contained extremum is included), otherwise the function is monotone and the ends
    /// give the range.
    pub fn sin(self) -> Interval {
        trig_range(self, 0.5, f64::sin)
    }

    /// `{cos x}`, sound for any width (extrema at kπ, as for [`Interval::sin`]).
    pub fn cos(self) -> Interval {
        trig_range(self, 0.0, f64::cos)
    }

    /// `{tan x}`: [`Interval::ENTIRE`] if a pole π/2 + kπ may lie inside (with a safety margin),
    /// otherwise the monotone range.
    pub fn tan(self) -> Interval {
        if !self.is_finite() {
            return Interval::ENTIRE;
        }
        let (a, b) = period_coords(self, 0.5);
        if b - a >= 1.0 || a.ceil() <= b.floor() {
            return Interval::ENTIRE;
        }
        Interval::widen(self.lo.tan(), self.hi.tan(), TRANSCENDENTAL_ULPS)
    }

    /// `{sign x}` with `sign 0 = 0` (the controller convention), as the hull of the values taken.
    pub fn sign(self) -> Interval {
        let lo = if self.lo < 0.0 {
            -1.0
        } else if self.lo == 0.0 {
            0.0
        } else {
            1.0
        };
        let hi = if self.hi > 0.0 {
            1.0
        } else if self.hi == 0.0 {
            0.0
        } else {
            -1.0
        };
        Interval::raw(lo, hi)
    }

    /// `{min(x, y)}` (exact).
    pub fn min(self, o: Interval) -> Interval {
        Interval::raw(self.lo.min(o.lo), self.hi.min(o.hi))
    }

    /// `{max(x, y)}` (exact).
    pub fn max(self, o: Interval) -> Interval {
        Interval::raw(self.lo.max(o.lo), self.hi.max(o.hi))
    }

    /// Bisection at [`Interval::mid`] for branch-and-bound; the halves share the midpoint.
    pub fn split(self) -> (Interval, Interval) {
        let m = self.mid();
        (Interval::raw(self.lo, m), Interval::raw(m, self.hi))
    }
}

/// A non-negative integer exponent `mant · 2^shift` (any integer-valued f64 fits: `mant < 2⁵³`).
#[derive(Clone, Copy, Debug)]
struct IntExp {
    mant: u64,
    shift: u32,
}

impl IntExp {
    fn from_u64(n: u64) -> IntExp {
        IntExp { mant: n, shift: 0 }
    }

    /// `p` must be a non-negative finite integer value.
    fn from_f64(p: f64) -> IntExp {
        let (mut mant, mut shift) = (p, 0u32);
        while mant >= 9007199254740992.0 {
            // ≥ 2⁵³: an even integer, exactly halved.
            mant *= 0.5;
            shift += 1;
        }
        IntExp {
            mant: mant as u64,
            shift,
        }
    }

    fn is_zero(self) -> bool {
        self.mant == 0
    }

    fn is_odd(self) -> bool {
        self.shift == 0 && self.mant & 1 == 1
    }
}

/// `a·b` for `a, b ≥ 0` rounded down (exact products, checked with an fma, are not moved).
fn mul_down(a: f64, b: f64) -> f64 {
    let p = emul(a, b);
    if exact_product(a, b, p) {
        p
    } else if p.is_infinite() {
        f64::MAX
    } else {
        next_down(p).max(0.0)
    }
}

/// `a·b` for `a, b ≥ 0` rounded up.
fn mul_up(a: f64, b: f64) -> f64 {
    let p = emul(a, b);
    if exact_product(a, b, p) {
        p
    } else {
        next_up(p)
    }
}

/// Whether the rounded product `p` of `a·b` is exact: a zero factor, or a normal finite `p` whose
/// residual `a·b − p` (exact under fma for normal results) is 0. Keeps `[1, 1]ⁿ = [1, 1]` for
/// huge `n` instead of letting one ulp per squaring grow into ∞.
fn exact_product(a: f64, b: f64, p: f64) -> bool {
    a == 0.0 || b == 0.0 || (p.is_normal() && a.mul_add(b, -p) == 0.0)
}

/// `xⁿ` for `x ⊆ [0, ∞)`, `n = mant·2^shift ≥ 1`: binary powering of the mantissa, then `shift`
/// squarings; each product is monotone in both non-negative factors, so lower and upper bounds
/// are powered separately with directed rounding.
fn pow_nonneg(x: Interval, n: IntExp) -> Interval {
    let (mut lo, mut hi) = (1.0f64, 1.0f64);
    let (mut blo, mut bhi) = (x.lo.max(0.0), x.hi);
    let mut e = n.mant;
    while e > 0 {
        if e & 1 == 1 {
            lo = mul_down(lo, blo);
            hi = mul_up(hi, bhi);
        }
        e >>= 1;
        if e > 0 {
            blo = mul_down(blo, blo);
            bhi = mul_up(bhi, bhi);
        }
    }
    for _ in 0..n.shift {
        lo = mul_down(lo, lo);
        hi = mul_up(hi, hi);
    }
    Interval::raw(lo, hi)
}

/// Interval `x/π − shift` in f64 with a margin covering the rounding of the division and of π
/// itself (relative 8·eps plus a tiny absolute term), so every true period coordinate is inside.
fn period_coords(x: Interval, shift: f64) -> (f64, f64) {
    let a = x.lo / PI - shift;
    let b = x.hi / PI - shift;
    let ma = (a.abs() + 1.0) * 8.0 * f64::EPSILON;
    let mb = (b.abs() + 1.0) * 8.0 * f64::EPSILON;
    (a - ma, b + mb)
}

/// Range of sin (shift ½) or cos (shift 0): both have the value (−1)ᵏ at `π(k + shift)` and are
/// monotone between consecutive such points.
fn trig_range(x: Interval, shift: f64, f: fn(f64) -> f64) -> Interval {
    let full = Interval::new(-1.0, 1.0);
    if !x.is_finite() {
        return full;
    }
    let (a, b) = period_coords(x, shift);
    if b - a >= 2.0 {
        return full;
    }
    let (fa, fb) = (f(x.lo), f(x.hi));
    let mut lo = down_k(fa.min(fb), TRANSCENDENTAL_ULPS);
    let mut hi = up_k(fa.max(fb), TRANSCENDENTAL_ULPS);
    let mut k = a.ceil();
    while k <= b {
        if (k * 0.5).fract() == 0.0 {
            hi = 1.0;
        } else {
            lo = -1.0;
        }
        k += 1.0;
    }
    Interval::raw(lo.max(-1.0), hi.min(1.0))
}

impl Add for Interval {
    type Output = Interval;
    fn add(self, o: Interval) -> Interval {
        Interval::raw(next_down(self.lo + o.lo), next_up(self.hi + o.hi))
    }
}

impl Sub for Interval {
    type Output = Interval;
    fn sub(self, o: Interval) -> Interval {
        Interval::raw(next_down(self.lo - o.hi), next_up(self.hi - o.lo))
    }
}

impl Neg for Interval {
    type Output = Interval;
    fn neg(self) -> Interval {
        Interval::raw(-self.hi, -self.lo)
    }
}

impl Mul for Interval {
    type Output = Interval;
    fn mul(self, o: Interval) -> Interval {
        let p = [
            emul(self.lo, o.lo),
            emul(self.lo, o.hi),
            emul(self.hi, o.lo),
            emul(self.hi, o.hi),
        ];
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::raw(next_down(lo), next_up(hi))
    }
}

impl Div for Interval {
    type Output = Interval;
    /// Zero strictly inside the divisor (or a divisor `[0, 0]`) gives [`Interval::ENTIRE`]; zero
    /// as one end of the divisor gives a one-sided unbounded result when the dividend has a sign.
    fn div(self, o: Interval) -> Interval {
        let (a, b) = (self, o);
        if b.lo > 0.0 || b.hi < 0.0 {
            let q = [a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi];
            if q.iter().any(|v| v.is_nan()) {
                // ∞/∞ between endpoints: give up tightness, stay sound.
                return Interval::ENTIRE;
            }
            let lo = q.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            return Interval::raw(next_down(lo), next_up(hi));
        }
        if b.lo == 0.0 && b.hi > 0.0 {
            if a.lo > 0.0 {
                return Interval::raw(next_down(a.lo / b.hi), f64::INFINITY);
            }
            if a.hi < 0.0 {
                return Interval::raw(f64::NEG_INFINITY, next_up(a.hi / b.hi));
            }
        }
        if b.hi == 0.0 && b.lo < 0.0 {
            if a.lo > 0.0 {
                return Interval::raw(f64::NEG_INFINITY, next_up(a.lo / b.lo));
            }
            if a.hi < 0.0 {
                return Interval::raw(next_down(a.hi / b.lo), f64::INFINITY);
            }
        }
        Interval::ENTIRE
    }
}

macro_rules! scalar_rhs {
    ($tr:ident, $f:ident) => {
        impl $tr<f64> for Interval {
            type Output = Interval;
            fn $f(self, o: f64) -> Interval {
                $tr::$f(self, Interval::point(o))
            }
        }
        impl $tr<Interval> for f64 {
            type Output = Interval;
            fn $f(self, o: Interval) -> Interval {
                $tr::$f(Interval::point(self), o)
            }
        }
    };
}
scalar_rhs!(Add, add);
scalar_rhs!(Sub, sub);
scalar_rhs!(Mul, mul);
scalar_rhs!(Div, div);

impl From<f64> for Interval {
    fn from(x: f64) -> Interval {
        Interval::point(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_up_matches_std_semantics() {
        assert_eq!(next_up(0.0), f64::from_bits(1));
        assert_eq!(next_up(-0.0), f64::from_bits(1));
        assert_eq!(next_up(1.0), 1.0 + f64::EPSILON);
        assert_eq!(next_down(1.0), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(next_up(f64::MAX), f64::INFINITY);
        assert_eq!(next_up(f64::NEG_INFINITY), -f64::MAX);
        assert_eq!(next_down(f64::NEG_INFINITY), f64::NEG_INFINITY);
    }

    #[test]
    fn sin_of_wide_and_narrow() {
        let s = Interval::new(0.0, 7.0).sin();
        assert_eq!((s.lo, s.hi), (-1.0, 1.0));
        let s = Interval::new(1.0, 2.0).sin(); // contains π/2
        assert_eq!(s.hi, 1.0);
        assert!(s.lo <= 1f64.sin() && s.lo > 0.84);
        let c = Interval::new(3.0, 3.2).cos(); // contains π
        assert_eq!(c.lo, -1.0);
        let c = Interval::new(0.1, 0.2).cos(); // monotone
        assert!(c.hi < 1.0 && c.contains(0.15f64.cos()));
    }

    #[test]
    fn division_by_zero_cases() {
        let one = Interval::point(1.0);
        assert_eq!(one / Interval::new(-1.0, 1.0), Interval::ENTIRE);
        let r = one / Interval::new(0.0, 2.0);
        assert!(r.hi == f64::INFINITY && r.lo <= 0.5 && r.lo > 0.49);
        let r = one / Interval::new(-2.0, 0.0);
        assert!(r.lo == f64::NEG_INFINITY && r.hi >= -0.5 && r.hi < -0.49);
        assert_eq!(
            Interval::new(-1.0, 1.0) / Interval::new(0.0, 1.0),
            Interval::ENTIRE
        );
        assert_eq!(one / Interval::point(0.0), Interval::ENTIRE);
    }

    #[test]
    fn even_power_has_exact_zero() {
        let p = Interval::new(-2.0, 3.0).powi(2);
        assert_eq!(p.lo, 0.0);
        assert!(p.hi >= 9.0 && p.hi < 9.0 + 1e-14);
        let q = Interval::new(-2.0, 3.0).powi(-2);
        assert_eq!(q.hi, f64::INFINITY);
    }
}

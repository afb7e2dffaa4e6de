//! Accuracy of the pure-`f32` functions against `libm`'s `f64` ones.
//!
//! The error of a result `r` for the exact value `v` is measured in ulps of `v` in `f32`. Both the
//! printed maxima and the assertions use the same measurement, so the module-doc table is checked.

use super::*;

extern crate std;
use std::println;

/// One `f32` ulp at the magnitude of `v` (the spacing of `f32` numbers in `[2^e, 2^{e+1})`).
fn ulp_f32(v: f64) -> f64 {
    let (_, e) = libm::frexp(v.abs());
    libm::ldexp(1.0, e - 24).max(libm::ldexp(1.0, -149))
}

/// Error of `r` against `v` in ulps.
fn ulps(r: f32, v: f64) -> f64 {
    ((r as f64) - v).abs() / ulp_f32(v)
}

/// A deterministic point set on `[lo, hi]`: an even grid plus xorshift-random points.
fn points(lo: f32, hi: f32, n: usize) -> impl Iterator<Item = f32> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..n).map(move |i| {
        if i % 2 == 0 {
            lo + (hi - lo) * (i as f32 / n as f32)
        } else {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let u = (s >> 40) as f32 / (1u64 << 24) as f32;
            lo + (hi - lo) * u
        }
    })
}

/// Max ulp error, and max absolute error over points where the value is tiny (|v| < 1e-3, where
/// relative accuracy is limited by the reduction of an `f32` argument, not by the polynomial).
fn measure(
    f: impl Fn(f32) -> f32,
    g: impl Fn(f64) -> f64,
    pts: impl Iterator<Item = f32>,
) -> (f64, f64, f32) {
    let (mut worst_ulp, mut worst_abs, mut at) = (0.0f64, 0.0f64, 0.0f32);
    for x in pts {
        let v = g(x as f64);
        let r = f(x);
        if v.abs() < 1e-3 {
            worst_abs = worst_abs.max(((r as f64) - v).abs());
        } else {
            let u = ulps(r, v);
            if u > worst_ulp {
                worst_ulp = u;
                at = x;
            }
        }
    }
    (worst_ulp, worst_abs, at)
}

#[test]
fn accuracy_report() {
    let n = 400_000;
    let (s, sa, sx) = measure(sin, libm::sin, points(-8192.0, 8192.0, n));
    let (c, ca, cx) = measure(cos, libm::cos, points(-8192.0, 8192.0, n));
    let (s1, _, _) = measure(sin, libm::sin, points(-4.0, 4.0, n));
    let (c1, _, _) = measure(cos, libm::cos, points(-4.0, 4.0, n));
    let (t, ta, tx) = measure(tan, libm::tan, points(-4.0, 4.0, n));
    // Far from the origin: error relative to the documented conditioned bound.
    let mut tan_far = 0.0f64;
    for x in points(-8192.0, 8192.0, n) {
        let v = libm::tan(x as f64);
        let err = ((tan(x) as f64) - v).abs();
        tan_far = tan_far.max(err / (4.0 * ulp_f32(v) + 1e-9 * (1.0 + v * v)));
    }
    let (e, _, ex) = measure(exp, libm::exp, points(-87.0, 88.0, n));
    let (em, ema, emx) = measure(exp_m1, libm::expm1, points(-20.0, 20.0, n));
    let (em2, _, _) = measure(exp_m1, libm::expm1, points(-0.5, 0.5, n));
    // ln over all positive normal f32: sample the bit patterns uniformly.
    let ln_pts = points(0.0, 1.0, n).map(|u| {
        let lo = f32::MIN_POSITIVE.to_bits() as f32;
        let hi = f32::MAX.to_bits() as f32;
        f32::from_bits((lo + (hi - lo) * u) as u32)
    });
    let (l, la, lx) = measure(ln, libm::log, ln_pts);
    let (l1, _, _) = measure(ln, libm::log, points(0.5, 2.0, n));
    println!("f32_math max error vs f64 libm ({n} points each):");
    println!("  sin |x|<=8192: {s:.3} ulp (at {sx}), abs err where |v|<1e-3: {sa:.2e}; |x|<=4: {s1:.3} ulp");
    println!("  cos |x|<=8192: {c:.3} ulp (at {cx}), abs err where |v|<1e-3: {ca:.2e}; |x|<=4: {c1:.3} ulp");
    println!("  tan |x|<=4: {t:.3} ulp (at {tx}), abs err where |v|<1e-3: {ta:.2e}; |x|<=8192: error/bound = {tan_far:.3}");
    println!("  exp [-87,88]: {e:.3} ulp (at {ex})");
    println!("  exp_m1 [-20,20]: {em:.3} ulp (at {emx}), abs err tiny: {ema:.2e}; [-0.5,0.5]: {em2:.3} ulp");
    println!("  ln positive normals: {l:.3} ulp (at {lx}), abs err near 1: {la:.2e}; [0.5,2]: {l1:.3} ulp");
    assert!(s <= 2.0 && c <= 2.0, "sin {s} cos {c}");
    assert!(sa <= 6e-8 && ca <= 6e-8, "sin abs {sa} cos abs {ca}");
    assert!(
        t <= 4.0 && ta <= 6e-8 && tan_far <= 1.0,
        "tan {t} abs {ta} far {tan_far}"
    );
    assert!(e <= 2.0, "exp {e}");
    assert!(
        em <= 3.0 && em2 <= 3.0 && ema <= 1e-9,
        "exp_m1 {em} {em2} {ema}"
    );
    assert!(l <= 2.0 && l1 <= 2.0 && la <= 1e-9, "ln {l} {l1} {la}");
}

#[test]
fn powf_relative_error_within_bound() {
    let mut worst = 0.0f64;
    for x in points(1e-3, 1e3, 2_000) {
        for y in points(-8.0, 8.0, 200) {
            let v = libm::pow(x as f64, y as f64);
            if !v.is_normal() || v > f32::MAX as f64 {
                continue;
            }
            let r = powf(x, y) as f64;
            let rel = (r - v).abs() / v;
            let bound = (3.0 + (y as f64 * libm::log(x as f64)).abs()) * libm::ldexp(1.0, -23);
            worst = worst.max(rel / bound);
            assert!(
                rel <= bound,
                "powf({x}, {y}) = {r}, exact {v}, rel {rel:e} > {bound:e}"
            );
        }
    }
    println!("powf: worst error / documented bound = {worst:.3}");
}

#[test]
fn special_values() {
    assert_eq!(sin(0.0), 0.0);
    assert_eq!(cos(0.0), 1.0);
    assert_eq!(tan(0.0), 0.0);
    assert!(
        sin(f32::INFINITY).is_nan() && cos(f32::NAN).is_nan() && tan(f32::NEG_INFINITY).is_nan()
    );
    assert_eq!(exp(0.0), 1.0);
    assert_eq!(exp(100.0), f32::INFINITY);
    assert_eq!(exp(-200.0), 0.0);
    assert_eq!(exp(f32::NEG_INFINITY), 0.0);
    assert_eq!(exp(f32::INFINITY), f32::INFINITY);
    assert!(exp(f32::NAN).is_nan());
    // Subnormal results of exp are still close (two-step scaling).
    let v = libm::exp(-100.0f64);
    assert!(((exp(-100.0) as f64) - v).abs() <= 2.0 * libm::ldexp(1.0, -149));
    assert_eq!(exp_m1(0.0), 0.0);
    assert_eq!(ln(1.0), 0.0);
    assert_eq!(ln(0.0), f32::NEG_INFINITY);
    assert!(ln(-1.0).is_nan());
    assert_eq!(ln(f32::INFINITY), f32::INFINITY);
    let sub = f32::from_bits(1);
    assert!(((ln(sub) as f64) - libm::log(sub as f64)).abs() < 1e-5);
    assert_eq!(powf(-2.0, 3.0), -8.0);
    assert_eq!(powf(-2.0, 2.0), 4.0);
    assert!(powf(-2.0, 0.5).is_nan());
    assert_eq!(powf(0.0, 2.0), 0.0);
    assert_eq!(powf(0.0, -1.0), f32::INFINITY);
    assert_eq!(powf(7.0, 0.0), 1.0);
    assert_eq!(sqrt(4.0), 2.0);
}

#[test]
fn huge_trig_arguments_are_finite_and_bounded() {
    for &x in &[8193.0f32, 1e5, 1e7, 3.4e38, -3.4e38, f32::MAX, -f32::MAX] {
        let (s, c) = (sin(x), cos(x));
        assert!(s.is_finite() && c.is_finite(), "{x}: {s} {c}");
        assert!(s.abs() <= 1.0 && c.abs() <= 1.0, "{x}: {s} {c}");
        assert!(tan(x).is_finite());
    }
    // Every 997th f32 magnitude in [1e-30, 10], both signs: |sin|, |cos| <= 1 (no overshoot).
    let mut b = 1e-30f32.to_bits();
    while b < 10.0f32.to_bits() {
        let x = f32::from_bits(b);
        for x in [x, -x] {
            assert!(sin(x).abs() <= 1.0 && cos(x).abs() <= 1.0, "{x}");
        }
        b += 997;
    }
}

proptest::proptest! {
    /// Every finite f32: sin/cos finite and in [−1, 1], exp never NaN, ln never NaN for x > 0.
    #[test]
    fn no_nan_for_finite_inputs(bits in proptest::prelude::any::<u32>()) {
        let x = f32::from_bits(bits);
        proptest::prop_assume!(x.is_finite());
        let (s, c, t) = (sin(x), cos(x), tan(x));
        proptest::prop_assert!(s.is_finite() && fabs(s) <= 1.0, "sin({}) = {}", x, s);
        proptest::prop_assert!(c.is_finite() && fabs(c) <= 1.0, "cos({}) = {}", x, c);
        proptest::prop_assert!(!t.is_nan(), "tan({}) = {}", x, t);
        proptest::prop_assert!(!exp(x).is_nan() && !exp_m1(x).is_nan());
        if x > 0.0 {
            proptest::prop_assert!(ln(x).is_finite());
        }
    }
}

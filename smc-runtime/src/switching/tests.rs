//! Values, limits, continuity and Proposition 6.1 of the switching functions, in f32 and f64.

use super::*;
use proptest::prelude::*;

#[test]
fn sign_is_zero_at_zero() {
    assert_eq!(sign(0.0f64), 0.0);
    assert_eq!(sign(-0.0f32), 0.0);
    assert_eq!(sign(3.0f64), 1.0);
    assert_eq!(sign(-1e-300f64), -1.0);
    assert_eq!(sign(f64::NAN), 0.0);
    assert_eq!(Switching::<f32>::sign().eval(0.0), 0.0);
}

#[test]
fn sat_values() {
    assert_eq!(sat(0.05f64, 0.1), 0.5);
    assert_eq!(sat(-0.05f64, 0.1), -0.5);
    assert_eq!(sat(0.1f64, 0.1), 1.0);
    assert_eq!(sat(7.0f64, 0.1), 1.0);
    assert_eq!(sat(-7.0f32, 0.1), -1.0);
    assert_eq!(sat(0.0f64, 0.1), 0.0);
    // alpha <= 0 degenerates to sign, alpha tiny stays bounded.
    assert_eq!(sat(0.3f64, 0.0), 1.0);
    assert_eq!(sat(1e300f64, 1e-300), 1.0);
    assert!((sat_gain(-0.02f64, 0.1) - 0.2).abs() < 1e-16);
}

#[test]
fn zinober_values_and_limits() {
    assert_eq!(zinober(0.0f64, 0.2), 0.0);
    assert!((zinober(0.2f64, 0.2) - 0.5).abs() < 1e-15);
    assert!((zinober(-0.6f64, 0.2) + 0.75).abs() < 1e-15);
    assert!((zinober(1e12f64, 0.2) - 1.0).abs() < 1e-12);
    assert!(zinober(1e12f64, 0.2) < 1.0, "f < 1 everywhere (6.5)");
    assert_eq!(zinober(0.0f64, 0.0), 0.0);
    assert!((zinober_gain(-0.2f64, 0.2) - 0.5).abs() < 1e-15);
}

#[test]
fn new_fractional_matches_formula() {
    let (delta, alpha) = (0.2f64, 0.1f64);
    let d1 = delta1(delta, alpha);
    assert!((d1 - (2.0 * 0.2 + 0.04 / 0.1)).abs() < 1e-15);
    for &s in &[-3.0, -0.1, -1e-3, 0.0, 2e-4, 0.05, 0.1, 0.7, 12.0] {
        let direct = (libm::fabs(s) + d1) * s / ((libm::fabs(s) + delta) * (libm::fabs(s) + delta));
        let ours = new_fractional_unit(s, delta, d1);
        assert!(
            (ours - direct).abs() <= 1e-15 * (1.0 + direct.abs()),
            "{s}: {ours} vs {direct}"
        );
        assert!((new_fractional(s, 10.1, delta, d1) - 10.1 * direct).abs() < 1e-13);
        assert!((new_fractional_gain(s, delta, d1) - direct.abs()).abs() < 1e-15);
    }
}

/// P1: k3 = k g ≥ k for |σ| ≥ α, with equality at |σ| = α (proof of Proposition 6.1).
#[test]
fn p1_gain_adequate_outside_bound() {
    for &(delta, alpha) in &[(0.2f64, 0.1f64), (0.25, 0.5), (0.01, 0.1), (0.5, 0.1)] {
        let d1 = delta1(delta, alpha);
        assert!((new_fractional_gain(alpha, delta, d1) - 1.0).abs() < 1e-14);
        assert!((new_fractional_gain(-alpha, delta, d1) - 1.0).abs() < 1e-14);
        let mut s = alpha;
        while s < 1e3 {
            assert!(new_fractional_gain(s, delta, d1) >= 1.0 - 1e-15, "{s}");
            assert!(new_fractional_gain(-s, delta, d1) >= 1.0 - 1e-15, "{s}");
            s *= 1.01;
        }
        // Inside the bound the gain is below k (that is what removes the chattering).
        assert!(new_fractional_gain(alpha * 0.5, delta, d1) < 1.0);
    }
}

/// P2: the law is C¹ at 0 with slope −kδ1/δ², checked by one-sided difference quotients.
#[test]
fn p2_slope_at_zero() {
    let (k, delta, alpha) = (10.1f64, 0.2, 0.1);
    let d1 = delta1(delta, alpha);
    let us = |s: f64| -new_fractional(s, k, delta, d1);
    let expected = -k * d1 / (delta * delta);
    let mut prev = f64::INFINITY;
    for &h in &[1e-3, 1e-5, 1e-7] {
        let right = (us(h) - us(0.0)) / h;
        let left = (us(0.0) - us(-h)) / h;
        // The quotients differ from the slope by O(h) (the curvature term): the error shrinks
        // 100-fold per 100-fold smaller h, down to rounding.
        let err = (right - expected).abs().max((left - expected).abs());
        assert!(
            err < 10.0 * h * expected.abs() && err < prev / 50.0,
            "{h}: {right} {left}"
        );
        prev = err;
    }
    // The derivative (6.10)/(6.12) is continuous: slopes just left/right of 0 approach the same value.
    let d = |s: f64| (us(s + 1e-9) - us(s - 1e-9)) / 2e-9;
    assert!((d(1e-5) - d(-1e-5)).abs() < 1e-2 * expected.abs());
}

/// P3: the equivalent gain tends to 1 (k3 → k) as |σ| → ∞.
#[test]
fn p3_gain_tends_to_one() {
    let d1 = delta1(0.2f64, 0.1);
    let mut prev_err = f64::INFINITY;
    for &s in &[1.0, 10.0, 100.0, 1e4, 1e8] {
        let err = new_fractional_gain(s, 0.2, d1) - 1.0;
        assert!(err > 0.0 && err < prev_err, "{s}: {err}");
        prev_err = err;
    }
    assert!(prev_err < 1e-8);
}

#[test]
fn continuous_at_zero() {
    for sw in [
        Switching::sat(0.1f64),
        Switching::zinober(0.2),
        Switching::new_fractional_for_bound(0.2, 0.1),
    ] {
        assert_eq!(sw.eval(0.0), 0.0);
        assert!(sw.eval(1e-12).abs() < 1e-9 && sw.eval(-1e-12).abs() < 1e-9);
        assert!(
            sw.eval(1e-12) > 0.0 && sw.eval(-1e-12) < 0.0,
            "odd, sign of σ"
        );
    }
    assert_eq!(Switching::sign().control(10.1f64, 0.5), -10.1);
}

#[test]
fn f32_and_f64_agree() {
    let d1 = delta1(0.01f32, 0.1);
    for i in -200..=200 {
        let s = i as f32 * 0.003;
        let a = new_fractional(s, 10.1f32, 0.01, d1) as f64;
        let b = new_fractional(s as f64, 10.1f64, 0.01, delta1(0.01f64, 0.1));
        assert!((a - b).abs() <= 1e-5 * (1.0 + b.abs()), "{s}: {a} {b}");
    }
}

fn all_finite_f64(s: f64, delta: f64, alpha: f64) -> bool {
    let d1 = delta1(delta, alpha);
    [
        sign(s),
        sat(s, alpha),
        zinober(s, delta),
        new_fractional_unit(s, delta, d1),
        new_fractional(s, 1e3, delta, d1),
        sat_gain(s, alpha),
        zinober_gain(s, delta),
        new_fractional_gain(s, delta, d1),
    ]
    .iter()
    .all(|v| v.is_finite())
}

proptest! {
    /// No NaN/∞ for any finite σ (including ±MAX and subnormals) and valid parameters.
    #[test]
    fn never_nan_f64(s in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
                     delta in 1e-6f64..1e3, alpha in 1e-6f64..1e3) {
        prop_assert!(all_finite_f64(s, delta, alpha));
    }

    #[test]
    fn never_nan_f32(s in proptest::num::f32::NORMAL | proptest::num::f32::SUBNORMAL | proptest::num::f32::ZERO,
                     delta in 1e-4f32..1e2, alpha in 1e-4f32..1e2) {
        let d1 = delta1(delta, alpha);
        let v = [sign(s), sat(s, alpha), zinober(s, delta), new_fractional(s, 10.0, delta, d1)];
        prop_assert!(v.iter().all(|x| x.is_finite()), "{:?}", v);
        // Bounds: |sat|, |zinober| ≤ 1, |new unit| ≤ δ1/δ (its sup, at σ → 0⁺ scaled).
        prop_assert!(v[1].abs() <= 1.0 && v[2].abs() <= 1.0);
    }

    /// Odd symmetry of every law: f(−σ) = −f(σ).
    #[test]
    fn odd(s in -1e6f64..1e6, delta in 1e-3f64..10.0, alpha in 1e-3f64..10.0) {
        let d1 = delta1(delta, alpha);
        prop_assert_eq!(sat(-s, alpha), -sat(s, alpha));
        prop_assert_eq!(zinober(-s, delta), -zinober(s, delta));
        prop_assert_eq!(new_fractional_unit(-s, delta, d1), -new_fractional_unit(s, delta, d1));
    }
}

#[test]
fn extremes_are_finite() {
    for &s in &[f64::MAX, -f64::MAX, f64::MIN_POSITIVE, 5e-324] {
        assert!(all_finite_f64(s, 0.2, 0.1), "{s}");
        assert!(all_finite_f64(s, 1e-300, 1e-300), "{s}");
    }
    assert!((new_fractional_unit(f64::MAX, 0.2, delta1(0.2, 0.1)) - 1.0).abs() < 1e-15);
    assert!((new_fractional_unit(f32::MAX, 0.2, delta1(0.2, 0.1)) - 1.0).abs() < 1e-6);
}

//! Inclusion property: for random intervals and random points inside them, the point value of every
//! operation lies in the interval value (f(x) ∈ F(X)). Point values are computed in f64 with the same
//! libm; the interval bounds must still contain them after outward rounding.
use proptest::prelude::*;
use solvers::interval::Interval;

/// An interval with ends in [-scale, scale] and a point inside it (by a fraction t ∈ [0,1]).
fn iv_and_point(scale: f64) -> impl Strategy<Value = (Interval, f64)> {
    (-scale..scale, -scale..scale, 0.0f64..=1.0).prop_map(|(a, b, t)| {
        let x = Interval::new(a, b);
        let p = (x.lo + t * (x.hi - x.lo)).clamp(x.lo, x.hi);
        (x, p)
    })
}

/// Narrow intervals too (width down to 0), where rounding matters most.
fn narrow_and_point(scale: f64) -> impl Strategy<Value = (Interval, f64)> {
    (-scale..scale, 0.0f64..1e-6, 0.0f64..=1.0).prop_map(|(a, w, t)| {
        let x = Interval::new(a, a + w * a.abs().max(1.0));
        let p = (x.lo + t * (x.hi - x.lo)).clamp(x.lo, x.hi);
        (x, p)
    })
}

fn check(name: &str, r: Interval, v: f64) -> Result<(), TestCaseError> {
    prop_assert!(
        r.contains(v),
        "{name}: value {v:e} not in [{:e}, {:e}]",
        r.lo,
        r.hi
    );
    Ok(())
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

fn unary_all(x: Interval, p: f64) -> Result<(), TestCaseError> {
    check("abs", x.abs(), p.abs())?;
    check("sqr", x.sqr(), p * p)?;
    check("neg", -x, -p)?;
    check("exp", x.exp(), p.exp())?;
    check("sin", x.sin(), p.sin())?;
    check("cos", x.cos(), p.cos())?;
    if (p.tan()).is_finite() {
        check("tan", x.tan(), p.tan())?;
    }
    check("sign", x.sign(), sign(p))?;
    if p >= 0.0 {
        check("sqrt", x.sqrt(), p.sqrt())?;
        check("ln", x.ln(), p.ln())?;
        for q in [0.5, 1.5, -0.7, 2.3, 1.0 / 3.0] {
            check("powf", x.powf(q), p.powf(q))?;
        }
    }
    for n in [-3, -2, -1, 0, 1, 2, 3, 4, 5, 7, 10] {
        let v = p.powi(n);
        // f64::powi is itself not correctly rounded; allow its own error by checking the exact
        // product chain instead for small n.
        let mut e = 1.0f64;
        for _ in 0..n.unsigned_abs() {
            e *= p;
        }
        let v2 = if n < 0 { 1.0 / e } else { e };
        if v.is_finite() && v2.is_finite() && (v - v2).abs() <= 1e-12 * v.abs().max(1e-300) {
            check("powi", x.powi(n), v)?;
        }
    }
    if p != 0.0 {
        check("recip", x.recip(), 1.0 / p)?;
    }
    let (l, r) = x.split();
    prop_assert!(l.contains(p) || r.contains(p), "split lost {p}");
    prop_assert!(l.lo == x.lo && r.hi == x.hi && l.hi == r.lo);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn unary_inclusion((x, p) in iv_and_point(10.0)) { unary_all(x, p)?; }

    #[test]
    fn unary_inclusion_narrow((x, p) in narrow_and_point(50.0)) { unary_all(x, p)?; }

    #[test]
    fn unary_inclusion_large((x, p) in iv_and_point(1e6)) {
        check("sin", x.sin(), p.sin())?;
        check("cos", x.cos(), p.cos())?;
        if p.tan().is_finite() { check("tan", x.tan(), p.tan())?; }
    }

    #[test]
    fn trig_narrow_large((x, p) in narrow_and_point(1e8)) {
        check("sin", x.sin(), p.sin())?;
        check("cos", x.cos(), p.cos())?;
    }

    #[test]
    fn binary_inclusion((x, p) in iv_and_point(100.0), (y, q) in iv_and_point(100.0)) {
        check("add", x + y, p + q)?;
        check("sub", x - y, p - q)?;
        check("mul", x * y, p * q)?;
        if q != 0.0 { check("div", x / y, p / q)?; }
        check("min", x.min(y), p.min(q))?;
        check("max", x.max(y), p.max(q))?;
        check("hull", x.hull(y), p)?;
        check("add_f64", x + q, p + q)?;
        check("mul_f64", x * q, p * q)?;
        check("f64_sub", q - x, q - p)?;
        if q != 0.0 { check("div_f64", x / q, p / q)?; }
        if let Some(z) = x.intersect(y) {
            prop_assert!(z.lo >= x.lo && z.hi <= x.hi && z.lo >= y.lo && z.hi <= y.hi);
        } else {
            prop_assert!(x.hi < y.lo || y.hi < x.lo);
        }
    }

    #[test]
    fn binary_inclusion_narrow((x, p) in narrow_and_point(1e3), (y, q) in narrow_and_point(1e3)) {
        check("add", x + y, p + q)?;
        check("sub", x - y, p - q)?;
        check("mul", x * y, p * q)?;
        if q != 0.0 { check("div", x / y, p / q)?; }
    }

    #[test]
    fn div_with_zero_endpoint((x, p) in iv_and_point(10.0), h in 0.0f64..10.0, t in 0.0f64..=1.0) {
        let y = Interval::new(0.0, h);
        let q = t * h;
        if q > 0.0 { check("div0+", x / y, p / q)?; }
        let y = Interval::new(-h, 0.0);
        if q > 0.0 { check("div0-", x / y, p / -q)?; }
    }

    #[test]
    fn mig_mag_width((x, p) in iv_and_point(100.0)) {
        prop_assert!(x.mig() <= p.abs() && p.abs() <= x.mag());
        prop_assert!(x.width() >= x.hi - x.lo);
        prop_assert!(x.contains(x.mid()));
    }
}

#[test]
fn unbounded_and_nan() {
    assert_eq!(Interval::new(f64::NAN, 1.0), Interval::ENTIRE);
    let e = Interval::new(0.0, f64::INFINITY).exp();
    assert!(e.lo <= 1.0 && e.hi == f64::INFINITY);
    let m = Interval::new(0.0, f64::INFINITY) * Interval::new(0.0, 1.0);
    assert_eq!(m.lo.max(0.0), 0.0);
    assert_eq!(m.hi, f64::INFINITY);
    assert_eq!(Interval::ENTIRE.sin(), Interval::new(-1.0, 1.0));
    assert_eq!(Interval::new(-2.0, -1.0).sqrt(), Interval::ENTIRE);
    assert_eq!(Interval::new(-2.0, -1.0).ln(), Interval::ENTIRE);
    assert!(Interval::new(1.0, 2.0).tan() == Interval::ENTIRE); // π/2 inside
    assert!(Interval::ENTIRE.contains(Interval::ENTIRE.mid()));
    let (a, b) = Interval::new(0.0, f64::INFINITY).split();
    assert!(a.hi == b.lo && a.lo == 0.0 && b.hi == f64::INFINITY);
}

#[test]
fn rounding_is_outward_on_inexact_sum() {
    let s = Interval::point(0.1) + Interval::point(0.2);
    assert!(s.lo < 0.1 + 0.2 && s.hi > 0.1 + 0.2);
    // the exact real 0.1+0.2 (of the binary values) lies within one ulp of the rounded sum
    assert!(s.width() < 1e-15);
}

/// Issue 13 item 5: an integer exponent ≥ 2³¹ skipped the integer-power path and used only the
/// base's non-negative part, so `x^2147483648` over `[-1.0000000001, 0.5]` was bounded by 0.5^n
/// ≈ 0 (the true maximum, at the left end, is ≈ 1.24).
#[test]
fn powf_integer_exponent_beyond_i32_straddling_zero() {
    let x = Interval::new(-1.0000000001, 0.5);
    let r = x.powf(2147483648.0);
    let at_left = (-1.0000000001f64).powf(2147483648.0);
    assert!(at_left > 1.2, "{at_left}");
    assert!(r.contains(at_left), "[{:e}, {:e}]", r.lo, r.hi);
    assert_eq!(r.lo, 0.0, "an even power of a base straddling 0 reaches 0");
    // odd: 2³¹ + 1 keeps the sign of the base
    let r = x.powf(2147483649.0);
    assert!(r.contains((-1.0000000001f64).powf(2147483649.0)) && r.lo < -1.2);
    // every f64 ≥ 2⁵³ is even; 1e300 too
    for p in [9007199254740992.0, 1e20, 1e300] {
        let r = Interval::new(-1.0, 0.5).powf(p);
        assert!(r.contains(1.0), "{p}: [{:e}, {:e}]", r.lo, r.hi);
        assert_eq!(r.lo, 0.0);
    }
    // [1, 1]^huge stays exactly 1 (exact products are not widened)
    assert_eq!(Interval::point(1.0).powf(1e300), Interval::point(1.0));
    assert_eq!(Interval::point(-1.0).powf(1e300), Interval::point(1.0));
    // negative huge exponents: a reciprocal, unbounded where the base reaches 0
    let r = Interval::new(-2.0, -1.5).powf(-2147483648.0);
    assert!(r.contains((-1.5f64).powf(-2147483648.0)) && r.hi < 1e-300);
    assert_eq!(x.powf(-2147483648.0).hi, f64::INFINITY);
    assert_eq!(x.powf(-2147483649.0), Interval::ENTIRE);
}

/// The value libm gives may be one ulp off the exact power the enclosure brackets: compare with
/// that slack.
fn contains_libm(r: Interval, v: f64) -> bool {
    let slack = 4.0 * f64::EPSILON * v.abs();
    r.lo - slack <= v && v <= r.hi + slack
        || (v.is_infinite() && r.contains(v))
        || (v.is_infinite() && v > 0.0 && r.hi == f64::INFINITY)
        || (v.is_infinite() && v < 0.0 && r.lo == f64::NEG_INFINITY)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Every integer-valued exponent of any size, both parities, both signs, against dense
    /// sampling of bases straddling (or near) 0 and ±1.
    #[test]
    fn powf_integer_exponents_dense(
        a in -1.2f64..1.2, b in -1.2f64..1.2,
        k in prop_oneof![
            Just(2147483647.0f64), Just(2147483648.0), Just(2147483649.0),
            Just(4294967297.0), Just(9007199254740991.0), Just(9007199254740992.0),
            Just(1e20), Just(3.0), Just(4.0), Just(31.0), Just(1e300), 1.0f64..1e6
        ].prop_map(|p: f64| p.round()),
        neg in any::<bool>(),
    ) {
        let p = if neg { -k } else { k };
        let x = Interval::new(a, b);
        let r = x.powf(p);
        for i in 0..=256 {
            let t = i as f64 / 256.0;
            let v = (x.lo + t * (x.hi - x.lo)).clamp(x.lo, x.hi);
            let y = v.powf(p);
            if y.is_nan() { continue; }
            prop_assert!(contains_libm(r, y), "{v}^{p} = {y:e} not in [{:e}, {:e}] over [{}, {}]", r.lo, r.hi, x.lo, x.hi);
        }
    }
}

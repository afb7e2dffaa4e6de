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

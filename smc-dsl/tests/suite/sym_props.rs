//! Properties at random points: derivatives against central differences, interval enclosures,
//! display round trips.
use crate::sym_common;
use smc_dsl::sym::{Arena, Id};
use solvers::interval::Interval;
use sym_common::{parse, Rng};

/// Smooth test functions of x, y on x ∈ [0.5, 2], y ∈ [-1, 1] (no kinks there).
const SMOOTH: [&str; 14] = [
    "x^3 - 2*x*y + 1",
    "sin(x*y) + cos(x)^2",
    "exp(-x^2)*y",
    "ln(x) + x^y",
    "sqrt(x + y^2)",
    "x/(1 + y^2)",
    "tan(0.3*x) - y^-2 * 0 + y",
    "(x + y)^5 / x^2",
    "x^1.7 * exp(y)",
    "abs(x)*sign(x) + abs(x - 3)",
    "sat(y, x + 1.5)",
    "min(x, 3) + max(y, -2)",
    "x/(abs(x) + 0.2)",
    "exp(sin(x)) * ln(1 + x^2) - 1/(x + y + 4)",
];

fn env2(x: Id, y: Id, xv: f64, yv: f64) -> impl Fn(Id) -> Option<f64> {
    move |id| {
        if id == x {
            Some(xv)
        } else if id == y {
            Some(yv)
        } else {
            None
        }
    }
}

#[test]
fn derivatives_match_central_differences() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for src in SMOOTH {
        let mut ar = Arena::new();
        let e = parse(&mut ar, src);
        let (x, y) = (ar.sym("x"), ar.sym("y"));
        for wrt in [x, y] {
            let d = ar.diff(e, wrt).unwrap();
            let (d2, _) = ar.simplify(d).unwrap();
            for _ in 0..20 {
                let (xv, yv) = (rng.range(0.5, 2.0), rng.range(-1.0, 1.0));
                let h = 1e-6;
                let at = |dx: f64, dy: f64| ar.eval(e, &env2(x, y, xv + dx, yv + dy)).unwrap();
                let fd = if wrt == x {
                    (at(h, 0.0) - at(-h, 0.0)) / (2.0 * h)
                } else {
                    (at(0.0, h) - at(0.0, -h)) / (2.0 * h)
                };
                for (label, de) in [("diff", d), ("simplified", d2)] {
                    let v = ar.eval(de, &env2(x, y, xv, yv)).unwrap();
                    let tol = 1e-5 * (1.0 + fd.abs());
                    assert!(
                        (v - fd).abs() < tol,
                        "{label} d/d{} of {src} at ({xv}, {yv}): {v} vs finite difference {fd}\n  {}",
                        if wrt == x { "x" } else { "y" },
                        ar.display(de)
                    );
                }
            }
        }
    }
}

#[test]
fn simplification_preserves_values() {
    let mut rng = Rng(12345);
    for src in SMOOTH {
        let mut ar = Arena::new();
        let e = parse(&mut ar, src);
        let (s, rep) = ar.simplify(e).unwrap();
        assert!(rep.cost_after <= rep.cost_before);
        let (x, y) = (ar.sym("x"), ar.sym("y"));
        for _ in 0..20 {
            let (xv, yv) = (rng.range(0.5, 2.0), rng.range(-1.0, 1.0));
            let a = ar.eval(e, &env2(x, y, xv, yv)).unwrap();
            let b = ar.eval(s, &env2(x, y, xv, yv)).unwrap();
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + a.abs()),
                "{src}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn intervals_enclose_sampled_values() {
    let mut rng = Rng(777);
    for src in SMOOTH {
        let mut ar = Arena::new();
        let e = parse(&mut ar, src);
        let (x, y) = (ar.sym("x"), ar.sym("y"));
        for _ in 0..30 {
            let (x0, x1) = (rng.range(0.5, 2.0), rng.range(0.5, 2.0));
            let (y0, y1) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let bx = Interval::new(x0, x1);
            let by = Interval::new(y0, y1);
            let iv = ar
                .eval_interval(e, &|id| {
                    if id == x {
                        Some(bx)
                    } else if id == y {
                        Some(by)
                    } else {
                        None
                    }
                })
                .unwrap();
            for _ in 0..30 {
                let (xv, yv) = (rng.range(bx.lo, bx.hi), rng.range(by.lo, by.hi));
                let v = ar.eval(e, &env2(x, y, xv, yv)).unwrap();
                assert!(
                    iv.contains(v),
                    "{src}: {v} at ({xv}, {yv}) outside [{}, {}]",
                    iv.lo,
                    iv.hi
                );
            }
        }
    }
}

#[test]
fn square_is_tight_over_intervals() {
    let mut ar = Arena::new();
    let e = parse(&mut ar, "x*x");
    let x = ar.sym("x");
    let iv = ar
        .eval_interval(e, &|id| (id == x).then(|| Interval::new(-1.0, 2.0)))
        .unwrap();
    // x*x as a product of independent factors would be [-2, 4].
    assert!(
        iv.lo >= -1e-300 && iv.lo <= 0.0 && iv.hi >= 4.0 && iv.hi < 4.0 + 1e-12,
        "{iv:?}"
    );
}

#[test]
fn display_round_trips() {
    let extra = [
        "x - 2*y",
        "-x^2 + 3",
        "x/(y*z) - 1/sqrt(x)",
        "a - (b + c)*d",
        "x^(y + 1) * 2^x",
        "(-x)^0.3 + (x + 1)^-2",
        "-(x*y)/(z + 1)",
        "sat(x - 1, 0.1) + step(y) - min(x, -y)",
        "1e-7*x + 1e22*y + 0.1",
        "-3 - x",
        "-sin(x)*cos(y)",
    ];
    for src in SMOOTH.iter().chain(extra.iter()) {
        let mut ar = Arena::new();
        let e = parse(&mut ar, src);
        let text = ar.display(e);
        let back = parse(&mut ar, &text);
        assert_eq!(
            e,
            back,
            "{src} displayed as {text}, read back as {}",
            ar.display(back)
        );
    }
}

//! Deep and huge inputs: no stack overflow, a clear size-limit error, bounded work.
use crate::sym_common;
use smc_dsl::sym::{Arena, Id, StopReason, SymError};
use std::time::Instant;
use sym_common::parse;

/// A 100 000-deep chain: every traversal (diff, eval, substitute, display, simplify, size) is
/// a loop, so none of them overflows the stack.
#[test]
fn deep_chain_does_not_overflow() {
    let mut ar = Arena::with_limit(1_000_000);
    let x = ar.sym("x");
    let mut e = x;
    for i in 0..100_000 {
        e = if i % 2 == 0 { ar.sin(e) } else { ar.add(e, x) };
    }
    assert!(ar.size(e) > 100_000);
    let v = ar.eval(e, &|_| Some(0.5)).unwrap();
    assert!(v.is_finite());
    let d = ar.diff(e, x).unwrap();
    assert!(ar.eval(d, &|_| Some(0.5)).unwrap().is_finite());
    let one = ar.num(1.0);
    let s = ar.substitute(e, &[(x, one)]).unwrap();
    assert!(ar.as_const(s).is_some() || ar.free_syms(s).is_empty());
    let text = ar.display(e);
    assert!(text.ends_with('…'));
    assert!(ar.depends_on(e, x));
    let (_, rep) = ar.simplify(e).unwrap();
    assert_ne!(rep.stop, StopReason::ArenaFull);
}

#[test]
fn blow_up_hits_the_size_limit_with_a_clear_error() {
    let mut ar = Arena::with_limit(2_000);
    let x = ar.sym("x");
    let y = ar.sym("y");
    // (x + y)^(2^k) expanded by hand: the DAG grows until the limit.
    let mut e = ar.add(x, y);
    for k in 0..5_000 {
        let c = ar.num(k as f64);
        let s = ar.sin(e);
        let t = ar.mul(s, c);
        e = ar.add(t, x);
    }
    assert!(ar.is_poison(e));
    let err = ar.check().unwrap_err();
    assert_eq!(err, SymError::SizeLimit { limit: 2_000 });
    assert!(err.to_string().contains("limit of 2000 nodes"), "{err}");
    assert_eq!(ar.eval(e, &|_| Some(1.0)), Err(err.clone()));
    assert_eq!(ar.diff(e, x), Err(err.clone()));
    assert!(ar.simplify(e).is_err());
    // Poison absorbs: folding `0 * poison` must not hide the overflow.
    let zero = ar.num(0.0);
    let z = ar.mul(zero, e);
    assert!(ar.is_poison(z));
}

#[test]
fn derivative_blow_up_is_reported() {
    let mut ar = Arena::with_limit(5_000);
    let x = ar.sym("x");
    let mut e = x;
    for _ in 0..200 {
        let s = ar.sin(e);
        let c = ar.cos(e);
        e = ar.mul(s, c);
    }
    let mut r: Result<Id, SymError> = Ok(e);
    for _ in 0..20 {
        r = r.and_then(|e| ar.diff(e, x));
    }
    assert_eq!(r, Err(SymError::SizeLimit { limit: 5_000 }));
}

#[test]
fn huge_sums_are_linear_to_build() {
    let mut ar = Arena::new();
    let t = Instant::now();
    let mut e = ar.num(0.0);
    for i in 0..20_000 {
        let s = ar.sym(&format!("x{i}"));
        e = ar.add(e, s);
    }
    assert!(!ar.is_poison(e));
    assert!(t.elapsed().as_secs_f64() < 2.0, "{:?}", t.elapsed());
}

/// diff + simplify of a few-hundred-node expression: measured, printed, and bounded loosely so
/// the test is meaningful in debug builds on a loaded machine (see the report for release times).
#[test]
fn diff_and_simplify_are_fast() {
    let src = |i: usize| {
        format!(
            "(x1 - r{i})^2*k{i} + sin(x2*x1)*cos(x3 + {i}) + exp(-x3^2)*x2/(1 + x1^2*c{i}) \
             + sat(x2 + 2*x1, d{i})*k{i} + abs(x1)^1.5*sign(x2) + ln(1 + x3^2)*x1*x2*c{i}"
        )
    };
    let mut ar = Arena::new();
    let mut e = ar.num(0.0);
    for i in 0..12 {
        let f = parse(&mut ar, &src(i));
        let p = ar.sym(&format!("p{i}"));
        let g = ar.mul(f, p);
        e = ar.add(e, g);
    }
    let size = ar.size(e);
    assert!(size > 200, "{size}");
    let x1 = ar.sym("x1");
    let runs = 50;
    let t = Instant::now();
    let mut out = e;
    for _ in 0..runs {
        let mut a = ar.clone();
        let d = a.diff(e, x1).unwrap();
        let (s, _) = a.simplify(d).unwrap();
        out = s;
    }
    let per = t.elapsed().as_secs_f64() / f64::from(runs);
    eprintln!(
        "diff+simplify of a {size}-node expression: {:.1} µs (incl. arena clone)",
        per * 1e6
    );
    let _ = out;
    assert!(per < 0.05, "{per}");
}

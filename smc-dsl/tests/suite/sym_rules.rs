//! One-line rules: derivatives, constructor identities, simplifier rewrites, display.
use crate::sym_common;
use smc_dsl::sym::{Arena, Func, SymError};
use sym_common::{parse, same, shows};

#[test]
fn derivatives() {
    for (lhs, rhs) in [
        ("d/dx ln x", "1/x"),
        ("d/dx x^3", "3*x^2"),
        ("d/dx 3*x^2 + 2*x + 1", "6*x + 2"),
        ("d/dx y", "0"),
        ("d/dx 1/x", "-1/x^2"),
        ("d/dx sin(x)*cos(x)", "cos(x)^2 - sin(x)^2"),
        ("d/dx exp(2*x)", "2*exp(2*x)"),
        ("d/dx sqrt(x)", "0.5/sqrt(x)"),
        ("d/dx x^1.5", "1.5*sqrt(x)"),
        ("d/dx abs(x)", "sign(x)"),
        ("d/dx sign(x)", "0"),
        ("d/dx tan(x)", "1 + tan(x)^2"),
        ("d/dx cos(x^2)", "-2*x*sin(x^2)"),
        ("d/dx x^y", "y*x^(y - 1)"),
        ("d/dy x^y", "x^y*ln(x)"),
        ("d/dx sat(x, a)", "step(a - abs(x))/a"),
        ("d/da sat(x, a)", "-x*step(a - abs(x))/a^2"),
        ("d/dx min(x, y)", "1 - step(x - y)"),
        ("d/dy min(x, y)", "step(x - y)"),
        ("d/dx max(x, y)", "1 - step(y - x)"),
        ("d/dx x*ln(x) - x", "ln(x)"),
        ("d/dx exp(x)*sin(x)", "exp(x)*sin(x) + exp(x)*cos(x)"),
        // Zinober's interpolation σ/(|σ| + δ): derivative δ/(|σ|+δ)² away from 0.
        (
            "d/ds s/(abs(s) + d)",
            "1/(abs(s) + d) - s*sign(s)/(abs(s) + d)^2",
        ),
    ] {
        same(lhs, rhs);
    }
}

#[test]
fn constructor_identities() {
    for (lhs, rhs) in [
        ("x + 0", "x"),
        ("x*1", "x"),
        ("x*0", "0"),
        ("--x", "x"),
        ("x - x", "0"),
        ("x/x", "1"),
        ("2*x + 3*x", "5*x"),
        ("x*x", "x^2"),
        ("x*y - y*x", "0"),
        ("(x*y)^2", "x^2*y^2"),
        ("(2*x)^3", "8*x^3"),
        ("x^2*x^-3", "1/x"),
        ("sqrt(x)^2", "x"),
        ("sqrt(x)*sqrt(x)", "x"),
        ("sqrt(x^2)", "abs(x)"),
        ("abs(x)^2", "x^2"),
        ("abs(x)*abs(x)", "x^2"),
        ("abs(-2*x)", "2*abs(x)"),
        ("abs(abs(x))", "abs(x)"),
        ("sign(-x)", "-sign(x)"),
        ("exp(ln(x))", "x"),
        ("ln(exp(x))", "x"),
        ("sin(-x)", "-sin(x)"),
        ("cos(-2*x)", "cos(2*x)"),
        ("tan(-x)", "-tan(x)"),
        ("2^3", "8"),
        ("sin(0) + cos(0)", "1"),
        ("(x + 1) + 2", "x + 3"),
        ("-(x - y)", "y - x"),
        ("x - (x + y)", "-y"),
        ("(x + y) - (x + z)", "y - z"),
        ("min(x, x)", "x"),
        ("max(y, x)", "max(x, y)"),
        ("sat(0.5, 2)", "0.25"),
        ("sat(-3, 2)", "-1"),
        ("x^0", "1"),
        ("x^0.5", "sqrt(x)"),
        ("(x^3)^2", "x^6"),
        ("2*x/4", "0.5*x"),
    ] {
        same(lhs, rhs);
    }
}

#[test]
fn simplifier_rules() {
    for (src, shown) in [
        ("sin(x)^2 + cos(x)^2", "1"),
        ("3*sin(t)^2 + 3*cos(t)^2 + x", "x + 3"),
        ("a*x + a*y", "a*(x + y)"),
        ("2*a + 2*b", "2*(a + b)"),
        ("2*(x + y) - 2*x", "2*y"),
        ("x*sign(x)", "abs(x)"),
        ("abs(x)*sign(x)", "x"),
        ("exp(x)*exp(y)", "exp(x + y)"),
        ("ln(x) + ln(y)", "ln(x*y)"),
        ("x + y", "x + y"),
    ] {
        shows(src, shown);
    }
}

#[test]
fn simplify_reports_why_it_stopped() {
    let mut ar = Arena::new();
    let e = parse(&mut ar, "a*x + a*y + sin(z)^2 + cos(z)^2");
    let (s, rep) = ar.simplify(e).unwrap();
    assert_eq!(ar.display(s), "a*(x + y) + 1");
    assert_eq!(rep.stop, smc_dsl::sym::StopReason::Saturated);
    assert!(rep.cost_after < rep.cost_before, "{rep:?}");
    assert!(rep.applied.iter().any(|(n, _)| *n == "factor"), "{rep:?}");
    assert!(
        rep.applied.iter().any(|(n, _)| *n == "pythagoras"),
        "{rep:?}"
    );
    let cfg = smc_dsl::sym::SimplifyConfig {
        iter_limit: 1,
        node_limit: 1000,
    };
    let e2 = parse(&mut ar, "b*(c*u + c*v) + b*w");
    let (_, rep) = ar.simplify_with(e2, cfg).unwrap();
    assert_eq!(rep.stop, smc_dsl::sym::StopReason::IterationLimit);
}

#[test]
fn display_forms() {
    for (src, shown) in [
        ("x - 2*y", "x - 2*y"),
        ("1/sqrt(x)", "1/sqrt(x)"),
        ("-x^2", "-x^2"),
        ("(x + 1)^2", "(x + 1)^2"),
        ("x^(y + 1)", "x^(y + 1)"),
        ("x/(y*z)", "x/(y*z)"),
        ("-x/y", "-x/y"),
        ("2/x", "2/x"),
        ("x^-1.5", "1/x^1.5"),
        ("x^(-y)", "x^(-y)"),
        ("(-x)^0.3", "(-x)^0.3"),
        ("a - (b + c)*d", "a - (b + c)*d"),
        ("sat(x - 1, 0.1)", "sat(x - 1, 0.1)"),
        ("x*1e-7", "1e-7*x"),
        ("0.1 + x", "x + 0.1"),
    ] {
        let mut ar = Arena::new();
        let e = parse(&mut ar, src);
        assert_eq!(ar.display(e), shown, "for {src:?}");
    }
}

#[test]
fn calls_check_arity_and_names() {
    let mut ar = Arena::new();
    let x = ar.sym("x");
    assert_eq!(Arena::func_by_name("sat"), Some((Func::Sat, 2)));
    assert_eq!(Arena::func_by_name("sqrt"), Some((Func::Sqrt, 1)));
    assert_eq!(Arena::func_by_name("step"), None);
    assert_eq!(Arena::func_by_name("foo"), None);
    let err = ar.call(Func::Sat, &[x]).unwrap_err();
    assert_eq!(
        err,
        SymError::Arity {
            func: "sat",
            expected: 2,
            got: 1,
            usage: "sat(x, a)"
        }
    );
    assert_eq!(
        err.to_string(),
        "`sat` takes 2 arguments but 1 was given; write it as `sat(x, a)`"
    );
    assert!(ar.call(Func::Min, &[x, x, x]).is_err());
    assert_eq!(ar.sym_name(x), Some("x"));
    assert_eq!(ar.sym("x"), x);
    let two = ar.num(2.0);
    assert_eq!(ar.sym_name(two), None);
    assert!(matches!(ar.diff(x, two), Err(SymError::NotASymbol(_))));
}

#[test]
fn graph_queries() {
    let mut ar = Arena::new();
    let e = parse(&mut ar, "sin(x)*y + sin(x)");
    let (x, y, z) = (ar.sym("x"), ar.sym("y"), ar.sym("z"));
    assert!(ar.depends_on(e, x) && ar.depends_on(e, y) && !ar.depends_on(e, z));
    assert_eq!(ar.free_syms(e), vec![x, y]);
    // x, sin(x), y, sin(x)*y, sum: sin(x) is stored once.
    assert_eq!(ar.size(e), 5);
    let c = parse(&mut ar, "2*3 + 1");
    assert_eq!(ar.as_const(c), Some(7.0));
    assert_eq!(ar.as_const(e), None);
    let two = ar.num(2.0);
    let s = ar.substitute(e, &[(x, two)]).unwrap();
    let expect = parse(&mut ar, "sin(2)*(y + 1)");
    let v = |id| if id == y { Some(0.25) } else { None };
    assert!((ar.eval(s, &v).unwrap() - ar.eval(expect, &v).unwrap()).abs() < 1e-15);
    assert_eq!(ar.free_syms(s), vec![y]);
    assert!(matches!(ar.eval(e, &v), Err(SymError::Unbound(n)) if n == "x"));
}

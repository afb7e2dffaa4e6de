//! Tests of a time-varying drift f(e, t): the LMI certified over the Jacobian hull on the domain ×
//! the time range, checked against (4.15) at sampled times with the true F(t); f(0, t) ≠ 0 and an
//! unbounded hull are errors.

use crate::design::common::riccati::lmi::{
    riccati_inequality_lmi, riccati_residual, RiccatiLmiOptions, RiccatiPoint,
};
use crate::design::Design;
use crate::test_support::{err_of, ok};
use nalgebra::dmatrix;

fn src(f2: &str, domain_t: &str) -> String {
    format!(
        "name: C, sample_time: 0.001, states: [x1, x2], input: u, \
         plant: {{ dot(x1) = x2, dot(x2) = {f2} + (1 + db)*u + eta }}, \
         uncertainty: {{ |db| <= 0.2, |eta| <= 1 }}, \
         domain: {{ x1 in [-2, 2], x2 in [-2, 2]{domain_t} }}, \
         scheme: integral {{ H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta, \
                             input_uncertainty: db }},"
    )
}

#[test]
fn time_varying_f_is_certified_at_every_sampled_time() {
    let c = ok(&src("-(2 + 1.5*sin(t))*x1 - 4*x2", ""));
    let Design::Integral(d) = &c.design.detail else {
        panic!("not integral")
    };
    let r = &c.design.report;
    let f0 = r
        .checks
        .iter()
        .find(|c| c.id == "remark4.4.f_zero")
        .unwrap();
    assert!(f0.pass && f0.statement.contains("t ∈ [0, ∞)"), "{f0:?}");
    let lmi = r.checks.iter().find(|c| c.id == "eq4.15").unwrap();
    assert!(lmi.pass && lmi.statement.contains("F(e, t)"), "{lmi:?}");
    let p = d.p.clone().expect("P");
    // the true F(t) = [[0, 1], [−2 − 1.5 sin t, −4]] at 400 times over several periods; N = 0
    let mut worst = f64::NEG_INFINITY;
    for k in 0..400 {
        let t = f64::from(k) * 0.05;
        let pt = RiccatiPoint {
            g: dmatrix![0.0, 1.0; -2.0 - 1.5 * t.sin(), -4.0],
            b: dmatrix![0.0; 1.0],
            r: 0.1,
            w: dmatrix![0.0, 0.0; 0.0, 0.0],
        };
        let l = riccati_residual(&p, &pt, 1.2)
            .symmetric_eigen()
            .eigenvalues
            .max();
        worst = worst.max(l);
    }
    assert!(
        worst < 0.0,
        "(4.15) violated at a sampled t: λ_max = {worst}"
    );
    // the hull matters: a P solved at the centre F (sin t = 0) only violates (4.15) at some t
    let opts = RiccatiLmiOptions::default();
    let centre = dmatrix![0.0, 1.0; -2.0, -4.0];
    let b = dmatrix![0.0; 1.0];
    let pc = riccati_inequality_lmi(
        &centre,
        &b,
        0.1,
        1.2,
        &[dmatrix![0.0, 0.0; 0.0, 0.0]],
        &opts,
    )
    .expect("centre LMI")
    .p
    .expect("centre P");
    let worst_centre = (0..400)
        .map(|k| {
            let t = f64::from(k) * 0.05;
            let pt = RiccatiPoint {
                g: dmatrix![0.0, 1.0; -2.0 - 1.5 * t.sin(), -4.0],
                b: b.clone(),
                r: 0.1,
                w: dmatrix![0.0, 0.0; 0.0, 0.0],
            };
            riccati_residual(&pc, &pt, 1.2)
                .symmetric_eigen()
                .eigenvalues
                .max()
        })
        .fold(f64::NEG_INFINITY, f64::max);
    eprintln!("hull P: worst λ_max {worst}; centre-only P: worst λ_max {worst_centre}");
    assert!(worst_centre > 0.0, "{worst_centre}");
    // the generated law keeps f(e, t): the integrand of (4.4) uses t
    let drift = &r.laws.iter().find(|(n, _)| n == "sigma").unwrap().1;
    assert!(drift.contains("sin(t)"), "{drift}");
}

#[test]
fn unbounded_time_term_asks_for_a_time_range() {
    let e = err_of(&src("-(2 + 0.01*t)*x1 - 4*x2", ""));
    assert!(e.contains("t in [0, T]"), "{e}");
    // with a declared range it is certified on that range, and the check says so
    let c = ok(&src("-(2 + 0.01*t)*x1 - 4*x2", ", t in [0, 10]"));
    let r = &c.design.report;
    let f0 = r.checks.iter().find(|c| c.id == "eq4.15").unwrap();
    assert!(
        f0.pass && f0.statement.contains("declared time range"),
        "{f0:?}"
    );
}

#[test]
fn f_not_zero_at_the_origin_for_some_t_is_an_error() {
    let e = err_of(&src("-2*x1 - 4*x2 + 0.1*sin(t)", ""));
    assert!(e.contains("f(0, t) ≠ 0"), "{e}");
    assert!(e.contains("at t = "), "{e}");
}

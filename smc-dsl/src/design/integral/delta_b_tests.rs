//! Tests of the full ΔB(e, δ): the bound β_b ≥ ‖ΔB‖ at sampled points (and that it is tight where
//! the Frobenius norm is the spectral norm, so the test fails if the bound loses its margin the
//! wrong way), the Assumption 4.1 check, and the structural errors.

use crate::design::Design;
use crate::test_support::{err_of, ok};
use crate::Compiled;
use nalgebra::DMatrix;

fn src1(dterm: &str, unc: &str, extra: &str) -> String {
    format!(
        "name: C, sample_time: 0.001, states: [x1, x2], input: u, \
         plant: {{ dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2, \
                   dot(x2) = -2*x1 - 4*x2 + (1 + {dterm})*u + eta + sin(x1)*w1 + cos(x1)*w2 }}, \
         uncertainty: {{ {unc}, |eta| <= 1, |w1| <= 1, |w2| <= 1 }}, \
         domain: {{ x1 in [-2, 2], x2 in [-2, 2] }}, \
         scheme: integral {{ H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta, {extra} }},"
    )
}

fn src2(plant23: &str, unc: &str, names: &str) -> String {
    format!(
        "name: C, sample_time: 0.001, states: [x1, x2, x3], inputs: [u1, u2], \
         plant: {{ dot(x1) = x2, {plant23} }}, uncertainty: {{ {unc} }}, \
         domain: {{ x1 in [-2, 2], x2 in [-2, 2], x3 in [-2, 2] }}, \
         scheme: integral {{ H: [[0, 1, 0], [0, 0, 1]], r: 0.1, rho: 1.5, alpha: 0.5, \
                             input_uncertainty: [{names}] }},"
    )
}

fn beta_b_at(c: &Compiled, x: &[f64]) -> f64 {
    let Design::Integral(d) = &c.design.detail else {
        panic!("not integral")
    };
    let xs: Vec<_> = c.model.states.iter().map(|s| s.id).collect();
    let env = |s| xs.iter().position(|&v| v == s).map(|i| x[i]);
    c.model.arena.eval(d.beta_b, &env).expect("β_b evaluates")
}

/// (pass, rhs) of a check: for `assumption4.1.beta_b` the rhs is max β_b over the domain.
fn check_value(c: &Compiled, id: &str) -> (bool, f64) {
    let r = &c.design.report;
    let ch = r.checks.iter().find(|c| c.id == id).expect(id);
    (ch.pass, ch.rhs)
}

#[test]
fn state_dependent_scalar_delta_b_is_bounded_per_sample() {
    // §4.4's Δb = 0.2 cos e2 written as a term of the plant: β_b(e) = 0.2|cos e2|, not 0.2
    let c = ok(&src1("0.2*cos(x2)*d", "|d| <= 1", "input_uncertainty: [d]"));
    assert!(c.design.report.hard_failures().next().is_none());
    for &x2 in &[-2.0, -1.0, 0.0, 0.4, 1.3, 2.0] {
        let bb = beta_b_at(&c, &[0.3, x2]);
        // ‖Δb‖ at the worst admissible δ = ±1
        let exact = (0.2 * f64::cos(x2)).abs();
        assert!(bb >= exact - 1e-15, "β_b {bb} < ‖Δb‖ {exact} at e2 = {x2}");
        // m = 1: the Frobenius bound is exact, so a 1 % smaller β_b would be violated
        assert!(
            bb * 0.99 < exact || exact < 1e-3,
            "β_b {bb} not tight at {x2}"
        );
    }
    // Assumption 4.1 by interval arithmetic: max β_b = 0.2 (at e2 = 0)
    let (pass, max_bb) = check_value(&c, "assumption4.1.beta_b");
    assert!(pass);
    assert!((max_bb - 0.2).abs() < 1e-12, "max β_b = {max_bb}");
}

#[test]
fn matrix_delta_b_bound_dominates_the_spectral_norm() {
    // B = [0 0; 1 0; 0 1], ΔB = [[d1, 0.5*d2], [0.3*sin(x1)*d2, d1]]
    let plant = "dot(x2) = -x1 - x2 + (1 + d1)*u1 + 0.5*d2*u2, \
                 dot(x3) = -x2 - 2*x3 + 0.3*sin(x1)*d2*u1 + (1 + d1)*u2";
    let c = ok(&src2(plant, "|d1| <= 0.3, |d2| <= 0.4", "d1, d2"));
    assert!(c.design.report.hard_failures().next().is_none());
    let (pass, _) = check_value(&c, "plant.delta_b");
    assert!(pass);
    for &x1 in &[-2.0, -0.7, 0.0, 1.2, 2.0] {
        let bb = beta_b_at(&c, &[x1, 0.1, -0.2]);
        // every vertex of the δ box: ‖ΔB‖₂ ≤ β_b
        let mut worst: f64 = 0.0;
        for d1 in [-0.3, 0.3] {
            for d2 in [-0.4, 0.4] {
                let db =
                    DMatrix::from_row_slice(2, 2, &[d1, 0.5 * d2, 0.3 * f64::sin(x1) * d2, d1]);
                worst = worst.max(db.singular_values().max());
            }
        }
        assert!(bb >= worst, "β_b {bb} < ‖ΔB‖ {worst} at e1 = {x1}");
        // β_b is the Frobenius norm of the entrywise bounds
        let fro = (2.0 * 0.09 + 0.04 + (0.12 * f64::sin(x1)).powi(2)).sqrt();
        assert!((bb - fro).abs() < 1e-12, "{bb} vs {fro}");
    }
    // interval max over e1 ∈ [−2, 2]: √(0.22 + 0.0144) at |sin e1| ≤ 1
    let (_, max_bb) = check_value(&c, "assumption4.1.beta_b");
    assert!(
        (max_bb - (0.22f64 + 0.0144).sqrt()).abs() < 1e-9,
        "{max_bb}"
    );
}

#[test]
fn delta_b_norm_at_least_one_is_an_error() {
    let plant = "dot(x2) = -x1 - x2 + (1 + d1)*u1 + d2*u2, \
                 dot(x3) = -x2 - 2*x3 + (1 + d1)*u2";
    let e = err_of(&src2(plant, "|d1| <= 0.6, |d2| <= 0.6", "d1, d2"));
    assert!(e.contains("Assumption 4.1 needs ‖ΔB‖ ≤ β_b < 1"), "{e}");
    assert!(e.contains("reaches 1.039"), "{e}");
}

#[test]
fn delta_b_not_linear_in_the_terms_is_an_error() {
    let e = err_of(&src1("0.2*d*d", "|d| <= 1", "input_uncertainty: [d]"));
    assert!(e.contains("not linear in the uncertainty terms"), "{e}");
}

#[test]
fn term_outside_b_is_a_structural_error() {
    // d also enters ė1 without u: not B·ΔB·u
    let s = src1("0.2*d", "|d| <= 1", "input_uncertainty: [d]")
        .replace("dot(x1) = x2 +", "dot(x1) = x2 + 0.1*d +");
    let e = err_of(&s);
    assert!(e.contains("plant.delta_b"), "{e}");
}

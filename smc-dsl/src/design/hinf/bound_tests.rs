//! Unit tests of the constant bound of C1C1ᵀ that (3.25) is solved with: C1C1ᵀ itself when C1
//! is constant, the matrix bound W̄ for a state-dependent C1 (Remark 3.1's scalar w̄I only where
//! it is the tighter one), the smallest certified ρ1 each costs, and the refusal of parameter
//! intervals the nominal design would fold away (issue 13, conservatism and false passes).

use crate::design::DesignReport;
use crate::test_support::{derived, err_of, report};

/// A 3-state cascade whose unmatched disturbance enters x11 strongly and x12 weakly:
/// C1 = diag(3·c(x11), 0.1), so C1C1ᵀ is far from a multiple of I.
fn src(c11: &str, rho1: f64, params: &str, a: &str) -> String {
    format!(
        "name: C, sample_time: 0.001, states: [x11, x12, x2], input: u, {params} \
         plant: {{ dot(x11) = x12 + 3*{c11}*eta11, dot(x12) = -{a}*x11 - 4*x12 + x2 + 0.1*eta12, \
                  dot(x2) = x11 + u + eta2 }}, \
         reference: {{ x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) }}, \
         uncertainty: {{ |eta11| <= 1, |eta12| <= 1, |eta2| <= 1 }}, \
         scheme: hinf {{ r1: 0.5, rho1: {rho1}, rho0: 40, delta: 0.5, eps: 1, nu: 0.1 }}, \
         domain: {{ x11 in [-1, 1], x12 in [-pi, pi] }},"
    )
}

fn riccati_statement(r: &DesignReport) -> String {
    r.checks
        .iter()
        .find(|c| c.id == "riccati.3.25")
        .map(|c| c.statement.clone())
        .unwrap_or_default()
}

/// The strong disturbance enters x12 (beside the input's row), the weak one x11.
fn strong_in_x12(c: &str, rho1: f64, params: &str) -> String {
    src("1", rho1, params, "2")
        .replace("3*1*eta11", "0.1*eta11")
        .replace("0.1*eta12", &format!("3*{c}*eta12"))
}

#[test]
fn a_constant_c1_is_used_exactly() {
    // C1C1ᵀ = diag(0.01, 9): Remark 3.1's 9·I needs ρ1 ≥ 4.63, C1C1ᵀ itself ρ1 ≥ 0.874, so the
    // design at ρ1 = 2 was refused before and is certified now
    let r = report(&strong_in_x12("1", 2.0, ""));
    assert!(r.hard_failures().next().is_none());
    let c = r.checks.iter().find(|c| c.id == "riccati.3.25").unwrap();
    assert_eq!(c.kind, crate::CheckKind::Exact);
    assert!(
        riccati_statement(&r).contains("C1C1ᵀ (constant)"),
        "{}",
        c.statement
    );
    let (exact, scalar) = (
        derived(&r, "rho1_min_exact"),
        derived(&r, "rho1_min_scalar"),
    );
    assert!((0.87..0.88).contains(&exact), "{exact}");
    assert!((4.6..4.7).contains(&scalar), "{scalar}");
    assert_eq!(derived(&r, "rho1_min"), exact);
}

#[test]
fn a_state_dependent_c1_gets_a_matrix_bound_that_dominates_it() {
    // C1C1ᵀ = diag(0.01, 9(1 + 0.1 sin x11)²) over x11 ∈ [−1, 1]
    let r = report(&strong_in_x12("(1 + 0.1*sin(x11))", 2.0, ""));
    assert!(r.hard_failures().next().is_none());
    assert!(riccati_statement(&r).contains("matrix bound"));
    let w = |i: usize, j: usize| derived(&r, &format!("W_bar[{i}][{j}]"));
    let wbar = nalgebra::dmatrix![w(1, 1), w(1, 2); w(2, 1), w(2, 2)];
    for k in 0..=2000 {
        let x11 = -1.0 + k as f64 * 1e-3;
        let c = 3.0 * (1.0 + 0.1 * f64::sin(x11));
        let wx = nalgebra::dmatrix![0.01, 0.0; 0.0, c * c];
        let gap = (&wbar - wx).symmetric_eigenvalues().min();
        assert!(gap >= 0.0, "W̄ − C1C1ᵀ has λmin {gap} at x11 = {x11}");
    }
    // tight: the weak row keeps its 0.01, the strong one its maximum 9·(1 + 0.1 sin 1)²
    assert!(w(1, 1) < 0.0101, "{}", w(1, 1));
    let top = (3.0 * (1.0 + 0.1 * f64::sin(1.0))).powi(2);
    assert!(w(2, 2) >= top && w(2, 2) < top * 1.001, "{}", w(2, 2));
    let (matrix, scalar) = (
        derived(&r, "rho1_min_matrix"),
        derived(&r, "rho1_min_scalar"),
    );
    assert!(matrix < 1.0 && scalar > 5.0, "{matrix} {scalar}");
}

#[test]
fn an_infeasible_rho1_names_the_smallest_certified_one() {
    let e = err_of(&strong_in_x12("1", 0.5, ""));
    assert!(
        e.contains("the smallest ρ1 with a certified P for r1 = 0.5 is 0.87"),
        "{e}"
    );
    assert!(
        e.contains("LMI (X = P⁻¹) bisection certifies from ρ1 = 0.87"),
        "{e}"
    );
}

#[test]
fn a_parameter_interval_is_refused_not_folded() {
    // before: `a` ∈ [1, 3] was replaced by 2 in G1 and in u_c, and every check passed
    let e = err_of(&src("1", 5.0, "params: { a = 2 +- 50% },", "a"));
    assert!(
        e.contains("scheme `hinf` designs for the nominal plant"),
        "{e}"
    );
    assert!(
        e.contains("parameter `a` ∈ [1, 3]") && e.contains("`a = 2`"),
        "{e}"
    );
    // a point value is the nominal plant
    report(&src("1", 5.0, "params: { a = 2 },", "a"));
}

//! Unit tests of the nonlinear-f1 `hinf` design: the Jacobian hull, the vertex LMI and its
//! certificate, the reference-in-domain check, ζ with f1(x1d, t), and the errors.

use crate::design::common::riccati::lmi::{riccati_residual, RiccatiPoint};
use crate::design::Design;
use crate::test_support::{derived, err_of};
use crate::{compile_str, CodegenOptions};
use nalgebra::dmatrix;

fn src(plant1: &str, reference: &str, domain: &str) -> String {
    format!(
        "name: C, sample_time: 0.001, states: [x11, x12, x2], input: u, \
         plant: {{ {plant1}, dot(x2) = x11*sin(x2) + (1 + db2)*(u + eta2) }}, \
         reference: {{ {reference} }}, \
         uncertainty: {{ |eta11| <= 1, |eta12| <= 1, |db2| <= 0.2, |eta2| <= 1 }}, \
         scheme: hinf {{ r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 }}, \
         domain: {{ {domain} }},"
    )
}

const CUBIC: &str = "dot(x11) = x12 - x11^3 + eta11, dot(x12) = -2*x11 - 4*x12 + x2 + eta12";
const CUBIC_REF: &str = "x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) + (0.2*sin(pi*t))^3";

#[test]
fn cubic_f1_is_certified_at_every_point_of_the_hull() {
    let s = src(
        CUBIC,
        CUBIC_REF,
        "x11 in [-1, 1], x12 in [-2, 2], t in [0, 30]",
    );
    let c = compile_str(&s, CodegenOptions::default()).expect("compiles");
    let Design::Hinf(d) = &c.design.detail else {
        panic!("not hinf")
    };
    assert!(c.design.report.hard_failures().next().is_none());
    assert_eq!(derived(&c.design.report, "jacobian_vertices"), 2.0);
    assert!((derived(&c.design.report, "dF1[1][1]_lo") + 3.0).abs() < 1e-9);
    // the vertex certificate holds at G(x11) = [[1 − 3x11², …]] for every x11 in the domain,
    // not only at the two vertices (affine in G, so this is the claim the design makes)
    for k in 0..=40 {
        let x11 = -1.0 + 2.0 * f64::from(k) / 40.0;
        let g = dmatrix![-3.0 * x11 * x11, 1.0; -2.0, -4.0];
        let pt = RiccatiPoint {
            g,
            b: dmatrix![0.0; 1.0],
            r: 0.1,
            w: dmatrix![1.0, 0.0; 0.0, 1.0],
        };
        let lam = riccati_residual(&d.p, &pt, 1.8)
            .symmetric_eigenvalues()
            .max();
        assert!(lam < 0.0, "(3.25) fails at x11 = {x11}: λmax = {lam}");
    }
    // a P designed for the linear part alone (G11 = 0) is not what we got: the hull mattered
    let chk = |id: &str| {
        c.design
            .report
            .checks
            .iter()
            .find(|c| c.id == id)
            .unwrap_or_else(|| panic!("no check {id}"))
            .clone()
    };
    assert!(chk("ass3.4.reference_in_domain").pass);
    assert!(chk("riccati.3.25").statement.contains("2 vertices"));
    // ζ uses f1(x1d, t): the residual (I − B1B1⁺)(f1(x1d) − ẋ1d) is exactly zero
    assert!(chk("ass3.4.zeta").pass);
}

#[test]
fn reference_outside_the_domain_fails_the_check() {
    // x11d = 0.2 sin(πt) leaves x11 ∈ [0, 1]: the segment x1d → x1 is not in the box
    let msg = err_of(&src(CUBIC, CUBIC_REF, "x11 in [0, 1], x12 in [-2, 2]"));
    assert!(
        msg.contains("ass3.4.reference_in_domain") && msg.contains("lhs = -0.2000"),
        "{msg}"
    );
    assert!(msg.contains("widen `domain`"), "{msg}");
}

#[test]
fn reference_not_compatible_with_the_cubic_term_is_an_error() {
    // x12d without the x11d³ term: f1(x1d) − ẋ1d ∉ range(B1)
    let s = src(
        CUBIC,
        "x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t)",
        "x11 in [-1, 1], x12 in [-2, 2]",
    );
    let msg = match compile_str(&s, CodegenOptions::default()) {
        Ok(c) => c
            .design
            .report
            .hard_failures()
            .map(|c| c.id.clone())
            .collect::<Vec<_>>()
            .join(","),
        Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
    };
    assert!(msg.contains("3.4") || msg.contains("zeta"), "{msg}");
}

#[test]
fn too_many_state_dependent_entries_is_a_spanned_error() {
    // x11·x12·x13 in every x1 row: all nine entries of ∂f1/∂x1 depend on the state (2⁹ > 2⁸)
    let s = "name: C, sample_time: 0.001, states: [x11, x12, x13, x2], input: u, plant: { \
             dot(x11) = x12 + x11*x12*x13 + eta11, dot(x12) = x13 + x11*x12*x13, \
             dot(x13) = -x11 - x12 - x13 + x11*x12*x13 + x2, dot(x2) = u }, \
             reference: { x11 = 0, x12 = 0, x13 = 0 }, uncertainty: { |eta11| <= 1 }, \
             scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 }, \
             domain: { x11 in [-1, 1], x12 in [-1, 1], x13 in [-1, 1] },";
    let msg = err_of(s);
    assert!(
        msg.contains("9 state-dependent entries") && msg.contains("at most 8"),
        "{msg}"
    );
}

#[test]
fn nonlinear_f1_with_a_schedule_is_refused() {
    let s = src(CUBIC, CUBIC_REF, "x11 in [-1, 1], x12 in [-2, 2]")
        .replace("r1: 0.1,", "r1: 0.1, schedule: x11,");
    let msg = err_of(&s);
    assert!(
        msg.contains("not implemented") && msg.contains("schedule"),
        "{msg}"
    );
}

#[test]
fn jacobian_without_a_domain_says_what_to_declare() {
    let msg = err_of(&src(CUBIC, CUBIC_REF, "x12 in [-2, 2]"));
    assert!(msg.contains("domain"), "{msg}");
}

const PHI_PLANT: &str = "dot(x11) = x12 + eta11, dot(x12) = -2*x11 - 4*x12 + x2 + x2^3/3 + eta12";
const EX1_REF: &str = "x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t)";
const PHI_DOMAIN: &str = "x11 in [-pi, pi], x12 in [-pi, pi], x2 in [-5, 5]";

fn with_phi(plant1: &str, phi: &str, domain: &str) -> String {
    src(plant1, EX1_REF, domain).replace("nu: 0.1 }", &format!("nu: 0.1, phi: {phi} }}"))
}

#[test]
fn phi_gives_b1_gamma_and_the_laws() {
    let c = compile_str(
        &with_phi(PHI_PLANT, "x2 + x2^3/3", PHI_DOMAIN),
        CodegenOptions::default(),
    )
    .expect("compiles");
    let Design::Hinf(d) = &c.design.detail else {
        panic!("not hinf")
    };
    assert!(c.design.report.hard_failures().next().is_none());
    assert_eq!(d.cascade.b1, dmatrix![0.0; 1.0]);
    let law = |n: &str| {
        c.design
            .report
            .laws
            .iter()
            .find(|l| l.0 == n)
            .map(|l| l.1.clone())
            .unwrap_or_default()
    };
    // σ carries φ(x2); u_c divides by Γ = 1 + x2² and has (D_x2φ)f2 = (1 + x2²)x11 sin x2
    assert!(law("sigma").contains("x2^3"), "{}", law("sigma"));
    assert!(law("u_c").contains("/(x2^2 + 1)"), "{}", law("u_c"));
    assert!(
        law("u_c").contains("x11*sin(x2)*(x2^2 + 1)"),
        "{}",
        law("u_c")
    );
}

#[test]
fn phi_errors_name_the_construct() {
    let m = err_of(&with_phi(PHI_PLANT, "x2 + x11", PHI_DOMAIN));
    assert!(m.contains("range-space state `x2` only"), "{m}");
    let m = err_of(&with_phi(PHI_PLANT, "x2 + x2^3", PHI_DOMAIN));
    assert!(m.contains("is not constant") && m.contains("phi"), "{m}");
    let m = err_of(&with_phi(
        "dot(x11) = x12 + eta11, dot(x12) = -2*x11 - 4*x12 + x2^2 - x2 + eta12",
        "x2^2 - x2",
        PHI_DOMAIN,
    ));
    assert!(
        m.contains("phi.invertible") && m.contains("ass3.3.gamma"),
        "{m}"
    );
    let m = err_of(&with_phi(
        PHI_PLANT,
        "x2 + x2^3/3",
        "x11 in [-pi, pi], x12 in [-pi, pi]",
    ));
    assert!(m.contains("declare `domain: { x2 in [lo, hi] }`"), "{m}");
}

#[test]
fn reference_model_is_checked_on_samples() {
    // ẋ11d = x12d − x11d³ is what Assumption 3.4 asks of the x11 row; the check is RK4-sampled
    let s = src(CUBIC, CUBIC_REF, "x11 in [-1, 1], x12 in [-2, 2]").replace(
        &format!("reference: {{ {CUBIC_REF} }}"),
        "reference: model { dot(x11d) = x12d - x11d^3, dot(x12d) = -x11d, dot(x2d) = 0 } \
         with { x11d(0) = 0, x12d(0) = 0.5, x2d(0) = 0 }",
    );
    let c = compile_str(&s, CodegenOptions::default()).expect("compiles");
    let chk = c
        .design
        .report
        .checks
        .iter()
        .find(|c| c.id == "ass3.4.reference_in_domain")
        .expect("check")
        .clone();
    assert!(chk.pass, "{chk:?}");
    assert_eq!(chk.kind, crate::design::CheckKind::Sampled);
    // |x11d| stays below 1 (the oscillator is damped by x11d³), so the margin is in (0, 1)
    assert!(chk.lhs > 0.0 && chk.lhs < 1.0, "{}", chk.lhs);
}

const B1_PLANT: &str =
    "dot(x11) = x12 + eta11, dot(x12) = -2*x11 - 4*x12 + (1 + 0.2*sin(x11))*x2 + eta12";

#[test]
fn state_dependent_b1_is_certified_for_every_b1_in_the_domain() {
    let c = compile_str(
        &src(B1_PLANT, EX1_REF, "x11 in [-pi, pi], x12 in [-pi, pi]"),
        CodegenOptions::default(),
    )
    .expect("compiles");
    let Design::Hinf(d) = &c.design.detail else {
        panic!("not hinf")
    };
    assert!(c.design.report.hard_failures().next().is_none());
    // (3.25) with the true B1(x11) = [0, 1 + 0.2 sin x11]ᵀ and C1C1ᵀ = I, on a grid of x11
    for k in 0..=64 {
        let x11 = -std::f64::consts::PI + std::f64::consts::TAU * f64::from(k) / 64.0;
        let pt = RiccatiPoint {
            g: dmatrix![0.0, 1.0; -2.0, -4.0],
            b: dmatrix![0.0; 1.0 + 0.2 * x11.sin()],
            r: 0.1,
            w: dmatrix![1.0, 0.0; 0.0, 1.0],
        };
        let lam = riccati_residual(&d.p, &pt, 1.8)
            .symmetric_eigenvalues()
            .max();
        assert!(lam < 0.0, "(3.25) fails at x11 = {x11}: λmax = {lam}");
    }
    // σ1 = B1(x11)ᵀP e1/r1 + ζ(x11, t): the law carries sin(x11)
    let sigma = &c
        .design
        .report
        .laws
        .iter()
        .find(|l| l.0 == "sigma")
        .expect("σ")
        .1;
    assert!(sigma.contains("sin(x11)"), "{sigma}");
}

#[test]
fn b1_vanishing_in_the_domain_fails_the_rank_check() {
    let plant = "dot(x11) = x12 + eta11, dot(x12) = -2*x11 - 4*x12 + sin(x11)*x2 + eta12";
    let m = err_of(&src(plant, EX1_REF, "x11 in [-pi, pi], x12 in [-pi, pi]"));
    assert!(m.contains("ass3.4.b1_rank") || m.contains("(3.25)"), "{m}");
}

/// Found by the soundness harness: without a `t` box the Jacobian hull ranges over t ≥ 0, but
/// Assumption 3.4's reference check covered [0, 1000] only; x11d → 1.1 leaves x11 ∈ [−1, 1] at
/// t ≈ 2300, and the check passed.
#[test]
fn the_reference_check_covers_the_time_after_the_horizon() {
    let drift = "x11 = 0.2*sin(pi*t) + 0.9*t/(t + 300), \
                 x12 = 0.2*pi*cos(pi*t) + 270/(t + 300)^2 + (0.2*sin(pi*t) + 0.9*t/(t + 300))^3";
    let e = err_of(&src(CUBIC, drift, "x11 in [-1, 1], x12 in [-2, 2]"));
    assert!(e.contains("ass3.4.reference_in_domain"), "{e}");
    // with a t box the horizon is the box, and the reference stays inside there
    let boxed = src(
        CUBIC,
        drift,
        "x11 in [-1, 1], x12 in [-2, 2], t in [0, 100]",
    );
    assert!(compile_str(&boxed, CodegenOptions::default()).is_ok());
}

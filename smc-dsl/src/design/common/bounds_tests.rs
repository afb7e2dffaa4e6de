//! Regression tests of issue 13's false passes 1–4 and 7: each description passed before the
//! shared bounds (domain × parameter box × t) and the reference-in-domain check.

use crate::design::CheckKind;
use crate::test_support::{derived, err_of, report};

fn filtering(plant: &str, params: &str, unc: &str, beta_k: f64) -> String {
    format!(
        "name: F, sample_time: 0.001, states: [x1, x2], input: u, params: {{ {params} }}, \
         plant: {{ dot(x1) = x2, dot(x2) = {plant} }}, reference: {{ x1 = 0.2*sin(t) }}, \
         uncertainty: {{ {unc} }}, surface: sigma = e2 + 2*e1, \
         domain: {{ x1 in [-1, 1], x2 in [-1, 1] }}, \
         scheme: closed_loop_filtering {{ lpf1: {{ tau: 0.1 }}, lpf2: none, beta_k: {beta_k} }},"
    )
}

/// Issue 13 item 1: β0 was the first uncertainty's bound without its coefficient (15, not 150).
#[test]
fn filtering_beta0_counts_the_coefficient() {
    let r = report(&filtering(
        "a + u + 10*eta",
        "a = 0",
        "|eta| <= 15, |dot(eta)| <= 1",
        200.0,
    ));
    assert_eq!(derived(&r, "beta0"), 150.0);
    assert_eq!(derived(&r, "beta_d"), 10.0);
    let e = err_of(&filtering(
        "a + u + 10*eta",
        "a = 0",
        "|eta| <= 15, |dot(eta)| <= 1",
        20.0,
    ));
    assert!(e.contains("thm2.1.alpha"), "{e}");
}

/// Issue 13 item 1: a second declared uncertainty was ignored.
#[test]
fn filtering_beta0_counts_every_uncertainty() {
    let unc = "|eta| <= 15, |dot(eta)| <= 1, |w| <= 1000, |dot(w)| <= 2";
    let e = err_of(&filtering("u + eta + w", "a = 0", unc, 20.0));
    assert!(e.contains("thm2.1.alpha"), "{e}");
    let r = report(&filtering("u + eta + w", "a = 0", unc, 2000.0));
    assert_eq!(derived(&r, "beta0"), 1015.0);
    assert_eq!(derived(&r, "beta_d"), 3.0);
}

/// Issue 13 item 2: ρ_min (hence t_r and the recovery bounds) came from the nominal b.
#[test]
fn filtering_rho_over_the_parameter_box() {
    let s = "name: F, sample_time: 0.001, states: [x1], input: u, params: { b = 1 +- 40% }, \
             plant: { dot(x1) = b*(u + eta) }, reference: { x1 = 0.2*sin(t) }, \
             uncertainty: { |eta| <= 1, |dot(eta)| <= 1 }, surface: sigma = e1, \
             domain: { x1 in [-1, 1] }, \
             scheme: closed_loop_filtering { lpf1: { tau: 0.1 }, lpf2: none, beta_k: 5 },";
    let r = report(s);
    let rho_min = derived(&r, "rho_min");
    assert!((rho_min - 0.6).abs() < 1e-9, "{rho_min}");
    let c = r
        .checks
        .iter()
        .find(|c| c.id == "control.rho")
        .expect("control.rho");
    assert_eq!(c.kind, CheckKind::Interval);
    // u_c(b̂) − u_c(b) = ẋ1d·(1/b − 1/b̂): β0 = 1 + 0.2·(1/0.6 − 1)
    let b0 = derived(&r, "beta0");
    assert!((b0 - (1.0 + 0.2 * (1.0 / 0.6 - 1.0))).abs() < 1e-6, "{b0}");
    // an interval a in the drift: the compensation error a·x1 enters β0 (x1 ∈ [-1, 1]: 0.5)
    let r = report(&filtering(
        "a*x1 + u + eta",
        "a = 1 in [0.5, 1.5]",
        "|eta| <= 1, |dot(eta)| <= 1",
        5.0,
    ));
    let b0 = derived(&r, "beta0");
    assert!((1.5..1.5 + 1e-6).contains(&b0), "{b0}");
    let g = r
        .checks
        .iter()
        .find(|c| c.id == "thm2.1.gamma1")
        .expect("gamma1");
    assert_eq!(g.kind, CheckKind::Interval);
}

fn pendulum(k: f64, params: &str) -> String {
    format!(
        "name: P, sample_time: 0.001, states: [x1, x2], input: u, params: {{ {params} }}, \
         plant: {{ dot(x1) = x2, dot(x2) = (g0/l)*sin(x1) + u/l + eta }}, \
         reference: {{ x1 = 0.1*sin(t) }}, uncertainty: {{ |eta| <= 2 }}, \
         surface: sigma = e2 + e1, domain: {{ x1 in [-1, 1], x2 in [-1, 1] }}, \
         scheme: classic {{ k: {k}, switching: sign }},"
    )
}

/// Issue 13 item 3: `classic` folded l ∈ [0.45, 0.55] to 0.5 and passed k = 1.05 (β = 1).
#[test]
fn classic_covers_the_parameter_box() {
    let e = err_of(&pendulum(1.05, "g0 = 9.81, l = 0.5 +- 10%"));
    assert!(e.contains("reaching.gain") && e.contains("rhs = "), "{e}");
    // the smallest passing k is the reported β: |η|·l ≤ 1.1 plus (l − l̂)·(x2 + ẋ1d … )
    let r = report(&pendulum(3.0, "g0 = 9.81, l = 0.5 +- 10%"));
    let beta = derived(&r, "beta");
    assert!(beta > 1.1 && beta < 3.0, "{beta}");
    let c = r
        .checks
        .iter()
        .find(|c| c.id == "reaching.gain")
        .expect("reaching.gain");
    assert_eq!(c.kind, CheckKind::Interval);
    // without the interval the old number stands, exactly
    let r = report(&pendulum(1.05, "g0 = 9.81, l = 0.5"));
    assert_eq!(derived(&r, "beta"), 1.0);
    assert!(r.checks.iter().all(|c| c.kind == CheckKind::Exact
        || c.id == "reference.in_domain"
        || c.id == "program.defined"));
}

/// Issue 13 item 4: an input gain of unfixed sign passed `control.rho` from the nominal b = 1.
#[test]
fn classic_input_gain_of_unfixed_sign_is_a_hard_error() {
    let s = "name: B, sample_time: 0.001, states: [x1, x2], input: u, params: { b in [-1, 2] }, \
             plant: { dot(x1) = x2, dot(x2) = b*u + eta }, reference: { x1 = 0 }, \
             uncertainty: { |eta| <= 1 }, surface: sigma = e2 + e1, \
             scheme: classic { k: 5, switching: sign },";
    let e = err_of(s);
    assert!(
        e.contains("control.rho") && e.contains("scheme: nussbaum"),
        "{e}"
    );
    let e = err_of(&s.replace("[-1, 2]", "[-2, -1]"));
    assert!(
        e.contains("control.rho") && e.contains("opposite sign"),
        "{e}"
    );
}

/// Issue 13 item 7: a reference outside the domain passed `classic`.
#[test]
fn classic_reference_leaving_the_domain_fails() {
    let s = |r: &str| {
        format!(
            "name: R, sample_time: 0.001, states: [x1, x2], input: u, \
             plant: {{ dot(x1) = x2, dot(x2) = u + eta }}, reference: {{ {r} }}, \
             uncertainty: {{ |eta| <= 1 + x1^2 }}, surface: sigma = e2 + e1, \
             domain: {{ x1 in [-0.5, 0.5], x2 in [-4, 4], t in [0, 10] }}, \
             scheme: classic {{ k: 5, switching: sign }},"
        )
    };
    let e = err_of(&s("x1 = 1.5*sin(2*t)"));
    assert!(
        e.contains("reference.in_domain") && e.contains("widen `domain`"),
        "{e}"
    );
    let r = report(&s("x1 = 0.4*sin(2*t)"));
    let c = r
        .checks
        .iter()
        .find(|c| c.id == "reference.in_domain")
        .expect("check");
    assert!(c.pass && c.kind == CheckKind::Interval, "{c:?}");
    // the derived x2d = 3 cos(2t) leaves x2 ∈ [-2, 2]
    let e = err_of(&s("x1 = 0.4*sin(2*t)").replace("x2 in [-4, 4]", "x2 in [-0.5, 0.5]"));
    assert!(
        e.contains("reference.in_domain") && e.contains("x2d"),
        "{e}"
    );
}

/// Soft findings reach a macro user: the expansion uses a `#[deprecated]` item per finding.
#[test]
fn soft_findings_expand_to_deprecated_uses() {
    let s = "name: S, sample_time: 0.05, states: [x1, x2], input: u, \
             plant: { dot(x1) = x2, dot(x2) = u + eta }, reference: { x1 = 0 }, \
             uncertainty: { |eta| <= 1, |dot(eta)| <= 1 }, surface: sigma = e2 + e1, \
             scheme: closed_loop_filtering { lpf1: { tau: 0.1 }, lpf2: none, beta_k: 2 },";
    let r = report(s);
    assert!(r.checks.iter().any(|c| c.id == "remark2.4.tau1" && !c.pass));
    let out = crate::expand(s.parse().expect("tokens")).to_string();
    assert!(
        out.contains("deprecated") && out.contains("smc: remark2.4.tau1:"),
        "{out}"
    );
    let quiet = s.replace("0.05", "0.001");
    let out = crate::expand(quiet.parse().expect("tokens")).to_string();
    assert!(!out.contains("deprecated"));
}

/// Issue 13, also found: a matched disturbance through a state-dependent input gain was refused
/// as "not matched"; its coefficient c(x) = 1/b(x) in σ̇/ρ is bounded over the domain instead.
#[test]
fn classic_matched_through_a_state_dependent_input_gain() {
    let s = |plant: &str, k: f64| {
        format!(
            "name: S, sample_time: 0.001, states: [x1, x2], input: u, \
             plant: {{ dot(x1) = x2, dot(x2) = {plant} }}, reference: {{ x1 = 0.2*sin(t) }}, \
             uncertainty: {{ |eta| <= 1 }}, surface: sigma = e2 + 2*e1, \
             domain: {{ x1 in [-1, 1], x2 in [-1, 1] }}, scheme: classic {{ k: {k}, switching: sign }},"
        )
    };
    // η beside the gain: β = sup |η/b(x)| = 1/(1 − 0.5 sin 1)
    let r = report(&s("-x1 + (1 + 0.5*sin(x1))*u + eta", 3.0));
    let exact = 1.0 / (1.0 - 0.5 * f64::sin(1.0));
    let beta = derived(&r, "beta");
    assert!(
        beta >= exact && beta < exact * (1.0 + 1e-6),
        "{beta} vs {exact}"
    );
    let e = err_of(&s("-x1 + (1 + 0.5*sin(x1))*u + eta", 1.7));
    assert!(e.contains("reaching.gain"), "{e}");
    // η through the gain: β = 1
    let r = report(&s("-x1 + (1 + 0.5*sin(x1))*(u + eta)", 1.05));
    assert!((derived(&r, "beta") - 1.0).abs() < 1e-9);
    // still refused: η in a row without the input (the chain form says so first)
    let e = err_of(
        &s("-x1 + (1 + 0.5*sin(x1))*u", 3.0).replace("dot(x1) = x2", "dot(x1) = x2 + sin(x1)*eta"),
    );
    assert!(e.contains("not a chain of integrators"), "{e}");
}

//! The controllers of `ui/shared/controllers.rs` expanded inside this crate under
//! `#![deny(clippy::all, unused_qualifications)]`: `cargo clippy -p smc-tests --all-targets -- -D
//! warnings` (run by CI) lints the generated code; the test checks that it also runs.
#![deny(warnings, clippy::all, unused_qualifications)]

include!("../../ui/shared/controllers.rs");

#[test]
fn expanded_controllers_run() {
    assert!(exercise().is_finite());
    assert!(LintSign::REPORT.hard_checks_pass());
    assert!(LintNew3::REPORT.hard_checks_pass());
    assert!(LintIsmc2::REPORT.hard_checks_pass());
    assert!(LintIsmc2::REPORT.check("bound.c").is_some_and(|c| c.pass));
}

// The chapter-5 Nussbaum controller (one state, an adaptive gain in the struct), f32 and f64,
// linted here under the same `deny` (not in `ui/shared`, which the trybuild pass case shares).
smc_macros::controller! {
    name: LintNussbaum32,
    scalar: f32,
    sample_time: 1e-3,
    states: [x1],
    input: u,
    params: { b in [-2, 2] },
    plant: { dot(x1) = eta + b*u },
    reference: { x1 = 0.2 + 0.2*sin(pi*t)^2 },
    uncertainty: { |eta| <= 2*x1^2 },
    surface: sigma = -e1,
    scheme: nussbaum { eps: 0.5, k0: 2 },
    simulate: { x0: [0.5], eta: 2*x1^2*sin(pi*t), b: -1 },
}

smc_macros::controller! {
    name: LintNussbaum64,
    scalar: f64,
    sample_time: 1e-3,
    states: [x1, x2],
    input: u,
    params: { b in [-3, 3] },
    plant: { dot(x1) = x2, dot(x2) = eta + b*u },
    reference: { x1 = sin(t) },
    uncertainty: { |eta| <= 1 },
    surface: sigma = 2*e2 + 3*e1,
    scheme: nussbaum { eps: 0.2, v: exp(k^2)*cos(pi*k/2) },
}

#[test]
fn expanded_nussbaum_controllers_run() {
    let mut a = LintNussbaum32::new();
    let o = a.step(0.0, &[0.5]);
    assert!(!o.fault && o.k == 2.0 && (o.v - 4.0 * 2.0f32.cos()).abs() < 1e-5);
    assert!(a.gain() != 2.0, "k adapts after the first sample");
    let mut b = LintNussbaum64::new();
    let o = b.step(0.0, &[0.1, 0.0]);
    // k(0) = 0: v(0) = 1 for exp(k²)cos(πk/2)
    assert!(!o.fault && o.v == 1.0 && o.u == o.z);
    assert!(LintNussbaum64::REPORT
        .check("def5.1.limsup")
        .is_some_and(|c| c.pass && c.kind == smc_runtime::report::CheckKind::Sampled));
}

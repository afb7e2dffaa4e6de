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

// A user's names are the user's: upper-case parameters and states (the thesis' I1, I2, a state
// `X`) become bindings, fields and accessors of the generated code, which must still compile
// warning-free under `deny(warnings)` (the `non_snake_case` lint), in the robot and the
// state-space form.
smc_macros::controller! {
    name: LintRobotUpper,
    scalar: f64,
    sample_time: 1e-3,
    params: { M1 = 1, I1 = 0.2 in [0.1, 0.3], L = 0.5, G = 9.8 },
    robot: {
        q: [Q], dq: [DQ], inputs: [U],
        M: [[I1 + M1*L^2]],
        C: [[0]],
        g: [M1*G*L*cos(Q)],
        saturation: [100],
    },
    reference: { Q = 0.5*sin(t) },
    scheme: robot_classic { lambda: [5], eps: [1], switching: sat { phi: [0.1] } },
}

smc_macros::controller! {
    name: LintStateUpper,
    scalar: f32,
    sample_time: 1e-3,
    states: [X, V],
    input: U,
    params: { K = 2 },
    plant: { dot(X) = V, dot(V) = -K*X + U + eta },
    reference: { X = sin(t) },
    uncertainty: { |eta| <= 1 },
    surface: sigma = e2 + 2*e1,
    scheme: classic { k: 2, switching: sat { alpha: 0.1 } },
}

#[test]
fn controllers_with_upper_case_names_compile_warning_free_and_run() {
    let mut r = LintRobotUpper::new();
    let o = r.step(0.0, &[0.1], &[0.0]);
    assert!(!o.fault && o.u.iter().all(|u| u.is_finite()));
    let mut s = LintStateUpper::new();
    let o = s.step(0.0, &[0.1, 0.0]);
    assert!(!o.fault && o.u.is_finite());
}

// A disturbance torque with a state-dependent bound (issue 13: the robot form takes an
// `uncertainty`), in f32, gain-shaped: the bound's code is generated warning-free too.
smc_macros::controller! {
    name: LintRobotDisturbed,
    scalar: f32,
    sample_time: 1e-3,
    params: { m1 = 1, l1 = 0.5, g0 = 9.8 },
    robot: {
        q: [q1], dq: [dq1], inputs: [u1],
        M: [[m1*l1^2]], C: [[0]], g: [m1*g0*l1*cos(q1)],
        disturbance: [0.5*Dist],
        saturation: [100],
    },
    uncertainty: { |Dist| <= 2*(1 + q1^2), |dot(Dist)| <= 10 },
    reference: { q1 = 0.5*sin(t) },
    scheme: gain_shaped { lambda: [5], eps: [1], T1: [0.1], T2: [0.1], alpha: 1.1, rho: [1] },
}

#[test]
fn a_disturbed_robot_compiles_warning_free_and_takes_the_bound_per_sample() {
    let mut r = LintRobotDisturbed::new();
    // reaching gain (7.9): k = 0.5·2·(1 + q1²) + ε at q1 = 1, r̄ = 0
    let o = r.step(0.0, &[1.0], &[0.0]);
    assert!(!o.fault && (o.k[0] - 3.0).abs() < 1e-5, "{:?}", o.k);
}

// Chapter 9 (issue 14): unmodelled blocks with a simulation truth, f32 — the augmented
// `sim_plant`, `sim_measure` and the chapter-9 report are generated warning-free too.
smc_macros::controller! {
    name: LintUnmodelled,
    scalar: f32,
    sample_time: 1e-3,
    states: [Pos, Vel],
    input: u,
    params: { J = 0.06, L = 0.0116 +- 10%, R = 2.215, tau1 = 0.01 +- 10% },
    plant: { dot(Pos) = Vel, dot(Vel) = (-0.255*Pos - 0.075*Vel + u + eta)/J },
    uncertainty: { |eta| <= 0.5 },
    reference: { Pos = 2 },
    surface: sigma = e2 + 6*e1,
    domain: { Pos in [0, 4], Vel in [-10, 10] },
    unmodelled: { actuator: tf([1], [L, R]), sensors: { Pos: lag { tau: tau1 } },
                  delay: sampling, limit_cycles: report },
    scheme: classic { k: 5.3, compensation: none, switching: sat { alpha: 0.5 } },
    simulate: { x0: [1, -1], eta: 0, t_end: 1, L: 0.012 },
}

#[test]
#[allow(deprecated)] // the soft finding a `limit_cycles: report` design may carry
fn an_unmodelled_truth_compiles_warning_free_and_measures_through_its_sensor() {
    // truth: [Pos, Vel, actuator current, sensor state]; the controller reads the sensor's Pos
    let x = [1.0, -1.0, 0.3, 0.7];
    assert_eq!(LintUnmodelled::sim_measure(&x), [0.7, -1.0]);
    let dx = LintUnmodelled::sim_plant(0.0, &x, 2.0);
    // the torque is the actuator's output (k_t = 1): J·dVel = −0.255·1 + 0.075 + 0.3
    assert!(
        (dx[1] - (-0.255 + 0.075 + 0.3) / 0.06).abs() < 1e-12,
        "{dx:?}"
    );
    assert!(LintUnmodelled::REPORT.check("df.no_limit_cycle").is_some());
}

//! Disturbance torques in the robot form (issue 13: "the robot form refuses an `uncertainty`
//! (a disturbance torque) although (7.1) has one"): M q̈ + C q̇ + g = ψ(u) + τ_d with
//! `robot: { …, disturbance: [d1, 0.5*d2] }` and `uncertainty: { |d1| <= …, |dot(d1)| <= … }`.
//! The bounds of τ_d add to those of η = E r̃ in the reaching gain (7.9) and in Γ1 of (7.20); the
//! closed loop with the disturbance at its bound stays in sliding mode, and the same loop with a
//! design that under-declares the bound does not.

use crate::cli_common::{scratch, smc, write};
use smc_dsl::interp::Interpreter;
use smc_dsl::{compile_str, CodegenOptions};

/// A two-link arm with exact parameters (r̄ = 0: every gain beyond ε comes from the disturbance),
/// a disturbance torque on each joint and `scheme`.
fn arm(bounds: &str, scheme: &str, simulate: &str) -> String {
    format!(
        "name: ArmDisturbed, sample_time: 1e-3,
         params: {{ m1 = 4, m2 = 3, l1 = 0.5, l2 = 0.5, lc1 = 0.3, lc2 = 0.25, I1 = 0.4, I2 = 0.25, g0 = 9.8 }},
         robot: planar_revolute {{ links: 2, m: [m1, m2], l: [l1, l2], lc: [lc1, lc2], I: [I1, I2],
                                   gravity: g0, saturation: [300, 300], disturbance: [d1, 0.5*d2] }},
         uncertainty: {{ {bounds} }},
         reference: {{ q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) }},
         scheme: {scheme},
         {simulate}"
    )
}

const GAIN_SHAPED: &str = "gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1], alpha: 1.1, rho: [1, 1] }";
const CLASSIC: &str = "robot_classic { lambda: [5, 5], eps: [1, 1], switching: sign }";

/// k and Γ1 of the first sample at (q, q̇) = (`q`, 0), t = 0 (the reaching phase).
fn first_sample(src: &str, q: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
    let c = compile_str(src, CodegenOptions::default()).expect("compiles");
    let mut ip = Interpreter::new(&c).expect("an interpreter");
    let out = ip.step_robot(0.0, &q, &[0.0, 0.0]).expect("evaluates");
    assert!(!out.fault);
    (out.k.to_vec(), out.gamma1.to_vec())
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
}

#[test]
fn the_disturbance_bounds_enter_the_reaching_gain_and_gamma1() {
    let bounds = "|d1| <= 20, |dot(d1)| <= 200, |d2| <= 10, |dot(d2)| <= 100";
    let (k, g1) = first_sample(&arm(bounds, GAIN_SHAPED, ""), [0.0, 0.0]);
    // (7.9): k_i = β_d,i + ε_i with β_d = (20, 0.5·10); (7.20): Γ1 = α β_d + T1 β_ḋ + ρ
    assert!(close(&k, &[21.0, 6.0]), "k = {k:?}");
    assert!(
        close(
            &g1,
            &[1.1 * 20.0 + 0.1 * 200.0 + 1.0, 1.1 * 5.0 + 0.1 * 50.0 + 1.0]
        ),
        "Γ1 = {g1:?}"
    );
    // the conventional law needs no rate bound, and takes the same reaching gain
    let (k, _) = first_sample(&arm("|d1| <= 20, |d2| <= 10", CLASSIC, ""), [0.0, 0.0]);
    assert!(close(&k, &[21.0, 6.0]), "k = {k:?}");
    // a state-dependent bound is evaluated per sample: at q1 = 0.5, 20·(1 + 0.25) + 1
    let state = "|d1| <= 20*(1 + q1^2), |dot(d1)| <= 200, |d2| <= 10, |dot(d2)| <= 100";
    let (k, _) = first_sample(&arm(state, GAIN_SHAPED, ""), [0.5, 0.0]);
    assert!(close(&k, &[26.0, 6.0]), "k = {k:?}");
}

/// `smc sim --json` of the arm with the disturbance at its bound (20 sin 10t, 10 cos 10t, rates
/// 200 and 100) starting on the surface: (share of samples with max_i |σ_i| ≤ 0.3, max |σ|
/// after reaching).
fn run(bounds: &str, scheme: &str) -> (f64, Option<f64>) {
    let dir = scratch(&format!(
        "robot-disturbance-{}",
        bounds.len() + scheme.len()
    ));
    let sim = "simulate: { q0: [0, 0], t_end: 3, substeps: 4, band: 0.3,
                           d1: 20*sin(10*t), d2: 10*cos(10*t) },";
    let f = write(&dir, "arm.smc", arm(bounds, scheme, sim));
    let r = smc(&["sim", "--json", &f]);
    assert_eq!(r.code, 0, "{}{}", r.out, r.err);
    let v: serde_json::Value = serde_json::from_str(&r.out).expect("JSON");
    let m = &v["metrics"];
    assert_eq!(m["fault_samples"], 0);
    (
        m["share_inside_band"].as_f64().expect("share"),
        m["max_abs_sigma_after_reach"].as_f64(),
    )
}

#[test]
fn a_disturbance_at_its_declared_bound_keeps_the_sliding_mode() {
    for scheme in [GAIN_SHAPED, CLASSIC] {
        let declared = "|d1| <= 20, |dot(d1)| <= 200, |d2| <= 10, |dot(d2)| <= 100";
        let (share, max) = run(declared, scheme);
        assert!(
            share == 1.0 && max.is_some_and(|m| m <= 0.3),
            "{scheme}: in band {share}, max |σ| {max:?}"
        );
        // the same truth against a design that declares a bound 2000× too small leaves the band:
        // the bound is what holds the sliding mode
        let under = "|d1| <= 0.01, |dot(d1)| <= 0.1, |d2| <= 0.01, |dot(d2)| <= 0.1";
        let (share, _) = run(under, scheme);
        assert!(
            share < 0.5,
            "{scheme}: in band {share} with the bound ignored"
        );
    }
}

//! `scheme: super_twisting` end to end on `examples/smc/pendulum_super_twisting.smc`: the closed
//! loop (the interpreted controller sampled at T_s, the declared true plant integrated with RK4
//! sub-steps) reaches a small band around σ = 0 and stays; a k2 below the Moreno–Osorio bound
//! is a compile error that names it; the generated code is pinned by a snapshot.

use smc_dsl::interp::Interpreter;
use smc_dsl::{compile_str, CodegenOptions, Scalar};

const SOURCE: &str = include_str!("../../../examples/smc/pendulum_super_twisting.smc");

/// Max |σ| over t ≥ `after` and the first time |σ| stays within `band` for good.
fn closed_loop(source: &str, after: f64, band: f64) -> (f64, f64) {
    let c = compile_str(source, CodegenOptions::default()).expect("compiles");
    let mut ip = Interpreter::new(&c).expect("an interpreter");
    let ts = ip.sample_time();
    let mut x = vec![0.3, 0.0];
    let (sub, h) = (10, ts / 10.0);
    let (mut worst, mut entered) = (0.0f64, f64::NAN);
    for k in 0..(10.0 / ts) as usize {
        let t = k as f64 * ts;
        let out = ip.step(t, &x).expect("evaluates");
        assert!(!out.fault, "fault at t = {t}");
        if out.sigma.abs() > band {
            entered = f64::NAN;
        } else if entered.is_nan() {
            entered = t;
        }
        if t >= after {
            worst = worst.max(out.sigma.abs());
        }
        // RK4 of the true plant with the sampled u held
        let f = |tt: f64, xx: &[f64]| {
            let mut d = vec![0.0; 2];
            ip.plant(tt, xx, out.u, &mut d).expect("plant evaluates");
            d
        };
        for j in 0..sub {
            let tj = t + j as f64 * h;
            let k1 = f(tj, &x);
            let x2: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
            let k2 = f(tj + 0.5 * h, &x2);
            let x3: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
            let k3 = f(tj + 0.5 * h, &x3);
            let x4: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
            let k4 = f(tj + h, &x4);
            for i in 0..2 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    (worst, entered)
}

#[test]
fn super_twisting_reaches_the_surface_and_stays() {
    let (worst, entered) = closed_loop(SOURCE, 2.0, 1e-3);
    eprintln!(
        "super-twisting pendulum: |σ| ≤ 1e-3 from t = {entered}, max |σ| after t = 2: {worst:e}"
    );
    assert!(worst < 1e-3, "max |σ| after t = 2: {worst}");
    assert!(entered < 2.0, "|σ| ≤ 1e-3 for good from t = {entered}");
}

#[test]
fn the_report_states_the_condition_with_its_numbers() {
    let c = compile_str(SOURCE, CodegenOptions::default()).expect("compiles");
    let r = &c.design.report;
    assert_eq!(r.hard_failures().count(), 0, "{}", r.table());
    let st = r.checks.iter().find(|c| c.id == "st.k2").expect("st.k2");
    // L = |ρ|·βd = 2·(2/2), k2_min = L + 2L²/k1² = 2 + 8/4
    assert!((st.rhs - 4.0).abs() < 1e-9, "{}", st.rhs);
    assert_eq!(st.lhs, 5.0);
    assert!(st.reference.contains("Moreno & Osorio 2012"));
    let derived = |n: &str| r.derived.iter().find(|d| d.name == n).map(|d| d.value);
    assert_eq!(derived("L"), Some(2.0));
}

#[test]
fn a_k2_below_the_bound_is_a_compile_error_naming_the_bound() {
    let low = SOURCE.replace("k2: 5", "k2: 3.5");
    let e = match compile_str(&low, CodegenOptions::default()) {
        Ok(_) => panic!("k2 = 3.5 < 4 must not compile"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("design condition `st.k2`")
            && e.contains("rhs = 4,")
            && e.contains("raise `k2` above 4 (for k1 = 2)"),
        "{e}"
    );
    // a larger k1 lowers the bound: k1 = 4 needs k2 > 2 + 8/16 = 2.5
    let k1 = low.replace("k1: 2", "k1: 4");
    compile_str(&k1, CodegenOptions::default()).expect("k1 = 4, k2 = 3.5 passes");
}

/// An interval input gain b ∈ [1.5, 2.5] (ρ̂ = 2): γ_min = 0.75 enters the bound, and a ρ that
/// moves with the state is refused rather than checked with a wrong L.
#[test]
fn multiplicative_uncertainty_is_accounted_for_and_a_moving_rho_refused() {
    let first_order = "name: StB, scalar: f64, sample_time: 0.002,
        states: [x1], input: u, params: { b = 2 in [1.5, 2.5] },
        plant: { dot(x1) = b*u + eta },
        reference: { x1 = 0.5*sin(t) },
        uncertainty: { |eta| <= 1, |dot(eta)| <= 2 },
        surface: sigma = e1,
        scheme: super_twisting { k1: 4, k2: 12 },";
    let c = compile_str(first_order, CodegenOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let st = c
        .design
        .report
        .checks
        .iter()
        .find(|c| c.id == "st.k2")
        .expect("st.k2");
    assert!(st.pass, "{st:?}");
    // L = |ρ|max·βd = 2.5·(2/1.5 + the compensation error's rate) ≥ sup |ḋ|, γ_min = 0.75
    let l = c
        .design
        .report
        .derived
        .iter()
        .find(|d| d.name == "L")
        .expect("L")
        .value;
    let g = 0.75;
    let want = l / g + 2.0 * l * l / (g * g * g * 16.0);
    assert!((st.rhs - want).abs() < 1e-9 * want, "{} vs {want}", st.rhs);
    assert!(l > 2.5 * 2.0 / 1.5 && l < 4.0, "L = {l}");
    eprintln!("b ∈ [1.5, 2.5]: L = {l}, k2_min = {}", st.rhs);
    let moving = SOURCE.replace("2*u + eta", "(2 + x1^2)*(u + eta/2)");
    let e = match compile_str(&moving, CodegenOptions::default()) {
        Ok(_) => panic!("a state-dependent ρ must be refused"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("independent of the states and t"), "{e}");
}

#[test]
fn super_twisting_generated_code() {
    for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
        let code = crate::snapshots::generated(SOURCE, scalar);
        insta::assert_snapshot!(format!("PendulumSt_{tag}"), code);
    }
}

//! The build-script-generated controller steps, carries its design report, and closes the loop.

use firmware_demo::{control_period, Case1New};

#[test]
fn design_report_passes_and_names_the_scheme() {
    assert!(Case1New::REPORT.hard_checks_pass());
    assert_eq!(Case1New::REPORT.name, "Case1New");
    assert!(Case1New::REPORT.check("prop6.1.P1").is_some_and(|c| c.pass));
    assert_eq!(Case1New::SAMPLE_TIME, 0.02);
}

#[test]
fn step_matches_the_hand_derived_law() {
    // σ = e2 + 5e1 with x1d = 1 − sin t, x2d = −cos t; u_c = sin t − 5(x2 + cos t); u_s = −k·s(σ)
    let mut c = Case1New::new();
    let (t, x1, x2) = (0.3_f64, 1.2_f64, -0.4_f64);
    let out = c.step(t, &[x1, x2]);
    let sigma = (x2 + t.cos()) + 5.0 * (x1 - 1.0 + t.sin());
    let (d, d1) = (0.2, 0.8);
    let s = (sigma.abs() + d1) * sigma / ((sigma.abs() + d) * (sigma.abs() + d));
    let u = t.sin() - 5.0 * (x2 + t.cos()) - 10.1 * s;
    assert!(
        (out.sigma - sigma).abs() < 1e-12,
        "{} vs {sigma}",
        out.sigma
    );
    assert!((out.u - u).abs() < 1e-12, "{} vs {u}", out.u);
    assert!(!out.fault);
}

#[test]
fn non_finite_measurement_is_a_fault_not_a_panic() {
    let mut c = Case1New::new();
    assert_eq!(control_period(&mut c, 0.0, f64::NAN, 0.0), 0.0);
    assert_eq!(c.faults(), 1);
    c.reset();
    assert_eq!(c.faults(), 0);
}

#[test]
fn closed_loop_reaches_the_precision_band() {
    // ẍ = u + η with η = 10 and u held over each 20 ms period: the exact ZOH discretisation
    let mut c = Case1New::new();
    let (mut x1, mut x2) = (1.5_f64, 0.0_f64);
    let ts = Case1New::SAMPLE_TIME;
    let mut last_sigma = f64::INFINITY;
    for k in 0..500 {
        let t = k as f64 * ts;
        let out = c.step(t, &[x1, x2]);
        last_sigma = out.sigma;
        let a = out.u + 10.0;
        x1 += ts * x2 + 0.5 * ts * ts * a;
        x2 += ts * a;
    }
    assert!(last_sigma.abs() <= 0.1, "|σ(10 s)| = {}", last_sigma.abs());
    assert_eq!(c.faults(), 0);
}

#[test]
fn upper_case_names_generate_a_working_controller() {
    use firmware_demo::upper_names::UpperNames;
    assert!(UpperNames::REPORT.hard_checks_pass());
    let mut c = UpperNames::new();
    let out = c.step(0.0, &[0.1], &[0.0]);
    assert!(!out.fault && out.u.iter().all(|u| u.is_finite()), "{out:?}");
}

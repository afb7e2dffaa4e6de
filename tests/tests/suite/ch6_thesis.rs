//! Thesis §6.4 reproduced in closed loop: each claim of the chapter asserted with numbers, on the
//! controllers the `controller!` macro generated (examples crate).

use smc_examples::ch6::{
    self, fast, Case1New, Case1Zinober, Case2aNew, Case2aSat, Case2bNew, Case2bSat,
};
use smc_examples::run_generated;

#[test]
fn case1_new_scheme_enters_and_stays_in_alpha() {
    let r = run_generated!(Case1New, 0.1);
    assert!(r.completed && r.faults == 0);
    let tr = r
        .metrics
        .reaching_time
        .expect("the new scheme reaches |σ| ≤ α");
    assert!(tr < 3.0, "reaching time {tr}");
    let after = r.metrics.max_abs_sigma_after_reach.unwrap();
    assert!(after <= 0.1, "max |σ| after reaching = {after} > α");
}

#[test]
fn case1_zinober_stays_far_outside_alpha_towards_its_bound() {
    let bound = Case1Zinober::REPORT
        .derived("zinober_precision_bound")
        .unwrap();
    assert!((bound - 20.0).abs() < 1e-6, "βδ/ε = {bound}");
    let check = Case1Zinober::REPORT.check("zinober.precision").unwrap();
    assert!(!check.pass, "the precision check must warn: {check:?}");
    let r = run_generated!(Case1Zinober, 0.1);
    assert!(r.metrics.reaching_time.is_none(), "Zinober never enters α");
    let min_after_1s = r
        .trace
        .t
        .iter()
        .zip(&r.trace.sigma)
        .filter(|(t, _)| **t > 1.0)
        .map(|(_, s)| s.abs())
        .fold(f64::INFINITY, f64::min);
    assert!(min_after_1s > 10.0 * 0.1, "|σ| dips to {min_after_1s}");
    // σ is still growing towards the bound 20 at the end of the run
    let n = r.trace.sigma.len();
    let (a, b) = (r.trace.sigma[n / 2], r.trace.sigma[n - 1]);
    assert!(
        b > a && b < bound,
        "σ({}) = {a}, σ(end) = {b}",
        r.trace.t[n / 2]
    );
}

#[test]
fn case2a_new_scheme_error_is_about_half_of_saturation_and_as_smooth() {
    let s = run_generated!(Case2aSat, 0.5);
    let n = run_generated!(Case2aNew, 0.5);
    let ratio = n.steady_max_abs_e1 / s.steady_max_abs_e1;
    assert!(
        (0.35..=0.65).contains(&ratio),
        "error ratio new/sat = {ratio}"
    );
    assert!(
        n.metrics.chattering_index <= s.metrics.chattering_index,
        "TV(u)/s new {} vs sat {}",
        n.metrics.chattering_index,
        s.metrics.chattering_index
    );
}

#[test]
fn case2b_smoothness_holds_at_fast_sampling_and_the_toolkit_warns_at_20ms() {
    // at T_s = 20 ms both smoothed laws are beyond the sampled-data limit: the toolkit warns
    for r in [&Case2bSat::REPORT, &Case2bNew::REPORT] {
        let c = r.check("sampling.boundary_layer").unwrap();
        assert!(!c.pass, "{}: {c:?}", r.name);
    }
    let c = fast::Case2bNewFast::REPORT
        .check("sampling.boundary_layer")
        .unwrap();
    assert!(!c.pass || c.rhs <= 2.0);
    let s = run_generated!(fast::Case2bSatFast, 0.1);
    let n = run_generated!(fast::Case2bNewFast, 0.1);
    assert!(
        n.metrics.chattering_index <= s.metrics.chattering_index * 1.05,
        "TV new {} sat {}",
        n.metrics.chattering_index,
        s.metrics.chattering_index
    );
    assert!(n.steady_max_abs_sigma < 0.5 * s.steady_max_abs_sigma);
    assert!(n.steady_max_abs_sigma <= 0.1 && n.metrics.reaching_time.is_some());
    // and at 20 ms the claim indeed fails (what the report says)
    let s20 = run_generated!(Case2bSat, 0.1);
    let n20 = run_generated!(Case2bNew, 0.1);
    assert!(n20.metrics.chattering_index > s20.metrics.chattering_index);
}

#[test]
fn every_ch6_design_passes_its_hard_conditions() {
    for r in ch6::run_all() {
        assert!(r.report.hard_checks_pass(), "{}", r.name);
        assert!(r.run.completed && r.run.faults == 0, "{}", r.name);
    }
}

#[test]
fn proposition_6_1_is_checked_with_its_numbers() {
    let r = &Case1New::REPORT;
    let p1 = r.check("prop6.1.P1").unwrap();
    assert!(p1.pass && (p1.lhs - 0.04).abs() < 1e-12 && (p1.rhs - 0.04).abs() < 1e-12);
    assert_eq!(r.derived("delta1"), Some(0.2 * 2.0 + 0.04 / 0.1));
    let slope = r.derived("slope_at_zero").unwrap();
    assert!((slope + 10.1 * 0.8 / 0.04).abs() < 1e-9);
    for id in [
        "prop6.1.P2",
        "prop6.1.P2.slope",
        "prop6.1.P3",
        "eq6.9",
        "reaching.gain",
        "surface.hurwitz",
    ] {
        assert!(r.check(id).is_some_and(|c| c.pass), "{id}");
    }
}

#[test]
fn f32_controllers_match_f64_closely_in_closed_loop() {
    let a = run_generated!(Case1New, 0.1);
    let b = run_generated!(ch6::single::Case1NewF32, 0.1);
    assert!((a.steady_max_abs_sigma - b.steady_max_abs_sigma).abs() < 1e-3);
}

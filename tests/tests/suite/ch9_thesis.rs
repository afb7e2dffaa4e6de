//! Thesis §9.4 reproduced: G(s), D1, D2 of (9.16) derived from the declaration, the crossings m
//! and n of Fig. 9.8 (one parameter at a time), H(0) of both designs, the limit cycle σ ≈ 0.8 of
//! α = 0.08 and the steady error 0.049 of α = 0.3 — and the toolkit's own findings: the joint
//! worst crossing over the ±20 % box, and the limit cycle of the thesis' fix at that vertex,
//! predicted by the describing function and shown by simulation of the fifth-order truth.

use smc_dsl::limit_cycle::LoopFamily;
use smc_examples::ch9::{
    self, ServoHelper, ServoNew008, ServoNew03, ServoNew03Worst, ServoNewCase1, ServoSign,
};

fn family(src: &str) -> LoopFamily {
    let mut c = smc_dsl::compile_str(src, Default::default()).expect("compiles");
    let lp = match &c.design.detail {
        smc_dsl::Design::Classic(d) => d.switching_loop.clone().expect("a linear surface"),
        _ => panic!("classic"),
    };
    LoopFamily::new(&mut c.model, &lp).expect("loop family")
}

fn close(a: &[f64], b: &[f64], rel: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= rel * y.abs().max(1.0))
}

#[test]
fn g_d1_d2_of_9_16_are_derived_from_the_declaration() {
    let fam = family(ServoNew03::SOURCE);
    let parts = fam.printed_parts(&fam.nominal);
    let get = |n: &str| parts.iter().find(|p| p.0 == n).cloned().expect(n);
    let g = get("G(s)");
    assert!(
        close(&g.1, &[16.6667, 100.0], 1e-4) && close(&g.2, &[1.0, 1.25, 4.25], 1e-12),
        "{g:?}"
    );
    let d1 = get("D1(s)");
    // the thesis prints 86.2/(s + 190.93); R/L_q = 2.215/0.0116 = 190.948
    assert!(
        close(&d1.1, &[86.2069], 1e-5) && close(&d1.2, &[1.0, 190.948], 1e-5),
        "{d1:?}"
    );
    let d2 = get("D2(s)");
    // (9.7): 125 s² + 13100 s + 75000 (the thesis prints 12585) over (s² + 225 s + 12500)(s + 6)
    assert!(close(&d2.1, &[125.0, 13100.0, 75000.0], 1e-9), "{d2:?}");
    assert!(
        close(&d2.2, &[1.0, 231.0, 13850.0, 75000.0], 1e-9),
        "{d2:?}"
    );
    assert_eq!(
        fam.params.len(),
        5,
        "L_q, R, k_t, τ1, τ2 vary; J, k_s, b_s, k1, k2 are points"
    );
    assert!(fam.exact, "the servo is linear: no linearisation error");
}

#[test]
fn theorem_9_1_numbers_and_the_joint_worst_case() {
    let (r008, r03) = (&ServoNew008::REPORT, &ServoNew03::REPORT);
    let d = |r: &smc_runtime::report::DesignReport, n: &str| {
        r.derived(n).unwrap_or_else(|| panic!("{n}"))
    };
    // H(0) = −δα/(k(2α+δ)): the thesis' −0.013 and −0.04
    assert!((d(r008, "limit_cycle.h0") - 0.013012).abs() < 1e-6);
    assert!((d(r03, "limit_cycle.h0") - 0.040431).abs() < 1e-6);
    // m = −0.034, n = −0.0176 (read off Fig. 9.8, no delay): reproduced within 6 %
    let (n, m) = (
        d(r03, "limit_cycle.one_at_a_time_min_no_delay"),
        d(r03, "limit_cycle.one_at_a_time_max_no_delay"),
    );
    assert!(
        (n / 0.0176 - 1.0).abs() < 0.06 && (m / 0.034 - 1.0).abs() < 0.06,
        "{n} {m}"
    );
    // jointly, the crossing moves much further left; the search's bounds bracket it
    let (lo, hi) = (
        d(r03, "limit_cycle.gamma_lower"),
        d(r03, "limit_cycle.gamma_upper"),
    );
    assert!(
        lo > 1.5 * m && lo <= hi && lo >= d(r03, "limit_cycle.gamma_vertices"),
        "{lo} {hi}"
    );
    // so Theorem 9.1 fails for both thesis designs over the box (reported, `limit_cycles: report`)
    for r in [r008, r03] {
        let c = r.check("thm9.1").expect("thm9.1");
        assert!(!c.pass && c.rhs >= lo, "{c:?}");
    }
    // case 1 (delay only): α = 0.08 clears the delay's crossing (Fig. 9.6), sign cannot
    assert!(ServoNewCase1::REPORT
        .check("thm9.1")
        .is_some_and(|c| c.pass));
    assert!(ServoSign::REPORT
        .check("df.no_limit_cycle")
        .is_some_and(|c| !c.pass));
    // the worst vertex simulated is the one the search found
    let w = &ServoNew03Worst::REPORT;
    for (name, v) in [
        ("L_q", 0.01392),
        ("R", 1.772),
        ("k_t", 1.2),
        ("tau1", 0.008),
        ("tau2", 0.0096),
    ] {
        let found = d(r03, &format!("limit_cycle.worst.{name}"));
        assert!(
            (found - v).abs() <= 1e-9 * v,
            "{name}: search {found}, simulated {v}"
        );
        assert!((d(w, &format!("limit_cycle.worst.{name}")) - v).abs() <= 1e-9 * v);
    }
}

#[test]
fn simulation_shows_the_predicted_limit_cycles() {
    let runs = ch9::run_all();
    let get = |n: &str| runs.iter().find(|r| r.name == n).expect(n);
    for r in &runs {
        assert!(r.run.completed && r.run.faults == 0, "{}", r.name);
        eprintln!(
            "{}: measured {:?}, predicted {:?}",
            r.name,
            r.measured,
            r.predicted()
        );
    }
    // α = 0.08 with the unmodelled dynamics: the thesis' σ ≈ 0.8 limit cycle
    let c = get("ServoNew008");
    assert!(
        c.measured.amplitude > 0.5 && c.measured.amplitude < 0.9,
        "{:?}",
        c.measured
    );
    // α = 0.3, δ = 1.5 at the nominal plant: no oscillation, steady σ offset 0.049
    let f = get("ServoNew03");
    assert!(
        f.predicted().is_none() && f.measured.amplitude < 1e-3,
        "{:?}",
        f.measured
    );
    assert!(
        (f.measured.mean.abs() - 0.049).abs() < 0.002,
        "{:?}",
        f.measured
    );
    // ... but at the worst vertex it oscillates, as the describing function predicts
    let w = get("ServoNew03Worst");
    let (pa, pw) = w
        .predicted()
        .expect("a cycle is predicted at the worst vertex");
    assert!(w.measured.amplitude > 0.2, "{:?}", w.measured);
    for r in [c, w, get("ServoNew008Worst")] {
        let (pa, pw) = r.predicted().expect("predicted");
        assert!(
            (pa / r.measured.amplitude - 1.0).abs() < 0.35,
            "{}: {pa} vs {:?}",
            r.name,
            r.measured
        );
        assert!(
            (pw / r.measured.omega - 1.0).abs() < 0.1,
            "{}: {pw} vs {:?}",
            r.name,
            r.measured
        );
    }
    let _ = (pa, pw);
    // the helper's pick (Theorem 9.1 holds over the box, a hard check): no oscillation at the
    // nominal plant nor at the worst vertex
    for n in ["ServoHelper", "ServoHelperWorst"] {
        let r = get(n);
        assert!(
            r.predicted().is_none() && r.measured.amplitude < 1e-3,
            "{n}: {:?}",
            r.measured
        );
    }
    // case 1: the smoothing removes the sampling-delay cycle of sign switching
    assert!(get("ServoNewCase1").measured.amplitude < 1e-3);
    assert!(get("ServoSign").measured.half_peak_to_peak > 0.01);
}

#[test]
fn the_helper_pick_is_the_helpers_answer() {
    let r = &ServoHelper::REPORT;
    let c = r.check("thm9.1").expect("thm9.1");
    assert!(
        c.pass && c.severity == smc_runtime::report::Severity::Hard,
        "{c:?}"
    );
    // `alpha: auto` is the helper's smallest α for δ = 1.5 and a 5 % margin, rounded up to 4 digits
    let a = r.derived("limit_cycle.helper.alpha").expect("helper");
    let chosen = r.derived("alpha").expect("alpha: auto");
    assert!(
        chosen >= a && chosen - a < 1e-3 && (chosen * 1e4).fract() == 0.0,
        "{a} {chosen}"
    );
    assert_eq!(r.derived("precision_bound"), Some(chosen));
    // without the sampling delay the helper allows a smaller α (more precision)
    let a0 = r
        .derived("limit_cycle.helper.alpha_no_delay")
        .expect("no delay");
    assert!(a0 < a, "{a0} {a}");
}

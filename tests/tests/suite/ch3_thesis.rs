//! Thesis §3.5 Example 1 reproduced: the solved P of (3.40) for ρ1 = 1.8 and ρ1 = 3, the design
//! checks of Theorems 3.1–3.2, and the closed-loop claims of Figs. 3.1–3.2 (e1 → 0, the L2-gain
//! inequality along the run) on the controllers `controller!` generated (examples crate).

use smc_examples::ch3::run::{p_of, Ch3Run};
use smc_examples::ch3::{self, HinfEx1Rho18, HinfEx1Rho3};
use smc_runtime::report::DesignReport;

fn assert_close(p: [[f64; 2]; 2], thesis: [[f64; 2]; 2], tol: f64) {
    for i in 0..2 {
        for j in 0..2 {
            assert!(
                (p[i][j] - thesis[i][j]).abs() <= tol,
                "P[{i}][{j}] = {} vs thesis {}",
                p[i][j],
                thesis[i][j]
            );
        }
    }
}

fn print(r: &DesignReport) {
    for c in r.checks {
        println!(
            "{} {} lhs={} rhs={} pass={} {:?}",
            c.id, c.statement, c.lhs, c.rhs, c.pass, c.kind
        );
    }
    for d in r.derived {
        println!("{} = {} ({})", d.name, d.value, d.reference);
    }
}

#[test]
fn example1_p_matches_the_thesis() {
    for r in [&HinfEx1Rho18::REPORT, &HinfEx1Rho3::REPORT] {
        print(r);
        assert!(r.hard_checks_pass());
        let w = r.derived("w_bar").unwrap();
        // λmax(C1C1ᵀ) = 1 + |sin(x11 + x12)| ≤ 2, attained: the sound bound is just above 2
        assert!((2.0..2.0 + 2e-4).contains(&w), "w̄ = {w}");
    }
    // The certified P uses the sound bound w̄ = 2.00013 instead of the exact supremum 2 the
    // thesis plugs in, so it differs from the printed P in the fourth significant digit
    // (the solvers tests reproduce the printed digits with W = 2I exactly).
    assert_close(
        p_of(&HinfEx1Rho18::REPORT),
        [[5.4398, 0.65719], [0.65719, 0.262]],
        1.5e-3,
    );
    assert_close(
        p_of(&HinfEx1Rho3::REPORT),
        [[2.7095, 0.2889], [0.2889, 0.21183]],
        1.5e-3,
    );
}

fn runs() -> Vec<Ch3Run> {
    ch3::run::run_all()
}

#[test]
fn example1_closed_loop_converges_and_meets_the_l2_gain() {
    let all = runs();
    // "the smaller ρ1, the better the transient attenuation" (Fig. 3.1)
    assert!(all[0].int_e.last() < all[1].int_e.last());
    for r in all {
        let last = r.e.last().unwrap();
        println!(
            "{}: completed {} faults {} e(10) = {:?} max|e| after 5 s = {} β1 = {} margin(3.6) = {} margin(3.38) = {} ∫‖e‖² = {}",
            r.name,
            r.completed,
            r.faults,
            last,
            r.max_e_after(5.0),
            r.beta1,
            r.l2_margin_rho1(),
            r.l2_margin_rho0(1.0, 0.1),
            r.int_e.last().unwrap()
        );
        assert!(r.completed && r.faults == 0);
        // e1 → 0 asymptotically (Corollary 3.2), at the pace η1 = e^{−0.1t} fades
        assert!(r.max_e_after(25.0) < 0.15, "{}", r.max_e_after(25.0));
        assert!(r.max_e_after(25.0) < 0.15 * r.max_e_after(0.0));
        // (3.38) with ρ0 along the whole run, and (3.6) with ρ1 (Fig. 3.2)
        assert!(r.l2_margin_rho0(1.0, 0.1) <= 0.0);
        assert!(r.l2_margin_rho1() <= 0.0);
    }
}

#[test]
fn example2_closed_form_p_against_the_riccati_equation() {
    use smc_examples::ch3::ex2;
    let mut worst: f64 = 0.0;
    for k in 0..=40 {
        let x11 = -2.0 + 0.1 * f64::from(k);
        let th = ex2::thesis_p(x11);
        let so = ex2::solved_p(x11).expect("stabilising solution");
        for i in 0..3 {
            worst = worst.max((th[i] - so[i]).abs() / so[i].abs().max(1e-9));
        }
        if k % 10 == 0 {
            println!("x11 = {x11:+.1}: thesis [p11, p0, p22] = {th:?}, solved = {so:?}");
        }
    }
    println!("worst relative difference {worst:.3e}");
    assert!(
        worst < 1e-6,
        "closed form and Riccati solution differ by {worst}"
    );
}

#[test]
fn example2_suboptimal_vsc_escapes() {
    use smc_examples::ch3::ex2;
    let ps = ex2::lqr_ps().unwrap();
    println!("P_s = {ps:?} (thesis [0.774, 0.098, 0.146])");
    // the printed P_s rounds the LQR solution with Q = R = I
    for (v, th) in ps.iter().zip([0.774, 0.098, 0.146]) {
        assert!((v - th).abs() < 6e-4, "{v} vs {th}");
    }
    let r = ex2::simulate_vsc(10.0);
    println!("escape at {:?}", r.escape);
    assert!(
        r.escape.is_some(),
        "the suboptimal VSC should diverge (Fig. 3.4)"
    );
}

#[test]
fn example2_generated_design_is_certified_and_reports_the_pdot_gap() {
    use smc_runtime::report::CheckKind;
    let r = &ch3::HinfEx2::REPORT;
    print(r);
    assert!(r.hard_checks_pass());
    let ric = r.check("riccati.3.25").expect("(3.25) check");
    assert!(ric.pass && ric.lhs > 0.0 && ric.kind == CheckKind::Interval);
    assert!(r.check("riccati.r1_pos").is_some_and(|c| c.pass));
    // the ½Ṗ term of (3.25) is not covered by the certified margin over the declared domain:
    // reported (soft), not hidden — the thesis' closed form takes Ṗ = 0 as well
    let pdot = r.check("riccati.pdot").expect("Ṗ check");
    assert!(!pdot.pass, "margin {} vs ½·dP·rate {}", pdot.lhs, pdot.rhs);
    assert_eq!(r.derived("grid_nodes"), Some(33.0));
    // |ẋ11| ≤ |x12| + |x21| + (1 + x11²)·|η11| = 3 + 5 + 5 over the declared domain
    assert_eq!(r.derived("rate_bound").map(|v| v.round()), Some(13.0));
}

#[test]
fn example2_table_against_the_thesis_closed_form() {
    use smc_examples::ch3::ex2;
    // the table solves (3.25) with (1 + κ)I, κ = 0.01, so it sits slightly above the closed
    // form (which is the κ = 0 solution, see the test above); at and between the nodes
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for k in 0..=400 {
        let x11 = -2.0 + 0.01 * f64::from(k);
        let (p, _) = ch3::HinfEx2::P_TABLE.lookup(x11).expect("finite");
        let th = ex2::thesis_p(x11);
        for (v, t) in p.iter().zip([th[0], th[1], th[2]]) {
            let rel = (v - t) / t;
            lo = lo.min(rel);
            hi = hi.max(rel);
        }
    }
    println!("table − closed form, relative: [{lo:.4}, {hi:.4}]");
    assert!(lo > 0.0 && hi < 0.015, "[{lo}, {hi}]");
    // clamped outside the domain, with zero slope
    let (p3, d3) = ch3::HinfEx2::P_TABLE.lookup(3.0).unwrap();
    let (p2, _) = ch3::HinfEx2::P_TABLE.lookup(2.0).unwrap();
    assert_eq!(p3, p2);
    assert_eq!(d3, [0.0; 3]);
    assert!(ch3::HinfEx2::P_TABLE.lookup(f64::NAN).is_none());
}

#[test]
fn example2_generated_controller_tracks_where_the_vsc_escapes() {
    use smc_examples::ch3::ex2;
    let ours = ex2::simulate_proposed(30.0);
    let vsc = ex2::simulate_vsc(30.0);
    println!(
        "proposed: escape {:?}, max |x| {:.3}, max ‖e1‖ after 5 s {:.4}, after 20 s {:.4}, ∫‖e1‖²(30) {:.4}, max |ẋ11| {:.3}; VSC escape at {:?}",
        ours.escape,
        ours.max_state,
        ours.max_e_after(5.0),
        ours.max_e_after(20.0),
        ours.int_e.last().copied().unwrap_or(f64::NAN),
        ours.max_rate,
        vsc.escape
    );
    // Fig. 3.3: bounded and converging, inside the tabulated range, no fault
    assert_eq!(ours.escape, None);
    assert_eq!(ours.faults, 0);
    assert_eq!(ours.outside_table, 0);
    assert!(ours.max_state < 4.0, "{}", ours.max_state);
    // the run stays inside the declared domain the design was certified over
    println!("max |x_i| = {:?}", ours.max_abs);
    for (m, bound) in ours.max_abs.iter().zip([2.0, 3.0, 5.0, 5.0]) {
        assert!(*m < bound, "{:?}", ours.max_abs);
    }
    assert!(ours.max_e_after(20.0) < 0.05, "{}", ours.max_e_after(20.0));
    assert!(ours.max_e_after(20.0) < 0.2 * ours.max_e_after(0.0));
    let ie = ours.int_e.last().copied().unwrap_or(f64::NAN);
    assert!(ie < 1.5, "∫‖e1‖² = {ie}");
    // Fig. 3.4: the suboptimal VSC escapes in finite time on the same plant
    let t = vsc.escape.expect("the VSC escapes");
    assert!((1.2..1.5).contains(&t), "escape at {t}");
}

#[test]
fn chapter3_report_section_has_both_examples() {
    let runs = runs();
    let s = ch3::section::section(&runs);
    assert_eq!(s.designs.len(), 3);
    for fig in ["Fig. 3.3(a)", "Fig. 3.3(b)", "Fig. 3.4"] {
        assert!(
            s.plots.iter().any(|p| p.0.starts_with(fig)),
            "{fig} missing"
        );
    }
    assert!(s
        .findings
        .iter()
        .any(|f| f.contains("Not certified: the ½Ṗ term")));
    let json = smc_examples::report::report_json(&[s]);
    let text = serde_json::to_string(&json).expect("json");
    assert!(text.contains("HinfEx2") && text.contains("riccati.pdot"));
}

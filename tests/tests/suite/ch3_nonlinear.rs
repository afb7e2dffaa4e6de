//! Chapter 3 with an f1 nonlinear in x1 (not in the thesis): the generated [`HinfCubic`]
//! controller (ẋ11 = x12 − x11³ + η11) is certified at the two vertices of the hull of
//! ∂f1/∂x1, and along the simulated closed loop the L2-gain inequalities (3.6) and (3.38) hold
//! while x1 stays inside the domain the certificate covers (checked on the samples); the same
//! for [`HinfPhi`] (φ(x2) = x2 + x2³/3, Γ = 1 + x2²) and [`HinfB1`] (B1(x11) = [0, 1 + 0.2 sin x11]ᵀ).

use smc_examples::ch3::nonlinear::{run_b1, run_cubic, run_phi, HinfB1, HinfCubic, HinfPhi};
use smc_examples::ch3::run::p_of;

#[test]
fn cubic_design_is_certified_at_the_jacobian_vertices() {
    let r = &HinfCubic::REPORT;
    for c in r.checks {
        println!(
            "{} lhs={} rhs={} pass={} {:?}",
            c.id, c.lhs, c.rhs, c.pass, c.kind
        );
    }
    for d in r.derived {
        println!("{} = {} ({})", d.name, d.value, d.reference);
    }
    assert!(r.hard_checks_pass());
    assert_eq!(r.derived("jacobian_vertices"), Some(2.0));
    let lo = r.derived("dF1[1][1]_lo").unwrap();
    assert!(
        (lo + 3.0).abs() < 1e-9,
        "−3x11² over x11 ∈ [−1, 1] reaches −3, got {lo}"
    );
    let lam = r.derived("riccati_max_eig").unwrap();
    assert!(lam < 0.0, "λmax of the (3.25) residual = {lam}");
    for id in ["ass3.4.reference_in_domain", "riccati.3.25", "ass3.4.zeta"] {
        assert!(
            r.checks.iter().any(|c| c.id == id && c.pass),
            "check {id} missing or failed"
        );
    }
    let p = p_of(r);
    let det = p[0][0] * p[1][1] - p[0][1] * p[1][0];
    assert!(p[0][0] > 0.0 && det > 0.0, "P = {p:?}");
}

#[test]
fn cubic_closed_loop_satisfies_the_l2_gain_inequality_inside_the_domain() {
    let run = run_cubic();
    assert!(run.completed && run.faults == 0);
    let (m1, m0) = (run.l2_margin_rho1(), run.l2_margin_rho0(1.0, 0.1));
    println!(
        "∫‖e1‖² = {:.4}, β1 = {:.4}, (3.6) margin = {m1:.4}, (3.38) margin = {m0:.4}, max‖e1‖ after 25 s = {:.4}",
        run.int_e.last().unwrap(),
        run.beta1,
        run.max_e_after(25.0)
    );
    // (3.6): ∫‖e1‖² ≤ β1 + ρ1²∫‖η1‖² at every sample; (3.38) with ρ0 and the ε/ν term
    assert!(m1 <= 0.0, "(3.6) violated along the run by {m1}");
    let ratio = run.l2_gain_ratio();
    println!("L2-gain ratio √((∫‖e1‖² − β1)/∫‖η1‖²) = {ratio:.4} (ρ1 = 1.8)");
    assert!(ratio < 1.8, "{ratio}");
    assert!(m0 <= 0.0, "(3.38) violated along the run by {m0}");
    // the certificate covers x1 in the domain box only: x11 = e11 + x11d ∈ [−1, 1] and
    // x12 = e12 + x12d ∈ [−2, 2] at every sample (sampled, not proved)
    let (mut x11, mut x12) = (0.0f64, 0.0f64);
    for (t, e) in run.t.iter().zip(&run.e) {
        let d = HinfCubic::reference(*t);
        x11 = x11.max((e[0] + d[0]).abs());
        x12 = x12.max((e[1] + d[1]).abs());
    }
    assert!(
        x11 <= 1.0 && x12 <= 2.0,
        "x1 left the domain: max|x11| = {x11}, max|x12| = {x12}"
    );
    // the tracking error is driven to a neighbourhood of 0 as η1 decays
    assert!(run.max_e_after(25.0) < 0.2, "{}", run.max_e_after(25.0));
}

#[test]
fn phi_design_checks_gamma_and_invertibility() {
    let r = &HinfPhi::REPORT;
    assert!(r.hard_checks_pass());
    let chk = |id: &str| {
        r.checks
            .iter()
            .find(|c| c.id == id)
            .unwrap_or_else(|| panic!("no check {id}"))
    };
    // φ'(x2) = 1 + x2² ≥ 1 and Γ = φ'·B2 = 1 + x2²: both minima are 1 over x2 ∈ [−5, 5]
    let inv = chk("phi.invertible");
    assert!(inv.pass && (inv.lhs - 1.0).abs() < 1e-9, "{}", inv.lhs);
    let g = chk("ass3.3.gamma");
    assert!(g.pass && (g.lhs - 1.0).abs() < 1e-9, "{}", g.lhs);
    // σ carries φ(x2): on the reference at t = 0 with x2 = 1, σ − σ(x2 = 0) = φ(1) = 4/3
    let x1 = HinfPhi::reference(0.0);
    let mut c = HinfPhi::new();
    let s1 = c.step(0.0, &[x1[0], x1[1], 1.0]).sigma;
    let mut c = HinfPhi::new();
    let s0 = c.step(0.0, &[x1[0], x1[1], 0.0]).sigma;
    assert!((s1 - s0 - 4.0 / 3.0).abs() < 1e-12, "{}", s1 - s0);
}

#[test]
fn phi_closed_loop_satisfies_the_l2_gain_inequality() {
    let run = run_phi();
    assert!(run.completed && run.faults == 0);
    let (m1, m0) = (run.l2_margin_rho1(), run.l2_margin_rho0(1.0, 0.1));
    let ratio = run.l2_gain_ratio();
    println!(
        "∫‖e1‖² = {:.4}, (3.6) margin = {m1:.4}, (3.38) margin = {m0:.4}, L2-gain ratio = {ratio:.4}, max‖e1‖ after 25 s = {:.4}, max|x2| = {:.4}",
        run.int_e.last().unwrap(),
        run.max_e_after(25.0),
        run.max_abs_x2
    );
    assert!(m1 <= 0.0 && m0 <= 0.0 && ratio < 1.8);
    // x2 inside [−5, 5], where φ' ≥ 1 and Γ = 1 + x2² were certified, and x1 inside
    // [−π, π]² along the run (sampled)
    assert!(run.max_abs_x2 <= 5.0, "max|x2| = {}", run.max_abs_x2);
    for (t, e) in run.t.iter().zip(&run.e) {
        let d = HinfPhi::reference(*t);
        assert!(
            (e[0] + d[0]).abs() <= std::f64::consts::PI
                && (e[1] + d[1]).abs() <= std::f64::consts::PI
        );
    }
}

#[test]
fn b1_design_uses_the_loewner_bound_and_the_closed_loop_keeps_the_l2_gain() {
    let r = &HinfB1::REPORT;
    assert!(r.hard_checks_pass());
    for id in ["ass3.4.b1_rank", "riccati.b1_lower", "riccati.3.25"] {
        assert!(
            r.checks.iter().any(|c| c.id == id && c.pass),
            "check {id} missing or failed"
        );
    }
    let beta = r.derived("b1_beta").unwrap();
    assert!((beta - 0.2).abs() < 1e-9, "β = {beta}");
    let run = run_b1();
    assert!(run.completed && run.faults == 0);
    let (m1, m0, ratio) = (
        run.l2_margin_rho1(),
        run.l2_margin_rho0(1.0, 0.1),
        run.l2_gain_ratio(),
    );
    println!(
        "∫‖e1‖² = {:.4}, (3.6) margin = {m1:.4}, (3.38) margin = {m0:.4}, L2-gain ratio = {ratio:.4}, max‖e1‖ after 25 s = {:.4}",
        run.int_e.last().unwrap(),
        run.max_e_after(25.0)
    );
    assert!(m1 <= 0.0 && m0 <= 0.0 && ratio < 1.8);
    for (t, e) in run.t.iter().zip(&run.e) {
        let d = HinfB1::reference(*t);
        assert!(
            (e[0] + d[0]).abs() <= std::f64::consts::PI
                && (e[1] + d[1]).abs() <= std::f64::consts::PI
        );
    }
}

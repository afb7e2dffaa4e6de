//! Thesis §5.4 reproduced: the design checks of Theorem 5.1 / Definition 5.1 and the closed-loop
//! claims of Figs. 5.1–5.2 (σ → 0, k bounded), for b = +1 (the thesis) and b = −1 with the same
//! generated controller; the interpreter steps the scheme as the generated code does.

use smc_dsl::interp::Interpreter;
use smc_examples::ch5::{self, Ex54, Ex54NegB};

#[test]
fn design_checks_of_theorem_5_1() {
    let r = &Ex54::REPORT;
    assert!(r.hard_checks_pass());
    for id in [
        "thm5.1.eps",
        "remark5.1.alpha",
        "ass5.b.unknown_sign",
        "def5.1.even",
        "def5.1.smooth",
        "def5.1.limsup",
        "def5.1.liminf",
    ] {
        assert!(r.check(id).is_some_and(|c| c.pass), "{id}");
    }
    assert_eq!(r.derived("alpha"), Some(-1.0), "σ = x_d − x: ∂σ/∂e1 = −1");
    assert_eq!(r.derived("eps"), Some(0.5));
}

#[test]
fn one_controller_for_both_directions() {
    // the design never reads b: the two descriptions (differing in the simulated b only)
    // generate the same controller, names aside
    let gen = |src: &str, name: &str| {
        let c = smc_dsl::compile_str(src, Default::default()).expect("compiles");
        let code = c.code.to_string();
        let cut = code.find("SIM_X0").unwrap_or(code.len());
        code[..cut].replace(name, "N")
    };
    assert_eq!(gen(Ex54::SOURCE, "Ex54"), gen(Ex54NegB::SOURCE, "Ex54NegB"));
}

#[test]
fn sigma_converges_and_k_stays_bounded_for_both_signs_of_b() {
    let runs = ch5::run_all();
    assert_eq!(runs.len(), 2);
    for r in &runs {
        let t_end = r.run.trace.t.last().copied().unwrap();
        let tail = r.max_abs_sigma(t_end - 2.0, t_end);
        let first = r.max_abs_sigma(0.0, 0.1);
        eprintln!(
            "{}: max|σ| last 2 s = {tail:.3e}, settled ≤ 0.01 after {:?}, max|k| = {:.4}, final k = {:.4}, v = {:.4}",
            r.label,
            r.settled_into(0.01),
            r.max_abs_k(),
            r.final_k(),
            r.v.last().unwrap()
        );
        assert!(r.run.completed && r.run.faults == 0, "{}", r.label);
        assert!(first > 0.25, "σ(0) = 0.2 − 0.5 = −0.3");
        // measured (T_s = 0.1 ms): 5.2e-4 for b = +1 (k → 2.41, v ≈ −4.3), 4.6e-3 for b = −1
        // (k → 6.03, v ≈ 35: the chattering band grows with |b·v(k)|)
        let (sigma_bound, k_bound) = if r.b > 0.0 { (1e-3, 3.0) } else { (1e-2, 7.0) };
        assert!(
            tail < sigma_bound,
            "{}: max |σ| over the last 2 s = {tail}",
            r.label
        );
        assert!(r.max_abs_k() < k_bound, "{}: k bounded", r.label);
        // in sliding b·v(k) < 0 (σ̇ ∝ b·v(k)·(β_η + ε)·sign σ must oppose σ)
        assert!(r.b * r.v.last().unwrap() < 0.0, "{}", r.label);
    }
}

#[test]
fn interpreter_matches_generated_nussbaum() {
    let c = smc_dsl::compile_str(Ex54::SOURCE, Default::default()).expect("compiles");
    let mut ip = Interpreter::new(&c).expect("an interpreter");
    let mut gen = Ex54::new();
    let ts = Ex54::SAMPLE_TIME;
    let mut x = Ex54::SIM_X0;
    let mut worst = 0.0f64;
    for i in 0..20000 {
        let t = i as f64 * ts;
        let g = gen.step(t, &x);
        let o = ip.step(t, &x).expect("evaluates");
        for (a, b) in [
            (g.u, o.u),
            (g.sigma, o.sigma),
            (g.u_c, o.u_c),
            (g.u_s, o.u_s),
        ] {
            worst = worst.max((a - b).abs() / (1.0 + a.abs()));
        }
        assert_eq!(g.fault, o.fault);
        let dx = Ex54::sim_plant(t, &x, g.u);
        x = [x[0] + ts * dx[0]];
    }
    assert!(gen.gain() != 0.0, "k adapted");
    assert!(worst < 1e-9, "largest relative difference {worst}");
}

/// Remark 5.1 for n = 2 (not in the thesis): σ = e2 + 2e1 → 0 for b = 2 and b = −2 with the
/// same controller, and the tracking error follows (ė1 = −2e1 on σ = 0).
#[test]
fn second_order_remark_5_1_for_both_signs() {
    for r in ch5::run_second_order() {
        let t_end = r.run.trace.t.last().copied().unwrap();
        let tail = r.max_abs_sigma(t_end - 2.0, t_end);
        let e1 = r.run.steady_max_abs_e1;
        eprintln!(
            "{}: max|σ| last 2 s = {tail:.3e}, steady max|e1| = {e1:.3e}, max|k| = {:.4}, final v = {:.4}",
            r.label,
            r.max_abs_k(),
            r.v.last().unwrap()
        );
        assert!(r.run.completed && r.run.faults == 0, "{}", r.label);
        assert!(
            tail < 5e-3,
            "{}: max |σ| over the last 2 s = {tail}",
            r.label
        );
        assert!(e1 < 5e-3, "{}: steady max |e1| = {e1}", r.label);
        assert!(r.max_abs_k() < 10.0, "{}: k bounded", r.label);
        assert!(r.b * r.v.last().unwrap() < 0.0, "{}", r.label);
    }
}

/// The chapter-5 report section: Figs. 5.1/5.2 and u(t) as SVG for both directions, one finding
/// per run with its numbers, and the JSON entry per design.
#[test]
fn report_section_for_chapter_5() {
    let mut runs = ch5::run_all();
    runs.extend(ch5::run_second_order());
    let s = ch5::section::section(&runs);
    assert_eq!(s.chapter, 5);
    assert_eq!(s.plots.len(), 3);
    for (caption, svg) in &s.plots {
        assert!(
            svg.starts_with("<svg") && svg.contains("b = −1"),
            "{caption}"
        );
    }
    assert!(s.findings.iter().any(|f| f.starts_with("b = +1: max |σ|")));
    assert!(s.findings.iter().any(|f| f.starts_with("b = −1: max |σ|")));
    assert!(s
        .findings
        .iter()
        .any(|f| f.starts_with("n = 2, b = −2: max |σ|")));
    for (_, svg) in &s.plots {
        assert!(
            !svg.contains("n = 2"),
            "the second-order runs are not in Figs. 5.1/5.2"
        );
    }
    let j = smc_examples::report::report_json(&[s]);
    let text = j.to_string();
    assert!(text.contains("\"scheme\":\"nussbaum\""), "{text:.400}");
}

/// The interpreter (`smc sim`) and the generated code agree on the second-order controller too.
#[test]
fn interpreter_matches_generated_second_order() {
    use smc_examples::ch5::SecondOrder;
    let c = smc_dsl::compile_str(SecondOrder::SOURCE, Default::default()).expect("compiles");
    let mut ip = Interpreter::new(&c).expect("an interpreter");
    let mut gen = SecondOrder::new();
    let ts = SecondOrder::SAMPLE_TIME;
    let mut x = SecondOrder::SIM_X0;
    let mut worst = 0.0f64;
    for i in 0..20000 {
        let t = i as f64 * ts;
        let g = gen.step(t, &x);
        let o = ip.step(t, &x).expect("evaluates");
        for (a, b) in [
            (g.u, o.u),
            (g.sigma, o.sigma),
            (g.u_c, o.u_c),
            (g.u_s, o.u_s),
        ] {
            worst = worst.max((a - b).abs() / (1.0 + a.abs()));
        }
        let dx = SecondOrder::sim_plant(t, &x, g.u);
        x = [x[0] + ts * dx[0], x[1] + ts * dx[1]];
    }
    assert!(gen.gain() != 0.0, "k adapted");
    assert!(worst < 1e-9, "largest relative difference {worst}");
}

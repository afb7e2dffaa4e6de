//! The chapter-4 example with a nonlinear drift (not in the thesis, examples/src/ch4/nonlinear.rs):
//! the design numbers ((4.15) at the Jacobian-hull vertices, checked again pointwise as the HJI
//! (4.11) on a grid) and what Theorem 4.1 promises in closed loop, against the conventional
//! linear surface σ = He, κ = −(Hb)⁻¹Hf.

use smc_dsl::interp::Interpreter;
use smc_examples::ch4::nonlinear::{self, NlIsmcCase1, NlIsmcCase1F32, NlLinearCase1};

const RHO: f64 = 1.5;
const R: f64 = 0.1;

fn p_matrix() -> [[f64; 2]; 2] {
    let d = |n: &str| {
        NlIsmcCase1::REPORT
            .derived(n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    [[d("P[1][1]"), d("P[1][2]")], [d("P[1][2]"), d("P[2][2]")]]
}

#[test]
fn nonlinear_design_numbers() {
    let r = &NlIsmcCase1::REPORT;
    assert!(r.hard_checks_pass());
    for id in [
        "plant.affine",
        "plant.matched",
        "plant.unmatched",
        "hb.invertible",
        "remark4.4.f_zero",
        "p.positive_definite",
        "eq4.15",
    ] {
        assert!(r.check(id).is_some_and(|c| c.pass), "{id}");
    }
    let c = r.check("eq4.15").expect("eq4.15");
    assert!(
        c.statement
            .contains("over the 4 vertices of F(e)'s interval hull"),
        "{}",
        c.statement
    );
    // measured: P = [[7.0393, 1.0267], [1.0267, 0.4525]], certified margin 2.0e-6 (the solver's
    // feasible point, not a maximised margin)
    let p = p_matrix();
    eprintln!("P = {p:?}, eq4.15 margin {:.3e}", c.lhs - c.rhs);
    assert!(
        (p[0][0] - 7.0393).abs() < 1e-3 && (p[0][1] - 1.0267).abs() < 1e-3,
        "{p:?}"
    );
    assert!((p[1][1] - 0.4525).abs() < 1e-3, "{p:?}");
    // N = [cos e2, −½cos e2]ᵀ: σ_max(N) = √1.25 at e2 = 0
    let smax = r.derived("sigma_max_N_bound").expect("σ_max(N)");
    assert!(
        smax >= 1.25f64.sqrt() && smax < 1.25f64.sqrt() + 1e-6,
        "{smax}"
    );
    assert!(NlLinearCase1::REPORT.hard_checks_pass());
    assert!(NlIsmcCase1F32::REPORT.hard_checks_pass());
    // independent of the vertex argument: the HJI (4.11) with V = ½eᵀPe and the nonlinear f,
    // eᵀPf(e) − (bᵀPe)²/r + eᵀe + ‖NᵀPe‖²/(4ρ²) ≤ 0, sampled on a 201 × 201 grid of the domain
    let mut worst = f64::NEG_INFINITY;
    for i in 0..=200 {
        for j in 0..=200 {
            let (e1, e2) = (-2.0 + 0.02 * f64::from(i), -2.0 + 0.02 * f64::from(j));
            let v = [p[0][0] * e1 + p[0][1] * e2, p[1][0] * e1 + p[1][1] * e2];
            let f = [e2, 2.0 * e1.sin() - 0.5 * e2 - 0.2 * e2.powi(3)];
            let nt = e2.cos() * v[0] - 0.5 * e2.cos() * v[1];
            let h = v[0] * f[0] + v[1] * f[1] - v[1] * v[1] / R
                + e1 * e1
                + e2 * e2
                + nt * nt / (4.0 * RHO * RHO);
            // scaled by ‖e‖² so the check near e = 0 means something
            let n2 = e1 * e1 + e2 * e2;
            if n2 > 0.0 {
                worst = worst.max(h / n2);
            }
        }
    }
    eprintln!("max over the grid of HJI(e)/‖e‖² = {worst:.4e}");
    assert!(worst <= 0.0, "(4.11) violated: {worst}");
}

#[test]
fn nonlinear_closed_loop_keeps_theorem_4_1() {
    let runs = nonlinear::run_all();
    for r in &runs {
        let (ie, iw) = r.integrals(30.0);
        eprintln!(
            "{:<14} max‖e‖[10,30]={:.4} first ‖e‖≤0.1 at {:?} max|σ|={:.4} ‖e(30)‖={:.3e} ∫‖e‖²={ie:.4} ∫w²={iw:.4} faults={}",
            r.run.name,
            r.run.max_norm(10.0, 30.0),
            r.run.first_below(0.1),
            r.run.max_sigma(0.0, 30.0),
            r.run.max_norm(30.0, 30.0),
            r.run.faults
        );
        assert_eq!(r.run.faults, 0, "{}", r.run.name);
        // the run stays in the domain the design was certified on
        assert!(r.run.max_norm(0.0, 30.0) < 2.0, "{}", r.run.name);
    }
    let (i1, l1, i2, l2) = (&runs[0], &runs[1], &runs[2], &runs[3]);
    // σ(0) = 0 and the boundary layer φ = 0.02 hold σ from t = 0 (measured 0.0064, 0.0092)
    for r in [i1, i2] {
        assert!(r.run.max_sigma(0.0, 30.0) < 0.02, "{}", r.run.name);
    }
    // (4.14) on the sliding manifold: ∫₀ᵗ‖e‖² ≤ ½e(0)ᵀPe(0) + ρ²∫₀ᵗ w² at every whole second
    let p = p_matrix();
    let e0 = [0.8, 0.3];
    let v0 =
        0.5 * (p[0][0] * e0[0] * e0[0] + 2.0 * p[0][1] * e0[0] * e0[1] + p[1][1] * e0[1] * e0[1]);
    for r in [i1, i2] {
        let mut tightest = f64::INFINITY;
        for s in 1..=30 {
            let (ie, iw) = r.integrals(f64::from(s));
            let bound = v0 + RHO * RHO * iw;
            assert!(
                ie <= bound,
                "{} t = {s}: ∫‖e‖² = {ie} > {bound}",
                r.run.name
            );
            tightest = tightest.min(bound - ie);
        }
        eprintln!(
            "{}: V(e0) = {v0:.4}, smallest slack of (4.14) {tightest:.4}",
            r.run.name
        );
    }
    // the baseline has no (4.14): its ∫‖e‖² is twice the ISMC's in both cases (measured 10.64
    // vs 5.03 and 10.48 vs 3.41; in case 2 above the ISMC's bound 8.15)
    for (i, l) in [(i1, l1), (i2, l2)] {
        let (ei, el) = (i.integrals(30.0).0, l.integrals(30.0).0);
        assert!(el > 1.8 * ei, "{} {ei} vs {} {el}", i.run.name, l.run.name);
    }
    // case 1, w ∈ L∞: bounded, and smaller than the baseline's (measured 0.512 vs 0.765)
    let (bi, bl) = (i1.run.max_norm(10.0, 30.0), l1.run.max_norm(10.0, 30.0));
    assert!(bi < 0.55 && bi < 0.75 * bl, "ISMC {bi} vs linear {bl}");
    // the thesis' bound γ3⁻¹(β_c) = ρ·max|w| = 0.75 holds too (the rigorous ultimate bound from
    // V̇ ≤ −‖e‖² + ρ²w² is that times √(λmax(P)/λmin(P)), ≈ 3.7 here)
    assert!(bi < RHO * 0.5, "{bi}");
    // case 2, w ∈ L2 ∩ L∞: e → 0 (measured ‖e‖ ≤ 0.0100 on [25, 30], ‖e(30)‖ = 1.85e-3), faster
    // than the baseline (first ‖e‖ ≤ 0.1 at 12.7 s vs 18.0 s; ‖e(30)‖ 8.3e-3)
    assert!(
        i2.run.max_norm(25.0, 30.0) < 0.011,
        "{}",
        i2.run.max_norm(25.0, 30.0)
    );
    assert!(i2.run.max_norm(30.0, 30.0) < 2.5e-3);
    assert!(i2.run.max_norm(29.0, 30.0) < 0.5 * i2.run.max_norm(20.0, 21.0));
    let (ti, tl) = (i2.run.first_below(0.1), l2.run.first_below(0.1));
    assert!(
        ti.zip(tl).is_some_and(|(a, b)| a < 14.0 && b > a + 4.0),
        "{ti:?} vs {tl:?}"
    );
    assert!(l2.run.max_norm(30.0, 30.0) > 3.0 * i2.run.max_norm(30.0, 30.0));
}

/// `smc sim`'s interpreter steps the nonlinear-f controller as the generated one (the SISO path).
#[test]
fn interpreter_matches_generated_nonlinear_ismc() {
    let c = smc_dsl::compile_str(NlIsmcCase1::SOURCE, Default::default()).expect("compiles");
    let mut ip = Interpreter::new(&c).expect("an interpreter");
    let mut gen = NlIsmcCase1::new();
    let ts = NlIsmcCase1::SAMPLE_TIME;
    let mut x = NlIsmcCase1::SIM_X0;
    let mut worst = 0.0f64;
    for k in 0..3000 {
        let t = k as f64 * ts;
        let g = gen.step(t, &x);
        let i = ip.step(t, &x).expect("evaluates");
        for (a, b) in [
            (g.u, i.u),
            (g.sigma, i.sigma),
            (g.u_c, i.u_c),
            (g.u_s, i.u_s),
        ] {
            worst = worst.max((a - b).abs() / (1.0 + a.abs()));
        }
        let dx = NlIsmcCase1::sim_plant(t, &x, g.u);
        x = [x[0] + ts * dx[0], x[1] + ts * dx[1]];
    }
    assert!(worst < 1e-9, "largest relative difference {worst}");
}

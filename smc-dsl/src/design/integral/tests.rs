//! Unit tests of the chapter-4 design: extraction of f, B, E and the roles, the NNᵀ bound, the
//! LMI and its errors.

use crate::design::common::riccati::lmi::{riccati_residual, RiccatiPoint};
use crate::design::Design;
use crate::test_support::err_of;
use crate::{compile_str, CodegenOptions};

fn src(plant: &str, unc: &str, scheme: &str) -> String {
    format!(
        "name: C, sample_time: 0.001, states: [x1, x2], input: u, plant: {{ {plant} }}, \
         uncertainty: {{ {unc} }}, domain: {{ x1 in [-2, 2], x2 in [-2, 2] }}, scheme: integral {{ {scheme} }},"
    )
}

const PLANT: &str = "dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2, \
                     dot(x2) = -2*x1 - 4*x2 + (1 + db)*u + eta + sin(x1)*w1 + cos(x1)*w2";
const UNC: &str = "|db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1";
const SCHEME: &str = "H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta, input_uncertainty: db";

#[test]
fn section_4_4_design_is_certified() {
    let c = compile_str(&src(PLANT, UNC, SCHEME), CodegenOptions::default()).expect("compiles");
    let Design::Integral(d) = &c.design.detail else {
        panic!("not integral")
    };
    assert!(c.design.report.hard_failures().next().is_none());
    let p = d.p.clone().expect("P");
    // P satisfies (4.15) with the exact NNᵀ = [[1, −½], [−½, ¼]] too
    let w = nalgebra::dmatrix![1.0, -0.5; -0.5, 0.25];
    let pt = RiccatiPoint {
        g: nalgebra::dmatrix![0.0, 1.0; -2.0, -4.0],
        b: nalgebra::dmatrix![0.0; 1.0],
        r: 0.1,
        w,
    };
    let res = riccati_residual(&p, &pt, 1.2);
    assert!(res.symmetric_eigen().eigenvalues.max() < 0.0);
}

#[test]
fn nn_bound_dominates_the_exact_value() {
    let c = compile_str(&src(PLANT, UNC, SCHEME), CodegenOptions::default()).expect("compiles");
    let Design::Integral(_) = &c.design.detail else {
        panic!()
    };
    let b = c
        .design
        .report
        .derived
        .iter()
        .find(|x| x.name == "sigma_max_N_bound")
        .unwrap()
        .value;
    assert!(b >= 1.25f64.sqrt() && b < 1.25f64.sqrt() * 1.001, "{b}");
}

#[test]
fn rho_too_small_reports_the_smallest_feasible_rho() {
    let e = err_of(&src(PLANT, UNC, &SCHEME.replace("rho: 1.2", "rho: 0.5")));
    assert!(e.contains("not certified feasible"), "{e}");
    assert!(
        e.contains("smallest ρ the toolkit certifies for r = 0.1 is 1.13"),
        "{e}"
    );
}

#[test]
fn matched_role_is_checked() {
    let e = err_of(&src(
        "dot(x1) = x2 + eta, dot(x2) = -2*x1 - 4*x2 + u",
        "|eta| <= 1",
        "H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta",
    ));
    assert!(e.contains("plant.matched"), "{e}");
}

#[test]
fn hb_zero_is_an_error() {
    let e = err_of(&src(
        "dot(x1) = x2, dot(x2) = -2*x1 - 4*x2 + u",
        "|eta| <= 1",
        "H: [1, 0], r: 0.1, rho: 1.2, alpha: 0.5",
    ));
    assert!(e.contains("hb.invertible"), "{e}");
}

#[test]
fn unknown_role_and_missing_alpha_are_errors() {
    let e = err_of(&src(
        PLANT,
        UNC,
        &SCHEME.replace("matched: eta", "matched: nope"),
    ));
    assert!(
        e.contains("`matched` must name one declared uncertainty"),
        "{e}"
    );
    let e = err_of(&src(PLANT, UNC, &SCHEME.replace("alpha: 0.5, ", "")));
    assert!(e.contains("alpha"), "{e}");
}

#[test]
fn linear_surface_needs_no_lmi() {
    let c = compile_str(
        &src(
            PLANT,
            UNC,
            "H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: db, surface: linear",
        ),
        CodegenOptions::default(),
    )
    .expect("compiles");
    assert!(c.design.report.checks.iter().all(|c| c.id != "eq4.15"));
}

/// A two-input plant (not in the thesis): n = 3, m = 2, B = [[0, 0], [1, 0], [½, 1]].
pub(super) const MIMO: &str =
    "name: M, sample_time: 0.001, states: [x1, x2, x3], inputs: [u1, u2], \
    plant: { dot(x1) = x2 + cos(x3)*w1, \
             dot(x2) = -x1 + x3 + (1 + db)*u1 + eta1 + 0.5*sin(x1)*w1, \
             dot(x3) = -2*x2 - x3 + (1 + db)*(0.5*u1 + u2) + 0.5*eta1 + eta2 }, \
    uncertainty: { |db| <= 0.2, |eta1| <= 1, |eta2| <= 0.5, |w1| <= 0.1 }, \
    domain: { x1 in [-2, 2], x2 in [-2, 2], x3 in [-2, 2] }, \
    scheme: integral { H: [[1, 1, 0], [0, 0, 1]], r: 0.1, rho: RHO, alpha: 0.5, \
                       matched: [eta1, eta2], input_uncertainty: db, boundary_layer: 0.02 },";

#[test]
fn two_input_design_is_certified() {
    let c = compile_str(&MIMO.replace("RHO", "1.5"), CodegenOptions::default());
    let c = match c {
        Ok(c) => c,
        Err(e) => panic!(
            "{}",
            e.into_iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join("\n")
        ),
    };
    let Design::Integral(d) = &c.design.detail else {
        panic!("not integral")
    };
    assert!(c.design.report.hard_failures().next().is_none());
    assert_eq!(d.kappa.len(), 2);
}

#[test]
fn two_input_errors_name_the_fix() {
    let ok = MIMO.replace("RHO", "1.5");
    // H·B singular: both rows of H see only u2's column
    let e = err_of(&ok.replace("H: [[1, 1, 0], [0, 0, 1]]", "H: [[0, 0, 1], [0, 0, 2]]"));
    assert!(e.contains("HB = H·B is singular"), "{e}");
    // H of the wrong size
    let e = err_of(&ok.replace("H: [[1, 1, 0], [0, 0, 1]]", "H: [1, 1, 0]"));
    assert!(e.contains("it is 2×3 (6 entries"), "{e}");
    // ragged rows
    let e = err_of(&ok.replace("H: [[1, 1, 0], [0, 0, 1]]", "H: [[1, 1, 0], [0, 1]]"));
    assert!(
        e.contains("give every row of the matrix the same length"),
        "{e}"
    );
    // one matched name for two inputs
    let e = err_of(&ok.replace("matched: [eta1, eta2]", "matched: eta1"));
    assert!(e.contains("`matched: [eta1, eta2]`"), "{e}");
    // η_2 entering through the wrong column
    let e = err_of(&ok.replace("matched: [eta1, eta2]", "matched: [eta2, eta1]"));
    assert!(e.contains("plant.matched"), "{e}");
    // no H for two inputs
    let e = err_of(&ok.replace("H: [[1, 1, 0], [0, 0, 1]], ", ""));
    assert!(e.contains("one row per input"), "{e}");
}

#[test]
fn bound_conditions_of_4_8() {
    let s = src(
        PLANT,
        "|db| <= 0.2, |eta| <= 1, |w1| <= 0.05, |w2| <= 0.05",
        &format!("{SCHEME}, bound_conditions: all"),
    );
    let c = compile_str(&s, CodegenOptions::default()).expect("compiles");
    let r = &c.design.report;
    let chk = |id: &str| r.checks.iter().find(|c| c.id == id).expect(id).clone();
    let der = |n: &str| r.derived.iter().find(|x| x.name == n).expect(n).value;
    // w ∈ L∞ with β_u(0) > 0: (a) fails (a counterexample), (b) and (c) hold
    assert!(!chk("bound.a").pass && chk("bound.a").lhs < 0.0);
    assert!(chk("bound.b").pass && chk("bound.c").pass);
    let (eta1, rb, cx) = (
        der("bound_c_eta1"),
        der("bound_b_radius"),
        der("bound_a_counterexample_norm"),
    );
    // the counterexample lies inside the uncertified ball, which lies inside the radius of (b)
    // (γ3 ≥ q‖e‖² and β_a ≤ ‖PM‖‖e‖β̄_u put every L ≤ 0 point within it), up to one box
    assert!(cx > 0.0 && cx <= eta1, "{cx} {eta1}");
    assert!(eta1 <= rb + 1e-3, "{eta1} {rb}");
    // independent: L = γ3 + γ4 − β_a > 0 at many points of η1 < ‖e‖ < 2, from P, M = I − bH/(Hb)
    // = [[1, 0], [−½, 0]], N = ME and β_u = ‖E‖_F·‖w̄‖ = √2·0.05·√2 = 0.1 written out here
    let (p11, p12, p22) = (der("P[1][1]"), der("P[1][2]"), der("P[2][2]"));
    let mut worst = f64::INFINITY;
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    for _ in 0..200_000 {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let ang = (seed % 1_000_000) as f64 * 1e-6 * std::f64::consts::TAU;
        let rad = eta1 + (2.0 - eta1) * ((seed >> 20) % 1_000_000) as f64 * 1e-6;
        let (e1, e2) = (rad * ang.cos(), rad * ang.sin());
        let (v1, v2) = (p11 * e1 + p12 * e2, p12 * e1 + p22 * e2);
        // eᵀPM = [v1 − v2/2, 0]
        let beta_a = (v1 - 0.5 * v2).abs() * 0.1;
        // Nᵀ Pe with N = M E, E = [[cos e2, sin e2], [sin e1, cos e1]]: (ME) rows [E1, −E1/2]
        let (n1, n2) = (e2.cos(), e2.sin());
        let g4 = ((n1 * v1 - 0.5 * n1 * v2).powi(2) + (n2 * v1 - 0.5 * n2 * v2).powi(2))
            / (4.0 * 1.2 * 1.2);
        worst = worst.min(e1 * e1 + e2 * e2 + g4 - beta_a);
    }
    assert!(worst > 0.0, "L = {worst} in the certified annulus");
}

#[test]
fn bound_conditions_with_two_inputs() {
    let s = MIMO.replace("RHO", "1.5").replace(
        "boundary_layer: 0.02",
        "boundary_layer: 0.02, bound_conditions: all",
    );
    let t0 = std::time::Instant::now();
    let c = compile_str(&s, CodegenOptions::default()).expect("compiles");
    let dt = t0.elapsed().as_secs_f64();
    let r = &c.design.report;
    for ch in r.checks.iter().filter(|c| c.id.starts_with("bound.")) {
        eprintln!(
            "{} pass={} lhs={} rhs={} {:?}",
            ch.id, ch.pass, ch.lhs, ch.rhs, ch.kind
        );
    }
    for x in r.derived.iter().filter(|x| x.name.starts_with("bound_")) {
        eprintln!("{} = {}", x.name, x.value);
    }
    eprintln!("{dt} s");
    let chk = |id: &str| r.checks.iter().find(|c| c.id == id).expect(id).pass;
    assert!(!chk("bound.a") && chk("bound.b") && chk("bound.c"));
}

#[test]
fn bound_condition_errors() {
    let e = err_of(&src(PLANT, UNC, &format!("{SCHEME}, bound_conditions: d")));
    assert!(
        e.contains("`bound_conditions` is `all`, `a`, `b` or `c`"),
        "{e}"
    );
    let lin = "H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: db, surface: linear, bound_conditions: all";
    let e = err_of(&src(PLANT, UNC, lin));
    assert!(e.contains("use them with `surface: integral`"), "{e}");
    let off = src(PLANT, UNC, &format!("{SCHEME}, bound_conditions: c"))
        .replace("x1 in [-2, 2]", "x1 in [0.5, 2]");
    let e = err_of(&off);
    assert!(e.contains("must contain 0 in its interior"), "{e}");
}

const NL_PLANT: &str = "dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2, \
     dot(x2) = -2*x1 - 4*x2 - 0.5*sin(x1) + (1 + db)*u + eta + sin(x1)*w1 + cos(x1)*w2";

#[test]
fn nonlinear_f_is_certified_at_the_jacobian_vertices() {
    let c = compile_str(&src(NL_PLANT, UNC, SCHEME), CodegenOptions::default()).expect("compiles");
    let Design::Integral(d) = &c.design.detail else {
        panic!()
    };
    assert!(c.design.report.hard_failures().next().is_none());
    let chk = c
        .design
        .report
        .checks
        .iter()
        .find(|c| c.id == "eq4.15")
        .expect("eq4.15");
    assert!(
        chk.pass && chk.statement.contains("vertices"),
        "{}",
        chk.statement
    );
    let p = d.p.clone().expect("P");
    // independent: the HJI (4.11) pointwise, eᵀP f(e) − ‖bᵀPe‖²/r + eᵀe + ‖NᵀPe‖²/(4ρ²) ≤ 0,
    // with the nonlinear f and N = [[cos e2, sin e2], [−½cos e2, −½sin e2]], on a grid
    let mut worst = f64::NEG_INFINITY;
    for i in 0..=200 {
        for j in 0..=200 {
            let (e1, e2) = (-2.0 + 0.02 * f64::from(i), -2.0 + 0.02 * f64::from(j));
            let (v1, v2) = (
                p[(0, 0)] * e1 + p[(0, 1)] * e2,
                p[(1, 0)] * e1 + p[(1, 1)] * e2,
            );
            let f = [e2, -2.0 * e1 - 4.0 * e2 - 0.5 * e1.sin()];
            let nt = [
                e2.cos() * v1 - 0.5 * e2.cos() * v2,
                e2.sin() * v1 - 0.5 * e2.sin() * v2,
            ];
            let h = v1 * f[0] + v2 * f[1] - v2 * v2 / 0.1
                + e1 * e1
                + e2 * e2
                + (nt[0] * nt[0] + nt[1] * nt[1]) / (4.0 * 1.2 * 1.2);
            worst = worst.max(h);
        }
    }
    assert!(worst <= 1e-12, "(4.11) violated: {worst}");
}

#[test]
fn unsupported_nonlinear_forms_are_errors() {
    // f(e, t) with f(0, t) = 0 is certified over t ∈ [0, ∞) (see `time_tests`); a
    // time-varying offset is not
    let t_dep = NL_PLANT.replace("- 0.5*sin(x1)", "- 0.5*sin(t)*x1");
    compile_str(&src(&t_dep, UNC, SCHEME), CodegenOptions::default()).expect("f(e, t)");
    let t_off = NL_PLANT.replace("- 0.5*sin(x1)", "- 0.5*sin(t)");
    let e = err_of(&src(&t_off, UNC, SCHEME));
    assert!(e.contains("f(0, t) ≠ 0"), "{e}");
    let offset = NL_PLANT.replace("- 0.5*sin(x1)", "- 0.5*cos(x1)");
    let e = err_of(&src(&offset, UNC, SCHEME));
    assert!(e.contains("f(0) ≠ 0"), "{e}");
    let b_of = |g: &str| PLANT.replace("(1 + db)*u + eta", &format!("{g}*(1 + db)*u + {g}*eta"));
    // B varies in its second row only: D = diag(0, rad²) ⪰ ΔBΔBᵀ certifies (4.15); with
    // δ̄²I (before) it was refused
    compile_str(
        &src(&b_of("(2 + cos(x1))"), UNC, SCHEME),
        CodegenOptions::default(),
    )
    .expect("B(e) with a diagonal variation bound");
    let b_of_e = b_of("(1 + 0.9*cos(x1))");
    let e = err_of(&src(&b_of_e, UNC, SCHEME));
    assert!(e.contains("B(e) depends on the states"), "{e}");
    // the linear surface accepts B(e)
    let lin = "H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: db, surface: linear";
    compile_str(&src(&b_of_e, UNC, lin), CodegenOptions::default()).expect("linear with B(e)");
}

#[test]
fn a_parameter_interval_is_refused_not_folded() {
    // before: `a` ∈ [1, 3] became 2 in f, F and κ, and (4.15) was certified for that plant only
    let plant = "dot(x1) = x2, dot(x2) = -a*x1 - 4*x2 + u + eta";
    let scheme = "H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta";
    let with = |params: &str| {
        src(plant, "|eta| <= 1", scheme)
            .replace("plant:", &format!("params: {{ {params} }}, plant:"))
    };
    let e = err_of(&with("a = 2 +- 50%"));
    assert!(
        e.contains("scheme `integral` designs for the nominal plant"),
        "{e}"
    );
    assert!(
        e.contains("parameter `a` ∈ [1, 3]") && e.contains("`a = 2`"),
        "{e}"
    );
    compile_str(&with("a = 2"), CodegenOptions::default()).expect("a point value compiles");
}

#[test]
fn a_three_state_design_reports_all_of_p() {
    // before: P[0][2] was reported as `P12` and P[2][2] as `P22`, the rest not at all
    let c = compile_str(&MIMO.replace("RHO", "1.5"), CodegenOptions::default()).expect("compiles");
    let Design::Integral(d) = &c.design.detail else {
        panic!("not integral")
    };
    let p = d.p.clone().expect("P");
    let r = &c.design.report;
    for i in 0..3 {
        for j in 0..3 {
            let name = format!("P[{}][{}]", i + 1, j + 1);
            let v = r.derived.iter().find(|x| x.name == name).map(|x| x.value);
            assert_eq!(v, Some(p[(i, j)]), "{name}");
        }
    }
    assert!(r
        .derived
        .iter()
        .all(|x| !["P11", "P12", "P22"].contains(&x.name.as_str())));
}

//! The thesis' Riccati inequalities as LMIs: chapter 3 Example 1 and §4.4.

use super::lmi::{
    min_feasible_rho, riccati_inequality_lmi, riccati_residual, RhoSearch, RiccatiLmiOptions,
    RiccatiObjective, RiccatiPoint,
};
use nalgebra::{dmatrix, DMatrix};
use solvers::lmi::LmiStatus;

fn g1() -> DMatrix<f64> {
    dmatrix![0.0, 1.0; -2.0, -4.0]
}
fn b1() -> DMatrix<f64> {
    dmatrix![0.0; 1.0]
}
fn point(w: DMatrix<f64>) -> RiccatiPoint {
    RiccatiPoint {
        g: g1(),
        b: b1(),
        r: 0.1,
        w,
    }
}

/// Ch. 3 Example 1, case 1: ρ₁ = 1.8, r₁ = 0.1, the bound C₁C₁ᵀ ⪯ 2I.
#[test]
fn chapter3_example1_is_feasible_and_certified() {
    let w = DMatrix::identity(2, 2) * 2.0;
    let s = riccati_inequality_lmi(
        &g1(),
        &b1(),
        0.1,
        1.8,
        std::slice::from_ref(&w),
        &RiccatiLmiOptions::default(),
    )
    .unwrap();
    assert_eq!(s.lmi.status, LmiStatus::Solved);
    assert!(s.certified, "{:?}", s.riccati_max_eig);
    let p = s.p.clone().unwrap();
    // independent re-check in P coordinates
    let r = riccati_residual(&p, &point(w), 1.8);
    let ev = r.symmetric_eigen().eigenvalues;
    assert!(ev.max() < 0.0, "{ev}");
    println!("P = {p}, lambda_max(R) = {}", ev.max());
}

/// With a small margin, maximising trace X drives P to the minimal solution,
/// which is the stabilising Riccati solution; the thesis prints that P.
#[test]
fn max_trace_x_approaches_thesis_p() {
    for (rho, w, p_thesis) in [
        (
            1.8,
            DMatrix::identity(2, 2) * 2.0,
            dmatrix![5.4398, 0.65719; 0.65719, 0.262],
        ),
        (
            3.0,
            DMatrix::identity(2, 2) * 2.0,
            dmatrix![2.7095, 0.2889; 0.2889, 0.21183],
        ),
    ] {
        let opts = RiccatiLmiOptions {
            margin: 1e-9,
            ..Default::default()
        };
        let s = riccati_inequality_lmi(&g1(), &b1(), 0.1, rho, &[w], &opts).unwrap();
        let p = s.p.unwrap();
        println!("rho {rho}: P = {p}");
        let rel = (&p - &p_thesis).amax() / p_thesis.amax();
        assert!(
            rel < 2e-3,
            "rho {rho}: P = {p}, thesis {p_thesis}, rel {rel}"
        );
    }
}

/// §4.4: F = G₁, r = 0.1, ρ = 1.2, NNᵀ bounded by I ("singular value of N is 1").
#[test]
fn chapter4_example_reproduces_thesis_p() {
    let opts = RiccatiLmiOptions::default();
    let s =
        riccati_inequality_lmi(&g1(), &b1(), 0.1, 1.2, &[DMatrix::identity(2, 2)], &opts).unwrap();
    assert!(
        s.certified,
        "{:?} {:?}",
        s.riccati_max_eig, s.lmi.certificate
    );
    let p = s.p.unwrap();
    let p_thesis = dmatrix![8.9774, 1.1376; 1.1376, 0.32734];
    assert!((&p - &p_thesis).amax() / p_thesis.amax() < 2e-4, "{p}");
}

/// C₁C₁ᵀ = [[1, s], [s, 1]] with s = sin(x₁₁ + x₁₂) ∈ [−1, 1]: the two vertices
/// enclose every value (the LMI is affine in W), and are less conservative than 2I.
#[test]
fn robust_vertices_and_bisection_agree_with_direct_sdp() {
    let vertices = [dmatrix![1.0, 1.0; 1.0, 1.0], dmatrix![1.0, -1.0; -1.0, 1.0]];
    let opts = RiccatiLmiOptions::default();
    let search = RhoSearch {
        lo: 0.05,
        hi: 10.0,
        rel_tol: 1e-5,
        max_steps: 80,
    };
    let robust = min_feasible_rho(&g1(), &b1(), 0.1, &vertices, &search, &opts).unwrap();
    let bound = min_feasible_rho(
        &g1(),
        &b1(),
        0.1,
        &[DMatrix::identity(2, 2) * 2.0],
        &search,
        &opts,
    )
    .unwrap();
    let (rr, rb) = (robust.rho.unwrap(), bound.rho.unwrap());
    println!(
        "min rho: vertices {rr}, 2I bound {rb}; steps {} / {}",
        robust.history.len(),
        bound.history.len()
    );
    assert!(rr <= rb * (1.0 + 1e-4), "{rr} vs {rb}");
    assert!(robust.solution.certified && bound.solution.certified);
    assert!(
        robust.rho_infeasible.unwrap() < rr && rr - robust.rho_infeasible.unwrap() <= 2e-5 * rr
    );
    // at each vertex and inside the hull, R(P) < 0 for the returned P
    let p = robust.solution.p.clone().unwrap();
    for s in [-1.0, -0.3, 0.0, 0.8, 1.0] {
        let w = dmatrix![1.0, s; s, 1.0];
        let ev = riccati_residual(&p, &point(w), rr)
            .symmetric_eigen()
            .eigenvalues
            .max();
        assert!(ev < 0.0, "s {s}: {ev}");
    }
    // the same optimum in one SDP: γ = 1/ρ² enters M affinely; maximise γ
    let rho_direct = direct_min_rho(&vertices, opts.margin, opts.p_max);
    println!("direct SDP min rho {rho_direct}");
    assert!(
        (rr - rho_direct).abs() <= 1e-3 * rho_direct,
        "{rr} vs {rho_direct}"
    );
}

fn direct_min_rho(ws: &[DMatrix<f64>], margin: f64, p_max: f64) -> f64 {
    use solvers::lmi::{LinExpr, LmiProblem, MatExpr, SolveOptions};
    let (g, b, r) = (g1(), b1(), 0.1);
    let mut p = LmiProblem::new();
    let x = p.sym_var(2);
    let gamma = p.scalar_var();
    for (k, w) in ws.iter().enumerate() {
        let xe = MatExpr::var(x);
        let gx = xe.lmul(&g).unwrap();
        let tl = gx
            .add(&gx.transpose())
            .unwrap()
            .scale(-1.0)
            .add_const(&(&b * b.transpose() * (2.0 / r)))
            .unwrap()
            .sub(&MatExpr::scalar(gamma, w / 2.0))
            .unwrap();
        let m =
            MatExpr::blocks(&[vec![tl, xe.clone()], vec![xe, MatExpr::identity(2, 0.5)]]).unwrap();
        p.add_lmi(&format!("M{k}"), m, margin).unwrap();
    }
    p.add_lmi("X", MatExpr::var(x), 1.0 / p_max).unwrap();
    p.maximize(LinExpr::scalar(gamma, 1.0));
    let s = p.solve(&SolveOptions::default()).unwrap();
    assert_eq!(s.status, LmiStatus::Solved);
    1.0 / s.scalar_value(gamma).sqrt()
}

#[test]
fn too_small_rho_is_an_infeasibility_status_and_search_reports_it() {
    let w = DMatrix::identity(2, 2) * 2.0;
    let s = riccati_inequality_lmi(
        &g1(),
        &b1(),
        0.1,
        0.01,
        std::slice::from_ref(&w),
        &RiccatiLmiOptions::default(),
    )
    .unwrap();
    assert!(s.lmi.status.is_infeasible(), "{:?}", s.lmi.status);
    assert!(!s.certified && s.p.is_none());
    let search = RhoSearch {
        lo: 0.001,
        hi: 0.01,
        ..Default::default()
    };
    let r = min_feasible_rho(
        &g1(),
        &b1(),
        0.1,
        &[w],
        &search,
        &RiccatiLmiOptions::default(),
    )
    .unwrap();
    assert!(r.rho.is_none() && r.rho_infeasible == Some(0.01));
}

#[test]
fn max_margin_objective_and_bad_parameters() {
    let w = DMatrix::identity(2, 2) * 2.0;
    let opts = RiccatiLmiOptions {
        objective: RiccatiObjective::MaxMargin,
        ..Default::default()
    };
    let s =
        riccati_inequality_lmi(&g1(), &b1(), 0.1, 1.8, std::slice::from_ref(&w), &opts).unwrap();
    assert!(s.certified);
    assert!(
        s.riccati_max_eig[0] < -1e-3,
        "max-margin P should be well inside: {:?}",
        s.riccati_max_eig
    );
    let d = RiccatiLmiOptions::default();
    use solvers::lmi::LmiError;
    assert!(matches!(
        riccati_inequality_lmi(&g1(), &b1(), 0.0, 1.8, std::slice::from_ref(&w), &d),
        Err(LmiError::InvalidParameter { .. })
    ));
    assert!(matches!(
        riccati_inequality_lmi(&g1(), &b1(), 0.1, -1.0, std::slice::from_ref(&w), &d),
        Err(LmiError::InvalidParameter { .. })
    ));
    assert!(matches!(
        riccati_inequality_lmi(&g1(), &b1(), 0.1, 1.8, &[DMatrix::identity(3, 3)], &d),
        Err(LmiError::Dimension { .. })
    ));
    assert!(matches!(
        riccati_inequality_lmi(&g1(), &b1(), 0.1, 1.8, &[], &d),
        Err(LmiError::Dimension { .. })
    ));
}

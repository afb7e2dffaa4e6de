//! The thesis' Riccati inequalities as LMIs: chapter 3 Example 1 and §4.4.

use nalgebra::{dmatrix, DMatrix};
use solvers::lmi::riccati::{
    min_feasible_rho, riccati_inequality_lmi, riccati_residual, RhoSearch, RiccatiLmiOptions,
    RiccatiObjective, RiccatiPoint,
};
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
        &[w.clone()],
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

//! The solved P matrices printed in the thesis, reproduced to the digits
//! printed (see [`super::care`] for the scaling and the CCᵀ bound).

use super::care::{scalar_bound, solve_thesis_riccati, thesis_terms};
use nalgebra::{dmatrix, DMatrix};
use solvers::riccati::{CareError, CareStatus};

/// Each entry of `p` rounds to the printed value at the printed number of
/// significant digits: |p − printed| ≤ half a unit in the last printed place.
fn assert_printed(p: &DMatrix<f64>, printed: [[(f64, i32); 2]; 2]) {
    for i in 0..2 {
        for j in 0..2 {
            let (v, decimals) = printed[i][j];
            let half_ulp = 0.5 * 10f64.powi(-decimals);
            assert!(
                (p[(i, j)] - v).abs() <= half_ulp,
                "P[{i},{j}] = {} does not round to {v}",
                p[(i, j)]
            );
        }
    }
}

fn g() -> DMatrix<f64> {
    dmatrix![0.0, 1.0; -2.0, -4.0]
}

fn b() -> DMatrix<f64> {
    dmatrix![0.0; 1.0]
}

#[test]
fn chapter3_example1_case1_rho_1_8() {
    let sol = solve_thesis_riccati(&g(), &b(), 0.1, 1.8, &scalar_bound(2, 2.0)).expect("input");
    assert_eq!(sol.status, CareStatus::Stabilising);
    assert!(sol.residual < 1e-14);
    assert_printed(
        &sol.x,
        [[(5.4398, 4), (0.65719, 5)], [(0.65719, 5), (0.262, 3)]],
    );
}

#[test]
fn chapter3_example1_case2_rho_3() {
    let sol = solve_thesis_riccati(&g(), &b(), 0.1, 3.0, &scalar_bound(2, 2.0)).expect("input");
    assert_eq!(sol.status, CareStatus::Stabilising);
    assert_printed(
        &sol.x,
        [[(2.7095, 4), (0.2889, 4)], [(0.2889, 4), (0.21183, 5)]],
    );
}

#[test]
fn chapter4_section4_4_rho_1_2() {
    let sol = solve_thesis_riccati(&g(), &b(), 0.1, 1.2, &scalar_bound(2, 1.0)).expect("input");
    assert_eq!(sol.status, CareStatus::Stabilising);
    assert_printed(
        &sol.x,
        [[(8.9774, 4), (1.1376, 4)], [(1.1376, 4), (0.32734, 5)]],
    );
}

#[test]
fn other_readings_of_the_bound_do_not_reproduce_chapter3() {
    // σ_max(C₁) = 2 read literally (CCᵀ = 4I) gives a different P (P₁₁ ≈ 51.5).
    let sol = solve_thesis_riccati(&g(), &b(), 0.1, 1.8, &scalar_bound(2, 4.0)).expect("input");
    assert!((sol.x[(0, 0)] - 5.4398).abs() > 1.0, "{}", sol.x[(0, 0)]);
}

#[test]
fn thesis_s_is_indefinite_for_chapter3() {
    let (s, q) = thesis_terms(&b(), 0.1, 1.8, &scalar_bound(2, 2.0)).expect("input");
    let ev = s.symmetric_eigenvalues();
    assert!(ev.min() < 0.0 && ev.max() > 0.0);
    assert_eq!(q, DMatrix::identity(2, 2) * 2.0);
    // S = 2(bbᵀ/r − 2I/(4·1.8²))
    let k = 2.0 * 2.0 / (4.0 * 1.8 * 1.8);
    assert!((s[(0, 0)] + k).abs() < 1e-15 && (s[(1, 1)] - (20.0 - k)).abs() < 1e-13);
}

#[test]
fn thesis_parameters_are_validated() {
    let e = solve_thesis_riccati(&g(), &b(), 0.0, 1.0, &scalar_bound(2, 1.0)).unwrap_err();
    assert!(matches!(e, CareError::InvalidParameter { name: "r", .. }));
    let e = solve_thesis_riccati(&g(), &b(), 0.1, -1.0, &scalar_bound(2, 1.0)).unwrap_err();
    assert!(matches!(e, CareError::InvalidParameter { name: "rho", .. }));
    let e = solve_thesis_riccati(&g(), &b(), 0.1, 1.0, &scalar_bound(3, 1.0)).unwrap_err();
    assert!(matches!(e, CareError::DimensionMismatch { .. }));
}

#[test]
fn too_small_rho_has_no_stabilising_solution() {
    // ρ small: S strongly indefinite; the H∞ bound cannot be met and the
    // solver must say so rather than return a wrong P.
    let sol = solve_thesis_riccati(&g(), &b(), 0.1, 0.05, &scalar_bound(2, 2.0)).expect("input");
    assert!(!sol.status.is_stabilising(), "{:?} {}", sol.status, sol.x);
}

//! Bad input (errors) and no-solution problems (statuses) for the CARE solver.

use nalgebra::{dmatrix, DMatrix};
use solvers::riccati::{solve_care, CareError, CareStatus};

#[test]
fn imaginary_axis_hamiltonian_eigenvalues() {
    // A = rotation generator, S = 0, Q = 0: the Hamiltonian has ±i (double).
    let a = dmatrix![0.0, 1.0; -1.0, 0.0];
    let z = DMatrix::zeros(2, 2);
    let sol = solve_care(&a, &z, &z).expect("input");
    assert!(
        matches!(sol.status, CareStatus::ImaginaryAxisEigenvalues { .. }),
        "{:?}",
        sol.status
    );
    assert!(sol.x.iter().all(|v| v.is_nan()));
}

#[test]
fn uncontrollable_unstable_mode_is_not_stabilising() {
    // x₂' = x₂ is neither controllable nor observed (Q₂₂ = 0): eigenvalue 1
    // and −1 in the Hamiltonian are fine but no X makes A − SX stable.
    let a = dmatrix![-1.0, 0.0; 0.0, 1.0];
    let s = dmatrix![1.0, 0.0; 0.0, 0.0];
    let q = dmatrix![1.0, 0.0; 0.0, 0.0];
    let sol = solve_care(&a, &s, &q).expect("input");
    assert!(!sol.status.is_stabilising(), "{:?}", sol.status);
}

#[test]
fn undamped_oscillator_observed_but_uncontrolled() {
    // Marginal mode, S = 0, Q ≻ 0: eigenvalues ±i stay in the Hamiltonian.
    let a = dmatrix![0.0, 2.0; -2.0, 0.0];
    let s = DMatrix::zeros(2, 2);
    let q = DMatrix::identity(2, 2);
    let sol = solve_care(&a, &s, &q).expect("input");
    assert!(!sol.status.is_stabilising(), "{:?}", sol.status);
}

#[test]
fn scalar_lqr_closed_form() {
    // a x + x a − s x² + q = 0 → x = (a + √(a² + s q))/s
    let (a, s, q): (f64, f64, f64) = (0.7, 2.0, 3.0);
    let sol = solve_care(&dmatrix![a], &dmatrix![s], &dmatrix![q]).expect("input");
    let exact = (a + (a * a + s * q).sqrt()) / s;
    assert_eq!(sol.status, CareStatus::Stabilising);
    assert!((sol.x[(0, 0)] - exact).abs() < 1e-14 * exact);
    assert!((sol.closed_loop_eigenvalues[0].re + (a * a + s * q).sqrt()).abs() < 1e-13);
}

#[test]
fn errors_for_malformed_input() {
    let a = DMatrix::<f64>::identity(2, 2);
    let rect = DMatrix::<f64>::zeros(2, 3);
    assert!(matches!(
        solve_care(&rect, &a, &a),
        Err(CareError::NotSquare { name: "A", .. })
    ));
    let big = DMatrix::<f64>::identity(3, 3);
    assert!(matches!(
        solve_care(&a, &big, &a),
        Err(CareError::DimensionMismatch { name: "S", .. })
    ));
    let mut nan = a.clone();
    nan[(0, 1)] = f64::NAN;
    assert!(matches!(
        solve_care(&a, &a, &nan),
        Err(CareError::NonFinite { name: "Q" })
    ));
    let asym = dmatrix![1.0, 1.0; 0.0, 1.0];
    assert!(matches!(
        solve_care(&a, &asym, &a),
        Err(CareError::NotSymmetric { name: "S", .. })
    ));
    let empty = DMatrix::<f64>::zeros(0, 0);
    assert!(matches!(
        solve_care(&empty, &empty, &empty),
        Err(CareError::Empty)
    ));
}

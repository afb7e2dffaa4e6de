//! Lyapunov solver: closed forms, random problems (residual), bad input.

use nalgebra::{dmatrix, DMatrix};
use solvers::lyapunov::{solve_lyapunov, LyapunovError, LyapunovStatus};

/// Deterministic pseudo-random numbers (xorshift), no dependency needed.
fn rng(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

#[test]
fn scalar_closed_form() {
    let sol = solve_lyapunov(&dmatrix![-2.0], &dmatrix![3.0]).expect("input");
    assert_eq!(sol.status, LyapunovStatus::Solved);
    assert!((sol.x[(0, 0)] - 0.75).abs() < 1e-15);
}

#[test]
fn two_by_two_complex_pair_against_kronecker() {
    // A with eigenvalues −0.5 ± 3i (a genuine 2×2 Schur block)
    let a = dmatrix![-0.5, 3.0; -3.0, -0.5];
    let q = dmatrix![1.0, 0.2; 0.2, 2.0];
    let sol = solve_lyapunov(&a, &q).expect("input");
    // (I⊗Aᵀ + Aᵀ⊗I) vec X = −vec Q
    let at = a.transpose();
    let k = at.kronecker(&DMatrix::identity(2, 2)) + DMatrix::identity(2, 2).kronecker(&at);
    let vq = DMatrix::from_column_slice(4, 1, q.as_slice());
    let vx = k.lu().solve(&(-vq)).expect("regular");
    let xk = DMatrix::from_column_slice(2, 2, vx.as_slice());
    assert!(
        (&sol.x - &xk).norm() < 1e-14 * xk.norm(),
        "{} vs {}",
        sol.x,
        xk
    );
}

#[test]
fn random_problems_have_small_residual() {
    let mut seed = 0x5eed_1234_u64;
    for n in 1..=30 {
        let a = DMatrix::from_fn(n, n, |_, _| rng(&mut seed)) - DMatrix::identity(n, n) * 1.5;
        let c = DMatrix::from_fn(n, n, |_, _| rng(&mut seed));
        let q = &c * c.transpose();
        let sol = solve_lyapunov(&a, &q).expect("input");
        assert_eq!(sol.status, LyapunovStatus::Solved, "n={n}");
        let tol = 1e-14 * n as f64;
        assert!(sol.residual < tol, "n={n}: residual {:e}", sol.residual);
        // recompute the residual independently in nalgebra
        let r = a.transpose() * &sol.x + &sol.x * &a + &q;
        let den = (a.transpose() * &sol.x).norm() + (&sol.x * &a).norm() + q.norm();
        assert!(r.norm() / den < tol);
        assert_eq!(sol.x, sol.x.transpose());
    }
}

#[test]
fn nonsymmetric_q_is_solved_too() {
    let a = dmatrix![-1.0, 2.0, 0.0; 0.0, -3.0, 1.0; 0.5, 0.0, -2.0];
    let q = dmatrix![1.0, 2.0, 3.0; 0.0, 1.0, -1.0; 4.0, 0.0, 2.0];
    let sol = solve_lyapunov(&a, &q).expect("input");
    let r = a.transpose() * &sol.x + &sol.x * &a + &q;
    assert!(r.norm() < 1e-13 * q.norm(), "{r}");
}

#[test]
fn singular_operator_is_flagged() {
    // eigenvalues 1 and −1 sum to zero: AᵀX + XA is singular
    let a = dmatrix![1.0, 0.0; 0.0, -1.0];
    let q = dmatrix![0.0, 1.0; 1.0, 0.0];
    let sol = solve_lyapunov(&a, &q).expect("input");
    assert_eq!(sol.status, LyapunovStatus::NearlySingular);
}

#[test]
fn errors_for_malformed_input() {
    let a = DMatrix::<f64>::identity(2, 2);
    assert!(matches!(
        solve_lyapunov(&DMatrix::zeros(2, 3), &a),
        Err(LyapunovError::NotSquare { name: "A", .. })
    ));
    assert!(matches!(
        solve_lyapunov(&a, &DMatrix::identity(3, 3)),
        Err(LyapunovError::DimensionMismatch { a: 2, q: 3 })
    ));
    let mut nan = a.clone();
    nan[(1, 1)] = f64::INFINITY;
    assert!(matches!(
        solve_lyapunov(&nan, &a),
        Err(LyapunovError::NonFinite { name: "A" })
    ));
}

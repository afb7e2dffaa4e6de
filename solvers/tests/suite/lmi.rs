//! The generic LMI layer: packing, expressions, statuses, certificates.

use nalgebra::{dmatrix, DMatrix};
use solvers::lmi::{smat, svec, LinExpr, LmiError, LmiProblem, LmiStatus, MatExpr, SolveOptions};

fn rand_sym(n: usize, seed: u64) -> DMatrix<f64> {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let m = DMatrix::from_fn(n, n, |_, _| next());
    &m + m.transpose()
}

#[test]
fn svec_layout_is_clarabels_scaled_upper_triangle() {
    let m = dmatrix![1.0, 2.0, 4.0; 2.0, 3.0, 5.0; 4.0, 5.0, 6.0];
    let r2 = std::f64::consts::SQRT_2;
    assert_eq!(svec(&m), vec![1.0, 2.0 * r2, 3.0, 4.0 * r2, 5.0 * r2, 6.0]);
    assert!((smat(&svec(&m), 3) - &m).amax() < 1e-15);
    for n in 1..7 {
        let (a, b) = (rand_sym(n, n as u64), rand_sym(n, 100 + n as u64));
        let dot: f64 = svec(&a).iter().zip(svec(&b)).map(|(x, y)| x * y).sum();
        assert!(
            (dot - (&a * &b).trace()).abs() <= 1e-14 * n as f64 * (a.norm() * b.norm()).max(1.0)
        );
    }
}

/// `max t s.t. C − tI ⪰ 0` is `λ_min(C)`: wrong packing (√2, order) changes the answer.
#[test]
fn min_eigenvalue_sdp_matches_nalgebra() {
    for n in [2, 3, 4, 7] {
        let c = rand_sym(n, 7 * n as u64);
        let mut p = LmiProblem::new();
        let t = p.scalar_var();
        p.add_lmi(
            "C - tI",
            MatExpr::constant(c.clone())
                .sub(&MatExpr::scalar(t, DMatrix::identity(n, n)))
                .unwrap(),
            0.0,
        )
        .unwrap();
        p.maximize(LinExpr::scalar(t, 1.0));
        let s = p
            .solve(&SolveOptions {
                chordal_decomposition: false,
                ..Default::default()
            })
            .unwrap();
        assert_eq!(s.status, LmiStatus::Solved);
        let lmin = c.symmetric_eigen().eigenvalues.min();
        assert!(
            (s.objective - lmin).abs() < 1e-7,
            "n {n}: {} vs {lmin}",
            s.objective
        );
        assert!((s.scalar_value(t) - lmin).abs() < 1e-7);
        // dual Z ⪰ 0 with trace 1 (it is the optimal rank-one eigenprojector)
        assert!((s.duals[0].trace() - 1.0).abs() < 1e-6, "{}", s.duals[0]);
    }
}

fn stable_a() -> DMatrix<f64> {
    dmatrix![-1.0, 2.0, 0.0, 0.0; 0.0, -2.0, 1.0, 0.0; 0.0, 0.0, -0.5, 3.0; 0.05, 0.0, 0.0, -1.5]
}

fn lyapunov_problem(a: &DMatrix<f64>) -> (LmiProblem, solvers::lmi::SymVar) {
    let n = a.nrows();
    let mut p = LmiProblem::new();
    let x = p.sym_var(n);
    p.add_lmi("X >= I", MatExpr::var(x), 1.0).unwrap();
    p.add_lmi(
        "-(A'X + XA) >= I",
        MatExpr::lyapunov(a, x).unwrap().scale(-1.0),
        1.0,
    )
    .unwrap();
    p.minimize(LinExpr::trace(&MatExpr::var(x)).unwrap());
    (p, x)
}

#[test]
fn lyapunov_lmi_is_solved_and_certified_independently() {
    let a = stable_a();
    assert!(a.complex_eigenvalues().iter().all(|l| l.re < 0.0));
    let (p, x) = lyapunov_problem(&a);
    let s = p.solve(&SolveOptions::default()).unwrap();
    assert_eq!(s.status, LmiStatus::Solved);
    assert!(s.is_certified(), "{:?}", s.certificate);
    let xv = s.sym_value(x);
    let lyap = -(a.transpose() * &xv + &xv * &a);
    let cert = s.certificate.as_ref().unwrap();
    // the certificate's eigenvalues are those of the matrices recomputed by hand
    let ev = lyap.symmetric_eigen().eigenvalues.min();
    assert!((cert.constraints[1].min_eig - ev).abs() < 1e-10);
    assert!(cert
        .constraints
        .iter()
        .all(|c| c.min_eig >= c.margin - 1e-6));
    assert!(s.residuals.primal < 1e-7 && s.residuals.dual < 1e-7);
}

#[test]
fn unstable_lyapunov_lmi_is_primal_infeasible_not_a_panic() {
    let mut a = stable_a();
    a[(2, 2)] = 0.7; // makes the matrix unstable
    assert!(a.complex_eigenvalues().iter().any(|l| l.re > 0.0));
    let (p, _) = lyapunov_problem(&a);
    let s = p.solve(&SolveOptions::default()).unwrap();
    assert_eq!(s.status, LmiStatus::PrimalInfeasible);
    assert!(s.certificate.is_none() && !s.is_certified());
    assert!(s.residuals.primal_infeasibility.is_finite());
}

#[test]
fn unbounded_objective_is_dual_infeasible() {
    let mut p = LmiProblem::new();
    let x = p.sym_var(4);
    p.add_lmi("X >= 0", MatExpr::var(x), 0.0).unwrap();
    p.maximize(LinExpr::trace(&MatExpr::var(x)).unwrap());
    let s = p.solve(&SolveOptions::default()).unwrap();
    assert_eq!(s.status, LmiStatus::DualInfeasible);
}

#[test]
fn block_expressions_and_construction_errors() {
    let mut p = LmiProblem::new();
    let x = p.sym_var(2);
    let a = dmatrix![1.0, 2.0; 3.0, 4.0];
    // A X is not symmetric
    let ax = MatExpr::var(x).lmul(&a).unwrap();
    assert!(matches!(
        p.add_lmi("AX", ax.clone(), 0.0),
        Err(LmiError::NotSymmetric { .. })
    ));
    // block [[I, AX], [(AX)', I]] is symmetric
    let blk = MatExpr::blocks(&[
        vec![MatExpr::identity(2, 1.0), ax.clone()],
        vec![ax.transpose(), MatExpr::identity(2, 1.0)],
    ])
    .unwrap();
    assert_eq!(blk.shape(), (4, 4));
    let xv = [1.0, 0.5, 2.0];
    let e = blk.eval(&xv);
    let xm = dmatrix![1.0, 0.5; 0.5, 2.0];
    assert!((e.view((0, 2), (2, 2)) - &a * &xm).amax() < 1e-15);
    assert!((e.view((2, 0), (2, 2)) - (&a * &xm).transpose()).amax() < 1e-15);
    p.add_lmi("block", blk, 0.0).unwrap();
    // mismatched blocks and sums
    assert!(matches!(
        MatExpr::blocks(&[vec![MatExpr::zeros(2, 2), MatExpr::zeros(3, 2)]]),
        Err(LmiError::Dimension { .. })
    ));
    assert!(matches!(
        MatExpr::zeros(2, 2).add(&MatExpr::zeros(3, 3)),
        Err(LmiError::Dimension { .. })
    ));
    assert!(matches!(
        MatExpr::var(x).lmul(&DMatrix::zeros(2, 3)),
        Err(LmiError::Dimension { .. })
    ));
    assert!(matches!(
        p.add_lmi("nan", MatExpr::identity(2, f64::NAN), 0.0),
        Err(LmiError::NonFinite(_))
    ));
    // sandwich L X R equals the explicit product
    let l = dmatrix![1.0, 0.0; 2.0, 1.0; 0.0, 3.0];
    let sw = MatExpr::sandwich(&l, x, &l.transpose()).unwrap();
    assert!((sw.eval(&xv) - &l * &xm * l.transpose()).amax() < 1e-14);
}

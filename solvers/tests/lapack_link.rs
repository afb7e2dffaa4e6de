//! Link test: a real clarabel SDP solve in a binary that does not call any
//! function of `solvers`; it only links the crate (`use solvers as _`). The
//! BLAS/LAPACK symbols clarabel needs must come from `solvers::lapack` through
//! rustc's `symbols.o` (see the module docs). If clarabel starts calling a
//! routine we do not provide, this test binary fails to link.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;
use solvers as _;

/// Symmetric test matrix with a known spectrum spread.
fn c_matrix(n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| {
        ((i * 7 + j * 7 + i * j) % 11) as f64 / 5.0 - 1.0 + if i == j { i as f64 } else { 0.0 }
    })
}

/// `min tr(C X) s.t. tr X = 1, X ⪰ 0` has optimum `λ_min(C)`.
#[test]
fn clarabel_sdp_with_psd_cone_6_and_no_chordal_decomposition() {
    let n = 6;
    let nv = n * (n + 1) / 2;
    let c = c_matrix(n);
    let sq2 = std::f64::consts::SQRT_2;
    let (mut q, mut tr) = (Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..=j {
            q.push(if i == j { c[(i, j)] } else { sq2 * c[(i, j)] });
            tr.push(if i == j { 1.0 } else { 0.0 });
        }
    }
    // rows 0: trace row (zero cone); rows 1..: -I (PSD cone on x = svec X)
    let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
    for (k, t) in tr.iter().enumerate() {
        if *t != 0.0 {
            ri.push(0);
            ci.push(k);
            vi.push(1.0);
        }
        ri.push(1 + k);
        ci.push(k);
        vi.push(-1.0);
    }
    let a = CscMatrix::new_from_triplets(1 + nv, nv, ri, ci, vi);
    let mut b = vec![0.0; 1 + nv];
    b[0] = 1.0;
    let cones = [
        SupportedConeT::ZeroConeT(1),
        SupportedConeT::PSDTriangleConeT(n),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .chordal_decomposition_enable(false)
        .build()
        .unwrap();
    let p = CscMatrix::zeros((nv, nv));
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap();
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved);
    let lmin = c.symmetric_eigen().eigenvalues.min();
    assert!(
        (solver.solution.obj_val - lmin).abs() < 1e-7,
        "{} vs {lmin}",
        solver.solution.obj_val
    );
}

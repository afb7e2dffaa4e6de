//! Which provided routines a clarabel SDP solve really calls (via the call
//! counters of `solvers::lapack`): proves clarabel uses *these* definitions and
//! that the link tests exercise every routine clarabel uses.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;
use solvers::lapack::{call_counts, PROVIDED_SYMBOLS};

/// `max t s.t. C − t I ⪰ 0` (optimum `λ_min(C)`) for a banded `C` of bandwidth `bw`.
fn lambda_min_sdp(n: usize, bw: usize, chordal: bool) -> (SolverStatus, f64, f64) {
    let c = DMatrix::from_fn(n, n, |i, j| {
        let d = i.abs_diff(j);
        if d > bw {
            0.0
        } else if d == 0 {
            2.0 + (i % 3) as f64
        } else {
            1.0 / (1.0 + d as f64 + (i + j) as f64 * 0.1)
        }
    });
    let sq2 = std::f64::consts::SQRT_2;
    // s = svec(C) - t svec(I): column of t is svec(I), b = svec(C); only band entries listed.
    let (mut rows, mut b) = (Vec::new(), Vec::new());
    let mut k = 0;
    for j in 0..n {
        for i in 0..=j {
            b.push(if i == j { c[(i, j)] } else { sq2 * c[(i, j)] });
            if i == j {
                rows.push(k);
            }
            k += 1;
        }
    }
    let a = CscMatrix::new_from_triplets(
        b.len(),
        1,
        rows.clone(),
        vec![0; rows.len()],
        vec![1.0; rows.len()],
    );
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .chordal_decomposition_enable(chordal)
        .chordal_decomposition_merge_method("none".to_string())
        .chordal_decomposition_complete_dual(true)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(
        &CscMatrix::zeros((1, 1)),
        &[-1.0],
        &a,
        &b,
        &[SupportedConeT::PSDTriangleConeT(n)],
        settings,
    )
    .unwrap();
    solver.solve();
    let lmin = c.symmetric_eigen().eigenvalues.min();
    (solver.solution.status, -solver.solution.obj_val, lmin)
}

fn delta(before: [usize; 8], after: [usize; 8]) -> Vec<(&'static str, usize)> {
    PROVIDED_SYMBOLS
        .iter()
        .zip(before.iter().zip(after))
        .map(|(s, (b, a))| (*s, a - b))
        .collect()
}

#[test]
fn dense_and_chordal_sdp_solves_call_every_routine_clarabel_uses() {
    // dense: one 8 × 8 PSD cone, chordal decomposition off
    let before = call_counts();
    let (status, obj, lmin) = lambda_min_sdp(8, 7, false);
    assert_eq!(status, SolverStatus::Solved);
    assert!((obj - lmin).abs() < 1e-7, "{obj} vs {lmin}");
    let dense = delta(before, call_counts());
    println!("dense SDP calls: {dense:?}");
    for (name, calls) in &dense {
        match *name {
            "dpotrs_" | "dgesvd_" => {}
            _ => assert!(*calls > 0, "{name} not exercised: {dense:?}"),
        }
    }
    // banded 12 × 12 with chordal decomposition and dual completion: cliques of
    // size 5 with separators of size 4, so the completion uses dpotrf_/dpotrs_.
    let before = call_counts();
    let (status, obj, lmin) = lambda_min_sdp(12, 4, true);
    assert_eq!(status, SolverStatus::Solved);
    assert!((obj - lmin).abs() < 1e-7, "{obj} vs {lmin}");
    let chordal = delta(before, call_counts());
    println!("chordal SDP calls: {chordal:?}");
    assert!(
        chordal.iter().any(|(n, c)| *n == "dpotrs_" && *c > 0),
        "dpotrs_ not exercised: {chordal:?}"
    );
}

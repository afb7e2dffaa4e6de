//! LMI benchmarks: the chapter-3 Example-1 Riccati LMI (a 4 × 4 PSD cone) and
//! 10 × 10 LMIs (a Riccati LMI with n = 5, and a Lyapunov LMI with n = 10, whose
//! PSD cones are 10 × 10), solved end to end through clarabel and the pure-Rust
//! BLAS/LAPACK provider, including assembly and the eigenvalue certificate.
//!
//! Run: `cargo bench -p solvers --bench lmi -- --warm-up-time 1 --measurement-time 2`.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{dmatrix, DMatrix};
use solvers::lmi::riccati::{riccati_inequality_lmi, RiccatiLmiOptions};
use solvers::lmi::{LinExpr, LmiProblem, MatExpr, SolveOptions};
use std::hint::black_box;

/// A fixed stable chain `ẋᵢ = −(1 + i/n) xᵢ + x_{i+1}`, input on the last state.
fn chain(n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let a = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            -(1.0 + i as f64 / n as f64)
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    });
    let b = DMatrix::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
    (a, b)
}

fn bench(c: &mut Criterion) {
    let g1 = dmatrix![0.0, 1.0; -2.0, -4.0];
    let b1 = dmatrix![0.0; 1.0];
    let w = DMatrix::identity(2, 2) * 2.0;
    let opts = RiccatiLmiOptions::default();
    c.bench_function("riccati_lmi_ch3_example1", |bch| {
        bch.iter(|| {
            let s = riccati_inequality_lmi(
                black_box(&g1),
                &b1,
                0.1,
                1.8,
                std::slice::from_ref(&w),
                &opts,
            )
            .unwrap();
            assert!(s.certified);
            s
        })
    });

    let (a5, b5) = chain(5);
    let w5 = DMatrix::identity(5, 5) * 0.5;
    c.bench_function("riccati_lmi_n5_cone10x10", |bch| {
        bch.iter(|| {
            let s = riccati_inequality_lmi(
                black_box(&a5),
                &b5,
                0.1,
                2.0,
                std::slice::from_ref(&w5),
                &opts,
            )
            .unwrap();
            assert!(s.certified);
            s
        })
    });

    let (a10, _) = chain(10);
    c.bench_function("lyapunov_lmi_n10_cone10x10", |bch| {
        bch.iter(|| {
            let mut p = LmiProblem::new();
            let x = p.sym_var(10);
            p.add_lmi("X >= I", MatExpr::var(x), 1.0).unwrap();
            let lyap = MatExpr::lyapunov(black_box(&a10), x).unwrap().scale(-1.0);
            p.add_lmi("-(A'X + XA) >= I", lyap, 1.0).unwrap();
            p.minimize(LinExpr::trace(&MatExpr::var(x)).unwrap());
            let s = p.solve(&SolveOptions::default()).unwrap();
            assert!(s.is_certified());
            s
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

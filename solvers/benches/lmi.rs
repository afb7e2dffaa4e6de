//! LMI benchmarks: a Riccati-type LMI with n = 2 (a 4 × 4 PSD cone) and 10 × 10
//! LMIs (the same Riccati-type LMI with n = 5, and a Lyapunov LMI with n = 10,
//! whose PSD cones are 10 × 10), solved end to end through clarabel and the
//! pure-Rust BLAS/LAPACK provider, including assembly and the eigenvalue
//! certificate.
//!
//! The Riccati-type LMI is written here with the generic API: for `(G, B, r, W, ρ)`
//!
//! ```text
//! [ −(GX + XGᵀ) + 2BBᵀ/r − W/(2ρ²)   X  ]
//! [              X                   ½I ]  ⪰ 10⁻⁶·I,   X ⪰ 10⁻⁶·I,   maximise trace X,
//! ```
//!
//! then `P = X⁻¹` and `λ_min(P) > 0` are checked (`smc-dsl` states the thesis'
//! inequalities (3.25)/(4.15) this way; the n = 2 case is its chapter-3 Example 1,
//! `G = [[0, 1], [−2, −4]]`, `B = [0; 1]`, `r = 0.1`, `ρ = 1.8`, `W = 2I`).
//!
//! Run: `cargo bench -p solvers --bench lmi -- --warm-up-time 1 --measurement-time 2`.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{dmatrix, DMatrix};
use solvers::lmi::{sym_eigs, LinExpr, LmiProblem, MatExpr, SolveOptions};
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

/// The Riccati-type LMI of the module docs, solved; `true` when the LMI
/// certificate holds and `P = X⁻¹` is positive definite.
fn riccati_lmi(g: &DMatrix<f64>, b: &DMatrix<f64>, r: f64, rho: f64, w: &DMatrix<f64>) -> bool {
    let (margin, p_max) = (1e-6, 1e6);
    let n = g.nrows();
    let mut prob = LmiProblem::new();
    let x = prob.sym_var(n);
    let xe = MatExpr::var(x);
    let gx = xe.lmul(g).unwrap();
    let c = b * b.transpose() * (2.0 / r) - w / (2.0 * rho * rho);
    let top_left = gx
        .add(&gx.transpose())
        .unwrap()
        .scale(-1.0)
        .add_const(&c)
        .unwrap();
    let m = MatExpr::blocks(&[
        vec![top_left, xe.clone()],
        vec![xe.clone(), MatExpr::identity(n, 0.5)],
    ])
    .unwrap();
    prob.add_lmi("riccati", m, margin).unwrap();
    prob.add_lmi("X >= I/p_max", xe.clone(), 1.0 / p_max)
        .unwrap();
    prob.maximize(LinExpr::trace(&xe).unwrap());
    let s = prob.solve(&SolveOptions::default()).unwrap();
    let p = s.sym_value(x).try_inverse();
    s.is_certified() && p.is_some_and(|p| sym_eigs(&p).0.first().is_some_and(|&l| l > 0.0))
}

fn bench(c: &mut Criterion) {
    let g1 = dmatrix![0.0, 1.0; -2.0, -4.0];
    let b1 = dmatrix![0.0; 1.0];
    let w = DMatrix::identity(2, 2) * 2.0;
    c.bench_function("riccati_lmi_ch3_example1", |bch| {
        bch.iter(|| assert!(riccati_lmi(black_box(&g1), &b1, 0.1, 1.8, &w)))
    });

    let (a5, b5) = chain(5);
    let w5 = DMatrix::identity(5, 5) * 0.5;
    c.bench_function("riccati_lmi_n5_cone10x10", |bch| {
        bch.iter(|| assert!(riccati_lmi(black_box(&a5), &b5, 0.1, 2.0, &w5)))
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

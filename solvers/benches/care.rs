//! CARE timing for n = 2, 4, 8, 10, 16 on the scipy fixture problems (LQR-type
//! and indefinite H∞ `S`). Compare with `fixtures/time_scipy_care.py`, which
//! times scipy's `solve_continuous_are` on the same problems.
//!
//! `cargo bench -p solvers --bench care -- --warm-up-time 1 --measurement-time 2`

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::DMatrix;
use serde_json::Value;
use solvers::riccati::solve_care;

fn mat(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .map(|r| {
            r.iter()
                .map(|row| {
                    row.as_array()
                        .map(|x| x.iter().filter_map(Value::as_f64).collect())
                        .unwrap_or_default()
                })
                .collect()
        })
        .unwrap_or_default();
    DMatrix::from_fn(rows.len(), rows.first().map_or(0, Vec::len), |i, j| {
        rows[i][j]
    })
}

fn care(c: &mut Criterion) {
    let v: Value =
        serde_json::from_str(include_str!("../fixtures/care.json")).expect("fixture json");
    let cases = v["cases"].as_array().cloned().unwrap_or_default();
    let mut group = c.benchmark_group("care");
    for kind in ["lqr", "hinf"] {
        for n in [2usize, 4, 8, 10, 16] {
            let name = format!("{kind}_n{n}");
            let Some(case) = cases.iter().find(|c| c["name"] == name.as_str()) else {
                continue;
            };
            let (a, s, q) = (mat(&case["a"]), mat(&case["s"]), mat(&case["q"]));
            group.bench_with_input(BenchmarkId::new(kind, n), &(a, s, q), |bch, (a, s, q)| {
                bch.iter(|| {
                    solve_care(black_box(a), black_box(s), black_box(q)).map(|r| r.residual)
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, care);
criterion_main!(benches);

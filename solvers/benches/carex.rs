//! CARE timing over the CAREX collection (scipy's 20 test cases, fixtures in
//! `tests/fixtures/carex/`). Compare with `tests/fixtures/carex/time_scipy.py`,
//! which times scipy's `solve_continuous_are` on the same problems.
//!
//! `cargo bench -p solvers --bench carex -- --warm-up-time 1 --measurement-time 2`
//! (case 19, n = 421, takes seconds per solve: filter it out with a regex
//! such as `'carex/case(0|1[0-8]?|[2-9])/'` or run it alone with
//! `carex/case19`).

#[path = "../tests/fixtures/carex/load.rs"]
mod load;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use solvers::riccati::solve_care;

fn carex(c: &mut Criterion) {
    let mut group = c.benchmark_group("carex");
    for k in 0..load::FILES.len() {
        let case = load::case(k);
        let n = case.a.nrows();
        if n > 100 {
            group.sample_size(10);
        }
        group.bench_with_input(
            BenchmarkId::new(format!("case{k}"), n),
            &(case.a, case.s, case.q),
            |bch, (a, s, q)| {
                bch.iter(|| {
                    solve_care(black_box(a), black_box(s), black_box(q)).map(|r| r.residual)
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, carex);
criterion_main!(benches);

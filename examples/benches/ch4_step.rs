//! ns/step of the generated chapter-4 controllers (ISMC and the linear-surface baseline) against
//! a hand-written implementation of the same ISMC law (`smc_examples::ch4::hand`), with the same
//! formula and with β simplified by cos² + sin² = 1.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use smc_examples::ch4::{hand::HandIsmc, IsmcCase1, LinearCase1};

/// 256 samples along a decaying closed-loop-like trajectory.
fn samples() -> Vec<(f64, [f64; 2])> {
    (0..256)
        .map(|k| {
            let t = 0.001 * k as f64;
            let d = 0.5 * (-3.0 * t).exp();
            (t, [d * (5.0 * t).cos(), -d * (5.0 * t).sin()])
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let xs = samples();
    let mut g = c.benchmark_group("IsmcCase1_f64");
    g.throughput(criterion::Throughput::Elements(xs.len() as u64));
    g.bench_function("generated", |b| {
        let mut c = IsmcCase1::new();
        b.iter(|| {
            for (t, x) in &xs {
                let o = c.step(black_box(*t), black_box(x));
                black_box((o.u, o.sigma, o.fault));
            }
        })
    });
    g.bench_function("hand", |b| {
        let mut c = HandIsmc::default();
        b.iter(|| {
            for (t, x) in &xs {
                black_box(c.step(black_box(*t), black_box(x)));
            }
        })
    });
    g.bench_function("hand_simplified", |b| {
        let mut c = HandIsmc::default();
        c.simplified = true;
        b.iter(|| {
            for (t, x) in &xs {
                black_box(c.step(black_box(*t), black_box(x)));
            }
        })
    });
    g.bench_function("linear_surface_generated", |b| {
        let mut c = LinearCase1::new();
        b.iter(|| {
            for (t, x) in &xs {
                let o = c.step(black_box(*t), black_box(x));
                black_box((o.u, o.sigma, o.fault));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

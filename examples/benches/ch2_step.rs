//! ns/step of the generated chapter-2 controller (SMC with closed-loop filtering, §2.5) against a
//! careful hand-written implementation of the same law (`smc_examples::ch2::hand`), SPEC §6.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use smc_examples::ch2::{hand::HandVdpFiltering, VdpFiltering};

/// 256 samples of a closed-loop-like trajectory; the controllers run through the reaching and
/// the sliding phase (t_r = 0.075 s at σ(0) = −1.5) within the first pass.
fn samples() -> Vec<(f64, [f64; 2])> {
    (0..256)
        .map(|k| {
            let t = 1e-3 * k as f64;
            (t, [1.5 + 0.5 * (-(5.0 * t)).exp().sin(), (3.0 * t).cos()])
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let xs = samples();
    let mut g = c.benchmark_group("VdpFiltering_f64");
    g.throughput(criterion::Throughput::Elements(xs.len() as u64));
    g.bench_function("generated", |b| {
        let mut c = VdpFiltering::new();
        b.iter(|| {
            for (t, x) in &xs {
                let o = c.step(black_box(*t), black_box(x));
                black_box((o.u, o.sigma, o.fault));
            }
        })
    });
    g.bench_function("hand", |b| {
        let mut c = HandVdpFiltering::new();
        b.iter(|| {
            for (t, x) in &xs {
                black_box(c.step(black_box(*t), black_box(x)));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

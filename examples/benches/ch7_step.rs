//! ns/step of the generated chapter-7 robot controllers against the hand-written implementation
//! of the same gain-shaped law (`smc_examples::ch7::hand`, same contract: phase logic, ZOH filters,
//! ψ, fault on non-finite input; same `Real` trig).
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use smc_examples::ch7::{hand::HandGainShaped, Arm3GainShaped, ArmConventional, ArmGainShaped};

/// 256 samples along the §7.5 trajectory with a decaying offset, crossing the surface so both
/// phases and both signs of σ are exercised.
fn samples() -> Vec<(f64, [f64; 2], [f64; 2])> {
    (0..256)
        .map(|k| {
            let t = 0.004 * k as f64;
            let c = 1.0 - (2.0 * std::f64::consts::PI * t).cos();
            let off = 0.3 * (-3.0 * t).exp() * (40.0 * t).cos();
            (
                t,
                [30f64.to_radians() * c + off, 45f64.to_radians() * c - off],
                [off * 5.0, -off * 5.0],
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let xs = samples();
    let mut g = c.benchmark_group("ArmGainShaped_f64");
    g.throughput(criterion::Throughput::Elements(xs.len() as u64));
    g.bench_function("generated", |b| {
        b.iter(|| {
            let mut c = ArmGainShaped::new();
            for (t, q, dq) in &xs {
                let o = c.step(black_box(*t), black_box(q), black_box(dq));
                black_box((o.u, o.sigma, o.fault));
            }
        })
    });
    g.bench_function("hand", |b| {
        b.iter(|| {
            let mut c = HandGainShaped::new();
            for (t, q, dq) in &xs {
                black_box(c.step(black_box(*t), black_box(q), black_box(dq)));
            }
        })
    });
    g.finish();
    let mut g = c.benchmark_group("ArmConventional_f64");
    g.throughput(criterion::Throughput::Elements(xs.len() as u64));
    g.bench_function("generated", |b| {
        b.iter(|| {
            let mut c = ArmConventional::new();
            for (t, q, dq) in &xs {
                black_box(c.step(black_box(*t), black_box(q), black_box(dq)).u);
            }
        })
    });
    g.finish();
    let xs3: Vec<(f64, [f64; 3], [f64; 3])> = xs
        .iter()
        .map(|(t, q, dq)| (*t, [q[0], q[1], 0.5 * q[0]], [dq[0], dq[1], 0.5 * dq[0]]))
        .collect();
    let mut g = c.benchmark_group("Arm3GainShaped_f64");
    g.throughput(criterion::Throughput::Elements(xs3.len() as u64));
    g.bench_function("generated", |b| {
        b.iter(|| {
            let mut c = Arm3GainShaped::new();
            for (t, q, dq) in &xs3 {
                black_box(c.step(black_box(*t), black_box(q), black_box(dq)).u);
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

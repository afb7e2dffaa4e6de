//! ns/step of the generated chapter-6 controllers against a careful hand-written implementation
//! of the same law (SPEC §6: within 1.1×).
//!
//! The hand-written law: σ = e2 + 5e1 with x1d = 1 − sin t, x2d = −cos t; u_c = sin t − 5e2;
//! u_s = −k·s(σ), k = 10.1; with the same contract as the generated code (non-finite input or
//! result → fault sample with u = 0), and the same `sin`/`cos` (`smc_runtime::Real`), so the ratio
//! measures the generated law, not a different trig implementation.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use smc_examples::ch6::{self, single};

use smc_examples::ch6::hand::*;

/// 256 samples along a closed-loop-like trajectory (the reference plus a decaying offset), so
/// branches in the switching functions are exercised as in use.
fn samples() -> Vec<(f64, [f64; 2])> {
    (0..256)
        .map(|k| {
            let t = 0.02 * k as f64;
            let off = 0.5 * (-t).exp() * (7.0 * t).cos();
            (t, [1.0 - t.sin() + off, -t.cos() - off])
        })
        .collect()
}

macro_rules! pair {
    ($c:expr, $group:literal, $T:ty, $gen:ty, $hand:ident) => {{
        let xs: Vec<($T, [$T; 2])> = samples()
            .iter()
            .map(|&(t, x)| (t as $T, [x[0] as $T, x[1] as $T]))
            .collect();
        let mut g = $c.benchmark_group($group);
        g.throughput(criterion::Throughput::Elements(xs.len() as u64));
        g.bench_function("generated", |b| {
            let mut c = <$gen>::new();
            b.iter(|| {
                for (t, x) in &xs {
                    let o = c.step(black_box(*t), black_box(x));
                    black_box((o.u, o.sigma, o.fault));
                }
            })
        });
        g.bench_function("hand", |b| {
            b.iter(|| {
                for (t, x) in &xs {
                    black_box($hand(black_box(*t), black_box(x)));
                }
            })
        });
        g.finish();
    }};
}

fn bench(c: &mut Criterion) {
    pair!(c, "Case1New_f64", f64, ch6::Case1New, hand_new_f64);
    pair!(c, "Case2bSat_f64", f64, ch6::Case2bSat, hand_sat_f64);
    pair!(
        c,
        "Case1Zinober_f64",
        f64,
        ch6::Case1Zinober,
        hand_zinober_f64
    );
    pair!(c, "Case1Sign_f64", f64, ch6::Case1Sign, hand_sign_f64);
    pair!(c, "Case1New_f32", f32, single::Case1NewF32, hand_new_f32);
    pair!(c, "Case2bSat_f32", f32, single::Case2bSatF32, hand_sat_f32);
}

criterion_group!(benches, bench);
criterion_main!(benches);

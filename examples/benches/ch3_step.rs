//! ns/step of the generated chapter-3 controllers (§3.5 Example 1, ρ1 = 1.8 and 3), over 256
//! samples along a closed-loop-like trajectory (the reference plus a decaying offset).
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use smc_examples::ch3::{HinfEx1Rho18, HinfEx1Rho3};

fn samples() -> Vec<(f64, [f64; 3])> {
    (0..256)
        .map(|k| {
            let t = 0.02 * k as f64;
            let pi = std::f64::consts::PI;
            let off = 0.5 * (-t).exp() * (7.0 * t).cos();
            (
                t,
                [
                    0.2 * (pi * t).sin() + off,
                    0.2 * pi * (pi * t).cos() - off,
                    0.3 * off,
                ],
            )
        })
        .collect()
}

macro_rules! bench {
    ($c:expr, $name:literal, $ty:ty) => {{
        let xs = samples();
        let mut g = $c.benchmark_group($name);
        g.throughput(criterion::Throughput::Elements(xs.len() as u64));
        g.bench_function("generated", |b| {
            let mut c = <$ty>::new();
            b.iter(|| {
                for (t, x) in &xs {
                    let o = c.step(black_box(*t), black_box(x));
                    black_box((o.u, o.sigma, o.fault));
                }
            })
        });
        g.finish();
    }};
}

fn ch3(c: &mut Criterion) {
    bench!(c, "ch3_ex1_rho1_1.8", HinfEx1Rho18);
    bench!(c, "ch3_ex1_rho1_3", HinfEx1Rho3);
}

criterion_group!(benches, ch3);
criterion_main!(benches);

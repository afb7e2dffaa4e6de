//! ns/step of the generated chapter-3 controllers (§3.5 Example 1, ρ1 = 1.8 and 3; Example 2 with
//! the scheduled P̂(x11), f64 and f32), over 256 samples along a closed-loop-like trajectory (the
//! reference plus a decaying offset), and of the hand-written Example-1 law (`ch3::hand`).
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use smc_examples::ch3::hand::HandEx1;
use smc_examples::ch3::{HinfEx1Rho18, HinfEx1Rho3, HinfEx2, HinfEx2F32};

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

/// Example 2's four states along the same kind of trajectory.
fn samples4() -> Vec<(f64, [f64; 4])> {
    samples()
        .into_iter()
        .map(|(t, x)| (t, [x[0], x[1], x[2], -0.5 * x[2]]))
        .collect()
}

fn ch3(c: &mut Criterion) {
    bench!(c, "ch3_ex1_rho1_1.8", HinfEx1Rho18);
    bench!(c, "ch3_ex1_rho1_3", HinfEx1Rho3);
    {
        let xs = samples();
        let mut g = c.benchmark_group("ch3_ex1_rho1_1.8");
        g.throughput(criterion::Throughput::Elements(xs.len() as u64));
        g.bench_function("hand", |b| {
            let h = HandEx1::from_report(&HinfEx1Rho18::REPORT, 0.1, 1.0, 0.1);
            b.iter(|| {
                for (t, x) in &xs {
                    let o = h.step(black_box(*t), black_box(x));
                    black_box((o.u, o.sigma));
                }
            })
        });
        g.finish();
    }
    let xs = samples4();
    let mut g = c.benchmark_group("ch3_ex2");
    g.throughput(criterion::Throughput::Elements(xs.len() as u64));
    g.bench_function("generated_f64", |b| {
        let mut c = HinfEx2::new();
        b.iter(|| {
            for (t, x) in &xs {
                let o = c.step(black_box(*t), black_box(x));
                black_box((o.u, o.sigma, o.fault));
            }
        })
    });
    let xs32: Vec<(f32, [f32; 4])> = xs
        .iter()
        .map(|(t, x)| (*t as f32, x.map(|v| v as f32)))
        .collect();
    g.bench_function("generated_f32", |b| {
        let mut c = HinfEx2F32::new();
        b.iter(|| {
            for (t, x) in &xs32 {
                let o = c.step(black_box(*t), black_box(x));
                black_box((o.u, o.sigma, o.fault));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, ch3);
criterion_main!(benches);

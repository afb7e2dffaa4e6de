//! Closed-loop simulation throughput: thesis §6.4 case 1 (new scheme) for 20 s at Ts = 0.02 s
//! (1000 controller samples), with 10 and with 1 RK4 substeps per sample.
//!
//! `cargo bench -p smc-runtime --bench sim -- --warm-up-time 1 --measurement-time 2`
//! Steps/s = 1000 samples / reported time (criterion prints elements/s as "thrpt").

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use smc_runtime::sim::{simulate, FnPlant, Metrics, MetricsConfig, SimConfig};
use smc_runtime::switching::{delta1, new_fractional};
use std::hint::black_box;

fn case1(substeps: u32) -> f64 {
    let plant = FnPlant(|_t: f64, x: &[f64; 2], u: &[f64; 1], dx: &mut [f64; 2]| {
        dx[0] = x[1];
        dx[1] = u[0];
    });
    let cfg = SimConfig::new(0.02, 20.0).with_substeps(substeps);
    let d1 = delta1(0.2, 0.1);
    let mut m = Metrics::<1>::new(MetricsConfig::new(0.1));
    let sigma = |t: f64, x: &[f64; 2]| {
        let e1 = x[0] - (1.0 - libm::sin(t));
        let e2 = x[1] + libm::cos(t);
        (e2 + 5.0 * e1, e2)
    };
    let controller = |t: f64, _k: u64, y: &[f64; 2]| {
        let (s, e2) = sigma(t, y);
        [libm::sin(t) - 5.0 * e2 - new_fractional(s, 10.1, 0.2, d1)]
    };
    let out = simulate(
        &plant,
        black_box([1.5, 0.0]),
        &cfg,
        |_, _| [10.0],
        controller,
        |r| {
            let (s, _) = sigma(r.t, &r.x);
            m.update(r.t, s, s, &r.u);
        },
    );
    out.x[0] + m.report().chattering_index
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("chapter6_case1_closed_loop");
    g.throughput(Throughput::Elements(1000));
    for substeps in [10u32, 1] {
        g.bench_function(format!("{substeps}_rk4_substeps"), |b| {
            b.iter(|| case1(black_box(substeps)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

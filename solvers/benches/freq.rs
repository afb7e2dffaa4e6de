//! Frequency-domain and describing-function timings (chapter 9 workloads).
//! Run: `cargo bench -p solvers --bench freq -- --warm-up-time 1 --measurement-time 2`.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use solvers::describing::{
    describing_function, predict_limit_cycles, Fractional, LimitCycleOptions,
};
use solvers::freq::*;
use solvers::interval::Interval;

/// The §9.4 DC servo G·D1·D2 with (L_q, R, k_t, τ1, τ2).
struct Servo;
impl ParamFamily for Servo {
    fn dim(&self) -> usize {
        5
    }
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        let c = T::cst;
        let (lq, r, kt, t1, t2) = (p[0], p[1], p[2], p[3], p[4]);
        let (j, ks, bs, c1) = (6.0e-2, 0.255, 0.075, 6.0);
        let g = Tf::from_descending(&[c(1.0 / j), c(c1 / j)], &[c(1.0), c(bs / j), c(ks / j)]);
        let d1 = Tf::from_descending(&[kt], &[lq, r]);
        let d2a = Tf::from_descending(
            &[t1, c(1.0) + c(c1) * t2, c(c1)],
            &[t1 * t2, t1 + t2, c(1.0)],
        );
        let d2b = Tf::from_descending(&[c(1.0)], &[c(1.0), c(c1)]);
        g.series(&d1).series(&d2a).series(&d2b)
    }
}

fn bench(c: &mut Criterion) {
    let nominal = [11.6e-3, 2.215, 1.0, 0.01, 0.008];
    let bx: Vec<Interval> = nominal
        .iter()
        .map(|&v| Interval::new(0.8 * v, 1.2 * v))
        .collect();
    let gd = Servo.build::<f64>(&nominal);
    let grid = log_grid(1e-2, 1e4, 1000).expect("valid range");
    c.bench_function("freq_response_servo_1000pts", |b| {
        b.iter(|| frequency_response(black_box(&gd), &grid))
    });
    c.bench_function("phase_crossovers_servo_200_per_decade", |b| {
        b.iter(|| phase_crossovers(black_box(&gd), 1e-2, 1e5, 200))
    });
    let f = Fractional::new(5.3, 1.0, 0.08).expect("valid parameters");
    c.bench_function("describing_function_fractional", |b| {
        b.iter(|| describing_function(&f, black_box(0.37)))
    });
    c.bench_function("limit_cycle_prediction_servo", |b| {
        b.iter(|| predict_limit_cycles(black_box(&gd), &f, &LimitCycleOptions::default()))
    });
    // Certify γ to 2% (converges in ≈145 000 bounds; the budget is only a safety net).
    let opts = WorstCaseOptions {
        omega_range: (1e-1, 1e4),
        rel_tol: 2e-2,
        max_cells: 400_000,
        ..Default::default()
    };
    let mut g = c.benchmark_group("worst_case");
    g.sample_size(10);
    g.bench_function("servo_5_params_to_2_percent", |b| {
        b.iter(|| worst_crossover(&Servo, black_box(&bx), &opts))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Instruction counts per step of the chapter-2 controller (valgrind callgrind is repeatable
//! where wall time is not): `callgrind_ch2 <generated|hand|none> <n>` runs n steps; the per-step
//! count is (Ir(mode, n) − Ir(none, n)) / n, `none` only building the inputs.
use smc_examples::ch2::{hand::HandVdpFiltering, VdpFiltering};
use std::hint::black_box;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mode = a.get(1).map_or("", |s| s.as_str());
    let n: u32 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let (mut gen, mut hand) = (VdpFiltering::new(), HandVdpFiltering::new());
    let mut acc = 0.0f64;
    for k in 0..n {
        let t = 1e-3 * f64::from(k);
        let x = [1.5 + 0.01 * f64::from(k % 7), 0.1 * f64::from(k % 5)];
        acc += match mode {
            "none" => black_box(x[0]) + black_box(t),
            "hand" => hand.step(black_box(t), black_box(&x)),
            _ => gen.step(black_box(t), black_box(&x)).u,
        };
    }
    println!("{acc}");
}

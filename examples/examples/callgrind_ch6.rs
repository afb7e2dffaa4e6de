//! Instruction counts per step (valgrind callgrind is repeatable where wall time is not):
//! `callgrind_ch6 <controller> <generated|hand> <n>` runs n steps; the per-step count is
//! (Ir(mode, n) − Ir(none, n)) / n, `none` only building the inputs. Usage: see the bench `ch6_step` for the law being compared.
use smc_examples::ch6::{self, single};
use std::hint::black_box;

use smc_examples::ch6::hand::*;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (name, mode) = (
        a.get(1).map_or("", |s| s.as_str()),
        a.get(2).map_or("", |s| s.as_str()),
    );
    let n: u32 = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut acc = 0.0f64;
    macro_rules! go {
        ($T:ty, $gen:ty, $hand:ident) => {{
            let mut c = <$gen>::new();
            for k in 0..n {
                let t = 0.02 * f64::from(k % 500);
                let x = [
                    (1.0 - t.sin() + 0.01 * f64::from(k % 7)) as $T,
                    (-t.cos()) as $T,
                ];
                let t = t as $T;
                if mode == "none" {
                    acc += f64::from(black_box(x[0]) + black_box(t));
                } else if mode == "hand" {
                    acc += f64::from(black_box($hand(black_box(t), black_box(&x))).0);
                } else {
                    acc += f64::from(black_box(c.step(black_box(t), black_box(&x))).u);
                }
            }
        }};
    }
    match name {
        "Case1New_f64" => go!(f64, ch6::Case1New, hand_new_f64),
        "Case2bSat_f64" => go!(f64, ch6::Case2bSat, hand_sat_f64),
        "Case1Zinober_f64" => go!(f64, ch6::Case1Zinober, hand_zinober_f64),
        "Case1Sign_f64" => go!(f64, ch6::Case1Sign, hand_sign_f64),
        "Case1New_f32" => go!(f32, single::Case1NewF32, hand_new_f32),
        "Case2bSat_f32" => go!(f32, single::Case2bSatF32, hand_sat_f32),
        _ => eprintln!("unknown controller {name}"),
    }
    println!("{acc}");
}

//! Instruction counts per step (valgrind callgrind is repeatable where wall time is not):
//! `callgrind_ch6 <controller> <generated|hand> <n>` runs n steps; the per-step count is
//! (Ir(mode, n) − Ir(none, n)) / n, `none` only building the inputs. Usage: see the bench `ch6_step` for the law being compared.
use smc_examples::ch6::{self, single};
use smc_runtime::Real;
use std::hint::black_box;

/// Output of one hand-written sample: (u, σ, fault).
type Hand<T> = (T, T, bool);

macro_rules! hand {
    ($name:ident, $T:ty, |$s:ident| $switch:expr) => {
        #[inline]
        fn $name(t: $T, x: &[$T; 2]) -> Hand<$T> {
            if !(t.is_finite() && x[0].is_finite() && x[1].is_finite()) {
                return (0.0, 0.0, true);
            }
            let (st, ct) = (<$T as Real>::sin(t), <$T as Real>::cos(t));
            let e1 = x[0] - (1.0 - st);
            let e2 = x[1] + ct;
            let $s = e2 + 5.0 * e1;
            let u = (st - 5.0 * e2) - 10.1 * $switch;
            if !u.is_finite() {
                return (0.0, 0.0, true);
            }
            (u, $s, false)
        }
    };
}

hand!(hand_new_f64, f64, |s| {
    // (6.7) with δ = 0.2, δ1 = 0.8
    let d = s.abs() + 0.2;
    (s / d) * (1.0 + 0.6 / d)
});
hand!(hand_sat_f64, f64, |s| (s * 10.0).clamp(-1.0, 1.0));
hand!(hand_zinober_f64, f64, |s| s / (s.abs() + 0.2));
hand!(hand_sign_f64, f64, |s| if s > 0.0 {
    1.0
} else if s < 0.0 {
    -1.0
} else {
    0.0
});
hand!(hand_new_f32, f32, |s| {
    let d = s.abs() + 0.2;
    (s / d) * (1.0 + 0.6 / d)
});
hand!(hand_sat_f32, f32, |s| (s * 10.0).clamp(-1.0, 1.0));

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

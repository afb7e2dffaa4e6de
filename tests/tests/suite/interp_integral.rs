//! The interpreter (`smc sim`) steps the chapter-4 scheme (integral-surface state, per-sample β,
//! saturation) exactly as the generated controller does, for the ISMC and the linear baseline.

use smc_dsl::interp::Interpreter;
use smc_examples::ch4::{IsmcCase1, LinearCase1};

macro_rules! compare {
    ($ty:ty) => {{
        let c = smc_dsl::compile_str(<$ty>::SOURCE, Default::default()).expect("compiles");
        let mut ip = Interpreter::new(&c).expect("an interpreter");
        let mut gen = <$ty>::new();
        let ts = <$ty>::SAMPLE_TIME;
        let mut x = <$ty>::SIM_X0;
        let mut worst = 0.0f64;
        for k in 0..3000 {
            let t = k as f64 * ts;
            let g = gen.step(t, &x);
            let i = ip.step(t, &x).expect("evaluates");
            for (a, b) in [
                (g.u, i.u),
                (g.sigma, i.sigma),
                (g.u_s, i.u_s),
                (g.u_c, i.u_c),
            ] {
                worst = worst.max((a - b).abs() / (1.0 + a.abs()));
            }
            assert_eq!(g.fault, i.fault);
            let dx = <$ty>::sim_plant(t, &x, g.u);
            x = [x[0] + ts * dx[0], x[1] + ts * dx[1]];
        }
        assert!(worst < 1e-9, "largest relative difference {worst}");
        // a non-finite measurement is a fault sample, never a panic
        assert!(ip.step(0.5, &[f64::NAN, 0.0]).expect("evaluates").fault);
    }};
}

#[test]
fn interpreter_matches_generated_integral_smc() {
    compare!(IsmcCase1);
}

#[test]
fn interpreter_matches_generated_linear_surface() {
    compare!(LinearCase1);
}

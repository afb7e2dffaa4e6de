//! The interpreter (`smc sim`) steps the chapter-3 `hinf` controller (σ, u_c (3.16) and the
//! smoothed unit vector (3.34)) exactly as the generated controller does.

use smc_dsl::interp::Interpreter;
use smc_examples::ch3::{HinfEx1Rho18, HinfEx1Rho3};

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
            // the plant truth too: the generated sim_plant against the interpreted one
            let dx = <$ty>::sim_plant(t, &x, g.u);
            let mut dxi = [0.0; 3];
            ip.plant(t, &x, g.u, &mut dxi).expect("evaluates");
            for (a, b) in dx.iter().zip(&dxi) {
                worst = worst.max((a - b).abs() / (1.0 + a.abs()));
            }
            x = [x[0] + ts * dx[0], x[1] + ts * dx[1], x[2] + ts * dx[2]];
        }
        assert!(worst < 1e-9, "largest relative difference {worst}");
        assert!(
            ip.step(0.5, &[f64::NAN, 0.0, 0.0])
                .expect("evaluates")
                .fault
        );
    }};
}

#[test]
fn interpreter_matches_generated_hinf_rho18() {
    compare!(HinfEx1Rho18);
}

#[test]
fn interpreter_matches_generated_hinf_rho3() {
    compare!(HinfEx1Rho3);
}

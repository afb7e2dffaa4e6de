//! The interpreter (`smc_dsl::interp`, what `smc sim` runs) and the generated code evaluate the
//! same IR: they agree to 1e-12 on random states and times, controller and plant truth alike.

use smc_dsl::interp::Interpreter;
use smc_dsl::{compile_str, CodegenOptions};
use smc_examples::ch6;

/// A small deterministic generator (xorshift64*), uniform in [lo, hi).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * r
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

macro_rules! agree {
    ($name:ident, $ty:ty) => {
        #[test]
        fn $name() {
            let c = compile_str(<$ty>::SOURCE, CodegenOptions::default())
                .expect("the example compiles");
            let ip = Interpreter::new(&c).expect("an interpreter");
            let mut gen = <$ty>::new();
            let mut rng = Lcg(0x9E37_79B9_7F4A_7C15);
            for _ in 0..2000 {
                let t = rng.next(0.0, 10.0);
                let x = [rng.next(-3.0, 3.0), rng.next(-5.0, 5.0)];
                let g = gen.step(t, &x);
                let i = ip.control(t, &x).expect("evaluates");
                assert_eq!(g.fault, i.fault);
                for (what, a, b) in [
                    ("u", g.u, i.u),
                    ("sigma", g.sigma, i.sigma),
                    ("u_c", g.u_c, i.u_c),
                    ("u_s", g.u_s, i.u_s),
                ] {
                    assert!(
                        close(a, b),
                        "{what} at t = {t}, x = {x:?}: generated {a}, interpreted {b}"
                    );
                }
                let u = rng.next(-20.0, 20.0);
                let gp = <$ty>::sim_plant(t, &x, u);
                let mut ipx = [0.0; 2];
                ip.plant(t, &x, u, &mut ipx).expect("plant evaluates");
                for (k, (g, i)) in gp.iter().zip(&ipx).enumerate() {
                    assert!(
                        close(*g, *i),
                        "plant[{k}] at t = {t}, x = {x:?}, u = {u}: {g} vs {i}"
                    );
                }
            }
            // the fault rule is the generated code's
            let f = ip.control(0.0, &[f64::NAN, 0.0]).expect("evaluates");
            assert!(f.fault && f.u == 0.0 && gen.step(0.0, &[f64::NAN, 0.0]).fault);
        }
    };
}

agree!(case1_new_agrees, ch6::Case1New);
agree!(case1_sign_agrees, ch6::Case1Sign);
agree!(case1_zinober_agrees, ch6::Case1Zinober);
agree!(case2a_sat_agrees, ch6::Case2aSat);
agree!(case2b_new_agrees, ch6::Case2bNew);

#[test]
fn dimension_mismatch_is_an_error_not_a_panic() {
    let c = compile_str(ch6::Case1New::SOURCE, CodegenOptions::default()).expect("compiles");
    let ip = Interpreter::new(&c).expect("an interpreter");
    assert!(ip.control(0.0, &[1.0]).is_err());
    assert!(ip.plant(0.0, &[1.0, 2.0, 3.0], 0.0, &mut [0.0; 3]).is_err());
}

#[test]
fn surges_switch_the_interpreted_truth_at_their_time() {
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/cli_fixtures/chain3.smc"
    ))
    .expect("fixture");
    let c = compile_str(&src, CodegenOptions::default()).expect("the chain fixture compiles");
    let ip = Interpreter::new(&c).expect("an interpreter");
    // dot(a) = -0.5 v + b (u + w), b = 2.3 (true), w = 2 sin 3t before 2.5 s and −3 after
    let x = [0.1, 0.2, 0.3];
    let mut d = [0.0; 3];
    ip.plant(1.0, &x, 0.5, &mut d).expect("evaluates");
    assert!(
        close(d[2], -0.1 + 2.3 * (0.5 + 2.0 * 3.0_f64.sin())),
        "{}",
        d[2]
    );
    ip.plant(3.0, &x, 0.5, &mut d).expect("evaluates");
    assert!(close(d[2], -0.1 + 2.3 * (0.5 - 3.0)), "{}", d[2]);
    assert_eq!((d[0], d[1]), (0.2, 0.3));
}

//! The interpreter steps the chapter-2 scheme (filters, phase switch, reference model) exactly as
//! the generated controller does: same outputs sample by sample along a closed-loop run.

use smc_dsl::interp::Interpreter;
use smc_examples::ch2::VdpFilteringSurge;

#[test]
fn interpreter_matches_generated_closed_loop_filtering() {
    let c = smc_dsl::compile_str(VdpFilteringSurge::SOURCE, Default::default()).expect("compiles");
    let mut ip = Interpreter::new(&c).expect("an interpreter");
    let mut gen = VdpFilteringSurge::new();
    let ts = VdpFilteringSurge::SAMPLE_TIME;
    let mut x = VdpFilteringSurge::SIM_X0;
    let mut worst = 0.0f64;
    for k in 0..3000 {
        let t = k as f64 * ts;
        let g = gen.step(t, &x);
        let i = ip.step(t, &x).expect("evaluates");
        for (a, b) in [
            (g.u, i.u),
            (g.sigma, i.sigma),
            (g.u_v, i.u_v),
            (g.u_s, i.u_s),
        ] {
            worst = worst.max((a - b).abs() / (1.0 + a.abs()));
        }
        assert_eq!(g.fault, i.fault);
        // advance the true plant with the generated control (Euler is enough to vary the states)
        let dx = VdpFilteringSurge::sim_plant(t, &x, g.u);
        x = [x[0] + ts * dx[0], x[1] + ts * dx[1]];
    }
    assert!(worst < 1e-9, "largest relative difference {worst}");
}

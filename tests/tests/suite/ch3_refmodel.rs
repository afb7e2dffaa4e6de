//! Chapter 3 with a reference-model ODE (3.2): Example 1's reference x1d = 0.2 sin(πt) written as
//! the oscillator ẋ11d = x12d, ẋ12d = −π²x11d (x1d(0) = [0, 0.2π]) gives the same closed loop as
//! the explicit reference. The model is integrated inside the controller by one RK4 step per
//! sample, so x_d differs from the exact sine by the RK4 global error, O((πT_s)⁴)·πt·0.2 ≈ 2e-10
//! over 10 s at T_s = 1 ms (measured 1.5e-11); the loop amplifies it by its gains (measured
//! max |Δx| = 7.0e-11, max |Δu| = 2.5e-10 with max |u| = 9.5). The test asserts 1e-9 on x_d and
//! 1e-8 on x and u: ~40× above the measured gap (room for libm/FMA differences), and many orders
//! below what dropping D_xd σ1·ψ from u_c or using −π² wrongly would give.

use smc_dsl::interp::Interpreter;
use smc_examples::ch3::{HinfEx1Model, HinfEx1Rho18 as Explicit};

fn rk4(t: f64, x: &[f64; 3], u: f64, h: f64) -> [f64; 3] {
    let f = |t: f64, x: &[f64; 3]| Explicit::sim_plant(t, x, u);
    let ax =
        |a: &[f64; 3], c: f64, b: &[f64; 3]| [a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2]];
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &ax(x, 0.5 * h, &k1));
    let k3 = f(t + 0.5 * h, &ax(x, 0.5 * h, &k2));
    let k4 = f(t + h, &ax(x, h, &k3));
    let mut n = *x;
    for i in 0..3 {
        n[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    n
}

#[test]
fn reference_model_matches_explicit_reference() {
    let ts = Explicit::SAMPLE_TIME;
    let h = ts / 2.0;
    let (mut ce, mut cm) = (Explicit::new(), HinfEx1Model::new());
    let (mut xe, mut xm) = (Explicit::SIM_X0, HinfEx1Model::SIM_X0);
    let (mut dx, mut du, mut dref, mut umax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..10_000u32 {
        let t = f64::from(k) * ts;
        let r = Explicit::reference(t);
        let rm = cm.reference_state();
        dref = dref.max((r[0] - rm[0]).abs()).max((r[1] - rm[1]).abs());
        let (oe, om) = (ce.step(t, &xe), cm.step(t, &xm));
        assert!(!oe.fault && !om.fault, "fault at t = {t}");
        du = du.max((oe.u - om.u).abs());
        umax = umax.max(oe.u.abs());
        for j in 0..2 {
            let tj = t + f64::from(j) * h;
            xe = rk4(tj, &xe, oe.u, h);
            xm = rk4(tj, &xm, om.u, h);
        }
        for i in 0..3 {
            dx = dx.max((xe[i] - xm[i]).abs());
        }
    }
    println!("max |x_d − x1d(t)| = {dref:.3e}, max |Δx| = {dx:.3e}, max |Δu| = {du:.3e} (max |u| = {umax:.3})");
    assert!(dref < 1e-9, "reference model drifted: {dref:e}");
    assert!(dx < 1e-8, "closed loops differ: {dx:e}");
    assert!(du < 1e-8, "controls differ: {du:e}");
}

/// The interpreter (`smc sim`) integrates the reference model and steps the law as the generated
/// controller does.
#[test]
fn interpreter_matches_generated_reference_model() {
    let c = smc_dsl::compile_str(HinfEx1Model::SOURCE, Default::default()).expect("compiles");
    let mut ip = Interpreter::new(&c).expect("an interpreter");
    let mut gen = HinfEx1Model::new();
    let ts = HinfEx1Model::SAMPLE_TIME;
    let mut x = HinfEx1Model::SIM_X0;
    let mut worst = 0.0f64;
    for k in 0..3000u32 {
        let t = f64::from(k) * ts;
        let g = gen.step(t, &x);
        let i = ip.step(t, &x).expect("evaluates");
        for (a, b) in [
            (g.u, i.u),
            (g.sigma, i.sigma),
            (g.u_c, i.u_c),
            (g.u_s, i.u_s),
        ] {
            worst = worst.max((a - b).abs() / (1.0 + a.abs()));
        }
        assert_eq!(g.fault, i.fault);
        let dx = HinfEx1Model::sim_plant(t, &x, g.u);
        x = [x[0] + ts * dx[0], x[1] + ts * dx[1], x[2] + ts * dx[2]];
    }
    assert!(worst < 1e-9, "largest relative difference {worst}");
}

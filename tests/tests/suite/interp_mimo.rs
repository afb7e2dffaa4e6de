//! The interpreter (`smc sim`) steps the multi-input controllers exactly as the generated ones:
//! the two-input ISMC and its linear-surface baseline (chapter 4, m = 2, the unit vector
//! ν/‖ν‖ with ν = (HB)ᵀσ) and chapter-3 Example 2 (two inputs, P̂(x11) looked up from the
//! certified table). Closed loop: RK4 with 4 substeps, u held over T_s; 5000 samples (ISMC,
//! linear) and 30000 (Example 2, whose σ converges in ≈ 25 s), so the reaching and the sliding
//! phase (σ inside the boundary layer / the 0.05 band) are both compared.

use smc_dsl::interp::Interpreter;
use smc_examples::ch3::HinfEx2;
use smc_examples::ch4::mimo::{self, IsmcTwoInput, LinearTwoInput};

fn fixture(name: &str) -> String {
    let p = format!(
        "{}/tests/cli_fixtures/{name}.smc",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

fn rk4<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    x: [f64; N],
    ts: f64,
) -> [f64; N] {
    let h = ts / 4.0;
    let mut x = x;
    let add = |a: &[f64; N], b: &[f64; N], s: f64| -> [f64; N] {
        let mut o = *a;
        for i in 0..N {
            o[i] += s * b[i];
        }
        o
    };
    for k in 0..4 {
        let tk = t + k as f64 * h;
        let k1 = f(tk, &x);
        let k2 = f(tk + h / 2.0, &add(&x, &k1, h / 2.0));
        let k3 = f(tk + h / 2.0, &add(&x, &k2, h / 2.0));
        let k4 = f(tk + h, &add(&x, &k3, h));
        for i in 0..N {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    x
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + a.abs())
}

/// Step generated and interpreted side by side; returns (largest relative difference, max ‖σ‖
/// over the last fifth of the run, ‖σ‖ at the first sample).
macro_rules! compare {
    ($ty:ty, $samples:expr, $ip:expr, $x0:expr, $plant:expr) => {{
        const SAMPLES: usize = $samples;
        let mut ip: Interpreter = $ip;
        let mut gen = <$ty>::new();
        let ts = <$ty>::SAMPLE_TIME;
        let mut x = $x0;
        let (mut worst, mut late_sigma, mut first_sigma) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..SAMPLES {
            let t = k as f64 * ts;
            let g = gen.step(t, &x);
            let i = ip.step_vec(t, &x).expect("evaluates");
            assert_eq!(g.fault, i.fault, "fault at t = {t}");
            assert!(!g.fault, "fault at t = {t}");
            for j in 0..2 {
                for (a, b) in [
                    (g.u[j], i.u[j]),
                    (g.sigma[j], i.sigma[j]),
                    (g.u_c[j], i.u_c[j]),
                    (g.u_s[j], i.u_s[j]),
                ] {
                    worst = worst.max(rel(a, b));
                }
            }
            let sn = g.sigma[0].hypot(g.sigma[1]);
            if k == 0 {
                first_sigma = sn;
            }
            if k >= SAMPLES * 4 / 5 {
                late_sigma = late_sigma.max(sn);
            }

            let u = g.u;
            x = rk4(|t, x| $plant(t, x, u), t, x, ts);
        }
        // extreme finite measurements: the same fault decision (Example 2: x11·(1/h) overflows
        // in the P̂ lookup; the ISMC: ν/μ and β overflow) and the same outputs when not a fault
        for big in [1e300, -1e300, f64::MAX] {
            let base = $x0;
            for k in 0..base.len() {
                let mut x = base;
                x[k] = big;
                let g = gen.clone().step(0.7, &x);
                let o = ip.control_vec(0.7, &x).expect("evaluates");
                assert_eq!(g.fault, o.fault, "{x:?}");
                if !g.fault {
                    for j in 0..2 {
                        assert!(rel(g.u[j], o.u[j]) < 1e-9, "{x:?}: {g:?} vs {o:?}");
                    }
                }
            }
        }
        // a non-finite measurement is a fault sample with u = 0, never a panic or an error
        let f = ip
            .step_vec(0.5, &[f64::NAN; { <$ty>::STATES.len() }])
            .expect("evaluates");
        assert!(f.fault && f.u.iter().all(|u| *u == 0.0));
        (worst, late_sigma, first_sigma)
    }};
}

#[test]
fn interpreter_matches_generated_two_input_ismc() {
    // the fixture declares the same design as the example plus the example's truth
    let c = smc_dsl::compile_str(&fixture("integral_mimo"), Default::default()).expect("compiles");
    let ip = Interpreter::new(&c).expect("an interpreter");
    assert_eq!(ip.inputs(), 2);
    // the declared truth is the example's hand-written plant (w = 0.1 sin 0.5t)
    let mut worst_plant = 0.0f64;
    for k in 0..200 {
        let t = k as f64 * 0.013;
        let x = [0.5 * (t).sin(), -0.3 + 0.1 * t, 0.2 * (2.0 * t).cos()];
        let u = [1.5 * (3.0 * t).cos(), -0.7 + t];
        let mut o = [0.0; 3];
        ip.plant_vec(t, &x, &u, &mut o).expect("evaluates");
        for (a, b) in mimo::plant(t, &x, &u, 0.1).iter().zip(&o) {
            worst_plant = worst_plant.max(rel(*a, *b));
        }
    }
    assert!(worst_plant < 1e-12, "plant: {worst_plant}");
    let (worst, late, first) = compare!(
        IsmcTwoInput,
        5000,
        ip,
        [0.5, -0.5, 0.3],
        |t, x: &[f64; 3], u: [f64; 2]| mimo::plant(t, x, &u, 0.1)
    );
    eprintln!("IsmcTwoInput: max rel. difference {worst:.3e}, ‖σ(0)‖ = {first:.3e}, max ‖σ‖ on [4, 5] s = {late:.4}");
    assert!(worst < 1e-9, "largest relative difference {worst}");
    // σ(0) = 0 and the boundary layer φ = 0.02 holds it: the whole run is the sliding phase
    assert!(first < 1e-12 && late < 0.02, "{first} {late}");
}

#[test]
fn interpreter_matches_generated_two_input_linear_surface() {
    let c = smc_dsl::compile_str(LinearTwoInput::SOURCE, Default::default()).expect("compiles");
    let ip = Interpreter::new(&c).expect("an interpreter");
    let (worst, late, first) = compare!(
        LinearTwoInput,
        5000,
        ip,
        [0.5, -0.5, 0.3],
        |t, x: &[f64; 3], u: [f64; 2]| mimo::plant(t, x, &u, 0.1)
    );
    eprintln!("LinearTwoInput: max rel. difference {worst:.3e}, ‖σ(0)‖ = {first:.3}, max ‖σ‖ on [4, 5] s = {late:.4}");
    assert!(worst < 1e-9, "largest relative difference {worst}");
    // σ(0) = He(0) ≠ 0: a reaching phase, then the boundary layer
    assert!(first > 0.1 && late < 0.02, "{first} {late}");
}

#[test]
fn interpreter_matches_generated_hinf_example2() {
    let c = smc_dsl::compile_str(HinfEx2::SOURCE, Default::default()).expect("compiles");
    let ip = Interpreter::new(&c).expect("an interpreter");
    // the generated truth against the interpreted one, along the way
    let probe = ip.clone();
    let (worst, late, first) = compare!(
        HinfEx2,
        30000,
        ip,
        HinfEx2::SIM_X0,
        |t, x: &[f64; 4], u: [f64; 2]| {
            let dx = HinfEx2::sim_plant(t, x, u);
            let mut o = [0.0; 4];
            probe.plant_vec(t, x, &u, &mut o).expect("evaluates");
            for (a, b) in dx.iter().zip(&o) {
                assert!(rel(*a, *b) < 1e-12, "plant at t = {t}: {a} vs {b}");
            }
            dx
        }
    );
    eprintln!("HinfEx2: max rel. difference {worst:.3e}, ‖σ(0)‖ = {first:.3}, max ‖σ‖ on [24, 30] s = {late:.4}");
    assert!(worst < 1e-9, "largest relative difference {worst}");
    // the smoothed unit vector (3.34) draws σ in slowly: ‖σ‖ 5.59 at t = 0, max 0.061 over
    // [24, 30] s (measured; `smc sim` sees max_j |σ_j| ≤ 0.05 from 24.86 s on)
    assert!(first > 5.0 && late < 0.07, "{first} {late}");
}

/// The P̂(x11) lookup off the closed-loop path: x11 swept over [−3, 3] (the table covers
/// [−2, 2], so both clamped ends with ∂P̂ = 0, every cell and the nodes themselves), the other
/// states and t varied; the interpreter's u, σ, u_c, u_s equal the generated ones.
#[test]
fn hinf_example2_schedule_lookup_over_and_beyond_the_table() {
    let c = smc_dsl::compile_str(HinfEx2::SOURCE, Default::default()).expect("compiles");
    let ip = Interpreter::new(&c).expect("an interpreter");
    let gen = HinfEx2::new();
    let mut worst = 0.0f64;
    for k in 0..=1200 {
        let x11 = -3.0 + 0.005 * f64::from(k);
        let s = f64::from(k);
        let x = [
            x11,
            (0.37 * s).sin() * 2.0,
            (0.11 * s).cos() * 3.0,
            (0.23 * s).sin() * 4.0,
        ];
        let t = 0.013 * s;
        let g = gen.clone().step(t, &x);
        let i = ip.control_vec(t, &x).expect("evaluates");
        assert_eq!(g.fault, i.fault, "{x:?}");
        assert!(!g.fault, "{x:?}");
        for j in 0..2 {
            for (a, b) in [
                (g.u[j], i.u[j]),
                (g.sigma[j], i.sigma[j]),
                (g.u_c[j], i.u_c[j]),
                (g.u_s[j], i.u_s[j]),
            ] {
                worst = worst.max(rel(a, b));
            }
        }
    }
    eprintln!("HinfEx2 lookup sweep: max rel. difference {worst:.3e}");
    assert!(worst < 1e-9, "{worst}");
}

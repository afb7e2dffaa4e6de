//! The robot interpreter (`smc sim` on a `robot:` description) steps the chapter-7 controllers
//! exactly as the generated code does (gain-shaped phase logic, LPF1/LPF2, conventional sign and
//! sat laws) and evaluates the same plant, and `smc sim` on the §7.5 fixture reproduces the
//! example's closed loop (generated controller, generated model functions).
#![allow(clippy::needless_range_loop)]

use crate::cli_common as common;
use smc_dsl::interp::Interpreter;
use smc_examples::ch7::{self, sim::solve, ArmConventional, ArmGainShaped, ArmSat005};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + a.abs())
}

/// Lockstep: the generated controller drives the generated model (true parameters 40 % off);
/// the interpreter sees the same states. Returns the largest relative difference of every
/// output and of the plant's accelerations, and whether the sliding phase was reached.
macro_rules! lockstep {
    ($ty:ty, $src:expr) => {{
        let c = smc_dsl::compile_str($src, Default::default()).expect("compiles");
        let mut ip = Interpreter::new(&c).expect("an interpreter");
        let mut gen = <$ty>::new();
        let p = ch7::truth2(ch7::DEV_BEFORE);
        let ts = <$ty>::TS;
        let (mut q, mut dq) = (ch7::Q0, [0.0; 2]);
        let (mut worst, mut worst_plant, mut slid) = (0.0f64, 0.0f64, false);
        for k in 0..2000 {
            let t = k as f64 * ts;
            let g = gen.step(t, &q, &dq);
            let i = ip.step_robot(t, &q, &dq).expect("evaluates");
            assert_eq!((g.fault, g.sliding), (i.fault, i.sliding), "t = {t}");
            slid |= g.sliding;
            for j in 0..2 {
                for (a, b) in [
                    (g.u[j], i.u[j]),
                    (g.sigma[j], i.sigma[j]),
                    (g.k[j], i.k[j]),
                    (g.uv[j], i.uv[j]),
                    (g.gamma1[j], i.gamma1[j]),
                ] {
                    worst = worst.max(rel(a, b));
                }
            }
            // the plant: the generated model functions against the interpreted M, C, g
            let b = <$ty>::bias(&p, &q, &dq);
            let tau = <$ty>::saturate(&g.u);
            let acc = solve(<$ty>::mass_matrix(&p, &q), [tau[0] - b[0], tau[1] - b[1]]);
            let (mass, bias) = ip.mass_and_bias(&p, &q, &dq).expect("evaluates");
            let acc_i = smc_dsl::interp::solve(mass, vec![tau[0] - bias[0], tau[1] - bias[1]]);
            for j in 0..2 {
                worst_plant = worst_plant.max(rel(acc[j], acc_i[j]));
            }
            // semi-implicit Euler is enough to move the state along a closed-loop path
            for j in 0..2 {
                dq[j] += ts * acc[j];
                q[j] += ts * dq[j];
            }
        }
        // a non-finite measurement is a fault sample, never a panic
        assert!(
            ip.step_robot(1.0, &[f64::NAN, 0.0], &[0.0, 0.0])
                .expect("evaluates")
                .fault
        );
        assert!(
            ip.step_robot(1.0, &[0.0], &[0.0, 0.0]).is_err(),
            "wrong length is an error"
        );
        (worst, worst_plant, slid)
    }};
}

#[test]
fn interpreter_matches_generated_gain_shaped() {
    let (w, wp, slid) = lockstep!(ArmGainShaped, ArmGainShaped::SOURCE);
    assert!(
        slid,
        "the run must reach the sliding phase to exercise LPF1/LPF2"
    );
    assert!(w < 1e-9, "largest relative difference {w}");
    assert!(wp < 1e-9, "plant: largest relative difference {wp}");
}

#[test]
fn interpreter_matches_generated_conventional_laws() {
    for (w, wp) in [
        {
            let r = lockstep!(ArmConventional, ArmConventional::SOURCE);
            (r.0, r.1)
        },
        {
            let r = lockstep!(ArmSat005, ArmSat005::SOURCE);
            (r.0, r.1)
        },
    ] {
        assert!(w < 1e-9, "largest relative difference {w}");
        assert!(wp < 1e-9, "plant: largest relative difference {wp}");
    }
}

/// `smc sim` on tests/cli_fixtures/arm_gain_shaped.smc (the §7.5 gain-shaped case with the
/// 40 % → 25 % surge at 2.5 s) against examples/src/ch7 (generated code, its own RK4 loop).
#[test]
fn smc_sim_reproduces_the_example_closed_loop() {
    let f = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/cli_fixtures/arm_gain_shaped.smc"
    );
    let r = common::smc_within(
        &["sim", f, "--json", "--band", "0.05"],
        std::time::Duration::from_secs(300),
    );
    assert_eq!(r.code, 0, "{}", r.err);
    let v: serde_json::Value = serde_json::from_str(&r.out).expect("JSON");
    let m = &v["metrics"];
    let surge = |t: f64| {
        ch7::truth2(if t < ch7::SURGE_AT {
            ch7::DEV_BEFORE
        } else {
            ch7::DEV_AFTER
        })
    };
    let run = ch7::sim::simulate(
        &mut ArmGainShaped::new(),
        ch7::Q0,
        ch7::T_END,
        ch7::SUBSTEPS,
        &surge,
        &ch7::qd2,
    );
    let t_r = run.t_r.expect("the example reaches the sliding phase");
    assert_eq!(m["controller_reaching_time"].as_f64(), Some(t_r));
    assert_eq!(v["samples"], run.t.len());
    let sigma0 = m["sigma0_norm"].as_f64().expect("σ(0)");
    assert!(
        rel(sigma0, run.sigma0_norm) < 1e-9,
        "{sigma0} vs {}",
        run.sigma0_norm
    );
    // the (7.19) bound holds for the simulated switch
    assert!(m["reaching_bound_7_19"].as_f64().expect("bound") >= t_r);
    // the share of samples with max|σ_i| ≤ 0.05, counted on the example's run
    let inside = run
        .steps
        .iter()
        .filter(|s| s.sigma.iter().all(|x| x.abs() <= 0.05))
        .count() as f64
        / run.steps.len() as f64;
    let share = m["share_inside_band"].as_f64().expect("share");
    assert!(
        (share - inside).abs() <= 2.0 / run.steps.len() as f64,
        "{share} vs {inside}"
    );
    assert_eq!(m["fault_samples"], 0);
}

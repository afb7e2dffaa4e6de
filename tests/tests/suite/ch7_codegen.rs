//! Chapter-7 generated code: insta snapshots of the robot controllers, `step()` allocation-free
//! with finite outputs for finite inputs and a fault flag for non-finite ones, and an f32
//! instance that must compile (the f32 path of the robot codegen).
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use smc_dsl::Scalar;

use smc_examples::ch7::{Arm3GainShaped, ArmConventional, ArmGainShaped, ArmSat005};

use crate::counting_alloc;
use counting_alloc::counted;

smc_macros::controller! {
    name: ArmF32,
    scalar: f32,
    sample_time: 1e-3,
    params: { m1 = 4, m2 = 3 +- 50%, l1 = 0.5, l2 = 0.5, lc1 = 0.3, lc2 = 0.25, I1 = 0.4, I2 = 0.25 +- 50%, g0 = 9.8 },
    robot: planar_revolute { links: 2, m: [m1, m2], l: [l1, l2], lc: [lc1, lc2], I: [I1, I2], gravity: g0,
                             saturation: [300, 300] },
    reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) },
    scheme: gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1], alpha: 1.1, rho: [1, 1] },
}

const INPUTS2: &[(f64, [f64; 2], [f64; 2])] = &[
    (0.0, [0.5, 2.0], [0.0, 0.0]),
    (0.3, [0.1, -0.2], [1.0, -3.0]),
    (0.6, [0.2, 0.3], [-1.0, 0.5]),
    (1.0, [0.0, 0.0], [0.0, 0.0]),
    (2.0, [1e6, -1e6], [1e6, 1e6]),
    (2.5, [f64::NAN, 0.0], [0.0, 0.0]),
    (2.6, [0.0, 0.0], [f64::INFINITY, 0.0]),
    (f64::NEG_INFINITY, [0.0, 0.0], [0.0, 0.0]),
];

macro_rules! exercise2 {
    ($ty:ty, $slides:expr) => {{
        let mut c = <$ty>::new();
        // enough samples to pass t_r so both phases are exercised
        let (n, outs) = counted(|| {
            let mut sliding = false;
            for k in 0..2000 {
                let t = k as f64 * 1e-3;
                let o = c.step(
                    t,
                    &[0.5 * (t * 3.0).sin(), 2.0 - t],
                    &[1.5 * (t * 3.0).cos(), -1.0],
                );
                sliding |= o.sliding;
                assert!(o.fault || o.u.iter().all(|v| v.is_finite()));
            }
            sliding
        });
        assert_eq!(n, 0, "{} allocated in step()", stringify!($ty));
        assert_eq!(outs, $slides, "{} sliding phase", stringify!($ty));
        for &(t, q, dq) in INPUTS2 {
            let (n, o) = counted(|| c.step(t, &q, &dq));
            assert_eq!(n, 0);
            let finite = t.is_finite() && q.iter().chain(dq.iter()).all(|v| v.is_finite());
            if finite {
                assert!(o.fault || o.u.iter().all(|v| v.is_finite()), "{o:?}");
            } else {
                assert!(
                    o.fault && o.u == [0.0; 2],
                    "non-finite input must fault: {o:?}"
                );
            }
        }
    }};
}

#[test]
fn step_is_allocation_free_and_guards_non_finite_input() {
    exercise2!(ArmGainShaped, true);
    exercise2!(ArmConventional, false);
    exercise2!(ArmSat005, false);
    let mut c = Arm3GainShaped::new();
    for k in 0..2000 {
        let t = k as f64 * 1e-3;
        let (n, o) = counted(|| c.step(t, &[0.5, 2.0 - t, 0.1], &[0.0, -1.0, 0.2]));
        assert_eq!(n, 0);
        assert!(!o.fault && o.u.iter().all(|v| v.is_finite()));
    }
    let (n, o) = counted(|| c.step(3.0, &[f64::NAN, 0.0, 0.0], &[0.0; 3]));
    assert!(n == 0 && o.fault);
    let mut f = ArmF32::new();
    let (n, o) = counted(|| f.step(0.1f32, &[0.5f32, 2.0], &[0.0, 0.0]));
    assert!(n == 0 && !o.fault && o.u.iter().all(|v| v.is_finite()));
    // ψ: the actuator limit is respected
    let mut c = ArmGainShaped::new();
    let o = c.step(0.0, &[100.0, -100.0], &[0.0, 0.0]);
    assert!(o.u.iter().all(|v| v.abs() <= 300.0), "{o:?}");
}

use crate::snapshots::generated;

#[test]
fn ch7_generated_code() {
    assert_eq!(smc_examples::ch7::SOURCES.len(), 4);
    for &(name, source) in smc_examples::ch7::SOURCES {
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

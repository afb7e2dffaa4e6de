//! The joint-2 gap in K_l(t_r) (thesis [27.8, 25.9], toolkit [27.5, 14.3]). K_l(t_r) is the
//! reaching gain (7.9) at t_r: [|E| r̄]_i + ε_i. Joint 1 agrees, so E's structure and the state
//! at t_r agree; joint 2's row of E holds only link-2 parameters (c3 = I2 + m2 lc2²,
//! c4 = m2 l1 lc2, c6 = m2 lc2 g), so the gap is in r̄ for those. This module re-evaluates the
//! bound at the recorded state at t_r for several readings of "50 % uncertainty on the mass
//! properties of link 2" (r̄ as the interval maximum over each box, as the toolkit derives it), and
//! [`run_lc2`] simulates the reading that also makes lc2 uncertain, to see its reaching phase.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::sim::{simulate, RobotRun};
use super::{qd2, DEV_BEFORE, Q0, SUBSTEPS};

/// Λ and ε of §7.5.
const LAMBDA: f64 = 5.0;
const EPS: f64 = 1.0;
/// Nominal physical parameters the lumped ones depend on (not named `I1`, `I2`: a constant of
/// that name in scope would turn the generated `let [.., I1, I2, ..] = *p` into a pattern).
const M1: f64 = 4.0;
const M2: f64 = 3.0;
const L1: f64 = 0.5;
const LC1: f64 = 0.3;
const LC2: f64 = 0.25;
const INERTIA1: f64 = 0.4;
const INERTIA2: f64 = 0.25;
const G: f64 = 9.8;

/// The lumped parameters r = [c5, c1 − c3, c4, c6, c3] (the toolkit's order) of (m2, I2, lc2).
fn lumped(m2: f64, i2: f64, lc2: f64) -> [f64; 5] {
    [
        M1 * LC1 * G + m2 * L1 * G,
        INERTIA1 + M1 * LC1 * LC1 + m2 * L1 * L1,
        m2 * L1 * lc2,
        m2 * lc2 * G,
        i2 + m2 * lc2 * lc2,
    ]
}

/// r̄_j = max |r_j − r0_j| over the box m2 ± f_m, I2 ± f_I, lc2 ± f_lc (fractions). Every r_j is
/// increasing in each of the three, so the maximum is at the low or the high corner (exact).
pub fn rbar(f_m: f64, f_i: f64, f_lc: f64) -> [f64; 5] {
    let r0 = lumped(M2, INERTIA2, LC2);
    let lo = lumped(M2 * (1.0 - f_m), INERTIA2 * (1.0 - f_i), LC2 * (1.0 - f_lc));
    let hi = lumped(M2 * (1.0 + f_m), INERTIA2 * (1.0 + f_i), LC2 * (1.0 + f_lc));
    let mut r = [0.0; 5];
    for j in 0..5 {
        r[j] = f64::max(hi[j] - r0[j], r0[j] - lo[j]);
    }
    r
}

/// |E(q, q̇, q̇_r, q̈_r)| of §7.5 (rows: joints; columns: r) at time t, written out by hand.
pub fn abs_regressor(t: f64, q: &[f64; 2], dq: &[f64; 2]) -> [[f64; 5]; 2] {
    let w = 2.0 * std::f64::consts::PI;
    let amp = [30f64.to_radians(), 45f64.to_radians()];
    let (s, c) = (w * t).sin_cos();
    let mut r1 = [0.0; 2];
    let mut r2 = [0.0; 2];
    for i in 0..2 {
        let (qd, dqd, ddqd) = (amp[i] * (1.0 - c), amp[i] * w * s, amp[i] * w * w * c);
        r1[i] = dqd - LAMBDA * (q[i] - qd);
        r2[i] = ddqd - LAMBDA * (dq[i] - dqd);
    }
    let (s2, c2) = q[1].sin_cos();
    let c12 = (q[0] + q[1]).cos();
    let e3 = [
        2.0 * c2 * r2[0] + c2 * r2[1] - s2 * dq[1] * r1[0] - s2 * (dq[0] + dq[1]) * r1[1],
        c2 * r2[0] + s2 * dq[0] * r1[0],
    ];
    [
        [q[0].cos(), r2[0], e3[0], c12, r2[0] + r2[1]].map(f64::abs),
        [0.0, 0.0, e3[1], c12, r2[0] + r2[1]].map(f64::abs),
    ]
}

/// The largest m2 fraction compatible with a reaching-gain pair `k` at this state: every unit of
/// Δm2 adds to k1 − k2 through columns c5 (l1 g), c1 − c3 (l1²) and c4 (l1 lc2) — columns c3 and c6
/// enter both rows equally — while I2, lc2 only add to the columns where |E_1j| ≥ |E_2j| too.
/// So Δm2 ≤ (k1 − k2)/(|E_11| l1 g + |E_12| l1² + (|E_13| − |E_23|) l1 lc2) (needs |E_1j| ≥ |E_2j|).
pub fn max_m2_fraction(t: f64, q: &[f64; 2], dq: &[f64; 2], k: [f64; 2]) -> Option<f64> {
    let e = abs_regressor(t, q, dq);
    if (0..5).any(|j| e[0][j] < e[1][j]) {
        return None;
    }
    let per_dm2 = e[0][0] * L1 * G + e[0][1] * L1 * L1 + (e[0][2] - e[1][2]) * L1 * LC2;
    Some((k[0] - k[1]) / per_dm2 / M2)
}

/// [|E| r̄]_i + ε_i at (t, q, q̇).
pub fn reaching_gain(t: f64, q: &[f64; 2], dq: &[f64; 2], rbar: &[f64; 5]) -> [f64; 2] {
    let e = abs_regressor(t, q, dq);
    let mut k = [EPS; 2];
    for i in 0..2 {
        for j in 0..5 {
            k[i] += e[i][j] * rbar[j];
        }
    }
    k
}

/// The lc2 fraction (with m2, I2 at ±50 %) at which joint 2's bound at this state reaches
/// `target` (bisection on [0, 0.99]; the bound increases with the fraction), if it does.
pub fn lc2_fraction_for(t: f64, q: &[f64; 2], dq: &[f64; 2], target: f64) -> Option<f64> {
    let k2 = |f: f64| reaching_gain(t, q, dq, &rbar(0.5, 0.5, f))[1];
    if k2(0.99) < target || k2(0.0) > target {
        return None;
    }
    let (mut lo, mut hi) = (0.0, 0.99);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if k2(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

::smc_macros::controller! {
    /// §7.5 gain-shaped law with lc2 ± 50 % as well as m2, I2 ± 50 % (the other reading).
    name: ArmGainShapedLc2,
    scalar: f64,
    sample_time: 1e-3,
    params: { m1 = 4, m2 = 3 in [1.5, 4.5], l1 = 0.5, l2 = 0.5, lc1 = 0.3, lc2 = 0.25 in [0.125, 0.375],
              I1 = 0.4, I2 = 0.25 in [0.125, 0.375], g0 = 9.8 },
    robot: planar_revolute { links: 2, m: [m1, m2], l: [l1, l2], lc: [lc1, lc2], I: [I1, I2],
                             gravity: g0, saturation: [300, 300] },
    reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) },
    scheme: gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1],
                          Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [1, 1] },
}
crate::robot_controller!(ArmGainShapedLc2, 2, 9);

/// The lc2-uncertain design on the same plant (true m2, I2 at +40 %, lc2 nominal), 1.5 s.
pub fn run_lc2() -> RobotRun<2> {
    let mut p = ArmGainShapedLc2::PARAMS_NOMINAL;
    // [m1, m2, l1, l2, lc1, lc2, I1, I2, g0]: m2 and I2 off by the same +40 % as elsewhere
    p[1] *= 1.0 + DEV_BEFORE;
    p[7] *= 1.0 + DEV_BEFORE;
    let truth = move |_t: f64| p;
    simulate(
        &mut ArmGainShapedLc2::new(),
        Q0,
        1.5,
        SUBSTEPS,
        &truth,
        &qd2,
    )
}

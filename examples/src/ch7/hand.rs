//! A hand-written implementation of the §7.5 gain-shaped law (two-link arm, the thesis'
//! c-parameters written out, E and E_d differentiated by hand), with the same contract as the
//! generated `ArmGainShaped` (phase logic, ZOH filters, ψ, fault on non-finite input). It is the
//! baseline of the `ch7_step` bench and an independent check of the symbolic derivation.
//!
//! `HandGainShaped<true>` is the same law derived from the Coriolis matrix as §7.5 prints it
//! (C21 = −h q̇1, for which Ṁ − 2C is not skew and which the toolkit rejects): it exists only to
//! test whether the thesis simulated that model (`printed_c21.rs`).
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use smc_runtime::Real;

const A1: f64 = std::f64::consts::FRAC_PI_6;
const A2: f64 = std::f64::consts::FRAC_PI_4;
const W: f64 = 2.0 * std::f64::consts::PI;
const LAM: f64 = 5.0;
// nominal c1 = I1 + m1 lc1² + I2 + m2 lc2² + m2 l1², c3 = I2 + m2 lc2², c4 = m2 l1 lc2,
// c5 = (m1 lc1 + m2 l1) g, c6 = m2 lc2 g
const C1: f64 = 0.4 + 4.0 * 0.09 + 0.25 + 3.0 * 0.0625 + 3.0 * 0.25;
const C3: f64 = 0.25 + 3.0 * 0.0625;
const C4: f64 = 3.0 * 0.5 * 0.25;
const C5: f64 = (4.0 * 0.3 + 3.0 * 0.5) * 9.8;
const C6: f64 = 3.0 * 0.25 * 9.8;
// r̄ of the lumped parameters [c5, c1 − c3, c4, c6, c3] with m2, I2 ± 50 %
const RB: [f64; 5] = [
    1.5 * 0.5 * 9.8,
    1.5 * 0.25,
    1.5 * 0.125,
    1.5 * 0.25 * 9.8,
    0.125 + 1.5 * 0.0625,
];
const UMAX: f64 = 300.0;

/// The hand-written controller state; `PRINTED_C21` selects the thesis' printed C21 = −h q̇1.
#[derive(Clone, Copy, Debug, Default)]
pub struct HandGainShaped<const PRINTED_C21: bool = false> {
    sliding: bool,
    started: bool,
    reached: [bool; 2],
    prev: [f64; 2],
    k: [f64; 2],
    uv: [f64; 2],
}

/// Output: (ψ(u), σ, K, fault).
pub type HandOut = ([f64; 2], [f64; 2], [f64; 2], bool);

impl HandGainShaped {
    /// At rest.
    pub fn new() -> Self {
        Self::default()
    }
}

impl HandGainShaped<true> {
    /// At rest, with the printed C21 = −h q̇1.
    pub fn printed() -> Self {
        Self::default()
    }
}

impl<const PRINTED_C21: bool> HandGainShaped<PRINTED_C21> {
    /// Sign of C21 = ±h q̇1: + (Christoffel) or − (as §7.5 prints it).
    const C21: f64 = if PRINTED_C21 { -1.0 } else { 1.0 };

    /// Whether the sliding phase is active.
    pub fn sliding(&self) -> bool {
        self.sliding
    }

    /// One sample.
    pub fn step(&mut self, t: f64, q: &[f64; 2], dq: &[f64; 2]) -> HandOut {
        let [q1, q2] = *q;
        let [dq1, dq2] = *dq;
        if !(t.is_finite()
            && q1.is_finite()
            && q2.is_finite()
            && dq1.is_finite()
            && dq2.is_finite())
        {
            return ([0.0; 2], [0.0; 2], [0.0; 2], true);
        }
        let (s, c) = (Real::sin(W * t), Real::cos(W * t));
        let qd = [A1 * (1.0 - c), A2 * (1.0 - c)];
        let dqd = [A1 * W * s, A2 * W * s];
        let ddqd = [A1 * W * W * c, A2 * W * W * c];
        let dddqd = [-A1 * W * W * W * s, -A2 * W * W * W * s];
        let e = [q1 - qd[0], q2 - qd[1]];
        let de = [dq1 - dqd[0], dq2 - dqd[1]];
        let r1 = [dqd[0] - LAM * e[0], dqd[1] - LAM * e[1]];
        let r2 = [ddqd[0] - LAM * de[0], ddqd[1] - LAM * de[1]];
        let r3 = [dddqd[0] + LAM * LAM * de[0], dddqd[1] + LAM * LAM * de[1]];
        let sigma = [de[0] + LAM * e[0], de[1] + LAM * e[1]];
        let (c2, s2) = (Real::cos(q2), Real::sin(q2));
        let (c1q, s1q) = (Real::cos(q1), Real::sin(q1));
        let (c12, s12) = (Real::cos(q1 + q2), Real::sin(q1 + q2));
        let h = C4 * s2;
        let uc = [
            (C1 + 2.0 * C4 * c2) * r2[0] + (C3 + C4 * c2) * r2[1]
                - h * dq2 * r1[0]
                - h * (dq1 + dq2) * r1[1]
                + C5 * c1q
                + C6 * c12,
            (C3 + C4 * c2) * r2[0] + C3 * r2[1] + Self::C21 * h * dq1 * r1[0] + C6 * c12,
        ];
        let e3 = [
            2.0 * c2 * r2[0] + c2 * r2[1] - s2 * dq2 * r1[0] - s2 * (dq1 + dq2) * r1[1],
            c2 * r2[0] + Self::C21 * s2 * dq1 * r1[0],
        ];
        let eb = [
            RB[0] * c1q.abs()
                + RB[1] * r2[0].abs()
                + RB[2] * e3[0].abs()
                + RB[3] * c12.abs()
                + RB[4] * (r2[0] + r2[1]).abs(),
            RB[2] * e3[1].abs() + RB[3] * c12.abs() + RB[4] * (r2[0] + r2[1]).abs(),
        ];
        let ed3 = [
            -2.0 * s2 * dq2 * r2[0] + 2.0 * c2 * r3[0] - s2 * dq2 * r2[1] + c2 * r3[1]
                - c2 * dq2 * dq2 * r1[0]
                - s2 * r2[1] * r1[0]
                - s2 * dq2 * r2[0]
                - c2 * dq2 * (dq1 + dq2) * r1[1]
                - s2 * (r2[0] + r2[1]) * r1[1]
                - s2 * (dq1 + dq2) * r2[1],
            -s2 * dq2 * r2[0]
                + c2 * r3[0]
                + Self::C21 * (c2 * dq2 * dq1 * r1[0] + s2 * r2[0] * r1[0] + s2 * dq1 * r2[0]),
        ];
        let d12 = s12 * (dq1 + dq2);
        let edb = [
            RB[0] * (s1q * dq1).abs()
                + RB[1] * r3[0].abs()
                + RB[2] * ed3[0].abs()
                + RB[3] * d12.abs()
                + RB[4] * (r3[0] + r3[1]).abs(),
            RB[2] * ed3[1].abs() + RB[3] * d12.abs() + RB[4] * (r3[0] + r3[1]).abs(),
        ];
        let mut reached = self.reached;
        for i in 0..2 {
            reached[i] |= self.started && sigma[i] * self.prev[i] <= 0.0;
        }
        let entering = !self.sliding && reached[0] && reached[1];
        let (k, uv) = if self.sliding {
            (self.k, self.uv)
        } else {
            ([eb[0] + 1.0, eb[1] + 1.0], [0.0; 2])
        };
        let us = sigma.map(|x| {
            if x > 0.0 {
                -1.0
            } else if x < 0.0 {
                1.0
            } else {
                0.0
            }
        });
        let g1 = [
            1.1 * eb[0] + 0.1 * edb[0] + 1.0,
            1.1 * eb[1] + 0.1 * edb[1] + 1.0,
        ];
        let u = [uc[0] + k[0] * us[0] + uv[0], uc[1] + k[1] * us[1] + uv[1]];
        let u = u.map(|x| Real::min(Real::max(x, -UMAX), UMAX));
        if !(u
            .iter()
            .chain(&sigma)
            .chain(&k)
            .chain(&g1)
            .all(|v| v.is_finite()))
        {
            return ([0.0; 2], [0.0; 2], [0.0; 2], true);
        }
        let sliding = self.sliding || entering;
        let a: f64 = (-0.001f64 / 0.1).exp();
        if sliding {
            for i in 0..2 {
                self.k[i] = a * k[i] + (1.0 - a) * sigma[i].abs();
                self.uv[i] = a * uv[i] + (1.0 - a) * g1[i] * us[i];
            }
        } else {
            self.k = k;
            self.uv = [0.0; 2];
        }
        self.sliding = sliding;
        self.started = true;
        self.reached = reached;
        self.prev = sigma;
        (u, sigma, k, false)
    }
}

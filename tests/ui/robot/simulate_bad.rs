// The robot form's `simulate:` entry (the truth of `smc sim`): a q0 of the wrong length, a setting
// of the SISO form (`x0`), a true parameter outside its interval and a surge without `at`.
smc_macros::controller! {
    name: Arm,
    sample_time: 0.001,
    params: { m1 = 4, m2 = 3 +- 50%, l1 = 0.5, lc1 = 0.3, lc2 = 0.25, I1 = 0.4, I2 = 0.25, g0 = 9.8 },
    robot: {
        q: [q1, q2], dq: [dq1, dq2], inputs: [u1, u2],
        M: [[I1 + m1*lc1^2 + I2 + m2*lc2^2 + m2*l1^2 + 2*m2*l1*lc2*cos(q2), I2 + m2*lc2^2 + m2*l1*lc2*cos(q2)],
            [I2 + m2*lc2^2 + m2*l1*lc2*cos(q2), I2 + m2*lc2^2]],
        C: [[-m2*l1*lc2*sin(q2)*dq2, -m2*l1*lc2*sin(q2)*(dq1 + dq2)], [m2*l1*lc2*sin(q2)*dq1, 0]],
        g: [m1*lc1*g0*cos(q1) + m2*g0*(lc2*cos(q1 + q2) + l1*cos(q1)), m2*lc2*g0*cos(q1 + q2)],
    },
    reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) },
    scheme: gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1], alpha: 1.1, rho: [1, 1] },
    simulate: { q0: [0.5], x0: [0.5, 0], m2: 6, surge: { m2: 4 } },
}

fn main() {}

// A disturbance torque that is not linear in the uncertainty (d1^2): no bound |coefficient|·β exists.
smc_macros::controller! {
    name: Arm,
    sample_time: 0.001,
    params: { m1 = 4, m2 = 3, l1 = 0.5, l2 = 0.5, lc1 = 0.3, lc2 = 0.25, I1 = 0.4, I2 = 0.25, g0 = 9.8, c = 1 +- 10% },
    robot: planar_revolute { links: 2, m: [m1, m2], l: [l1, l2], lc: [lc1, lc2], I: [I1, I2], gravity: g0,
                             disturbance: [d1^2, 0] },
    uncertainty: { |d1| <= 2, |dot(d1)| <= 20 },
    reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) },
    scheme: gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1], alpha: 1.1, rho: [1, 1] },
}

fn main() {}

// A 2-joint robot with a 2x3 inertia matrix.
smc_macros::controller! {
    name: Arm,
    sample_time: 0.001,
    params: { m = 1, l = 1 },
    robot: {
        q: [q1, q2], dq: [dq1, dq2], inputs: [u1, u2],
        M: [[m*l^2, 0, 0], [0, m*l^2]],
        C: [[0, 0], [0, 0]],
        g: [0, 0],
    },
    reference: { q1 = 0, q2 = 0 },
    scheme: robot_classic { lambda: [5, 5], eps: [1, 1] },
}

fn main() {}

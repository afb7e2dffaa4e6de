// HB(e) depends on the states with m = 4 inputs: the symbolic inverse is generated for m ≤ 3.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2, x3, x4],
    inputs: [u1, u2, u3, u4],
    plant: { dot(x1) = -x1 + (2 + cos(x2))*u1,
             dot(x2) = -x2 + u2,
             dot(x3) = -x3 + u3,
             dot(x4) = -x4 + u4 },
    domain: { x1 in [-1, 1], x2 in [-1, 1], x3 in [-1, 1], x4 in [-1, 1] },
    scheme: integral { H: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
                       alpha: 0.5, surface: linear },
}

fn main() {}

// A matrix option whose rows have different lengths.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2, x3],
    inputs: [u1, u2],
    plant: { dot(x1) = x2, dot(x2) = -x1 + x3 + u1, dot(x3) = -2*x2 - x3 + u2 },
    domain: { x1 in [-2, 2], x2 in [-2, 2], x3 in [-2, 2] },
    scheme: integral { H: [[1, 1, 0], [0, 1]], r: 0.1, rho: 1.5, alpha: 0.5 },
}

fn main() {}

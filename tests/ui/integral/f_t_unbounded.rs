// A drift term that grows with t has no interval hull over t ∈ [0, ∞): declare a time range.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = -(2 + 0.01*t)*x1 - 4*x2 + u },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5 },
}

fn main() {}

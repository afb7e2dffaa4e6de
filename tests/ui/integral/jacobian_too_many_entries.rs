// ∂f/∂e with 9 state-dependent entries: the vertex enclosure of F(e) stops at 8 (2⁸ LMI points).
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2, x3],
    input: u,
    plant: { dot(x1) = x2 + 0.1*x1*x2*x3,
             dot(x2) = x3 + 0.1*x1*x2*x3,
             dot(x3) = -x1 - 2*x2 - 3*x3 + 0.1*x1*x2*x3 + u },
    domain: { x1 in [-1, 1], x2 in [-1, 1], x3 in [-1, 1] },
    scheme: integral { H: [1, 2, 1], r: 0.1, rho: 1.2, alpha: 0.5 },
}

fn main() {}

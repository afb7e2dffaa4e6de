// A subnormal boundary layer makes 1/φ infinite in the law: the option's range is checked.
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = -2*x1 - 4*x2 + u + eta },
    uncertainty: { |eta| <= 1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta, boundary_layer: 5e-324 },
}

fn main() {}

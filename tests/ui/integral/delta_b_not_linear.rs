// A full ΔB must be linear in its uncertainty terms (β_b sums |coefficient|·bound per term).
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = -2*x1 - 4*x2 + (1 + 0.2*d*d)*u },
    uncertainty: { |d| <= 1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, input_uncertainty: [d] },
}

fn main() {}

// `eta` is declared matched but enters the first equation, not through B: the structural check
// of (4.1) fails.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + eta, dot(x2) = -2*x1 - 4*x2 + u },
    uncertainty: { |eta| <= 1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta },
}

fn main() {}

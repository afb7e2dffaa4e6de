// The bound conditions (a)–(c) after (4.8) are implemented for a constant B only.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + w1, dot(x2) = -2*x1 - 4*x2 + (1 + 0.1*sin(x1))*u },
    uncertainty: { |w1| <= 0.1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 2, alpha: 0.5, bound_conditions: all },
}

fn main() {}

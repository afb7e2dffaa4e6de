// The conditions after (4.8) are about e = 0, which this domain does not contain.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + cos(x2)*w, dot(x2) = -2*x1 - 4*x2 + u },
    uncertainty: { |w| <= 0.05 },
    domain: { x1 in [0.5, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 1.5, alpha: 0.5, bound_conditions: c },
}

fn main() {}

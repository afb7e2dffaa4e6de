// The conditions after (4.8) are about V = ½eᵀPe of the integral surface, not the linear one.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = -2*x1 - 4*x2 + u },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], alpha: 0.5, surface: linear, bound_conditions: all },
}

fn main() {}

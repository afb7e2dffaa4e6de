// B(e) = [0, 1 + 0.9 cos x1]ᵀ varies too much over the domain for the unmatched w: (4.15) with its Loewner lower bound is not certified.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + w, dot(x2) = -2*x1 - 4*x2 + (1 + 0.9*cos(x1))*u },
    uncertainty: { |w| <= 1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5 },
}

fn main() {}

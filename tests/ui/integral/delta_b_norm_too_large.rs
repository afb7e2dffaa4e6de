// A full ΔB whose bound β_b = ‖entrywise bound‖_F reaches 1 violates Assumption 4.1.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2, x3],
    inputs: [u1, u2],
    plant: { dot(x1) = x2,
             dot(x2) = -x1 - x2 + (1 + d1)*u1 + d2*u2,
             dot(x3) = -x2 - 2*x3 + (1 + d1)*u2 },
    uncertainty: { |d1| <= 0.6, |d2| <= 0.6 },
    domain: { x1 in [-2, 2], x2 in [-2, 2], x3 in [-2, 2] },
    scheme: integral { H: [[0, 1, 0], [0, 0, 1]], r: 0.1, rho: 1.5, alpha: 0.5,
                       input_uncertainty: [d1, d2] },
}

fn main() {}

// x11·x12·x13 in every null-space row: all nine entries of ∂f1/∂x1 depend on the state, more than
// the 8 (2⁸ vertices) the Jacobian-hull certificate of (3.25) handles: error at the plant.
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x11, x12, x13, x2],
    input: u,
    plant: {
        dot(x11) = x12 + x11*x12*x13 + eta11,
        dot(x12) = x13 + x11*x12*x13,
        dot(x13) = -x11 - x12 - x13 + x11*x12*x13 + x2,
        dot(x2) = u,
    },
    reference: { x11 = 0, x12 = 0, x13 = 0 },
    uncertainty: { |eta11| <= 1 },
    scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
    domain: { x11 in [-1, 1], x12 in [-1, 1], x13 in [-1, 1] },
}

fn main() {}

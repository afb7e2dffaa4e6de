// ρ1 = 0.05 is below the attenuation (3.25) can reach with r1 = 0.1: the solver status and the
// smallest feasible ρ1 found by bisection are reported at `rho1`.
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x11, x12, x2],
    input: u,
    plant: {
        dot(x11) = x12 + eta11,
        dot(x12) = -2*x11 - 4*x12 + x2 + eta12,
        dot(x2) = u + eta2,
    },
    reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) },
    uncertainty: { |eta11| <= 1, |eta12| <= 1, |eta2| <= 1 },
    scheme: hinf { rho1: 0.05, r1: 0.1, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
}

fn main() {}

// With −x11³ in f1, P must satisfy (3.25) at both vertices of the Jacobian hull; ρ1 = 0.05 is
// below what r1 = 0.1 allows: error at `rho1` with the smallest ρ1 certified at every vertex.
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x11, x12, x2],
    input: u,
    plant: {
        dot(x11) = x12 - x11^3 + eta11,
        dot(x12) = -2*x11 - 4*x12 + x2 + eta12,
        dot(x2) = u + eta2,
    },
    reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) + (0.2*sin(pi*t))^3 },
    uncertainty: { |eta11| <= 1, |eta12| <= 1, |eta2| <= 1 },
    scheme: hinf { r1: 0.1, rho1: 0.05, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
    domain: { x11 in [-1, 1], x12 in [-2, 2] },
}

fn main() {}

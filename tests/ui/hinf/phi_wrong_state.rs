// φ is a function of the range-space state x2 only (3.8); this one uses x11: error at `phi`.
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
    scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1, phi: x2 + x11 },
    domain: { x11 in [-pi, pi], x12 in [-pi, pi], x2 in [-5, 5] },
}

fn main() {}

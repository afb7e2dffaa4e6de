// B1(x11) = [0, sin x11]ᵀ vanishes inside the domain: its Loewner lower bound has B0 = 0, so no P
// satisfies (3.25) for any θ tried: error at `rho1`, naming the bound and what to change.
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x11, x12, x2],
    input: u,
    plant: {
        dot(x11) = x12 + eta11,
        dot(x12) = -2*x11 - 4*x12 + sin(x11)*x2 + eta12,
        dot(x2) = u + eta2,
    },
    reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) },
    uncertainty: { |eta11| <= 1, |eta12| <= 1, |eta2| <= 1 },
    scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
    domain: { x11 in [-pi, pi], x12 in [-pi, pi] },
}

fn main() {}

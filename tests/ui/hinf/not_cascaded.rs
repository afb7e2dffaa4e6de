// The input acts on every state: there is no null-space subsystem x1 (3.1).
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + u, dot(x2) = u + eta },
    reference: { x1 = sin(t) },
    uncertainty: { |eta| <= 1 },
    scheme: hinf { rho1: 3, r1: 0.1, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
}

fn main() {}

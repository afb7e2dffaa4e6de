// f1 has −x11³, so (3.25) is certified over the Jacobian hull on x11 ∈ [0, 1]; the reference
// x11d = 0.2 sin(πt) leaves that box (the segment x1d → x1 would leave it): error at `reference`.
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
    scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
    domain: { x11 in [0, 1], x12 in [-2, 2], t in [0, 30] },
}

fn main() {}

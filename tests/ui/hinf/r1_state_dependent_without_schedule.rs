// r1 depends on x11 but no `schedule:` says which state P should be tabulated over: the error at `r1`
// asks for `schedule: x11` (or a constant r1).
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x11, x12, x21, x22],
    inputs: [u1, u2],
    plant: {
        dot(x11) = x12 + x21 + (1 + x11^2)*eta11,
        dot(x12) = -2*x11 - 4*x12 + x22 + 0.5*eta12,
        dot(x21) = u1 + eta21,
        dot(x22) = u2 + eta22,
    },
    reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) },
    uncertainty: { |eta11| <= 1, |eta12| <= 1, |eta21| <= 1, |eta22| <= 1 },
    scheme: hinf { r1: 4*0.3^2/(1 + x11^2)^2, rho1: 0.3, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
    domain: { x11 in [-2, 2] },
}

fn main() {}

// margin = 1e-9 leaves the interpolation of P(x11) no room: the nodes solve (3.25) with (1 + 1e-9)·I,
// so even 513 nodes leave cells whose residual bound is not negative; the error is at `schedule`.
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
    scheme: hinf { r1: 4*0.3^2/(1 + x11^2)^2, schedule: x11, margin: 1e-9, rho1: 0.3, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
    domain: { x11 in [-2, 2] },
}

fn main() {}

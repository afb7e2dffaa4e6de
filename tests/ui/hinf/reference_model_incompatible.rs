// Assumption 3.4: with a reference model (3.2), ẋ1d − f1(0) − G1·x1d must lie in the range of B1;
// here ẋ11d = x12d + 1 cannot be followed by x11 (ẋ11 = x12 + η11 has no input through x2).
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
    reference: model { dot(x11d) = x12d + 1, dot(x12d) = -x11d, dot(x2d) = 0 }
               with { x11d(0) = 0, x12d(0) = 1, x2d(0) = 0 },
    uncertainty: { |eta11| <= 1, |eta12| <= 1, |eta2| <= 1 },
    scheme: hinf { rho1: 3, r1: 0.1, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
}

fn main() {}

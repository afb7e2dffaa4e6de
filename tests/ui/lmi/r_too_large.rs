// r = 5 makes the control term BBᵀ/r too weak for ρ = 1.2: (4.15) is infeasible, and the error
// gives the smallest ρ the toolkit certifies for this r.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2,
             dot(x2) = -2*x1 - 4*x2 + (1 + db)*u + eta + sin(x1)*w1 + cos(x1)*w2 },
    uncertainty: { |db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 5, rho: 1.2, alpha: 0.5, matched: eta, input_uncertainty: db },
}

fn main() {}

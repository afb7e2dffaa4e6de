// ρ = 0.5 is below the smallest attenuation level (4.15) admits for r = 0.1 (≈ 1.13): the error
// names the solver status and the bisected smallest feasible ρ.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2,
             dot(x2) = -2*x1 - 4*x2 + (1 + db)*u + eta + sin(x1)*w1 + cos(x1)*w2 },
    uncertainty: { |db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 0.5, alpha: 0.5, matched: eta, input_uncertainty: db },
}

fn main() {}

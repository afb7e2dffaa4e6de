// k2 = 3 <= L + 2L²/k1² = 2 + 8/4 = 4 (L = |ρ|·βd = 2): the super-twisting condition fails.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.002,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = -9.81*sin(x1) + 2*u + eta },
    reference: { x1 = 0.5*sin(t) },
    uncertainty: { |eta| <= 1, |dot(eta)| <= 2 },
    surface: sigma = e2 + 3*e1,
    scheme: super_twisting { k1: 2, k2: 3 },
}

fn main() {}

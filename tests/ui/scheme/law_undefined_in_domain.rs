// The law divides by x1 (u_c = x2/x1 − …) and x1 crosses 0 inside the domain: `program.defined`.
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = -x2/x1 + u + eta },
    reference: { x1 = 1 + 0.5*sin(t) },
    uncertainty: { |eta| <= 1 },
    surface: sigma = e2 + 2*e1,
    domain: { x1 in [-2, 2], x2 in [-1, 1] },
    scheme: classic { k: 2, switching: sat { alpha: 0.05 } },
}

fn main() {}

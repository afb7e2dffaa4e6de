// η enters through b: its bound in σ̇ would need |b|, which is unknown.
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x1],
    input: u,
    params: { b in [-2, 2] },
    plant: { dot(x1) = b*(u + eta) },
    reference: { x1 = 0.2 + 0.2*sin(pi*t)^2 },
    uncertainty: { |eta| <= 2*x1^2 },
    surface: sigma = -e1,
    scheme: nussbaum { eps: 0.5 },
    simulate: { x0: [0.5], eta: 2*x1^2*sin(pi*t), b: 1 },
}

fn main() {}

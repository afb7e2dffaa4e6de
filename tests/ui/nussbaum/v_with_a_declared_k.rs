// `k` in `v` is the adaptive gain; a declared parameter `k` makes it ambiguous.
smc_macros::controller! {
    name: Ctl,
    sample_time: 1e-3,
    states: [x1],
    input: u,
    params: { b in [-2, 2], k = 3 },
    plant: { dot(x1) = -k*x1 + eta + b*u },
    reference: { x1 = 0.2 + 0.2*sin(pi*t)^2 },
    uncertainty: { |eta| <= 2*x1^2 },
    surface: sigma = -e1,
    scheme: nussbaum { eps: 0.5, v: k^2*cos(k) },
}

fn main() {}

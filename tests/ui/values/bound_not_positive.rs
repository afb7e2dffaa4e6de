// An uncertainty bound that is not positive.
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.02,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= -1 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: sat { alpha: 0.1 } },
}

fn main() {}

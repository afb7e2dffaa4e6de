// Four independent mistakes: all are reported in one compilation.
smc_macros::controller! {
    name: Ctl,
    sample_time: -1,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = b*u + eta + q },
    params: { b = 3 in [1, 2] },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 0 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: sat { alpha: 0.1 } },
}

fn main() {}

// delta1 given but not equal to 2 delta + delta^2/alpha (6.9).
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.02,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: new_fractional { delta: 0.2, alpha: 0.1, delta1: 0.5 } },
}

fn main() {}

// A delay beyond what the analysis takes (1000 s): an error, not a stalled compiler.
smc_macros::controller! {
    name: Servo,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    params: { J = 0.06, L = 0.0116 +- 20%, R = 2.215 +- 20%, tau1 = 0.01 +- 20%, tau2 = 0.008 +- 20% },
    plant: { dot(x1) = x2, dot(x2) = (-0.255*x1 - 0.075*x2 + u + eta)/J },
    uncertainty: { |eta| <= 0.5 },
    reference: { x1 = 2 },
    surface: sigma = e2 + 6*e1,
    domain: { x1 in [0, 4], x2 in [-10, 10] },
    unmodelled: { delay: 1e6 },
    scheme: classic { k: 5.3, compensation: none, switching: new_fractional { delta: 1.5, alpha: 0.3 } },
}

fn main() {}

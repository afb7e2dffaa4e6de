//! The f32 chapter-6 controllers, declared exactly as `examples/src/ch6.rs` declares them (with
//! `scalar: f32`), so the embedded build checks the code users get.

smc_macros::controller! {
    /// §6.4 case 1, the new fractional interpolation (δ = 0.2, α = 0.1).
    name: Case1New,
    scalar: f32,
    sample_time: 0.02,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: new_fractional { delta: 0.2, alpha: 0.1 } },
    simulate: { x0: [1.5, 0], eta: 10, t_end: 10, substeps: 10 },
}

smc_macros::controller! {
    /// §6.4 case 1, saturation (α = 0.1).
    name: Case1Sat,
    scalar: f32,
    sample_time: 0.02,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: sat { alpha: 0.1 } },
    simulate: { x0: [1.5, 0], eta: 10, t_end: 10, substeps: 10 },
}

smc_macros::controller! {
    /// §6.4 case 1, Zinober's interpolation (δ = 0.2).
    name: Case1Zinober,
    scalar: f32,
    sample_time: 0.02,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: zinober { delta: 0.2, alpha: 0.1 } },
    simulate: { x0: [1.5, 0], eta: 10, t_end: 10, substeps: 10 },
}

smc_macros::controller! {
    /// §6.4 case 1, sign switching.
    name: Case1Sign,
    scalar: f32,
    sample_time: 0.02,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: sign },
    simulate: { x0: [1.5, 0], eta: 10, t_end: 10, substeps: 10 },
}

smc_macros::controller! {
    /// §6.4 case 2b, the new fractional interpolation (δ = 0.01, α = 0.1).
    name: Case2bNew,
    scalar: f32,
    sample_time: 0.02,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: new_fractional { delta: 0.01, alpha: 0.1 } },
    simulate: { x0: [1.5, 0], eta: 5*sin(10*t) + 5*cos(x2), t_end: 10, substeps: 10 },
}

smc_macros::controller! {
    /// §6.4 case 2b, saturation (α = 0.1).
    name: Case2bSat,
    scalar: f32,
    sample_time: 0.02,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: sat { alpha: 0.1 } },
    simulate: { x0: [1.5, 0], eta: 5*sin(10*t) + 5*cos(x2), t_end: 10, substeps: 10 },
}

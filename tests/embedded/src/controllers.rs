//! The f32 chapter-6 controllers, declared as `examples/src/ch6/mod.rs` declares them (with
//! `scalar: f32`), so the embedded build checks the code users get.

/// One §6.4 controller: the plant, reference, surface and bound are the chapter's; the switching
/// function and the simulated disturbance vary.
macro_rules! ch6_f32 {
    ($(#[$doc:meta])* $name:ident, switching: { $($sw:tt)* }, eta: { $($eta:tt)* }) => {
        smc_macros::controller! {
            $(#[$doc])*
            name: $name,
            scalar: f32,
            sample_time: 0.02,
            states: [x1, x2],
            input: u,
            plant: { dot(x1) = x2, dot(x2) = u + eta },
            reference: { x1 = 1 - sin(t) },
            uncertainty: { |eta| <= 10 },
            surface: sigma = e2 + 5*e1,
            scheme: classic { k: 10.1, switching: $($sw)* },
            simulate: { x0: [1.5, 0], eta: $($eta)*, t_end: 10, substeps: 10 },
        }
    };
}

ch6_f32!(/// §6.4 case 1, the new fractional interpolation (δ = 0.2, α = 0.1).
    Case1New, switching: { new_fractional { delta: 0.2, alpha: 0.1 } }, eta: { 10 });
ch6_f32!(/// §6.4 case 1, saturation (α = 0.1).
    Case1Sat, switching: { sat { alpha: 0.1 } }, eta: { 10 });
ch6_f32!(/// §6.4 case 1, Zinober's interpolation (δ = 0.2).
    Case1Zinober, switching: { zinober { delta: 0.2, alpha: 0.1 } }, eta: { 10 });
ch6_f32!(/// §6.4 case 1, sign switching.
    Case1Sign, switching: { sign }, eta: { 10 });
ch6_f32!(/// §6.4 case 2b, the new fractional interpolation (δ = 0.01, α = 0.1).
    Case2bNew, switching: { new_fractional { delta: 0.01, alpha: 0.1 } }, eta: { 5*sin(10*t) + 5*cos(x2) });
ch6_f32!(/// §6.4 case 2b, saturation (α = 0.1).
    Case2bSat, switching: { sat { alpha: 0.1 } }, eta: { 5*sin(10*t) + 5*cos(x2) });

smc_macros::controller! {
    /// §4.4 integral SMC (case 1 design), f32: the integral-surface state, κ, β per sample and
    /// sat(σ/0.02) of `examples/src/ch4/mod.rs`, checked here for a panic-free step on the M4F.
    name: IsmcCase1,
    scalar: f32,
    sample_time: 1e-3,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2,
             dot(x2) = -2*x1 - 4*x2 + (1 + db)*u + eta + sin(x1)*w1 + cos(x1)*w2 },
    uncertainty: { |db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: db,
                       boundary_layer: 0.02, surface: integral, r: 0.1, rho: 1.2 },
}

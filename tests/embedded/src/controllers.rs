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

smc_macros::controller! {
    /// §3.5 Example 1 (case 1, ρ1 = 1.8), f32: the nonlinear H∞ surface σ = σ1 + φ(x2), u_c
    /// (3.16) and the smoothed unit vector (3.34) of `examples/src/ch3/mod.rs`.
    name: HinfEx1,
    scalar: f32,
    sample_time: 1e-3,
    states: [x11, x12, x2],
    input: u,
    plant: {
        dot(x11) = x12 + cos(x12)*eta11 + sin(x12)*eta12,
        dot(x12) = -2*x11 - 4*x12 + x2 + sin(x11)*eta11 + cos(x11)*eta12,
        dot(x2) = x11*sin(x2) + (1 + db2)*(u + eta2),
    },
    reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) },
    uncertainty: { |eta11| <= 1, |eta12| <= 1, |db2| <= 0.2, |eta2| <= 1 },
    scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
    domain: { x11 in [-pi, pi], x12 in [-pi, pi] },
}

smc_macros::controller! {
    /// §3.5 Example 2, f32: two inputs, r1 = 4ρ1²/(1 + x11²)² and the certified P(x11) table
    /// (`P_TABLE`, clamped lookup) of `examples/src/ch3/mod.rs`.
    name: HinfEx2,
    scalar: f32,
    sample_time: 1e-3,
    states: [x11, x12, x21, x22],
    inputs: [u1, u2],
    plant: {
        dot(x11) = x12 + x21 + (1 + x11^2)*eta11,
        dot(x12) = -2*x11 - 4*x12 + x22 + 0.5*eta12,
        dot(x21) = x11*sin(x21) + (1 + db21)*(u1 + eta21),
        dot(x22) = x12*sin(x22) + (1 + db22)*(u2 + eta22),
    },
    reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) },
    uncertainty: {
        |eta11| <= 1, |eta12| <= 1, |db21| <= 0.2, |db22| <= 0.2, |eta21| <= 1, |eta22| <= 1,
    },
    scheme: hinf {
        r1: 4*0.3^2/(1 + x11^2)^2, schedule: x11,
        rho1: 0.3, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1, phi2: 1.5,
    },
    domain: { x11 in [-2, 2], x12 in [-3, 3], x21 in [-5, 5], x22 in [-5, 5] },
}

smc_macros::controller! {
    /// §7.5 case 3, f32: gain-shaped SMC of the two-link arm (E r0, [|E| r̄], [|E_d| r̄], Γ1 of
    /// (7.20), LPF1/LPF2 per joint, ψ) of `examples/src/ch7/mod.rs`.
    name: ArmGainShaped,
    scalar: f32,
    sample_time: 1e-3,
    params: { m1 = 4, m2 = 3 +- 50%, l1 = 0.5, lc1 = 0.3, lc2 = 0.25,
              I1 = 0.4, I2 = 0.25 +- 50%, g0 = 9.8 },
    robot: {
        q: [q1, q2], dq: [dq1, dq2], inputs: [u1, u2],
        M: [[I1 + m1*lc1^2 + I2 + m2*lc2^2 + m2*l1^2 + 2*m2*l1*lc2*cos(q2),
             I2 + m2*lc2^2 + m2*l1*lc2*cos(q2)],
            [I2 + m2*lc2^2 + m2*l1*lc2*cos(q2), I2 + m2*lc2^2]],
        C: [[-m2*l1*lc2*sin(q2)*dq2, -m2*l1*lc2*sin(q2)*(dq1 + dq2)],
            [m2*l1*lc2*sin(q2)*dq1, 0]],
        g: [m1*lc1*g0*cos(q1) + m2*g0*(lc2*cos(q1 + q2) + l1*cos(q1)),
            m2*lc2*g0*cos(q1 + q2)],
        saturation: [300, 300],
    },
    reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) },
    scheme: gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1],
                          Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [1, 1] },
}

smc_macros::controller! {
    /// §5.4 Nussbaum-gain adaptive VSC, f32: u = v(k)z with k integrated per sample, for an input
    /// gain of unknown sign (`examples/src/ch5/mod.rs`).
    name: Nussbaum54,
    scalar: f32,
    sample_time: 1e-4,
    states: [x1],
    input: u,
    params: { b in [-2, 2] },
    plant: { dot(x1) = eta + b*u },
    reference: { x1 = 0.2 + 0.2*sin(pi*t)^2 },
    uncertainty: { |eta| <= 2*x1^2 },
    surface: sigma = -e1,
    scheme: nussbaum { eps: 0.5 },
}

smc_macros::controller! {
    /// The chapter-4 ISMC with a nonlinear f(e) (inverted pendulum with cubic friction,
    /// `examples/src/ch4/nonlinear.rs`, not in the thesis), f32: (4.15) certified at the four
    /// vertices of the Jacobian hull, f(e) evaluated per sample.
    name: IsmcNonlinear,
    scalar: f32,
    sample_time: 1e-3,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2 + cos(x2)*w1,
             dot(x2) = 2*sin(x1) - 0.5*x2 - 0.2*x2^3 + (1 + db)*u + eta + sin(x1)*w1 },
    uncertainty: { |db| <= 0.2, |eta| <= 1, |w1| <= 1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: db,
                       boundary_layer: 0.02, surface: integral, r: 0.1, rho: 1.5 },
}

smc_macros::controller! {
    /// §9.4 DC servo with its unmodelled dynamics, f32: the design helper's pick (δ = 1.5,
    /// `alpha: auto`), Theorem 9.1 a hard check over the ±20 % box (`examples/src/ch9/mod.rs`); the
    /// blocks shape the design checks only, the generated law is the pure switching law (9.10).
    name: ServoHelper,
    scalar: f32,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    params: { J = 0.06, k_s = 0.255, b_s = 0.075,
              L_q = 0.0116 +- 20%, R = 2.215 +- 20%, k_t = 1 +- 20%,
              tau1 = 0.01 +- 20%, tau2 = 0.008 +- 20%, k1 = 1, k2 = 1 },
    plant: { dot(x1) = x2, dot(x2) = (-k_s*x1 - b_s*x2 + u + eta)/J },
    uncertainty: { |eta| <= 0.5 },
    reference: { x1 = 2 },
    surface: sigma = e2 + 6*e1,
    domain: { x1 in [0, 4], x2 in [-10, 10] },
    unmodelled: { actuator: tf([k_t], [L_q, R]),
                  sensors: { x1: lag { tau: tau1, gain: k1 }, x2: lag { tau: tau2, gain: k2 } },
                  delay: sampling, margin: 0.05 },
    scheme: classic { k: 5.3, compensation: none, switching: new_fractional { delta: 1.5, alpha: auto } },
}

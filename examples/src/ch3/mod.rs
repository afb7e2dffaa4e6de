//! Thesis chapter 3, §3.5 Example 1: nonlinear H∞ sliding surface on the cascaded system (3.39)
//! with the unmatched disturbance η1 = [e^{−0.1t}, −e^{−0.5t}] entering through the
//! state-dependent C1 = [[cos x12, sin x12], [sin x11, cos x11]], the matched η2 = sin πt and the
//! input-gain uncertainty Δb2 = 0.2 cos x12; r1 = 0.1, ρ0 = 3.5, δ = 0.5, ε = 1, ν = 0.1, for
//! ρ1 = 1.8 and ρ1 = 3 (Figs. 3.1–3.2), and ρ1 = 1.8 with the reference as a model (3.2)
//! ([`HinfEx1Model`]); §3.5 Example 2 (Figs. 3.3–3.4): [`HinfEx2`], with r1(x11)
//! and P(x11) scheduled, against the suboptimal VSC in [`ex2`]; beyond the thesis, an f1 nonlinear
//! in x1, a nonlinear φ(x2) and a state-dependent B1(x1) ([`nonlinear`]).

pub mod ex2;
pub mod hand;
pub mod nonlinear;
pub mod run;
pub mod section;
pub mod section_ex2;

/// One chapter-3 Example-1 controller: the plant (3.39), the reference and the bounds.
#[macro_export]
#[doc(hidden)]
macro_rules! ch3_ex1 {
    ($(#[$doc:meta])* $name:ident, rho1: $rho1:literal) => {
        $crate::ch3_ex1!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: f64,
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
            scheme: hinf { r1: 0.1, rho1: $rho1, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
            domain: { x11 in [-pi, pi], x12 in [-pi, pi] },
            simulate: {
                x0: [0.5, 0.5, 0.2], t_end: 30, substeps: 2,
                eta11: exp(-0.1*t), eta12: -exp(-0.5*t), eta2: sin(pi*t), db2: 0.2*cos(x12),
            },
        });
    };
    (@emit $(#[$doc:meta])* $name:ident { $($body:tt)* }) => {
        ::smc_macros::controller! { $(#[$doc])* $($body)* }
        impl $name {
            /// The description this controller was generated from (for snapshots and the CLI).
            pub const SOURCE: &'static str = stringify!($($body)*);
        }
    };
}

ch3_ex1!(/// §3.5 Example 1, case 1: ρ1 = 1.8.
    HinfEx1Rho18, rho1: 1.8);

ch3_ex1!(/// §3.5 Example 1, case 2: ρ1 = 3.
    HinfEx1Rho3, rho1: 3);

ch3_ex1!(@emit
    /// §3.5 Example 1, case 1 (ρ1 = 1.8) with the reference written as a reference model (3.2):
    /// x1d = 0.2 sin(πt) solves the oscillator ẋ11d = x12d, ẋ12d = −π²x11d from x1d(0) = [0, 0.2π]
    /// (`w2` = π²). The controller integrates it (RK4, one step per sample) and ζ, ζ̇ use the
    /// model's right-hand side; x2 needs a reference state too (`x2d`, constant 0, unused by the
    /// law, which only references x1d).
    HinfEx1Model {
        name: HinfEx1Model,
        scalar: f64,
        sample_time: 1e-3,
        states: [x11, x12, x2],
        input: u,
        plant: {
            dot(x11) = x12 + cos(x12)*eta11 + sin(x12)*eta12,
            dot(x12) = -2*x11 - 4*x12 + x2 + sin(x11)*eta11 + cos(x11)*eta12,
            dot(x2) = x11*sin(x2) + (1 + db2)*(u + eta2),
        },
        reference: model { dot(x11d) = x12d, dot(x12d) = -w2*x11d, dot(x2d) = 0 }
                   with { w2 = 9.869604401089358, x11d(0) = 0, x12d(0) = 0.6283185307179586, x2d(0) = 0 },
        uncertainty: { |eta11| <= 1, |eta12| <= 1, |db2| <= 0.2, |eta2| <= 1 },
        scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
        domain: { x11 in [-pi, pi], x12 in [-pi, pi] },
        simulate: {
            x0: [0.5, 0.5, 0.2], t_end: 30, substeps: 2,
            eta11: exp(-0.1*t), eta12: -exp(-0.5*t), eta2: sin(pi*t), db2: 0.2*cos(x12),
        },
    }
);

/// One chapter-3 Example-2 controller: the two-input cascade (3.43) with the NGLC term
/// 1 + x11² in C1 = diag(1 + x11², 0.5), the state-dependent r1 = 4ρ1²/(1 + x11²)² and P(x11)
/// scheduled on x11 (solved on a grid, certified between the nodes).
#[macro_export]
#[doc(hidden)]
macro_rules! ch3_ex2 {
    ($(#[$doc:meta])* $name:ident, scalar: $s:ident) => {
        $crate::ch3_ex1!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: $s,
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
            simulate: {
                x0: [0.5, 0.5, 0.2, 0.2], t_end: 30, substeps: 4,
                eta11: exp(-0.1*t), eta12: -exp(-0.5*t), eta21: sin(pi*t), eta22: cos(pi*t),
                db21: 0.2*cos(x12), db22: 0.2*sin(x21),
            },
        });
    };
}

ch3_ex2!(/// §3.5 Example 2: the proposed controller, P(x11) scheduled (f64).
    HinfEx2, scalar: f64);

ch3_ex2!(/// §3.5 Example 2 in single precision (same design, f32 table and arithmetic).
    HinfEx2F32, scalar: f32);

/// Every chapter-3 controller: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("HinfEx1Rho18", HinfEx1Rho18::SOURCE),
    ("HinfEx1Rho3", HinfEx1Rho3::SOURCE),
    ("HinfEx2", HinfEx2::SOURCE),
    ("HinfEx1Model", HinfEx1Model::SOURCE),
    ("HinfCubic", nonlinear::HinfCubic::SOURCE),
    ("HinfPhi", nonlinear::HinfPhi::SOURCE),
    ("HinfB1", nonlinear::HinfB1::SOURCE),
];

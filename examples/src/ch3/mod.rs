//! Thesis chapter 3, §3.5 Example 1: nonlinear H∞ sliding surface on the cascaded system (3.39)
//! with the unmatched disturbance η1 = [e^{−0.1t}, −e^{−0.5t}] entering through the
//! state-dependent C1 = [[cos x12, sin x12], [sin x11, cos x11]], the matched η2 = sin πt and the
//! input-gain uncertainty Δb2 = 0.2 cos x12; r1 = 0.1, ρ0 = 3.5, δ = 0.5, ε = 1, ν = 0.1, for
//! ρ1 = 1.8 and ρ1 = 3 (Figs. 3.1–3.2).

pub mod ex2;
pub mod run;
pub mod section;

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

/// Every chapter-3 controller: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("HinfEx1Rho18", HinfEx1Rho18::SOURCE),
    ("HinfEx1Rho3", HinfEx1Rho3::SOURCE),
];

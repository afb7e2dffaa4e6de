//! Thesis chapter 6, §6.4: the new fractional interpolation (6.7) against sign, saturation (6.6)
//! and Zinober's fractional interpolation (6.3), on ẍ = u + η tracking x1d = 1 − sin t with
//! σ = e2 + 5e1, k = β + ε = 10.1, T_s = 0.02 s.
//!
//! Case 1: η = 10, δ = 0.2, α = 0.1. Case 2: η = 5 sin 10t + 5 cos x2 with α = 0.5, δ = 0.25
//! (case 2a) and α = 0.1, δ = 0.01 (case 2b). Every scheme is declared for every case.

/// One chapter-6 controller: the plant, reference, surface and bound are those of §6.4; the
/// switching function and the disturbance of the case vary.
#[macro_export]
#[doc(hidden)]
macro_rules! ch6 {
    ($(#[$doc:meta])* $name:ident, scalar: $s:ident, switching: { $($sw:tt)* }, eta: { $($eta:tt)* }) => {
        $crate::ch6!(@emit $(#[$doc])* {
            name: $name,
            scalar: $s,
            sample_time: 0.02,
            states: [x1, x2],
            input: u,
            plant: { dot(x1) = x2, dot(x2) = u + eta },
            reference: { x1 = 1 - sin(t) },
            uncertainty: { |eta| <= 10 },
            surface: sigma = e2 + 5*e1,
            scheme: classic { k: 10.1, switching: $($sw)* },
            simulate: { x0: [1.5, 0], eta: $($eta)*, t_end: 10, substeps: 10 },
        } $name);
    };
    (@emit $(#[$doc:meta])* { $($body:tt)* } $name:ident) => {
        ::smc_macros::controller! { $(#[$doc])* $($body)* }
        impl $name {
            /// The description this controller was generated from (for snapshots and the CLI).
            pub const SOURCE: &'static str = stringify!($($body)*);
        }
    };
}

macro_rules! case1 {
    ($(#[$doc:meta])* $name:ident, $s:ident, $($sw:tt)*) => {
        ch6!($(#[$doc])* $name, scalar: $s, switching: { $($sw)* }, eta: { 10 });
    };
}
macro_rules! case2 {
    ($(#[$doc:meta])* $name:ident, $s:ident, $($sw:tt)*) => {
        ch6!($(#[$doc])* $name, scalar: $s, switching: { $($sw)* }, eta: { 5*sin(10*t) + 5*cos(x2) });
    };
}

case1!(/// §6.4 case 1, sign switching.
    Case1Sign, f64, sign);
case1!(/// §6.4 case 1, saturation with α = 0.1.
    Case1Sat, f64, sat { alpha: 0.1 });
case1!(/// §6.4 case 1, Zinober's interpolation with δ = 0.2 (target α = 0.1).
    Case1Zinober, f64, zinober { delta: 0.2, alpha: 0.1 });
case1!(/// §6.4 case 1, the new fractional interpolation with δ = 0.2, α = 0.1.
    Case1New, f64, new_fractional { delta: 0.2, alpha: 0.1 });

case2!(/// §6.4 case 2a, sign switching.
    Case2aSign, f64, sign);
case2!(/// §6.4 case 2a, saturation with α = 0.5.
    Case2aSat, f64, sat { alpha: 0.5 });
case2!(/// §6.4 case 2a, Zinober's interpolation with δ = 0.25 (target α = 0.5).
    Case2aZinober, f64, zinober { delta: 0.25, alpha: 0.5 });
case2!(/// §6.4 case 2a, the new fractional interpolation with δ = 0.25, α = 0.5.
    Case2aNew, f64, new_fractional { delta: 0.25, alpha: 0.5 });

case2!(/// §6.4 case 2b, sign switching.
    Case2bSign, f64, sign);
case2!(/// §6.4 case 2b, saturation with α = 0.1.
    Case2bSat, f64, sat { alpha: 0.1 });
case2!(/// §6.4 case 2b, Zinober's interpolation with δ = 0.01 (target α = 0.1).
    Case2bZinober, f64, zinober { delta: 0.01, alpha: 0.1 });
case2!(/// §6.4 case 2b, the new fractional interpolation with δ = 0.01, α = 0.1.
    Case2bNew, f64, new_fractional { delta: 0.01, alpha: 0.1 });

/// f32 versions of the case-1 and case-2b controllers (what a Cortex-M4F runs).
pub mod single {
    case1!(/// §6.4 case 1, the new fractional interpolation, f32.
        Case1NewF32, f32, new_fractional { delta: 0.2, alpha: 0.1 });
    case2!(/// §6.4 case 2b, saturation with α = 0.1, f32.
        Case2bSatF32, f32, sat { alpha: 0.1 });
    case2!(/// §6.4 case 2b, the new fractional interpolation, f32.
        Case2bNewF32, f32, new_fractional { delta: 0.01, alpha: 0.1 });
}

/// Every chapter-6 controller: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("Case1Sign", Case1Sign::SOURCE),
    ("Case1Sat", Case1Sat::SOURCE),
    ("Case1Zinober", Case1Zinober::SOURCE),
    ("Case1New", Case1New::SOURCE),
    ("Case2aSign", Case2aSign::SOURCE),
    ("Case2aSat", Case2aSat::SOURCE),
    ("Case2aZinober", Case2aZinober::SOURCE),
    ("Case2aNew", Case2aNew::SOURCE),
    ("Case2bSign", Case2bSign::SOURCE),
    ("Case2bSat", Case2bSat::SOURCE),
    ("Case2bZinober", Case2bZinober::SOURCE),
    ("Case2bNew", Case2bNew::SOURCE),
];

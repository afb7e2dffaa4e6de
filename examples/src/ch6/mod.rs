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
        $crate::ch6!($(#[$doc])* $name, scalar: $s, ts: 0.02, switching: { $($sw)* }, eta: { $($eta)* });
    };
    ($(#[$doc:meta])* $name:ident, scalar: $s:ident, ts: $ts:literal, switching: { $($sw:tt)* }, eta: { $($eta:tt)* }) => {
        $crate::ch6!(@emit $(#[$doc])* {
            name: $name,
            scalar: $s,
            sample_time: $ts,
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

/// Case 2b again at T_s = 1 ms: the thesis' smoothness claim for δ = 0.01 depends on the
/// sampling rate (the slope kδ1/δ² = 2121 at σ = 0 times T_s = 0.02 s is far above the discrete
/// stability limit 2), so the report shows both rates.
pub mod fast {
    ch6!(/// §6.4 case 2b at T_s = 1 ms, saturation with α = 0.1.
        Case2bSatFast, scalar: f64, ts: 0.001, switching: { sat { alpha: 0.1 } }, eta: { 5*sin(10*t) + 5*cos(x2) });
    ch6!(/// §6.4 case 2b at T_s = 1 ms, the new fractional interpolation with δ = 0.01.
        Case2bNewFast, scalar: f64, ts: 0.001, switching: { new_fractional { delta: 0.01, alpha: 0.1 } }, eta: { 5*sin(10*t) + 5*cos(x2) });
}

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

/// One simulated chapter-6 controller.
pub struct Ch6Run {
    /// Controller name.
    pub name: &'static str,
    /// Which case of §6.4.
    pub case: &'static str,
    /// Its design report.
    pub report: &'static smc_runtime::report::DesignReport,
    /// The closed-loop run.
    pub run: crate::run::Run,
}

/// The reaching band of the metrics: the precision bound of the scheme when it has one, else the
/// case's α.
fn band(report: &smc_runtime::report::DesignReport, alpha: f64) -> f64 {
    report.derived("precision_bound").unwrap_or(alpha)
}

macro_rules! run_one {
    ($ty:ty, $case:expr, $alpha:expr) => {{
        const R: &smc_runtime::report::DesignReport = &<$ty>::REPORT;
        Ch6Run {
            name: R.name,
            case: $case,
            report: R,
            run: crate::run_generated!($ty, band(R, $alpha)),
        }
    }};
}

/// Simulate every chapter-6 controller of §6.4 on its case.
pub fn run_all() -> Vec<Ch6Run> {
    vec![
        run_one!(Case1Sign, "case 1 (η = 10, α = 0.1)", 0.1),
        run_one!(Case1Sat, "case 1 (η = 10, α = 0.1)", 0.1),
        run_one!(Case1Zinober, "case 1 (η = 10, α = 0.1)", 0.1),
        run_one!(Case1New, "case 1 (η = 10, α = 0.1)", 0.1),
        run_one!(Case2aSign, "case 2a (α = 0.5)", 0.5),
        run_one!(Case2aSat, "case 2a (α = 0.5)", 0.5),
        run_one!(Case2aZinober, "case 2a (α = 0.5)", 0.5),
        run_one!(Case2aNew, "case 2a (α = 0.5)", 0.5),
        run_one!(Case2bSign, "case 2b (α = 0.1)", 0.1),
        run_one!(Case2bSat, "case 2b (α = 0.1)", 0.1),
        run_one!(Case2bZinober, "case 2b (α = 0.1)", 0.1),
        run_one!(Case2bNew, "case 2b (α = 0.1)", 0.1),
        run_one!(fast::Case2bSatFast, "case 2b (α = 0.1), Ts = 1 ms", 0.1),
        run_one!(fast::Case2bNewFast, "case 2b (α = 0.1), Ts = 1 ms", 0.1),
        run_one!(single::Case1NewF32, "case 1 (η = 10, α = 0.1), f32", 0.1),
        run_one!(single::Case2bSatF32, "case 2b (α = 0.1), f32", 0.1),
        run_one!(single::Case2bNewF32, "case 2b (α = 0.1), f32", 0.1),
    ]
}

pub mod hand;
pub mod section;

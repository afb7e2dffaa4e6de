//! Thesis chapter 9, §9.4: the DC servo J θ̈ + b_s θ̇ + k_s θ = τ (9.1) with σ = e2 + 6e1,
//! θ_d = 2, k = 5.3, T_s = 1 ms, x(0) = (1, −1), and the unmodelled dynamics the design ignores:
//! the stator lag D1 = k_t/(L_q s + R) (9.5) between the voltage u and the torque, and the
//! encoder and tachogenerator lags τ_i x̂̇_i + x̂_i = k_i x_i (9.7), L_q, R, k_t, τ1, τ2 ± 20 %.
//!
//! The law is the pure switching law (9.10), u = −k·s(σ̂) (`compensation: none`), on the
//! measured states. Case 1 has no unmodelled blocks (only the sampling delay of Remark 9.3),
//! case 2 all of them. Every design is simulated on the full fifth-order truth, at the nominal
//! parameters and at the worst vertex of the box the toolkit's search finds.

pub mod measure;
pub mod section;

/// One §9.4 servo controller: the plant, surface, gain and box are the thesis'; the switching
/// function, the unmodelled blocks and the true parameters vary.
#[macro_export]
#[doc(hidden)]
macro_rules! ch9 {
    ($(#[$doc:meta])* $name:ident, switching: { $($sw:tt)* }, unmodelled: { $($um:tt)* }, truth: { $($truth:tt)* }) => {
        $crate::ch9!(@emit $(#[$doc])* {
            name: $name,
            scalar: f64,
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
            unmodelled: { $($um)* },
            scheme: classic { k: 5.3, compensation: none, switching: $($sw)* },
            simulate: { x0: [1, -1], eta: 0, t_end: 10, substeps: 4, $($truth)* },
        } $name);
    };
    (@emit $(#[$doc:meta])* { $($body:tt)* } $name:ident) => {
        ::smc_macros::controller! { $(#[$doc])* $($body)* }
        impl $name {
            /// The description this controller was generated from.
            pub const SOURCE: &'static str = stringify!($($body)*);
        }
    };
}

/// A case-2 design: the stator lag, both sensor lags and the sampling delay (Remark 9.3).
macro_rules! case2 {
    ($(#[$doc:meta])* $name:ident, $sw:tt, $policy:ident $(, margin: $m:literal)?, truth: { $($truth:tt)* }) => {
        ch9!($(#[$doc])* $name, switching: $sw,
            unmodelled: { actuator: tf([k_t], [L_q, R]),
                sensors: { x1: lag { tau: tau1, gain: k1 }, x2: lag { tau: tau2, gain: k2 } },
                delay: sampling, limit_cycles: $policy $(, margin: $m)? },
            truth: { $($truth)* });
    };
}

/// The same design simulated at the worst vertex of the box, (L_q, R, k_t, τ1, τ2) at
/// (+20 %, −20 %, +20 %, −20 %, +20 %): where the certified search puts the leftmost crossing
/// (`limit_cycle.worst.*` of every case-2 report; a test keeps the two in step).
macro_rules! case2_worst {
    ($(#[$doc:meta])* $name:ident, $sw:tt, $policy:ident $(, margin: $m:literal)?) => {
        case2!($(#[$doc])* $name, $sw, $policy $(, margin: $m)?,
            truth: { L_q: 0.01392, R: 1.772, k_t: 1.2, tau1: 0.008, tau2: 0.0096 });
    };
}

ch9!(/// §9.4 case 1: sign switching, no unmodelled blocks; the sampling delay alone (Fig. 9.5).
    ServoSign, switching: { sign }, unmodelled: { delay: sampling, limit_cycles: report }, truth: {});
ch9!(/// §9.4 case 1: the new fractional interpolation α = 0.08, δ = 1 (Fig. 9.6).
    ServoNewCase1, switching: { new_fractional { delta: 1, alpha: 0.08 } },
    unmodelled: { delay: sampling }, truth: {});
case2!(/// §9.4 case 2: α = 0.08, δ = 1 with the unmodelled dynamics (Fig. 9.7).
    ServoNew008, { new_fractional { delta: 1, alpha: 0.08 } }, report, truth: {});
case2!(/// §9.4 case 2: the thesis' fix α = 0.3, δ = 1.5 (Fig. 9.9).
    ServoNew03, { new_fractional { delta: 1.5, alpha: 0.3 } }, report, truth: {});
case2_worst!(/// §9.4 case 2 at the worst vertex: α = 0.08, δ = 1.
    ServoNew008Worst, { new_fractional { delta: 1, alpha: 0.08 } }, report);
case2_worst!(/// §9.4 case 2 at the worst vertex: the thesis' α = 0.3, δ = 1.5.
    ServoNew03Worst, { new_fractional { delta: 1.5, alpha: 0.3 } }, report);
case2!(/// The design helper's pick for δ = 1.5 (`alpha: auto`): the smallest α that clears the
    /// certified joint worst crossing (with the sampling delay) by 5 %, rounded up to 4 digits —
    /// Theorem 9.1 is a hard check here (`limit_cycles: forbid`), so it compiles only because it holds.
    ServoHelper, { new_fractional { delta: 1.5, alpha: auto } }, forbid, margin: 0.05, truth: {});
case2_worst!(/// The helper's pick at the worst vertex.
    ServoHelperWorst, { new_fractional { delta: 1.5, alpha: auto } }, forbid, margin: 0.05);

/// Every chapter-9 controller: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("ServoSign", ServoSign::SOURCE),
    ("ServoNewCase1", ServoNewCase1::SOURCE),
    ("ServoNew008", ServoNew008::SOURCE),
    ("ServoNew03", ServoNew03::SOURCE),
    ("ServoNew008Worst", ServoNew008Worst::SOURCE),
    ("ServoNew03Worst", ServoNew03Worst::SOURCE),
    ("ServoHelper", ServoHelper::SOURCE),
    ("ServoHelperWorst", ServoHelperWorst::SOURCE),
];

/// One simulated chapter-9 controller.
pub struct Ch9Run {
    /// Controller name.
    pub name: &'static str,
    /// What it shows.
    pub label: &'static str,
    /// Its design report.
    pub report: &'static smc_runtime::report::DesignReport,
    /// Its description (for the loop's Nyquist data).
    pub source: &'static str,
    /// The closed-loop run on the fifth-order truth.
    pub run: crate::run::Run,
    /// The measured oscillation of σ̂ over the last 3 s.
    pub measured: measure::Oscillation,
    /// Whether the run is at the worst vertex (else nominal).
    pub worst: bool,
}

impl Ch9Run {
    /// The describing-function prediction for this run's parameters: (amplitude, ω) of the
    /// largest predicted cycle, `None` when none is predicted.
    pub fn predicted(&self) -> Option<(f64, f64)> {
        let tag = if self.worst { "worst" } else { "nominal" };
        let a = self
            .report
            .derived(&format!("limit_cycle.{tag}.1.amplitude"))?;
        let w = self.report.derived(&format!("limit_cycle.{tag}.1.omega"))?;
        Some((a, w))
    }
}

/// Pad the controller's reference (plant states) to the truth's state (plant and block states).
fn pad<const N: usize>(r: [f64; 2]) -> [f64; N] {
    let mut out = [0.0; N];
    out[..2].copy_from_slice(&r);
    out
}

macro_rules! run_one {
    ($ty:ty, $label:expr, $worst:expr) => {{
        const R: &smc_runtime::report::DesignReport = &<$ty>::REPORT;
        let spec = crate::run::RunSpec {
            ts: <$ty>::SAMPLE_TIME,
            t_end: <$ty>::SIM_T_END,
            substeps: <$ty>::SIM_SUBSTEPS,
            x0: <$ty>::SIM_X0,
            band: R.derived("precision_bound").unwrap_or(0.1),
            surge: None,
        };
        let mut c = <$ty>::new();
        let run = crate::run::run(
            &spec,
            <$ty>::sim_plant,
            |t| pad(<$ty>::reference(t)),
            move |t, x| {
                let o = c.step(t, &<$ty>::sim_measure(x));
                crate::run::Sample {
                    u: o.u,
                    sigma: o.sigma,
                    fault: o.fault,
                }
            },
        );
        let t_end = <$ty>::SIM_T_END;
        let measured =
            measure::oscillation(&run.trace.t, &run.trace.sigma, t_end - 3.0, 2.0, 3000.0);
        Ch9Run {
            name: R.name,
            label: $label,
            report: R,
            source: <$ty>::SOURCE,
            run,
            measured,
            worst: $worst,
        }
    }};
}

/// Simulate every chapter-9 controller on the fifth-order truth.
pub fn run_all() -> Vec<Ch9Run> {
    vec![
        run_one!(ServoSign, "case 1, sign (sampling delay only)", false),
        run_one!(ServoNewCase1, "case 1, α = 0.08, δ = 1", false),
        run_one!(ServoNew008, "case 2, α = 0.08, δ = 1, nominal", false),
        run_one!(ServoNew03, "case 2, α = 0.3, δ = 1.5, nominal", false),
        run_one!(
            ServoNew008Worst,
            "case 2, α = 0.08, δ = 1, worst vertex",
            true
        ),
        run_one!(
            ServoNew03Worst,
            "case 2, α = 0.3, δ = 1.5, worst vertex",
            true
        ),
        run_one!(ServoHelper, "case 2, helper's α (auto), δ = 1.5", false),
        run_one!(
            ServoHelperWorst,
            "case 2, helper's α (auto), δ = 1.5, worst vertex",
            true
        ),
    ]
}

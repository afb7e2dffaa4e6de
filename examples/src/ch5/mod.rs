//! Thesis chapter 5, §5.4: Nussbaum-gain adaptive VSC for an unknown control direction on
//! ẋ = η + b·u, η = 2x²sin(πt), β_η = 2x², x_d = 0.2 + 0.2 sin²(πt), σ = x_d − x, ε = 0.5,
//! x(0) = 0.5 (the state is called `x1`: `x` is reserved for the state vector).
//!
//! The thesis simulates b = 1 only; here the one generated controller [`Ex54`] runs on b = +1
//! and on b = −1 ([`Ex54NegB`] differs only in its `simulate:` block; its plant truth is the one
//! used). The thesis gives neither T_s nor k(0) nor the horizon: T_s = 0.1 ms, k(0) = 0, 20 s.

pub mod section;

/// One chapter-5 description: the §5.4 plant, bound, reference and surface; only the simulated
/// true b varies.
#[macro_export]
#[doc(hidden)]
macro_rules! ch5 {
    ($(#[$doc:meta])* $name:ident, b: $b:expr) => {
        $crate::ch5!($(#[$doc])* $name, scalar: f64, b: $b);
    };
    ($(#[$doc:meta])* $name:ident, scalar: $s:ident, b: $b:expr) => {
        $crate::ch5!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: $s,
            sample_time: 1e-4,
            states: [x1],
            input: u,
            params: { b in [-2, 2] },
            plant: { dot(x1) = eta + b*u },
            reference: { x1 = 0.2 + 0.2*sin(pi*t)^2 },
            uncertainty: { |eta| <= 2*x1^2 },
            surface: sigma = -e1,
            scheme: nussbaum { eps: 0.5 },
            simulate: { x0: [0.5], eta: 2*x1^2*sin(pi*t), b: $b, t_end: 20, substeps: 2 },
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

ch5!(/// §5.4 with the thesis' b = 1 (sign unknown to the controller).
    Ex54, b: 1);
ch5!(/// §5.4 with b = −1: the same description, only the simulated direction flipped.
    Ex54NegB, b: -1);

ch5!(/// §5.4 in f32 (for the no-alloc and embedded checks).
    Ex54F32, scalar: f32, b: 1);

/// Remark 5.1's n-th order form for n = 2 (not in the thesis: it gives no example): ẍ = η + b·u
/// with the sign of b unknown, σ = e2 + 2·e1 (α = 1), x1d = sin t, β_η = 0.5 + 0.5·x1².
#[macro_export]
#[doc(hidden)]
macro_rules! ch5_second_order {
    ($(#[$doc:meta])* $name:ident, b: $b:expr) => {
        $crate::ch5!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: f64,
            sample_time: 1e-4,
            states: [x1, x2],
            input: u,
            params: { b in [-3, 3] },
            plant: { dot(x1) = x2, dot(x2) = eta + b*u },
            reference: { x1 = sin(t) },
            uncertainty: { |eta| <= 0.5 + 0.5*x1^2 },
            surface: sigma = e2 + 2*e1,
            scheme: nussbaum { eps: 0.5 },
            simulate: { x0: [0.5, 0], eta: 0.5*sin(3*t) + 0.5*x1^2*cos(t), b: $b, t_end: 20, substeps: 2 },
        });
    };
}

ch5_second_order!(/// Remark 5.1, n = 2 (not in the thesis), simulated with b = 2.
    SecondOrder, b: 2);
ch5_second_order!(/// Remark 5.1, n = 2 (not in the thesis), simulated with b = −2.
    SecondOrderNegB, b: -2);

/// The shipped chapter-5 descriptions.
pub const SOURCES: &[(&str, &str)] = &[
    ("Ex54", Ex54::SOURCE),
    ("Ex54NegB", Ex54NegB::SOURCE),
    ("Ex54F32", Ex54F32::SOURCE),
    ("SecondOrder", SecondOrder::SOURCE),
    ("SecondOrderNegB", SecondOrderNegB::SOURCE),
];

/// One chapter-5 run: the closed loop and the adaptive gain.
pub struct Ch5Run {
    /// Label (`b = +1`, `b = −1`).
    pub label: &'static str,
    /// True b.
    pub b: f64,
    /// Design report of the controller.
    pub report: &'static smc_runtime::report::DesignReport,
    /// σ, u, e1 per sample.
    pub run: crate::run::Run,
    /// k per sample.
    pub k: Vec<f64>,
    /// v(k) per sample.
    pub v: Vec<f64>,
}

impl Ch5Run {
    /// max |σ| over [from, to].
    pub fn max_abs_sigma(&self, from: f64, to: f64) -> f64 {
        self.run
            .trace
            .t
            .iter()
            .zip(&self.run.trace.sigma)
            .filter(|(t, _)| **t >= from && **t <= to)
            .fold(0.0f64, |m, (_, s)| m.max(s.abs()))
    }
    /// max |k| over the run.
    pub fn max_abs_k(&self) -> f64 {
        self.k.iter().fold(0.0f64, |m, k| m.max(k.abs()))
    }
    /// The last k.
    pub fn final_k(&self) -> f64 {
        self.k.last().copied().unwrap_or(f64::NAN)
    }
    /// The last time |σ| exceeded `band` (when the run entered the band for good).
    pub fn settled_into(&self, band: f64) -> Option<f64> {
        let mut last = None;
        for (t, s) in self.run.trace.t.iter().zip(&self.run.trace.sigma) {
            if s.abs() > band {
                last = Some(*t);
            }
        }
        last
    }
}

/// Run the one controller `$ctl` on the plant truth of `$truth` (b = +1 or b = −1).
macro_rules! run_on {
    ($truth:ty, $label:expr, $b:expr) => {
        run_on!(Ex54, $truth, $label, $b)
    };
    ($ctl:ty, $truth:ty, $label:expr, $b:expr) => {{
        let spec = crate::run::RunSpec {
            ts: <$ctl>::SAMPLE_TIME,
            t_end: <$truth>::SIM_T_END,
            substeps: <$truth>::SIM_SUBSTEPS,
            x0: <$truth>::SIM_X0,
            band: 0.01,
            surge: None,
        };
        let mut c = <$ctl>::new();
        let (mut k, mut v) = (Vec::new(), Vec::new());
        let run = crate::run::run(&spec, <$truth>::sim_plant, <$ctl>::reference, |t, x| {
            let o = c.step(t, x);
            k.push(o.k);
            v.push(o.v);
            crate::run::Sample {
                u: o.u,
                sigma: o.sigma,
                fault: o.fault,
            }
        });
        Ch5Run {
            label: $label,
            b: $b,
            report: &<$ctl>::REPORT,
            run,
            k,
            v,
        }
    }};
}

/// Simulate §5.4 with b = +1 and b = −1, the same controller.
pub fn run_all() -> Vec<Ch5Run> {
    vec![
        run_on!(Ex54, "b = +1", 1.0),
        run_on!(Ex54NegB, "b = −1", -1.0),
    ]
}

/// Simulate the second-order example (Remark 5.1, not in the thesis) with b = 2 and b = −2, the
/// same controller [`SecondOrder`].
pub fn run_second_order() -> Vec<Ch5Run> {
    vec![
        run_on!(SecondOrder, SecondOrder, "n = 2, b = +2", 2.0),
        run_on!(SecondOrder, SecondOrderNegB, "n = 2, b = −2", -2.0),
    ]
}

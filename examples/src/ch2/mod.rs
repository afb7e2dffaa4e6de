//! Thesis chapter 2, §2.5: SMC with closed-loop filtering on the Van der Pol synchronisation
//! (2.39)–(2.41): μ = 3 tracking a Van der Pol reference model with μ_d = 1, η = 10 sin 5πt +
//! 5 sin 2√(t+1), β0 = 15, βd = 50π + 5, σ = e1 + e2, T_s = 1 ms, 0.1 u̇_v + u_v = γ1 u_s,
//! 0.1 k̇ + k = 25√|σ|, βk = 20.
//!
//! Compared as in the thesis: conventional SMC with k = β0 + βk (Fig. 2.4), LPF1 in the loop
//! without gain shaping (Fig. 2.5), the proposed scheme (Figs. 2.6–2.8) and the proposed scheme
//! with the disturbance surge at t = 2.3 s (Figs. 2.9–2.10).

pub mod hand;
pub mod section;

/// One chapter-2 controller: plant, reference model, bounds and surface of §2.5.
#[macro_export]
#[doc(hidden)]
macro_rules! ch2 {
    ($(#[$doc:meta])* $name:ident, scheme: { $($scheme:tt)* }, simulate: { $($sim:tt)* }) => {
        $crate::ch2!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: f64,
            sample_time: 1e-3,
            states: [x1, x2],
            input: u,
            plant: { dot(x1) = x2, dot(x2) = -2*x1 + mu*(1 - x1^2)*x2 + u + eta },
            params: { mu = 3 },
            reference: model { dot(x1d) = x2d, dot(x2d) = -x1d + mud*(1 - x1d^2)*x2d }
                       with { mud = 1, x1d(0) = 2, x2d(0) = 1 },
            uncertainty: { |eta| <= 15, |dot(eta)| <= 50*pi + 5 },
            surface: sigma = e1 + e2,
            scheme: $($scheme)*,
            simulate: { x0: [1.5, 0], t_end: 5, substeps: 4, $($sim)* },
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

ch2!(/// §2.5 case 1: conventional SMC, u = u_c − (β0 + βk) sign σ (Fig. 2.4).
    VdpConventional,
    scheme: { classic { k: 35, switching: sign } },
    simulate: { eta: 10*sin(5*pi*t) + 5*sin(2*sqrt(t + 1)) });

ch2!(/// §2.5 case 1: LPF1 in the closed loop without gain shaping (Fig. 2.5).
    VdpLpf1Only,
    scheme: { closed_loop_filtering { lpf1: { tau: 0.1 }, lpf2: none, beta_k: 20 } },
    simulate: { eta: 10*sin(5*pi*t) + 5*sin(2*sqrt(t + 1)) });

ch2!(/// §2.5 case 2: SMC with closed-loop filtering, γ1 chosen by Theorem 2.1 (Figs. 2.6–2.8).
    VdpFiltering,
    scheme: { closed_loop_filtering { lpf1: { tau: 0.1 }, lpf2: { tau: 0.1, gamma: 25, q: 0.5 }, beta_k: 20 } },
    simulate: { eta: 10*sin(5*pi*t) + 5*sin(2*sqrt(t + 1)) });

ch2!(/// §2.5 case 2 with the disturbance surge at t1 = 2.3 s (Figs. 2.9–2.10).
    VdpFilteringSurge,
    scheme: { closed_loop_filtering { lpf1: { tau: 0.1 }, lpf2: { tau: 0.1, gamma: 25, q: 0.5 }, beta_k: 20 } },
    simulate: { eta: 10*sin(5*pi*t) + 5*sin(2*sqrt(t + 1)),
                surge: { at: 2.3, eta: 10*sin(5*pi*t + pi/2) + 5*sin(2*sqrt(t + 1) + pi/2) } });

/// Every chapter-2 controller: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("VdpConventional", VdpConventional::SOURCE),
    ("VdpLpf1Only", VdpLpf1Only::SOURCE),
    ("VdpFiltering", VdpFiltering::SOURCE),
    ("VdpFilteringSurge", VdpFilteringSurge::SOURCE),
];

/// A chapter-2 run with the filter signals the thesis plots.
pub struct Ch2Run {
    /// Controller name.
    pub name: &'static str,
    /// Design report.
    pub report: &'static smc_runtime::report::DesignReport,
    /// Closed-loop run (σ, u, e1 …).
    pub run: crate::run::Run,
    /// u_v per sample (0 for the conventional scheme).
    pub u_v: Vec<f64>,
    /// The switching gain k_s in force per sample.
    pub k: Vec<f64>,
    /// The true η per sample.
    pub eta: Vec<f64>,
    /// Reaching time t_r the controller used.
    pub t_r: Option<f64>,
}

impl Ch2Run {
    /// RMS of u_v + η over [from, to): how well LPF1 captures −η.
    pub fn rms_uv_plus_eta(&self, from: f64, to: f64) -> f64 {
        let (mut s, mut n) = (0.0, 0usize);
        for ((t, uv), eta) in self.run.trace.t.iter().zip(&self.u_v).zip(&self.eta) {
            if *t >= from && *t < to {
                s += (uv + eta) * (uv + eta);
                n += 1;
            }
        }
        if n == 0 {
            f64::NAN
        } else {
            (s / n as f64).sqrt()
        }
    }
    /// Mean switching gain over [from, to).
    pub fn mean_gain(&self, from: f64, to: f64) -> f64 {
        let v: Vec<f64> = self
            .run
            .trace
            .t
            .iter()
            .zip(&self.k)
            .filter(|(t, _)| **t >= from && **t < to)
            .map(|(_, k)| *k)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    }
    /// max |σ| over [from, to).
    pub fn max_abs_sigma(&self, from: f64, to: f64) -> f64 {
        self.run
            .trace
            .t
            .iter()
            .zip(&self.run.trace.sigma)
            .filter(|(t, _)| **t >= from && **t < to)
            .fold(0.0f64, |m, (_, s)| m.max(s.abs()))
    }
    /// Time after `at` until |σ| is back within 1.5× its level over the second before `at` (the
    /// sampled sliding band) and stays there; `None` if σ never left it.
    pub fn recovery_after_surge(&self, at: f64) -> Option<f64> {
        self.recovery_after(at, 1.5 * self.max_abs_sigma(at - 1.0, at))
    }
    /// Time after `at` until |σ| is back below `band` and stays there.
    pub fn recovery_after(&self, at: f64, band: f64) -> Option<f64> {
        let mut last_out = None;
        for (t, s) in self.run.trace.t.iter().zip(&self.run.trace.sigma) {
            if *t >= at && s.abs() > band {
                last_out = Some(*t);
            }
        }
        last_out.map(|t| t - at)
    }
}

macro_rules! run_ch2 {
    ($ty:ty, with_filters: $f:tt) => {{
        let spec = crate::run::RunSpec {
            ts: <$ty>::SAMPLE_TIME,
            t_end: <$ty>::SIM_T_END,
            substeps: <$ty>::SIM_SUBSTEPS,
            x0: <$ty>::SIM_X0,
            // above the ≈ 0.012 sampled-data chattering of |σ| at T_s = 1 ms in sliding
            band: 0.02,
            surge: <$ty>::SIM_SURGES.first().copied(),
        };
        let mut c = <$ty>::new();
        let (mut u_v, mut k, mut eta) = (Vec::new(), Vec::new(), Vec::new());
        // the reference model lives in the controller: hand its state at t_k to the metrics
        let xd = std::cell::Cell::new(c.reference_state());
        let run = crate::run::run(
            &spec,
            <$ty>::sim_plant,
            |_t| xd.get(),
            |t, x| {
                xd.set(c.reference_state());
                let o = c.step(t, x);
                run_ch2!(@log $f, o, u_v, k);
                eta.push(<$ty>::sim_disturbance(t, x)[0]);
                crate::run::Sample { u: o.u, sigma: o.sigma, fault: o.fault }
            },
        );
        let t_r = run_ch2!(@tr $f, c);
        Ch2Run { name: <$ty>::REPORT.name, report: &<$ty>::REPORT, run, u_v, k, eta, t_r }
    }};
    (@log true, $o:ident, $u_v:ident, $k:ident) => {{ $u_v.push($o.u_v); $k.push($o.k); }};
    (@log false, $o:ident, $u_v:ident, $k:ident) => {{ $u_v.push(0.0); $k.push(35.0); }};
    (@tr true, $c:ident) => { Some($c.reaching_time()) };
    (@tr false, $c:ident) => { None };
}

/// Simulate the four §2.5 variants.
pub fn run_all() -> Vec<Ch2Run> {
    vec![
        run_ch2!(VdpConventional, with_filters: false),
        run_ch2!(VdpLpf1Only, with_filters: true),
        run_ch2!(VdpFiltering, with_filters: true),
        run_ch2!(VdpFilteringSurge, with_filters: true),
    ]
}

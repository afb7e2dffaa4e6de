//! The closed-loop runner the examples share: the generated controller sampled at T_s with ZOH on
//! the declared simulation truth (RK4 sub-steps, `smc_runtime::sim`), with online metrics and a
//! trace for plots.

use smc_runtime::sim::{
    simulate, FnPlant, Metrics, MetricsConfig, MetricsReport, SimConfig, Status,
};

/// One controller sample as the runner sees it (f64 whatever the controller's scalar).
#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    /// Control.
    pub u: f64,
    /// Sliding variable.
    pub sigma: f64,
    /// Fault flag.
    pub fault: bool,
}

/// What to simulate.
#[derive(Clone, Debug)]
pub struct RunSpec<const N: usize> {
    /// Sample time.
    pub ts: f64,
    /// Horizon.
    pub t_end: f64,
    /// RK4 sub-steps per sample.
    pub substeps: u32,
    /// Initial state.
    pub x0: [f64; N],
    /// Reaching band ε for the metrics.
    pub band: f64,
    /// Surge time, if any.
    pub surge: Option<f64>,
}

/// Time series of one run (for plots).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Sample times.
    pub t: Vec<f64>,
    /// σ.
    pub sigma: Vec<f64>,
    /// u.
    pub u: Vec<f64>,
    /// e1 = x1 − x1d.
    pub e1: Vec<f64>,
    /// x1.
    pub x1: Vec<f64>,
    /// x2 (or x1 again for first-order plants).
    pub x2: Vec<f64>,
}

/// The result of one run.
#[derive(Clone, Debug)]
pub struct Run {
    /// Metrics.
    pub metrics: MetricsReport,
    /// Samples with a fault output.
    pub faults: u64,
    /// Whether the run completed (the state stayed finite).
    pub completed: bool,
    /// Trace.
    pub trace: Trace,
    /// Steady-state max |σ| over the last 20 % of the run.
    pub steady_max_abs_sigma: f64,
    /// Steady-state max |e1| over the last 20 % of the run.
    pub steady_max_abs_e1: f64,
    /// Total variation of u per second over the last 50 % of the run (smoothness in sliding).
    pub steady_chattering: f64,
}

/// Run the closed loop.
pub fn run<const N: usize>(
    spec: &RunSpec<N>,
    plant: fn(f64, &[f64; N], f64) -> [f64; N],
    reference: impl Fn(f64) -> [f64; N],
    mut step: impl FnMut(f64, &[f64; N]) -> Sample,
) -> Run {
    let cfg = SimConfig::<N, 1>::new(spec.ts, spec.t_end).with_substeps(spec.substeps);
    let mut mcfg = MetricsConfig::new(spec.band);
    if let Some(at) = spec.surge {
        mcfg = mcfg.with_surge(at, spec.band);
    }
    let mut metrics = Metrics::<1>::new(mcfg);
    let mut trace = Trace::default();
    let faults = std::cell::Cell::new(0u64);
    let last = std::cell::Cell::new(Sample::default());
    let truth = FnPlant(
        move |t: f64, x: &[f64; N], u: &[f64; 1], out: &mut [f64; N]| {
            *out = plant(t, x, u[0]);
        },
    );
    let outcome = simulate(
        &truth,
        spec.x0,
        &cfg,
        |_, _| [0.0],
        |t: f64, _k: u64, y: &[f64; N]| {
            let s = step(t, y);
            last.set(s);
            if s.fault {
                faults.set(faults.get() + 1);
            }
            [s.u]
        },
        |r| {
            let xd = reference(r.t);
            let e1 = r.x[0] - xd[0];
            let sigma = last.get().sigma;
            metrics.update(r.t, sigma, e1, &r.u);
            trace.t.push(r.t);
            trace.sigma.push(sigma);
            trace.u.push(r.u[0]);
            trace.e1.push(e1);
            trace.x1.push(r.x[0]);
            trace.x2.push(r.x[N.min(2) - 1]);
        },
    );
    let n = trace.t.len();
    let tail = |frac: f64| n - ((n as f64 * frac) as usize).min(n);
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let from20 = tail(0.2);
    let from50 = tail(0.5);
    let tv: f64 = trace.u[from50..]
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .sum();
    let span = (n - from50) as f64 * spec.ts;
    Run {
        metrics: metrics.report(),
        faults: faults.get(),
        completed: matches!(outcome.status, Status::Completed),
        steady_max_abs_sigma: max_abs(&trace.sigma[from20..]),
        steady_max_abs_e1: max_abs(&trace.e1[from20..]),
        steady_chattering: if span > 0.0 { tv / span } else { 0.0 },
        trace,
    }
}

/// Run a generated SISO controller type on its own simulation truth (`simulate:` block):
/// `run_generated!(Type, band)`.
#[macro_export]
macro_rules! run_generated {
    ($ty:ty, $band:expr) => {{
        let spec = $crate::run::RunSpec {
            ts: <$ty>::SAMPLE_TIME as f64,
            t_end: <$ty>::SIM_T_END,
            substeps: <$ty>::SIM_SUBSTEPS,
            x0: <$ty>::SIM_X0,
            band: <$ty>::SIM_BAND.unwrap_or($band),
            surge: <$ty>::SIM_SURGES.first().copied(),
        };
        let mut c = <$ty>::new();
        $crate::run::run(
            &spec,
            <$ty>::sim_plant,
            |t| <$ty>::reference(t as _).map(|v| v as f64),
            move |t, x| {
                let o = c.step(t as _, &x.map(|v| v as _));
                $crate::run::Sample {
                    u: o.u as f64,
                    sigma: o.sigma as f64,
                    fault: o.fault,
                }
            },
        )
    }};
}

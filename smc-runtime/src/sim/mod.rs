//! An allocation-free fixed-step closed-loop simulator, for tests, benchmarks and `no_std`.
//!
//! The true plant `ẋ = f(t, x, u + d(t, x))` is integrated in `f64` with RK4 ([`rk4_step`]),
//! `substeps` steps per sample period Ts. The controller is sampled at `t_k = t0 + k·Ts` on the
//! measured state `y = x + noise` and its output is held constant (ZOH) until `t_{k+1}`, after
//! clamping to the actuator limits. Everything lives on the stack; results go to a caller-provided
//! sink closure, once per sample, so recording needs no allocation either (write into a fixed
//! array, feed [`Metrics`], or print).
//!
//! - Disturbances: `d(t, x)` is a *matched* input disturbance, added to the held control inside
//!   the RK4 stages (so it is evaluated at the stage times, like the plant). Unmatched
//!   disturbances belong in the plant, which also receives `t`.
//! - Surges and parameter steps "at given times": both closures get `t`; [`step_at`] and
//!   [`pulse`] write them. Align such times with the sample grid: RK4 loses its order across a
//!   discontinuity inside a step.
//! - Multi-rate tasks: the controller receives the sample index `k`; a module with period `r·Ts`
//!   runs when `k % r == 0` and holds its output otherwise.
//! - Sensor noise: independent Gaussian per state component with the given standard deviation,
//!   from a seeded [`Rng`] (same seed, same run).
//! - Numerical blow-up: when the state becomes non-finite the run stops and reports
//!   [`Status::NonFinite`] instead of producing NaN records.

mod metrics;
mod noise;
mod rk4;
mod signals;

pub use metrics::{Metrics, MetricsConfig, MetricsReport};
pub use noise::Rng;
pub use rk4::rk4_step;
pub use signals::{pulse, step_at};

/// The true plant `ẋ = f(t, x, u)` with `N` states and `M` inputs, in `f64`.
pub trait Plant<const N: usize, const M: usize> {
    /// Writes `f(t, x, u)` into `out`. `u` already contains the matched disturbance.
    fn deriv(&self, t: f64, x: &[f64; N], u: &[f64; M], out: &mut [f64; N]);
}

/// A plant given as a closure `|t, x, u, out| …`.
#[derive(Debug, Clone, Copy)]
pub struct FnPlant<F>(pub F);

impl<F, const N: usize, const M: usize> Plant<N, M> for FnPlant<F>
where
    F: Fn(f64, &[f64; N], &[f64; M], &mut [f64; N]),
{
    #[inline]
    fn deriv(&self, t: f64, x: &[f64; N], u: &[f64; M], out: &mut [f64; N]) {
        (self.0)(t, x, u, out)
    }
}

/// A sampled controller: called at `t_k` with the sample index `k` and the measured state.
///
/// Implemented for closures `FnMut(f64, u64, &[f64; N]) -> [f64; M]`.
pub trait Controller<const N: usize, const M: usize> {
    /// The control to hold over `[t_k, t_{k+1})`.
    fn control(&mut self, t: f64, k: u64, y: &[f64; N]) -> [f64; M];
}

impl<F, const N: usize, const M: usize> Controller<N, M> for F
where
    F: FnMut(f64, u64, &[f64; N]) -> [f64; M],
{
    #[inline]
    fn control(&mut self, t: f64, k: u64, y: &[f64; N]) -> [f64; M] {
        self(t, k, y)
    }
}

/// Simulation settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig<const N: usize, const M: usize> {
    /// Start time.
    pub t0: f64,
    /// End time; the run takes `round((t_end − t0)/ts)` samples.
    pub t_end: f64,
    /// Controller sample time Ts.
    pub ts: f64,
    /// RK4 steps per sample period (at least 1).
    pub substeps: u32,
    /// Standard deviation of the Gaussian noise added to each measured state (0: none).
    pub noise_std: [f64; N],
    /// Seed of the noise generator.
    pub seed: u64,
    /// Lower actuator limits (−∞: none).
    pub u_min: [f64; M],
    /// Upper actuator limits (+∞: none).
    pub u_max: [f64; M],
}

impl<const N: usize, const M: usize> SimConfig<N, M> {
    /// From 0 to `t_end` at sample time `ts`, 10 RK4 substeps, no noise, no saturation.
    pub const fn new(ts: f64, t_end: f64) -> Self {
        SimConfig {
            t0: 0.0,
            t_end,
            ts,
            substeps: 10,
            noise_std: [0.0; N],
            seed: 1,
            u_min: [f64::NEG_INFINITY; M],
            u_max: [f64::INFINITY; M],
        }
    }

    /// Sets the number of RK4 substeps per sample (0 is treated as 1).
    pub const fn with_substeps(mut self, substeps: u32) -> Self {
        self.substeps = substeps;
        self
    }

    /// Sets the sensor noise standard deviations and the seed.
    pub const fn with_noise(mut self, std: [f64; N], seed: u64) -> Self {
        self.noise_std = std;
        self.seed = seed;
        self
    }

    /// Sets the actuator limits. A NaN command is applied as 0 (then clamped).
    pub const fn with_saturation(mut self, u_min: [f64; M], u_max: [f64; M]) -> Self {
        self.u_min = u_min;
        self.u_max = u_max;
        self
    }

    /// The number of samples the run takes (0 for a non-positive or non-finite span or Ts).
    pub fn samples(&self) -> u64 {
        let n = (self.t_end - self.t0) / self.ts;
        if n.is_finite() && n > 0.0 {
            libm::round(n) as u64
        } else {
            0
        }
    }
}

/// What the sink sees at each sample `t_k`, before the plant moves on to `t_{k+1}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record<const N: usize, const M: usize> {
    /// Sample index k.
    pub k: u64,
    /// Sample time t_k.
    pub t: f64,
    /// True state x(t_k).
    pub x: [f64; N],
    /// Measured state (x plus noise) the controller saw.
    pub y: [f64; N],
    /// Control as commanded by the controller.
    pub u_cmd: [f64; M],
    /// Control applied (after actuator saturation), held over [t_k, t_{k+1}).
    pub u: [f64; M],
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Status {
    /// All samples were simulated.
    Completed,
    /// The state became NaN or infinite during the period starting at `t`.
    NonFinite {
        /// Start of the sample period in which the state stopped being finite.
        t: f64,
    },
}

/// The end of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<const N: usize> {
    /// Completed or stopped early.
    pub status: Status,
    /// Samples taken (records given to the sink).
    pub samples: u64,
    /// Time reached.
    pub t: f64,
    /// State at `t` (the last finite state if the run stopped early).
    pub x: [f64; N],
}

/// Runs the closed loop from `x0` (see the module docs for the timing and ZOH conventions).
///
/// `disturbance(t, x)` is added to the applied control inside the integration; pass
/// `|_, _| [0.0; M]` for none. `sink` is called once per sample with the [`Record`].
pub fn simulate<const N: usize, const M: usize>(
    plant: &impl Plant<N, M>,
    x0: [f64; N],
    cfg: &SimConfig<N, M>,
    disturbance: impl Fn(f64, &[f64; N]) -> [f64; M],
    mut controller: impl Controller<N, M>,
    mut sink: impl FnMut(&Record<N, M>),
) -> Outcome<N> {
    let n = cfg.samples();
    let substeps = cfg.substeps.max(1);
    let h = cfg.ts / substeps as f64;
    let mut rng = Rng::new(cfg.seed);
    let mut x = x0;
    let mut t = cfg.t0;
    for k in 0..n {
        t = cfg.t0 + k as f64 * cfg.ts;
        let mut y = x;
        for (yi, &s) in y.iter_mut().zip(&cfg.noise_std) {
            if s > 0.0 {
                *yi += s * rng.gaussian();
            }
        }
        let u_cmd = controller.control(t, k, &y);
        let mut u = u_cmd;
        for ((ui, &lo), &hi) in u.iter_mut().zip(&cfg.u_min).zip(&cfg.u_max) {
            // A NaN command (a controller fault) is applied as 0, then clamped.
            let v = if ui.is_nan() { 0.0 } else { *ui };
            let v = if v < lo { lo } else { v };
            *ui = if v > hi { hi } else { v };
        }
        sink(&Record {
            k,
            t,
            x,
            y,
            u_cmd,
            u,
        });
        let mut rhs = |tau: f64, xs: &[f64; N], out: &mut [f64; N]| {
            let d = disturbance(tau, xs);
            let mut ud = u;
            for (a, b) in ud.iter_mut().zip(&d) {
                *a += b;
            }
            plant.deriv(tau, xs, &ud, out);
        };
        let mut xn = x;
        for j in 0..substeps {
            rk4_step(&mut rhs, t + j as f64 * h, &mut xn, h);
        }
        if !xn.iter().all(|v| v.is_finite()) {
            return Outcome {
                status: Status::NonFinite { t },
                samples: k + 1,
                t,
                x,
            };
        }
        x = xn;
    }
    if n > 0 {
        t = cfg.t0 + n as f64 * cfg.ts;
    }
    Outcome {
        status: Status::Completed,
        samples: n,
        t,
        x,
    }
}

#[cfg(test)]
mod tests;

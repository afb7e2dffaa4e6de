//! The one closed-loop simulation of `smc sim`: the declared plant truth integrated by
//! `smc_runtime::sim` (RK4 sub-steps) with the interpreted controller program sampled every T_s
//! and held — for every scheme and plant form (state-space or robot, one or m inputs).
//!
//! The run-level metrics take σ as max_j |σ_j| and the tracking error as
//! [`Interpreter::tracking_error`] (e1 for a state-space plant, max_i |q_i − q_d,i| for a
//! robot): one number per run must bound every channel. Each channel j then gets its own
//! reaching time, max |σ_j| after it, the chattering of u_j and max |u_j|.
// Per-channel loops over several parallel arrays read as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use crate::interp::Interpreter;
use smc_runtime::sim::{
    simulate, FnPlant, Metrics, MetricsConfig, MetricsReport, SimConfig, Status,
};
use std::cell::{Cell, RefCell};

/// The metrics of one input channel.
pub(super) struct Channel {
    pub metrics: MetricsReport,
    pub max_abs_u: f64,
}

/// A simulated run, one entry per sample (σ_j, u_j per channel).
pub(super) struct Trace {
    pub t: Vec<f64>,
    pub sigma: Vec<Vec<f64>>,
    pub u: Vec<Vec<f64>>,
    pub status: Status,
    pub metrics: MetricsReport,
    pub channels: Vec<Channel>,
    /// Samples where the controller output a fault (u = 0).
    pub faults: u64,
    /// ‖σ(0)‖₂ (for the robot form's reaching bound (7.19)).
    pub sigma0: f64,
    /// The controller's own phase switch t_r, when it has one.
    pub t_r: Option<f64>,
}

/// The largest |v_i| (NaN if any is NaN): the max-norm the multi-channel metrics use.
pub(super) fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(
        0.0,
        |m: f64, x| {
            if x.is_nan() {
                f64::NAN
            } else {
                m.max(x.abs())
            }
        },
    )
}

/// Run the loop for `N` states and `M` inputs.
fn run_nm<const N: usize, const M: usize>(
    ip: &Interpreter,
    x0: &[f64],
    cfg: &SimConfig<N, M>,
    mcfg: MetricsConfig,
) -> Result<Trace, String> {
    // the truth's state: the plant's, then the `unmodelled:` blocks' (at rest)
    let n = ip.states();
    if x0.len() != n {
        return Err(format!(
            "`x0` has {} entries, the model {n} states",
            x0.len()
        ));
    }
    let mut x0_truth = [0.0; N];
    x0_truth[..n].copy_from_slice(x0);
    let x0 = x0_truth;
    // evaluate once up front so a broken model is an error, not a silent NaN run
    let mut probe = [0.0; N];
    ip.plant_vec(0.0, &x0, &[0.0; M], &mut probe)
        .map_err(|e| e.to_string())?;
    let y0 = ip.measure(0.0, &x0).map_err(|e| e.to_string())?;
    ip.control_vec(0.0, &y0).map_err(|e| e.to_string())?;
    ip.tracking_error(0.0, &x0[..n])
        .map_err(|e| e.to_string())?;
    let plant = FnPlant(|t: f64, x: &[f64; N], u: &[f64; M], out: &mut [f64; N]| {
        if ip.plant_vec(t, x, u, out).is_err() {
            out.fill(f64::NAN);
        }
    });
    let ctl = RefCell::new(ip.clone());
    let last_sigma = RefCell::new([f64::NAN; M]);
    let last_error = Cell::new(f64::NAN);
    let faults = Cell::new(0u64);
    // the tracking error is read before the step, against the reference at t_k
    let controller = |t: f64, _k: u64, y: &[f64; N]| -> [f64; M] {
        let mut c = ctl.borrow_mut();
        last_error.set(c.tracking_error(t, &y[..n]).unwrap_or(f64::NAN));
        let mut u = [0.0; M];
        let mut s = [f64::NAN; M];
        let meas = c.measure(t, y).unwrap_or_else(|_| vec![f64::NAN; n]);
        // a fault sample outputs u = 0 (as the generated controller does), σ is then unknown
        match c.step_vec(t, &meas) {
            Ok(o) if !o.fault => {
                for j in 0..M {
                    u[j] = o.u.get(j).copied().unwrap_or(f64::NAN);
                    s[j] = o.sigma.get(j).copied().unwrap_or(f64::NAN);
                }
            }
            Ok(_) => faults.set(faults.get() + 1),
            Err(_) => u = [f64::NAN; M],
        }
        *last_sigma.borrow_mut() = s;
        u
    };
    let samples = cfg.samples() as usize;
    let mut trace = Trace {
        t: Vec::with_capacity(samples),
        sigma: vec![Vec::with_capacity(samples); M],
        u: vec![Vec::with_capacity(samples); M],
        status: Status::Completed,
        metrics: MetricsReport::default(),
        channels: Vec::new(),
        faults: 0,
        sigma0: f64::NAN,
        t_r: None,
    };
    let mut metrics = Metrics::<M>::new(mcfg);
    let mut per = [Metrics::<1>::new(mcfg); M];
    let mut max_u = [0.0f64; M];
    let outcome = simulate(
        &plant,
        x0,
        cfg,
        |_, _| [0.0; M],
        controller,
        |r| {
            let s = *last_sigma.borrow();
            let e = last_error.get();
            if r.k == 0 {
                trace.sigma0 = s.iter().map(|x| x * x).sum::<f64>().sqrt();
            }
            metrics.update(r.t, max_abs(&s), e, &r.u);
            trace.t.push(r.t);
            for j in 0..M {
                per[j].update(r.t, s[j], e, &[r.u[j]]);
                max_u[j] = max_u[j].max(r.u[j].abs());
                trace.sigma[j].push(s[j]);
                trace.u[j].push(r.u[j]);
            }
        },
    );
    trace.status = outcome.status;
    trace.faults = faults.get();
    trace.metrics = metrics.report();
    trace.t_r = ctl.borrow().reaching_time();
    trace.channels = (0..M)
        .map(|j| Channel {
            metrics: per[j].report(),
            max_abs_u: max_u[j],
        })
        .collect();
    Ok(trace)
}

macro_rules! dispatch {
    ($n:expr, $m:expr, $ip:expr, $x0:expr, $ts:expr, $t_end:expr, $sub:expr, $mc:expr; $(($k:literal, $j:literal))*) => {
        match ($n, $m) {
            $(($k, $j) => run_nm::<$k, $j>($ip, $x0, &SimConfig::<$k, $j>::new($ts, $t_end).with_substeps($sub), $mc),)*
            (n, m) => Err(format!("`smc sim` simulates models with up to 8 states and 4 inputs (m ≤ n); the model has {n} states and {m} inputs")),
        }
    };
}

/// Simulate `ip` from `x0` over `[0, t_end]` with `substeps` RK4 steps per sample.
pub(super) fn run(
    ip: &Interpreter,
    x0: &[f64],
    t_end: f64,
    substeps: u32,
    mcfg: MetricsConfig,
) -> Result<Trace, String> {
    let ts = ip.sample_time();
    dispatch!(ip.truth_states(), ip.inputs(), ip, x0, ts, t_end, substeps, mcfg;
        (1, 1) (2, 1) (3, 1) (4, 1) (5, 1) (6, 1) (7, 1) (8, 1)
        (2, 2) (3, 2) (4, 2) (5, 2) (6, 2) (7, 2) (8, 2)
        (3, 3) (4, 3) (5, 3) (6, 3) (7, 3) (8, 3)
        (4, 4) (5, 4) (6, 4) (7, 4) (8, 4))
}

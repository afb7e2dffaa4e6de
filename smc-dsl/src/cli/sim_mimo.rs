//! `smc sim` for multi-input models (m > 1: chapter-3 `hinf` with `inputs: [u1, u2]`, chapter-4
//! `integral` with m inputs): the declared plant truth in closed loop with the interpreted
//! controller ([`Interpreter::step_vec`]), RK4 sub-steps, every input sampled and held.
//!
//! The run-level metrics take σ as max_j |σ_j| (one number must bound every channel, as for the
//! robot form); each channel j then gets its own: reaching time of |σ_j| ≤ band, max |σ_j| after
//! it, the chattering of u_j (total variation of u_j per second, whole run and after its own
//! reaching) and max |u_j|.
// Per-channel loops over several parallel arrays read as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::sim::{
    max_abs, opt, show, write_chattering_and_recovery, write_reaching_and_tracking, SimArgs,
};
use crate::interp::Interpreter;
use smc_runtime::sim::{
    simulate, FnPlant, Metrics, MetricsConfig, MetricsReport, SimConfig, Status,
};
use std::cell::{Cell, RefCell};
use std::io::Write;

/// A simulated run, one entry per sample (σ_j, u_j per channel).
struct Trace {
    t: Vec<f64>,
    sigma: Vec<Vec<f64>>,
    u: Vec<Vec<f64>>,
    status: Status,
    metrics: MetricsReport,
    channels: Vec<Channel>,
    /// Samples where the controller output a fault (u = 0).
    faults: u64,
}

/// The metrics of one input channel.
struct Channel {
    metrics: MetricsReport,
    max_abs_u: f64,
}

/// Run the loop for `N` states and `M` inputs.
fn run_nm<const N: usize, const M: usize>(
    ip: &Interpreter,
    x0: &[f64],
    cfg: &SimConfig<N, M>,
    mcfg: MetricsConfig,
) -> Result<Trace, String> {
    let x0: [f64; N] = x0
        .try_into()
        .map_err(|_| format!("`x0` has {} entries, the model {N} states", x0.len()))?;
    // evaluate once up front so a broken model is an error, not a silent NaN run
    let mut probe = [0.0; N];
    ip.plant_vec(0.0, &x0, &[0.0; M], &mut probe)
        .map_err(|e| e.to_string())?;
    ip.control_vec(0.0, &x0).map_err(|e| e.to_string())?;
    ip.tracking_error(0.0, &x0).map_err(|e| e.to_string())?;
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
        last_error.set(c.tracking_error(t, y).unwrap_or(f64::NAN));
        let mut u = [0.0; M];
        let mut s = [f64::NAN; M];
        // a fault sample outputs u = 0 (as the generated controller does), σ is then unknown
        if let Ok(o) = c.step_vec(t, y) {
            if !o.fault {
                for j in 0..M {
                    u[j] = o.u.get(j).copied().unwrap_or(f64::NAN);
                    s[j] = o.sigma.get(j).copied().unwrap_or(f64::NAN);
                }
            } else {
                faults.set(faults.get() + 1);
            }
        } else {
            u = [f64::NAN; M];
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
            (n, m) => Err(format!("`smc sim` simulates multi-input models with up to 8 states and 4 inputs (m ≤ n); the model has {n} states and {m} inputs")),
        }
    };
}

/// What [`super::sim`] has already settled: the horizon, the band and the surge.
pub(super) struct Run {
    pub t_end: f64,
    pub ts: f64,
    pub substeps: u32,
    pub band: f64,
    pub first_surge: Option<f64>,
    pub mcfg: MetricsConfig,
}

/// Simulate a multi-input model and write its report; returns the exit code.
pub(super) fn sim(
    args: &SimArgs,
    ip: &Interpreter,
    run: &Run,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let fail = |err: &mut dyn Write, msg: String| {
        let _ = writeln!(err, "error: {msg}");
        1
    };
    let Some(spec) = ip.model().simulate.as_ref() else {
        return fail(err, crate::interp::InterpError::NoSimulation.to_string());
    };
    let (n, mi) = (ip.states(), ip.inputs());
    let trace = match dispatch!(n, mi, ip, &spec.x0, run.ts, run.t_end, run.substeps, run.mcfg;
        (2, 2) (3, 2) (4, 2) (5, 2) (6, 2) (7, 2) (8, 2)
        (3, 3) (4, 3) (5, 3) (6, 3) (7, 3) (8, 3)
        (4, 4) (5, 4) (6, 4) (7, 4) (8, 4))
    {
        Ok(t) => t,
        Err(msg) => return fail(err, msg),
    };
    let mut m = trace.metrics;
    let tracking = ip.has_reference();
    if !tracking {
        m.rms_error_after_reach = None;
        m.max_error_after_reach = None;
    }
    let name = &ip.model().name;
    let inputs: Vec<&str> = ip.model().inputs.iter().map(|u| u.name.as_str()).collect();
    let (status, blew_up) = match trace.status {
        Status::Completed => ("completed".to_string(), false),
        Status::NonFinite { t } => (format!("the state became non-finite at t = {t}"), true),
    };
    if let Some(path) = &args.svg {
        let labels: Vec<(String, String)> = (0..mi)
            .map(|j| {
                let u = inputs.get(j).copied().unwrap_or("u");
                (format!("σ{}(t)", j + 1), format!("{u}(t)"))
            })
            .collect();
        let mut series: Vec<(&str, &[f64], Option<f64>)> = Vec::new();
        for j in 0..mi {
            series.push((&labels[j].0, &trace.sigma[j], Some(run.band)));
        }
        for j in 0..mi {
            series.push((&labels[j].1, &trace.u[j], None));
        }
        let svg = super::svg::plot(name, &trace.t, &series);
        if let Err(e) = std::fs::write(path, svg) {
            let _ = writeln!(err, "error: cannot write `{}`: {e}", path.display());
            return 2;
        }
    }
    if args.json {
        let channels: Vec<serde_json::Value> = trace
            .channels
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let cm = &c.metrics;
                serde_json::json!({
                    "input": inputs.get(j).copied().unwrap_or(""),
                    "reaching_time": opt(cm.reaching_time),
                    "max_abs_sigma_after_reach": opt(cm.max_abs_sigma_after_reach),
                    "chattering_index": cm.chattering_index,
                    "chattering_index_after_reach": opt(cm.chattering_index_after_reach),
                    "max_abs_u": c.max_abs_u,
                })
            })
            .collect();
        let v = serde_json::json!({
            "name": name,
            "file": args.file.display().to_string(),
            "inputs": inputs,
            "status": status,
            "samples": m.samples,
            "sample_time": run.ts,
            "t_end": run.t_end,
            "substeps": run.substeps,
            "band": run.band,
            "surge_time": opt(run.first_surge),
            "metrics": {
                "reaching_time": opt(m.reaching_time),
                "max_abs_sigma_after_reach": opt(m.max_abs_sigma_after_reach),
                "rms_error_after_reach": opt(m.rms_error_after_reach),
                "max_error_after_reach": opt(m.max_error_after_reach),
                "chattering_index": m.chattering_index,
                "chattering_index_after_reach": opt(m.chattering_index_after_reach),
                "recovery_time": opt(m.recovery_time),
                "share_inside_band": m.share_inside_bound,
                "fault_samples": trace.faults,
            },
            "channels": channels,
        });
        let _ = writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        );
    } else {
        let _ = writeln!(out, "simulated {name} ({mi} inputs: {}): {} samples, T_s = {} s, t_end = {} s, {} RK4 substeps: {status}", inputs.join(", "), m.samples, run.ts, run.t_end, run.substeps);
        let _ = writeln!(
            out,
            "  reaching band              max_j |σ_j| ≤ {}",
            run.band
        );
        write_reaching_and_tracking(out, &m, tracking);
        write_chattering_and_recovery(out, &m, run.first_surge, ", summed over inputs");
        if trace.faults > 0 {
            let _ = writeln!(
                out,
                "  fault samples              {} (non-finite measurement or law: u = 0)",
                trace.faults
            );
        }
        for (j, c) in trace.channels.iter().enumerate() {
            let cm = &c.metrics;
            let _ = writeln!(
                out,
                "  {:<4} |σ{}| ≤ band from {}, max |σ{}| after {}, chattering {:.6} ({} after reaching), max |{}| {:.6}",
                inputs.get(j).copied().unwrap_or("u"),
                j + 1,
                show(cm.reaching_time, " s"),
                j + 1,
                show(cm.max_abs_sigma_after_reach, ""),
                cm.chattering_index,
                show(cm.chattering_index_after_reach, ""),
                inputs.get(j).copied().unwrap_or("u"),
                c.max_abs_u
            );
        }
    }
    if blew_up {
        // the metrics above are of the samples before it; say why the exit code is 1
        let _ = writeln!(
            err,
            "error: simulating {name}: {status}; check the `simulate:` truth (a disturbance that divides by zero, an initial state outside the domain) or shorten the sample time"
        );
        1
    } else {
        0
    }
}

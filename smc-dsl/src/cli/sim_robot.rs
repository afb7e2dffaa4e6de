//! `smc sim` for the robot form (chapter 7): the declared M(q), C(q, q̇), g(q) with the true
//! parameters of `simulate:` (and its parametric surges) in closed loop with the interpreted
//! MIMO controller. State x = (q, q̇), RK4 sub-steps, torques sampled and held.
//!
//! The metrics take σ and e as the largest joint magnitude, max_i |σ_i| and max_i |q_i − q_d,i|
//! (the thesis plots every joint; one number per run must bound them all).
// Per-joint loops over several parallel arrays read as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::sim::{
    max_abs, opt, show, write_chattering_and_recovery, SimArgs, MAX_RK4_STEPS, MAX_SAMPLES,
};
use crate::interp::robot::RobotInterpreter;
use crate::CompiledRobot;
use smc_runtime::sim::{
    simulate, FnPlant, Metrics, MetricsConfig, MetricsReport, SimConfig, Status,
};
use std::cell::{Cell, RefCell};
use std::io::Write;

/// A simulated robot run, one entry per sample.
struct Trace {
    t: Vec<f64>,
    sigma: Vec<Vec<f64>>,
    u: Vec<Vec<f64>>,
    status: Status,
    metrics: MetricsReport,
    /// ‖σ(0)‖₂, for the reaching bound (7.19).
    sigma0: f64,
    /// The controller's phase switch t_r (gain-shaped law).
    t_r: Option<f64>,
    faults: u32,
}

/// Run the loop for `N = 2n` states and `M = n` joints.
fn run_n<const N: usize, const M: usize>(
    ip: &RobotInterpreter,
    cfg: &SimConfig<N, M>,
    mcfg: MetricsConfig,
) -> Result<Trace, String> {
    let spec = ip.spec().ok_or("no `simulate:` entry")?;
    let mut x0 = [0.0; N];
    for (i, (q, dq)) in spec.q0.iter().zip(&spec.dq0).enumerate().take(M) {
        x0[i] = *q;
        x0[M + i] = *dq;
    }
    // evaluate once up front so a broken model is an error, not a silent NaN run
    let mut probe = [0.0; M];
    ip.plant(0.0, &x0[..M], &x0[M..], &[0.0; M], &mut probe)
        .map_err(|e| e.to_string())?;
    ip.reference(0.0).map_err(|e| e.to_string())?;
    ip.clone()
        .step(0.0, &x0[..M], &x0[M..])
        .map_err(|e| e.to_string())?;
    let plant = FnPlant(|t: f64, x: &[f64; N], u: &[f64; M], out: &mut [f64; N]| {
        let mut ddq = [0.0; M];
        if ip.plant(t, &x[..M], &x[M..], u, &mut ddq).is_err() {
            out.fill(f64::NAN);
            return;
        }
        out[..M].copy_from_slice(&x[M..]);
        out[M..].copy_from_slice(&ddq);
    });
    let ctl = RefCell::new(ip.clone());
    let last_sigma = RefCell::new(vec![f64::NAN; M]);
    let last_error = Cell::new(f64::NAN);
    let controller = |t: f64, _k: u64, y: &[f64; N]| -> [f64; M] {
        let mut c = ctl.borrow_mut();
        let e = c.reference(t).map_or(f64::NAN, |qd| {
            max_abs(
                &y[..M]
                    .iter()
                    .zip(&qd)
                    .map(|(a, b)| a - b)
                    .collect::<Vec<_>>(),
            )
        });
        last_error.set(e);
        let mut u = [0.0; M];
        match c.step(t, &y[..M], &y[M..]) {
            Ok(o) if !o.fault => {
                u.copy_from_slice(&o.u);
                *last_sigma.borrow_mut() = o.sigma;
            }
            // a fault sample outputs u = 0 (as the generated controller does)
            _ => *last_sigma.borrow_mut() = vec![f64::NAN; M],
        }
        u
    };
    let samples = cfg.samples() as usize;
    let mut trace = Trace {
        t: Vec::with_capacity(samples),
        sigma: vec![Vec::with_capacity(samples); M],
        u: vec![Vec::with_capacity(samples); M],
        status: Status::Completed,
        metrics: MetricsReport::default(),
        sigma0: f64::NAN,
        t_r: None,
        faults: 0,
    };
    let mut metrics = Metrics::<M>::new(mcfg);
    let outcome = simulate(
        &plant,
        x0,
        cfg,
        |_, _| [0.0; M],
        controller,
        |r| {
            let s = last_sigma.borrow();
            if r.k == 0 {
                trace.sigma0 = s.iter().map(|x| x * x).sum::<f64>().sqrt();
            }
            metrics.update(r.t, max_abs(&s), last_error.get(), &r.u);
            trace.t.push(r.t);
            for i in 0..M {
                trace.sigma[i].push(s.get(i).copied().unwrap_or(f64::NAN));
                trace.u[i].push(r.u[i]);
            }
        },
    );
    trace.status = outcome.status;
    trace.metrics = metrics.report();
    let c = ctl.borrow();
    trace.t_r = c.reaching_time();
    trace.faults = c.faults();
    Ok(trace)
}

macro_rules! dispatch {
    ($n:expr, $ip:expr, $ts:expr, $t_end:expr, $sub:expr, $m:expr; $(($k:literal, $s:literal))*) => {
        match $n {
            $($k => run_n::<$s, $k>($ip, &SimConfig::<$s, $k>::new($ts, $t_end).with_substeps($sub), $m),)*
            n => Err(format!("`smc sim` simulates robots with up to 4 joints; the model has {n}")),
        }
    };
}

/// Run `smc sim` on a compiled robot description.
pub(super) fn sim(
    args: &SimArgs,
    c: &CompiledRobot,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let fail = |err: &mut dyn Write, msg: String| {
        let _ = writeln!(err, "error: {msg}");
        1
    };
    let ip = match RobotInterpreter::new(c) {
        Ok(ip) => ip,
        Err(e) => return fail(err, e.to_string()),
    };
    let Some(spec) = ip.spec().cloned() else {
        return fail(
            err,
            "the robot description has no `simulate: { … }` entry: declare q0 (and dq0), t_end and the true parameters (e.g. `m2: 4.2`) to simulate".into(),
        );
    };
    let t_end = args.t_end.unwrap_or(spec.t_end);
    let ts = c.model.sample_time;
    if !(t_end.is_finite() && t_end > 0.0) {
        let _ = writeln!(
            err,
            "error: the end time must be a positive finite number of seconds, got {t_end}"
        );
        return 2;
    }
    let samples = t_end / ts;
    let substeps = spec.substeps.max(1);
    if !(samples <= MAX_SAMPLES as f64 && samples * substeps as f64 <= MAX_RK4_STEPS as f64) {
        return fail(
            err,
            format!(
                "t_end / sample_time = {samples:.3e} samples × {substeps} substeps exceeds the limit of {MAX_SAMPLES} samples and {MAX_RK4_STEPS} RK4 steps; shorten `t_end` (or pass `--t-end`)"
            ),
        );
    }
    let band = [args.band, spec.band]
        .into_iter()
        .flatten()
        .find(|b| b.is_finite() && *b > 0.0)
        .unwrap_or(0.05);
    let mut mcfg = MetricsConfig::new(band);
    let first_surge = spec.surges.iter().map(|s| s.at).min_by(f64::total_cmp);
    if let Some(at) = first_surge {
        mcfg = mcfg.with_surge(at, band);
    }
    let n = ip.joints();
    let trace = match dispatch!(n, &ip, ts, t_end, substeps, mcfg; (1, 2) (2, 4) (3, 6) (4, 8)) {
        Ok(t) => t,
        Err(msg) => return fail(err, msg),
    };
    let m = &trace.metrics;
    let name = &c.model.name;
    let (status, blew_up) = match trace.status {
        Status::Completed => ("completed".to_string(), false),
        Status::NonFinite { t } => (format!("the state became non-finite at t = {t}"), true),
    };
    let factor = c
        .design
        .report
        .derived
        .iter()
        .find(|d| d.name == "reaching_factor")
        .map(|d| d.value);
    let bound = factor.map(|f| f * trace.sigma0);
    if let Some(path) = &args.svg {
        let labels: Vec<(String, String)> = (1..=n)
            .map(|i| (format!("σ{i}(t)"), format!("u{i}(t)")))
            .collect();
        let mut series: Vec<(&str, &[f64], Option<f64>)> = Vec::new();
        for i in 0..n {
            series.push((&labels[i].0, &trace.sigma[i], Some(band)));
        }
        for i in 0..n {
            series.push((&labels[i].1, &trace.u[i], None));
        }
        let svg = super::svg::plot(name, &trace.t, &series);
        if let Err(e) = std::fs::write(path, svg) {
            let _ = writeln!(err, "error: cannot write `{}`: {e}", path.display());
            return 2;
        }
    }
    if args.json {
        let v = serde_json::json!({
            "name": name,
            "file": args.file.display().to_string(),
            "form": "robot",
            "joints": n,
            "status": status,
            "samples": m.samples,
            "sample_time": ts,
            "t_end": t_end,
            "substeps": substeps,
            "band": band,
            "surge_time": opt(first_surge),
            "true_params": c.model.params.iter().zip(&spec.params)
                .map(|(p, v)| (p.sym.name.clone(), serde_json::Value::from(*v)))
                .collect::<serde_json::Map<_, _>>(),
            "metrics": {
                "reaching_time": opt(m.reaching_time),
                "controller_reaching_time": opt(trace.t_r),
                "reaching_bound_7_19": opt(bound),
                "sigma0_norm": trace.sigma0,
                "max_abs_sigma_after_reach": opt(m.max_abs_sigma_after_reach),
                "rms_error_after_reach": opt(m.rms_error_after_reach),
                "max_error_after_reach": opt(m.max_error_after_reach),
                "chattering_index": m.chattering_index,
                "chattering_index_after_reach": opt(m.chattering_index_after_reach),
                "recovery_time": opt(m.recovery_time),
                "share_inside_band": m.share_inside_bound,
                "fault_samples": trace.faults,
            },
        });
        let _ = writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        );
    } else {
        let _ = writeln!(out, "simulated {name} ({n} joints): {} samples, T_s = {ts} s, t_end = {t_end} s, {substeps} RK4 substeps: {status}", m.samples);
        let truth: Vec<String> = c
            .model
            .params
            .iter()
            .zip(&spec.params)
            .filter(|(p, v)| p.nominal != **v)
            .map(|(p, v)| format!("{} = {v} (nominal {})", p.sym.name, p.nominal))
            .collect();
        if !truth.is_empty() {
            let _ = writeln!(out, "  true parameters            {}", truth.join(", "));
        }
        let _ = writeln!(out, "  reaching band              max_i |σ_i| ≤ {band}");
        let _ = writeln!(
            out,
            "  reaching time              {}",
            show(m.reaching_time, " s")
        );
        if matches!(
            c.design.law,
            crate::design::robot::RobotLaw::GainShaped { .. }
        ) {
            let _ = writeln!(
                out,
                "  phase switch t_r           {} (every σ_i crossed zero; bound (7.19) {})",
                show(trace.t_r, " s"),
                show(bound, " s")
            );
        }
        let _ = writeln!(
            out,
            "  max |σ| after reaching     {}",
            show(m.max_abs_sigma_after_reach, "")
        );
        let _ = writeln!(
            out,
            "  RMS max_i|e_i| after reach {}",
            show(m.rms_error_after_reach, " rad")
        );
        let _ = writeln!(
            out,
            "  max |e_i| after reaching   {}",
            show(m.max_error_after_reach, " rad")
        );
        write_chattering_and_recovery(out, m, first_surge, ", summed over joints");
        if trace.faults > 0 {
            let _ = writeln!(out, "  fault samples              {}", trace.faults);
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

//! `smc sim`: the declared plant truth in closed loop with the interpreted controller
//! (`smc_runtime::sim`: RK4 sub-steps, controller sampled and held), and the metrics.

use crate::interp::Interpreter;
use crate::{compile_any_str, AnyCompiled, CodegenOptions};
use smc_runtime::sim::{
    simulate, FnPlant, Metrics, MetricsConfig, MetricsReport, SimConfig, Status,
};
use std::cell::Cell;
use std::io::Write;
use std::path::PathBuf;

/// The largest number of controller samples a run may take (bounds the time of any `smc sim`).
pub const MAX_SAMPLES: u64 = 1_000_000;
/// The largest number of RK4 steps a run may take.
pub const MAX_RK4_STEPS: u64 = 10_000_000;

/// Options of `smc sim`.
pub(super) struct SimArgs {
    pub file: PathBuf,
    pub t_end: Option<f64>,
    pub band: Option<f64>,
    pub svg: Option<PathBuf>,
    pub json: bool,
}

/// A simulated run, one entry per sample.
struct Trace {
    t: Vec<f64>,
    sigma: Vec<f64>,
    u: Vec<f64>,
    status: Status,
    metrics: MetricsReport,
}

/// Run the loop for `N` states.
fn run_n<const N: usize>(
    ip: &Interpreter,
    x0: &[f64],
    cfg: &SimConfig<N, 1>,
    mcfg: MetricsConfig,
) -> Result<Trace, String> {
    let x0: [f64; N] = x0
        .try_into()
        .map_err(|_| format!("`x0` has {} entries, the model {N} states", x0.len()))?;
    // evaluate once up front so a broken model is an error, not a silent NaN run
    let mut probe = [0.0; N];
    ip.plant(0.0, &x0, 0.0, &mut probe)
        .map_err(|e| e.to_string())?;
    ip.control(0.0, &x0).map_err(|e| e.to_string())?;
    ip.tracking_error(0.0, &x0).map_err(|e| e.to_string())?;
    let plant = FnPlant(|t: f64, x: &[f64; N], u: &[f64; 1], out: &mut [f64; N]| {
        if ip.plant(t, x, u[0], out).is_err() {
            out.fill(f64::NAN);
        }
    });
    let last_sigma = Cell::new(f64::NAN);
    let last_error = Cell::new(f64::NAN);
    // the controller has memory (filters, a reference model): step a copy of the interpreter;
    // the tracking error is read before the step, against the reference at t_k
    let mut ctl = ip.clone();
    let controller = |t: f64, _k: u64, y: &[f64; N]| -> [f64; 1] {
        last_error.set(ctl.tracking_error(t, y).unwrap_or(f64::NAN));
        match ctl.step(t, y) {
            Ok(o) => {
                last_sigma.set(if o.fault { f64::NAN } else { o.sigma });
                [o.u]
            }
            Err(_) => {
                last_sigma.set(f64::NAN);
                [f64::NAN]
            }
        }
    };
    let samples = cfg.samples() as usize;
    let mut trace = Trace {
        t: Vec::with_capacity(samples),
        sigma: Vec::with_capacity(samples),
        u: Vec::with_capacity(samples),
        status: Status::Completed,
        metrics: MetricsReport::default(),
    };
    let mut metrics = Metrics::<1>::new(mcfg);
    let outcome = simulate(
        &plant,
        x0,
        cfg,
        |_, _| [0.0],
        controller,
        |r| {
            let s = last_sigma.get();
            let e = last_error.get();
            metrics.update(r.t, s, e, &r.u);
            trace.t.push(r.t);
            trace.sigma.push(s);
            trace.u.push(r.u[0]);
        },
    );
    trace.status = outcome.status;
    trace.metrics = metrics.report();
    Ok(trace)
}

macro_rules! dispatch {
    ($n:expr, $ip:expr, $x0:expr, $ts:expr, $t_end:expr, $sub:expr, $m:expr; $($k:literal)*) => {
        match $n {
            $($k => run_n::<$k>($ip, $x0, &SimConfig::<$k, 1>::new($ts, $t_end).with_substeps($sub), $m),)*
            n => Err(format!("`smc sim` simulates up to 8 states; the model has {n}")),
        }
    };
}

/// The reaching band: the option, the description's `band:`, the design's precision bound, 0.05.
fn band(args: &SimArgs, ip: &Interpreter, report: &crate::DesignReport) -> f64 {
    let from_spec = ip.model().simulate.as_ref().and_then(|s| s.band);
    let from_design = report
        .derived
        .iter()
        .find(|d| d.name == "precision_bound")
        .map(|d| d.value);
    [args.band, from_spec, from_design]
        .into_iter()
        .flatten()
        .find(|b| b.is_finite() && *b > 0.0)
        .unwrap_or(0.05)
}

pub(super) fn opt(v: Option<f64>) -> serde_json::Value {
    v.map_or(serde_json::Value::Null, serde_json::Value::from)
}

pub(super) fn show(v: Option<f64>, unit: &str) -> String {
    v.map_or_else(|| "—".into(), |x| format!("{x:.6}{unit}"))
}

/// The reaching and tracking-error lines of the SISO and multi-input reports (the tracking error
/// only when a reference is declared; otherwise the states are the errors).
pub(super) fn write_reaching_and_tracking(out: &mut dyn Write, m: &MetricsReport, tracking: bool) {
    let _ = writeln!(
        out,
        "  reaching time              {}",
        show(m.reaching_time, " s")
    );
    let _ = writeln!(
        out,
        "  max |σ| after reaching     {}",
        show(m.max_abs_sigma_after_reach, "")
    );
    if tracking {
        let _ = writeln!(
            out,
            "  RMS e1 after reaching      {}",
            show(m.rms_error_after_reach, "")
        );
        let _ = writeln!(
            out,
            "  max |e1| after reaching    {}",
            show(m.max_error_after_reach, "")
        );
    } else {
        let _ = writeln!(
            out,
            "  tracking error             — (no reference declared: the states are the errors, see max |σ|)"
        );
    }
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

/// The text lines every `smc sim` run ends with (SISO and robot): chattering, recovery after the
/// first surge, share of time in the band. `u_note` qualifies "total variation of u per second".
pub(super) fn write_chattering_and_recovery(
    out: &mut dyn Write,
    m: &MetricsReport,
    first_surge: Option<f64>,
    u_note: &str,
) {
    let _ = writeln!(
        out,
        "  chattering index           {:.6} (total variation of u per second{u_note})",
        m.chattering_index
    );
    let _ = writeln!(
        out,
        "  chattering after reaching  {}",
        show(m.chattering_index_after_reach, "")
    );
    match first_surge {
        Some(at) => {
            let _ = writeln!(
                out,
                "  recovery after surge {at} s  {}",
                show(m.recovery_time, " s")
            );
        }
        None => {
            let _ = writeln!(out, "  recovery time              — (no surge declared)");
        }
    }
    let _ = writeln!(
        out,
        "  share of time in band      {:.4}",
        m.share_inside_bound
    );
}

/// Run `smc sim`.
pub(super) fn sim(args: &SimArgs, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let src = match super::read(&args.file, err) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let compiled = match compile_any_str(&src, CodegenOptions::default()) {
        Ok(AnyCompiled::Siso(c)) => c,
        Ok(AnyCompiled::Robot(c)) => return super::sim_robot::sim(args, &c, out, err),
        Err(e) => {
            super::report_errors(&e, &args.file, &src, err);
            return 1;
        }
    };
    let fail = |err: &mut dyn Write, msg: String| {
        let _ = writeln!(err, "error: {msg}");
        1
    };
    let ip = match Interpreter::new(&compiled) {
        Ok(ip) => ip,
        Err(e) => return fail(err, e.to_string()),
    };
    let Some(spec) = ip.model().simulate.clone() else {
        return fail(err, crate::interp::InterpError::NoSimulation.to_string());
    };
    let t_end = args.t_end.unwrap_or(spec.t_end);
    let ts = ip.sample_time();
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
    let band = band(args, &ip, compiled.design.report());
    let mut mcfg = MetricsConfig::new(band);
    let first_surge = spec.surges.iter().map(|s| s.at).min_by(f64::total_cmp);
    if let Some(at) = first_surge {
        mcfg = mcfg.with_surge(at, band);
    }
    if ip.inputs() != 1 {
        let run = super::sim_mimo::Run {
            t_end,
            ts,
            substeps,
            band,
            first_surge,
            mcfg,
        };
        return super::sim_mimo::sim(args, &ip, &run, out, err);
    }
    let n = ip.states();
    let trace = match dispatch!(n, &ip, &spec.x0, ts, t_end, substeps, mcfg; 1 2 3 4 5 6 7 8) {
        Ok(t) => t,
        Err(msg) => return fail(err, msg),
    };
    let mut m = trace.metrics;
    // without a reference the "tracking error" is identically 0: the metric would claim a
    // perfect tracking that was never measured (the chapter-4 plant is in error coordinates)
    let tracking = ip.has_reference();
    if !tracking {
        m.rms_error_after_reach = None;
        m.max_error_after_reach = None;
    }
    let m = &m;
    let name = &ip.model().name;
    let (status, blew_up) = match trace.status {
        Status::Completed => ("completed".to_string(), false),
        Status::NonFinite { t } => (format!("the state became non-finite at t = {t}"), true),
    };
    if let Some(path) = &args.svg {
        let svg = super::svg::plot(
            name,
            &trace.t,
            &[("σ(t)", &trace.sigma, Some(band)), ("u(t)", &trace.u, None)],
        );
        if let Err(e) = std::fs::write(path, svg) {
            let _ = writeln!(err, "error: cannot write `{}`: {e}", path.display());
            return 2;
        }
    }
    if args.json {
        let v = serde_json::json!({
            "name": name,
            "file": args.file.display().to_string(),
            "status": status,
            "samples": m.samples,
            "sample_time": ts,
            "t_end": t_end,
            "substeps": substeps,
            "band": band,
            "surge_time": opt(first_surge),
            "metrics": {
                "reaching_time": opt(m.reaching_time),
                "max_abs_sigma_after_reach": opt(m.max_abs_sigma_after_reach),
                "rms_error_after_reach": opt(m.rms_error_after_reach),
                "max_error_after_reach": opt(m.max_error_after_reach),
                "chattering_index": m.chattering_index,
                "chattering_index_after_reach": opt(m.chattering_index_after_reach),
                "recovery_time": opt(m.recovery_time),
                "share_inside_band": m.share_inside_bound,
            },
        });
        let _ = writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        );
    } else {
        let _ = writeln!(out, "simulated {name}: {} samples, T_s = {ts} s, t_end = {t_end} s, {substeps} RK4 substeps: {status}", m.samples);
        let _ = writeln!(out, "  reaching band              |σ| ≤ {band}");
        write_reaching_and_tracking(out, m, tracking);
        write_chattering_and_recovery(out, m, first_surge, "");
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

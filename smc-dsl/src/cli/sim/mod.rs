//! `smc sim`: the declared plant truth in closed loop with the interpreted controller program
//! ([`run`]: one loop for every scheme and plant form), then the metrics, an optional SVG and a
//! text or JSON report. The report has a common part (here) and a part per form: [`siso`] (one
//! input), [`mimo`] (m inputs: per-channel metrics), [`robot`] (joints, true parameters, the
//! phase switch against the bound (7.19)). The form modules depend on this one only.

mod mimo;
mod robot;
mod run;
mod siso;

use crate::interp::{InterpError, Interpreter};
use crate::{compile_str, CodegenOptions, Compiled};
use run::Trace;
use smc_runtime::sim::{MetricsConfig, MetricsReport, Status};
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

/// What every form's report reads: the run's settings and its trace.
struct Run<'a> {
    args: &'a SimArgs,
    c: &'a Compiled,
    ip: &'a Interpreter,
    trace: Trace,
    t_end: f64,
    substeps: u32,
    band: f64,
    first_surge: Option<f64>,
    status: String,
}

impl Run<'_> {
    fn name(&self) -> &str {
        &self.ip.model().name
    }

    /// The metrics, with the tracking error dropped when there is no reference: it would be
    /// identically 0 and claim a perfect tracking that was never measured (the chapter-4 plant
    /// is in error coordinates).
    fn metrics(&self) -> MetricsReport {
        let mut m = self.trace.metrics;
        if !self.ip.has_reference() {
            m.rms_error_after_reach = None;
            m.max_error_after_reach = None;
        }
        m
    }

    /// The JSON fields every form reports.
    fn json_base(&self) -> serde_json::Map<String, serde_json::Value> {
        let m = self.metrics();
        let v = serde_json::json!({
            "name": self.name(),
            "file": self.args.file.display().to_string(),
            "status": self.status,
            "samples": m.samples,
            "sample_time": self.ip.sample_time(),
            "t_end": self.t_end,
            "substeps": self.substeps,
            "band": self.band,
            "surge_time": opt(self.first_surge),
            "metrics": {
                "reaching_time": opt(m.reaching_time),
                "max_abs_sigma_after_reach": opt(m.max_abs_sigma_after_reach),
                "rms_error_after_reach": opt(m.rms_error_after_reach),
                "max_error_after_reach": opt(m.max_error_after_reach),
                "chattering_index": m.chattering_index,
                "chattering_index_after_reach": opt(m.chattering_index_after_reach),
                "recovery_time": opt(m.recovery_time),
                "share_inside_band": m.share_inside_bound,
                "fault_samples": self.trace.faults,
            },
        });
        match v {
            serde_json::Value::Object(o) => o,
            _ => serde_json::Map::new(),
        }
    }

    /// σ_j(t) and u_j(t) panels, one pair per channel.
    fn svg(
        &self,
        sigma_label: &dyn Fn(usize) -> String,
        u_label: &dyn Fn(usize) -> String,
    ) -> String {
        let k = self.trace.sigma.len();
        let labels: Vec<(String, String)> = (0..k).map(|j| (sigma_label(j), u_label(j))).collect();
        let mut series: Vec<(&str, &[f64], Option<f64>)> = Vec::new();
        for (j, l) in labels.iter().enumerate() {
            series.push((&l.0, &self.trace.sigma[j], Some(self.band)));
        }
        for (j, l) in labels.iter().enumerate() {
            series.push((&l.1, &self.trace.u[j], None));
        }
        super::svg::plot(self.name(), &self.trace.t, &series)
    }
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

fn opt(v: Option<f64>) -> serde_json::Value {
    v.map_or(serde_json::Value::Null, serde_json::Value::from)
}

/// A metric with its unit; a missing or non-finite value is a word, never `NaN s`/`inf s`.
fn show(v: Option<f64>, unit: &str) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.6}{unit}"),
        Some(x) if x.is_infinite() => "unbounded".into(),
        _ => "—".into(),
    }
}

/// Why a run that did not blow up is still a failure: no sample at all, or samples where the
/// controller faulted (u = 0, the law was not computed). `None` for a clean run.
fn unusable_run(samples: usize, faults: u64) -> Option<String> {
    if samples == 0 {
        Some("the run has 0 samples (t_end is shorter than one sample time); raise `t_end` (or `--t-end`)".into())
    } else if faults > 0 {
        Some(format!(
            "the controller faulted on {faults} of {samples} samples (a non-finite measurement or law value: u = 0 there); start inside the domain (`x0`) or check the law's constants"
        ))
    } else {
        None
    }
}

/// The reaching and tracking-error lines of the state-space reports (the tracking error only
/// when a reference is declared; otherwise the states are the errors).
fn write_reaching_and_tracking(out: &mut dyn Write, m: &MetricsReport, tracking: bool) {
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

/// The text lines every `smc sim` run ends with: chattering, recovery after the first surge,
/// share of time in the band, fault samples. `u_note` qualifies "total variation of u per
/// second".
fn write_chattering_and_recovery(out: &mut dyn Write, r: &Run, u_note: &str) {
    let m = r.metrics();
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
    match r.first_surge {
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
    if r.trace.faults > 0 {
        let _ = writeln!(
            out,
            "  fault samples              {} (non-finite measurement or law: u = 0)",
            r.trace.faults
        );
    }
}

/// Run `smc sim`.
pub(super) fn sim(args: &SimArgs, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let src = match super::read(&args.file, err) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let compiled = match compile_str(&src, CodegenOptions::default()) {
        Ok(c) => c,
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
    let robot = ip.joints() > 0;
    let Some(spec) = ip.model().simulate.clone() else {
        let msg = if robot {
            "the robot description has no `simulate: { … }` entry: declare q0 (and dq0), t_end and the true parameters (e.g. `m2: 4.2`) to simulate".to_string()
        } else {
            InterpError::NoSimulation.to_string()
        };
        return fail(err, msg);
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
    let band = band(args, &ip, &compiled.design.report);
    let mut mcfg = MetricsConfig::new(band);
    let first_surge = spec.surges.iter().map(|s| s.at).min_by(f64::total_cmp);
    if let Some(at) = first_surge {
        mcfg = mcfg.with_surge(at, band);
    }
    let trace = match run::run(&ip, &spec.x0, t_end, substeps, mcfg) {
        Ok(t) => t,
        Err(msg) => return fail(err, msg),
    };
    let (status, blew_up) = match trace.status {
        Status::Completed if unusable_run(trace.t.len(), trace.faults).is_some() => {
            ("completed with faults".to_string(), false)
        }
        Status::Completed => ("completed".to_string(), false),
        Status::NonFinite { t } => (format!("the state became non-finite at t = {t}"), true),
    };
    let r = Run {
        args,
        c: &compiled,
        ip: &ip,
        trace,
        t_end,
        substeps,
        band,
        first_surge,
        status,
    };
    let written = if robot {
        robot::write(&r, out)
    } else if ip.inputs() > 1 {
        mimo::write(&r, out)
    } else {
        siso::write(&r, out)
    };
    if let Err(e) = written {
        let _ = writeln!(err, "error: {e}");
        return 2;
    }
    if blew_up {
        // the metrics above are of the samples before it; say why the exit code is 1
        let _ = writeln!(
            err,
            "error: simulating {}: {}; check the `simulate:` truth (a disturbance that divides by zero, an initial state outside the domain) or shorten the sample time",
            r.name(),
            r.status
        );
        1
    } else if let Some(why) = unusable_run(r.trace.t.len(), r.trace.faults) {
        let _ = writeln!(err, "error: simulating {}: {why}", r.name());
        1
    } else {
        0
    }
}

/// Write the SVG (when asked) and the JSON object (when asked); `false` when the caller should
/// write its text report.
fn write_svg_and_json(
    r: &Run,
    out: &mut dyn Write,
    svg: &dyn Fn() -> String,
    json: serde_json::Map<String, serde_json::Value>,
) -> Result<bool, String> {
    if let Some(path) = &r.args.svg {
        std::fs::write(path, svg())
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    }
    if r.args.json {
        let _ = writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&serde_json::Value::Object(json)).unwrap_or_default()
        );
        return Ok(false);
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    /// Thesis §4.4 case 1 with a `simulate:` entry of our choosing.
    fn ismc(simulate: &str) -> String {
        format!(
            "name: Ismc, scalar: f64, sample_time: 1e-3, states: [x1, x2], input: u,
             plant: {{ dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2,
                      dot(x2) = -2*x1 - 4*x2 + (1 + db)*u + eta + sin(x1)*w1 + cos(x1)*w2 }},
             uncertainty: {{ |db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1 }},
             domain: {{ x1 in [-2, 2], x2 in [-2, 2] }},
             scheme: integral {{ H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta,
                                input_uncertainty: db, boundary_layer: 0.02 }},
             simulate: {{ {simulate}, substeps: 4, db: 0.2*cos(x2), eta: sin(pi*t), w1: 0, w2: 0 }},"
        )
    }

    fn sim(src: &str, name: &str) -> (i32, String, String) {
        let dir = std::env::temp_dir().join(format!("smc-sim-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let f = dir.join(name);
        std::fs::write(&f, src).expect("write");
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = crate::cli::run(
            ["smc", "sim", f.to_str().expect("utf-8 path")],
            &mut out,
            &mut err,
        );
        let s = |v: Vec<u8>| String::from_utf8_lossy(&v).into_owned();
        (code, s(out), s(err))
    }

    /// Issue 13: a controller that faulted on every sample was "completed", exit 0. (The
    /// issue's reproduction, x0 = 1e154 with the fractional interpolation, no longer faults on
    /// main: the runtime's form is overflow-free; the rule is tested on the counts.)
    #[test]
    fn a_run_that_faults_is_unusable_with_the_fault_count() {
        let why = super::unusable_run(20, 20).expect("a faulting run is a failure");
        assert!(why.contains("faulted on 20 of 20 samples"), "{why}");
        assert!(super::unusable_run(20, 1).is_some());
        assert!(super::unusable_run(0, 0).is_some_and(|w| w.contains("0 samples")));
        assert!(super::unusable_run(20, 0).is_none());
    }

    /// Issue 13: a run of 0 samples was "completed", exit 0.
    #[test]
    fn an_empty_run_exits_1() {
        let (code, out, err) = sim(&ismc("x0: [0.5, 0.5], t_end: 0.0001"), "empty.smc");
        assert_eq!(code, 1, "{out}\n{err}");
        assert!(err.contains("0 samples"), "{err}");
    }

    /// The clean run still exits 0.
    #[test]
    fn a_clean_run_exits_0() {
        let (code, out, err) = sim(&ismc("x0: [0.5, 0.5], t_end: 0.05"), "clean.smc");
        assert_eq!(code, 0, "{out}\n{err}");
    }

    /// No `NaN s` / `inf s` in a report.
    #[test]
    fn non_finite_metrics_print_as_words() {
        assert_eq!(super::show(Some(f64::NAN), " s"), "—");
        assert_eq!(super::show(Some(f64::INFINITY), " s"), "unbounded");
        assert_eq!(super::show(Some(1.5), " s"), "1.500000 s");
    }
}

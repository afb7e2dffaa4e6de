//! The thesis report: `target/smc-report/index.html` (one section per chapter: design-report
//! tables, metrics, inline SVG plots, thesis-vs-toolkit findings) and `report.json`.

pub mod svg;

use crate::run::Run;
use serde_json::{json, Value};
use smc_runtime::report::{CheckKind, DesignReport, Relation, Severity};
use std::fmt::Write;
use std::path::Path;

/// One design in the report: its static report and, when simulated, the run.
pub struct DesignEntry<'a> {
    /// Case / variant label.
    pub label: String,
    /// The design report the generated controller carries.
    pub report: &'static DesignReport,
    /// The closed-loop run.
    pub run: Option<&'a Run>,
    /// Solved matrices, by name.
    pub matrices: Vec<(String, Vec<Vec<f64>>)>,
    /// Quantities measured in the run beside the design's predictions (e.g. a limit cycle's
    /// amplitude and frequency, chapter 9), by name.
    pub measured: Vec<(String, f64)>,
}

/// One chapter's section.
pub struct Section<'a> {
    /// Thesis chapter.
    pub chapter: u32,
    /// Title.
    pub title: String,
    /// Introductory paragraph (HTML).
    pub intro: String,
    /// The designs.
    pub designs: Vec<DesignEntry<'a>>,
    /// Inline SVG plots with captions.
    pub plots: Vec<(String, String)>,
    /// Findings: where the toolkit reproduces or disagrees with the thesis, with numbers (HTML).
    pub findings: Vec<String>,
}

fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn opt(v: Option<f64>) -> Value {
    v.map_or(Value::Null, num)
}

fn relation(r: Relation) -> &'static str {
    match r {
        Relation::AtLeast => "at_least",
        Relation::Greater => "greater",
        Relation::Equal => "equal",
        Relation::Decided => "decided",
    }
}

fn kind(k: CheckKind) -> &'static str {
    match k {
        CheckKind::Exact => "exact",
        CheckKind::Interval => "interval",
        CheckKind::Sampled => "sampled",
    }
}

/// The JSON of one design, in the section of `chapter` (a baseline such as the conventional SMC
/// of chapter 2 is reported in the chapter that compares with it; `scheme_chapter` is where its
/// scheme comes from).
pub fn design_json(d: &DesignEntry, chapter: u32) -> Value {
    let r = d.report;
    let checks: Vec<Value> = r
        .checks
        .iter()
        .map(|c| {
            json!({
                "id": c.id, "reference": c.reference, "statement": c.statement,
                "lhs": num(c.lhs), "rhs": num(c.rhs), "margin": num(c.margin), "pass": c.pass,
                "relation": relation(c.relation), "tolerance": num(c.tolerance),
                "kind": kind(c.kind), "severity": if c.severity == Severity::Hard { "hard" } else { "soft" },
            })
        })
        .collect();
    let matrices: serde_json::Map<String, Value> = d
        .matrices
        .iter()
        .map(|(n, m)| (n.clone(), json!(m)))
        .collect();
    let derived: serde_json::Map<String, Value> = r
        .derived
        .iter()
        .map(|x| (x.name.to_string(), num(x.value)))
        .collect();
    let measured: serde_json::Map<String, Value> = d
        .measured
        .iter()
        .map(|(n, v)| (n.clone(), num(*v)))
        .collect();
    let metrics = d.run.map_or(Value::Null, |run| {
        let m = &run.metrics;
        json!({
            "reaching_time": opt(m.reaching_time),
            "max_abs_sigma_after_reach": opt(m.max_abs_sigma_after_reach),
            "max_error_after_reach": opt(m.max_error_after_reach),
            "rms_error_after_reach": opt(m.rms_error_after_reach),
            "chattering_index": num(m.chattering_index),
            "chattering_index_after_reach": opt(m.chattering_index_after_reach),
            "recovery_time": opt(m.recovery_time),
            "share_inside_bound": num(m.share_inside_bound),
            "steady_max_abs_sigma": num(run.steady_max_abs_sigma),
            "steady_max_abs_e1": num(run.steady_max_abs_e1),
            "steady_chattering_index": num(run.steady_chattering),
            "faults": run.faults,
            "completed": run.completed,
        })
    });
    json!({
        "name": r.name, "label": d.label, "chapter": chapter, "scheme_chapter": r.chapter, "scheme": r.scheme,
        "checks": checks, "derived": derived, "matrices": matrices, "metrics": metrics,
        "measured": measured,
    })
}

/// The whole `report.json`.
pub fn report_json(sections: &[Section]) -> Value {
    let designs: Vec<Value> = sections
        .iter()
        .flat_map(|s| s.designs.iter().map(|d| design_json(d, s.chapter)))
        .collect();
    let findings: Vec<Value> = sections
        .iter()
        .map(|s| json!({ "chapter": s.chapter, "findings": s.findings }))
        .collect();
    json!({ "designs": designs, "findings": findings })
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn fmt(v: f64) -> String {
    if v.is_nan() {
        "—".into()
    } else if v == 0.0 || (v.abs() >= 1e-3 && v.abs() < 1e5) {
        format!("{v:.4}")
    } else {
        format!("{v:.3e}")
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("—".into(), fmt)
}

fn checks_table(r: &DesignReport) -> String {
    let mut s = String::from(
        "<table><tr><th>check</th><th>reference</th><th>statement</th><th>lhs</th><th>rhs</th><th>margin</th><th>verdict</th><th>kind</th></tr>",
    );
    for c in r.checks {
        let verdict = match (c.pass, c.severity) {
            (true, _) => "<td class=pass>pass</td>",
            (false, Severity::Hard) => "<td class=fail>FAIL</td>",
            (false, Severity::Soft) => "<td class=warn>warning</td>",
        };
        let _ = write!(
            s,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{verdict}<td>{}</td></tr>",
            esc(c.id),
            esc(c.reference),
            esc(c.statement),
            fmt(c.lhs),
            fmt(c.rhs),
            fmt(c.margin),
            kind(c.kind)
        );
    }
    s.push_str("</table>");
    if !r.derived.is_empty() {
        s.push_str("<p class=derived>");
        for d in r.derived {
            let _ = write!(
                s,
                "{} = {} <small>({})</small>; ",
                esc(d.name),
                fmt(d.value),
                esc(d.reference)
            );
        }
        s.push_str("</p>");
    }
    s
}

fn metrics_table(designs: &[DesignEntry]) -> String {
    let mut s = String::from(
        "<table><tr><th>controller</th><th>case</th><th>t_r</th><th>max |σ| after t_r</th><th>RMS e1 after t_r</th><th>steady max |σ|</th><th>steady max |e1|</th><th>chattering (TV(u)/s)</th><th>steady TV(u)/s</th><th>recovery</th></tr>",
    );
    for d in designs {
        let Some(run) = d.run else { continue };
        let m = &run.metrics;
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(d.report.name),
            esc(&d.label),
            fmt_opt(m.reaching_time),
            fmt_opt(m.max_abs_sigma_after_reach),
            fmt_opt(m.rms_error_after_reach),
            fmt(run.steady_max_abs_sigma),
            fmt(run.steady_max_abs_e1),
            fmt(m.chattering_index),
            fmt(run.steady_chattering),
            fmt_opt(m.recovery_time)
        );
    }
    s.push_str("</table>");
    s
}

/// The whole `index.html`.
pub fn report_html(sections: &[Section]) -> String {
    let mut s = String::from(
        "<!doctype html><html><head><meta charset=utf-8><title>smc — thesis report</title><style>\
         body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}\
         table{border-collapse:collapse;font-size:12px;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 6px}\
         .pass{color:#070}.fail{color:#b00;font-weight:bold}.warn{color:#a60}.derived{font-size:12px}\
         figure{display:inline-block;margin:0.5em}figcaption{font-size:12px}details{margin:0.3em 0}</style></head><body>\
         <h1>smc — reproduction of the thesis' examples</h1>\
         <p>Every controller below was declared with <code>controller!</code>, designed and checked at compile time, \
         and simulated in closed loop (true plant integrated with RK4 sub-steps, controller sampled at T<sub>s</sub> \
         with zero-order hold). Check kinds: <b>exact</b> = closed form in the design constants, <b>interval</b> = \
         interval arithmetic over the declared domain (sound), <b>sampled</b> = evaluated at sample points only.</p>",
    );
    s.push_str("<ul>");
    for sec in sections {
        let _ = write!(
            s,
            "<li><a href=\"#ch{}\">Chapter {}: {}</a></li>",
            sec.chapter,
            sec.chapter,
            esc(&sec.title)
        );
    }
    s.push_str("</ul>");
    for sec in sections {
        let _ = write!(
            s,
            "<h2 id=\"ch{}\">Chapter {}: {}</h2><p>{}</p>",
            sec.chapter,
            sec.chapter,
            esc(&sec.title),
            sec.intro
        );
        if !sec.findings.is_empty() {
            s.push_str("<h3>Thesis vs toolkit</h3><ul>");
            for f in &sec.findings {
                let _ = write!(s, "<li>{f}</li>");
            }
            s.push_str("</ul>");
        }
        s.push_str("<h3>Closed-loop metrics</h3>");
        s.push_str(&metrics_table(&sec.designs));
        s.push_str("<h3>Plots</h3>");
        for (caption, svg) in &sec.plots {
            let _ = write!(
                s,
                "<figure>{svg}<figcaption>{}</figcaption></figure>",
                esc(caption)
            );
        }
        s.push_str("<h3>Design reports</h3>");
        for d in &sec.designs {
            let _ = write!(
                s,
                "<details><summary><b>{}</b> — {} — scheme <code>{}</code> — {}</summary>{}</details>",
                esc(d.report.name),
                esc(&d.label),
                esc(d.report.scheme),
                if d.report.hard_checks_pass() { "all hard conditions hold" } else { "HARD CONDITION FAILS" },
                checks_table(d.report)
            );
        }
    }
    s.push_str("</body></html>");
    s
}

/// Write `index.html` and `report.json` into `dir`.
pub fn write(dir: &Path, sections: &[Section]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join("index.html"), report_html(sections))?;
    let json =
        serde_json::to_string_pretty(&report_json(sections)).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("report.json"), json)
}

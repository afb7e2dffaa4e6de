//! `index.html`: the verdict table of all claims, then one section per chapter.

use super::ids::design_ids;
use super::json::data_path;
use super::json::kind;
use super::{claims, DesignEntry, Section};
use smc_runtime::report::{DesignReport, Severity};
use std::fmt::Write;

/// `n` and the noun, plural unless one: "1 soft warning", "2 soft warnings".
pub(super) fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// HTML-escape text.
pub(super) fn esc(s: &str) -> String {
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

fn passing(hard: usize) -> String {
    if hard == 1 {
        "1 hard check passes".into()
    } else {
        format!("{hard} hard checks pass")
    }
}

/// The verdict of a design's checks in one line, with counts and the ids that fail, so a soft
/// warning is visible without opening the table.
pub fn check_summary(r: &DesignReport) -> String {
    let ids = |hard: bool| -> Vec<&str> {
        r.checks
            .iter()
            .filter(|c| !c.pass && (c.severity == Severity::Hard) == hard)
            .map(|c| c.id)
            .collect()
    };
    let (failed, warned) = (ids(true), ids(false));
    if !failed.is_empty() {
        return format!(
            "<span class=fail>HARD CONDITION FAILS: {}</span>",
            esc(&failed.join(", "))
        );
    }
    let hard = r
        .checks
        .iter()
        .filter(|c| c.severity == Severity::Hard)
        .count();
    if warned.is_empty() {
        format!("{}, 0 soft warnings", passing(hard))
    } else {
        format!(
            "{}, <span class=warn>{} ({})</span>",
            passing(hard),
            count(warned.len(), "soft warning"),
            esc(&warned.join(", "))
        )
    }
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
         figure{display:inline-block;margin:0.5em}figcaption{font-size:12px}details{margin:0.3em 0}\
         .v-ok{background:#dfd}.v-diff{background:#fed}.v-new{background:#ddf}</style></head><body>\
         <h1>smc — reproduction of the thesis' examples</h1>",
    );
    s.push_str(&claims::overview_table(sections));
    s.push_str(
        "<p>Every controller below was declared with <code>controller!</code>, designed and checked at compile time, \
         and simulated in closed loop (true plant integrated with RK4 sub-steps, controller sampled at T<sub>s</sub> \
         with zero-order hold). Check kinds: <b>exact</b> = closed form in the design constants, <b>interval</b> = \
         interval arithmetic over the declared domain (sound), <b>sampled</b> = evaluated at sample points only.</p>",
    );
    s.push_str("<ul>");
    for sec in sections {
        let n = claims::counts(std::slice::from_ref(sec));
        let _ = write!(
            s,
            "<li><a href=\"#ch{}\">Chapter {}: {}</a> — {}: {} reproduced, {} differ (explained), {}</li>",
            sec.chapter,
            sec.chapter,
            esc(&sec.title),
            count(sec.claims.len(), "claim"),
            n[0],
            n[1],
            count(n[2], "toolkit finding")
        );
    }
    s.push_str("</ul>");
    let mut ids = design_ids(sections).into_iter();
    for sec in sections {
        let _ = write!(
            s,
            "<h2 id=\"ch{}\">Chapter {}: {}</h2><p>{}</p>",
            sec.chapter,
            sec.chapter,
            esc(&sec.title),
            sec.intro
        );
        s.push_str(&claims::section_table(sec));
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
        for (d, id) in sec.designs.iter().zip(ids.next().unwrap_or_default()) {
            let data = match d.run {
                Some(_) => format!(" — <a href=\"{}\">trace (CSV)</a>", data_path(&id)),
                None => String::new(),
            };
            let _ = write!(
                s,
                "<details><summary><b>{}</b> — {} — scheme <code>{}</code> — {}{data}</summary>{}</details>",
                esc(d.report.name),
                esc(&d.label),
                esc(d.report.scheme),
                check_summary(d.report),
                checks_table(d.report)
            );
        }
    }
    s.push_str("</body></html>");
    s
}

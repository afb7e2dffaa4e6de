//! `report.json`: the designs with their checks, metrics and runs, and the claims and findings
//! of each chapter. Its shape is `examples/report.schema.json` (bump [`SCHEMA_VERSION`] with
//! it). Numbers are SI; the unit of each field that has one is in the top-level `units` map,
//! keyed by the field's path (`designs[].metrics.reaching_time` → `s`), so the field names stay
//! those the CLI's JSON uses too. Non-finite numbers are `null`.

use super::claims::claim_json;
use super::ids::design_ids;
use super::{DesignEntry, Section};
use crate::run::Run;
use serde_json::{json, Value};
use smc_runtime::report::{CheckKind, Relation, Severity};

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

pub(super) fn kind(k: CheckKind) -> &'static str {
    match k {
        CheckKind::Exact => "exact",
        CheckKind::Interval => "interval",
        CheckKind::Sampled => "sampled",
    }
}

/// The version of the shape of `report.json` (`examples/report.schema.json`).
pub const SCHEMA_VERSION: u32 = 1;

/// The unit of every field that has one, by path.
const UNITS: [(&str, &str); 11] = [
    ("designs[].metrics.reaching_time", "s"),
    ("designs[].metrics.recovery_time", "s"),
    (
        "designs[].metrics.chattering_index",
        "1/s (TV(u) per second, unit of u)",
    ),
    (
        "designs[].metrics.chattering_index_after_reach",
        "1/s (TV(u) per second, unit of u)",
    ),
    (
        "designs[].metrics.steady_chattering_index",
        "1/s (TV(u) per second, unit of u)",
    ),
    (
        "designs[].metrics.share_inside_bound",
        "1 (fraction of samples)",
    ),
    ("designs[].settings.ts", "s"),
    ("designs[].settings.t_end", "s"),
    ("designs[].settings.band", "unit of σ"),
    ("designs[].measured.oscillation.omega", "rad/s"),
    ("designs[].measured.predicted.omega", "rad/s"),
];

/// The simulation settings of a run as far as `run::Run` exposes them: T_s and the horizon
/// from the trace's sample times, x0 from its first sample (the first two states: the trace
/// records x1 and x2 only; one for a first-order plant). Substeps and the reaching band are not kept by `Run` (they are in
/// the `RunSpec` the chapter built), so they are `null` here rather than guessed.
pub fn settings_json(run: &Run) -> Value {
    let t = &run.trace.t;
    let ts = match t.as_slice() {
        [a, b, ..] => b - a,
        _ => f64::NAN,
    };
    // a first-order plant's trace repeats x1 as x2
    let first_order = run.trace.x1 == run.trace.x2;
    let x0 = match (run.trace.x1.first(), run.trace.x2.first()) {
        (Some(a), _) if first_order => json!([num(*a)]),
        (Some(a), Some(b)) => json!([num(*a), num(*b)]),
        _ => Value::Null,
    };
    json!({
        "ts": num(ts),
        "t_end": num(t.last().map_or(f64::NAN, |l| l + ts)),
        "samples": t.len(),
        "x0": x0,
        "substeps": Value::Null,
        "band": Value::Null,
    })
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
    let settings = d.run.map_or(Value::Null, settings_json);
    json!({
        "id": Value::Null, "data": Value::Null, "settings": settings,
        "name": r.name, "label": d.label, "chapter": chapter, "scheme_chapter": r.chapter, "scheme": r.scheme,
        "checks": checks, "derived": derived, "matrices": matrices, "metrics": metrics,
        "measured": measured,
    })
}

/// The path of a design's trace file, relative to the report directory.
pub fn data_path(id: &str) -> String {
    format!("data/{id}.csv")
}

/// The whole `report.json`.
pub fn report_json(sections: &[Section]) -> Value {
    let ids = design_ids(sections);
    let designs: Vec<Value> = sections
        .iter()
        .zip(&ids)
        .flat_map(|(s, ids)| {
            s.designs.iter().zip(ids).map(|(d, id)| {
                let mut v = design_json(d, s.chapter);
                v["id"] = json!(id);
                if d.run.is_some() {
                    v["data"] = json!(data_path(id));
                }
                v
            })
        })
        .collect();
    let claims: Vec<Value> = sections
        .iter()
        .flat_map(|s| s.claims.iter().map(|c| claim_json(c, s.chapter)))
        .collect();
    let findings: Vec<Value> = sections
        .iter()
        .map(|s| json!({ "chapter": s.chapter, "findings": s.findings }))
        .collect();
    let units: serde_json::Map<String, Value> = UNITS
        .iter()
        .map(|(k, u)| (k.to_string(), json!(u)))
        .collect();
    json!({
        "schema_version": SCHEMA_VERSION, "units": units, "designs": designs,
        "claims": claims, "findings": findings,
    })
}

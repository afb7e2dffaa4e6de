//! `smc check`: the design report, as a table or JSON.

use crate::{compile_str, partial_report, CodegenOptions};
use std::io::Write;
use std::path::Path;

/// One diagnostic as JSON: message and 1-based line, 1-based column range.
fn diag_json(e: &syn::Error) -> Vec<serde_json::Value> {
    e.clone()
        .into_iter()
        .map(|d| {
            let (s, t) = (d.span().start(), d.span().end());
            serde_json::json!({
                "message": d.to_string(),
                "line": s.line, "column": s.column + 1,
                "end_line": t.line, "end_column": t.column + 1,
            })
        })
        .collect()
}

/// Run `smc check`.
pub(super) fn check(file: &Path, json: bool, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let src = match super::read(file, err) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let (report, errors) = match compile_str(&src, CodegenOptions::default()) {
        Ok(c) => (Some(c.design.report.clone()), None),
        Err(e) => (partial_report(&src), Some(e)),
    };
    let hard_fail = report
        .as_ref()
        .is_some_and(|r| r.hard_failures().next().is_some());
    let ok = errors.is_none() && !hard_fail;
    if json {
        let v = serde_json::json!({
            "file": file.display().to_string(),
            "ok": ok,
            "hard_checks_pass": report.as_ref().map(|r| r.hard_failures().next().is_none()),
            "report": report,
            "diagnostics": errors.as_ref().map(diag_json).unwrap_or_default(),
        });
        match serde_json::to_string_pretty(&v) {
            Ok(s) => {
                let _ = writeln!(out, "{s}");
            }
            Err(e) => {
                let _ = writeln!(err, "error: serialising the report: {e}");
                return 2;
            }
        }
    } else {
        if let Some(r) = &report {
            let _ = write!(out, "{}", r.table());
            if !r.laws.is_empty() {
                let _ = writeln!(out, "control law:");
                for (k, v) in &r.laws {
                    let _ = writeln!(out, "  {k} = {v}");
                }
            }
        }
        if let Some(e) = &errors {
            super::report_errors(e, file, &src, err);
        }
    }
    if ok {
        0
    } else {
        1
    }
}

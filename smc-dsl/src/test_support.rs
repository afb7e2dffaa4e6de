//! What the compiler's unit tests share: compile a description and get its design, its report or
//! its error messages, and read a derived number.

use crate::design::DesignReport;
use crate::{compile_str, CodegenOptions, Compiled};

/// The compiled description (panics with the messages when it does not compile).
pub fn ok(s: &str) -> Compiled {
    match compile_str(s, CodegenOptions::default()) {
        Ok(c) => c,
        Err(e) => panic!("expected a design: {}", messages(&e)),
    }
}

/// The design report of a description that compiles.
pub fn report(s: &str) -> DesignReport {
    ok(s).design.report
}

/// Every error message of a description that must not compile, one per line (panics with the
/// report when it compiles).
pub fn err_of(s: &str) -> String {
    match compile_str(s, CodegenOptions::default()) {
        Ok(c) => panic!("expected an error; report:\n{}", c.design.report.table()),
        Err(e) => messages(&e),
    }
}

/// A derived number by name (NaN when the report has none).
pub fn derived(r: &DesignReport, name: &str) -> f64 {
    r.derived
        .iter()
        .find(|d| d.name == name)
        .map_or(f64::NAN, |d| d.value)
}

fn messages(e: &syn::Error) -> String {
    e.clone()
        .into_iter()
        .map(|e| e.to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

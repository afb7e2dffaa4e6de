//! Compile-fail suite: one `ui/<category>/<case>.rs` per diagnostic class of the description
//! language, each with the committed `.stderr` the compiler must print (span, construct, fix).
//!
//! The same trybuild project also compiles the *pass* case `ui/pass/lints.rs`: the generated code
//! under `#![deny(warnings, unused_qualifications, clippy::all)]` (thiserror's
//! `tests/test_lints.rs`). One project with a pass case builds its dependencies once (`cargo
//! build`); a second test binary with only compile-fail cases would build them again (`cargo
//! check`). Clippy's own lints are enforced by `lint_expansion.rs`, which expands the same
//! controllers in a test target that `cargo clippy --all-targets -- -D warnings` checks.
//!
//! Regenerate after an intended message change with
//! `TRYBUILD=overwrite cargo test -p smc-tests --test compile_fail`, then read every `.stderr`.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.pass("ui/pass/lints.rs");
    for category in [
        "entries",
        "functions",
        "hinf",
        "integral",
        "limits",
        "lmi",
        "multi",
        "names",
        "nussbaum",
        "plant",
        "robot",
        "scheme",
        "surface",
        "syntax",
        "values",
    ] {
        t.compile_fail(format!("ui/{category}/*.rs"));
    }
}

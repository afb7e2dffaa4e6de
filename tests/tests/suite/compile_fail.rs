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
//! Ignored by default: trybuild builds its project in its own target directory, which rebuilds
//! the compiler's dependency tree (faer, clarabel, clap) — minutes on two cores. The messages and
//! spans of every case are checked in-process on every `cargo test` by `ui_errors.rs`; this run
//! confirms how rustc renders them and compiles the lint pass case:
//! `cargo test -p smc-tests --test suite compile_fail -- --ignored`.
//!
//! Regenerate after an intended message change with
//! `TRYBUILD=overwrite cargo test -p smc-tests --test suite compile_fail -- --ignored`, then read
//! every `.stderr`.

#[test]
#[ignore = "rebuilds the dependency tree in trybuild's own target (minutes); ui_errors checks the messages"]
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
        "unmodelled",
        "values",
    ] {
        t.compile_fail(format!("ui/{category}/*.rs"));
    }
}

//! The generated code compiles under `#![deny(warnings, unused_qualifications, clippy::all)]`
//! (thiserror's `tests/test_lints.rs`): a trybuild *pass* case, compiled by rustc as a user crate.
//! Clippy's own lints are enforced by `lint_expansion.rs`, which expands the same controllers in
//! a test target that `cargo clippy --all-targets -- -D warnings` (CI) checks.

#[test]
fn generated_code_is_lint_clean() {
    let t = trybuild::TestCases::new();
    t.pass("ui/pass/lints.rs");
}

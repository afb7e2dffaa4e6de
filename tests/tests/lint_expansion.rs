//! The controllers of `ui/shared/controllers.rs` expanded inside this crate under
//! `#![deny(clippy::all, unused_qualifications)]`: `cargo clippy -p smc-tests --all-targets -- -D
//! warnings` (run by CI) lints the generated code; the test checks that it also runs.
#![deny(warnings, clippy::all, unused_qualifications)]

include!("../ui/shared/controllers.rs");

#[test]
fn expanded_controllers_run() {
    assert!(exercise().is_finite());
    assert!(LintSign::REPORT.hard_checks_pass());
    assert!(LintNew3::REPORT.hard_checks_pass());
    assert!(LintIsmc2::REPORT.hard_checks_pass());
    assert!(LintIsmc2::REPORT.check("bound.c").is_some_and(|c| c.pass));
}

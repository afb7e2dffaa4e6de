//! `program.defined` on laws that are undefined somewhere in the domain (issue 13 item 6) and
//! on the guarded runtime blocks that must not trip it.

use crate::{compile_str, CodegenOptions};

/// A classic design of `dot(x1) = x2, dot(x2) = f + u + eta` over `domain`.
fn classic(f: &str, domain: &str) -> String {
    format!(
        "name: T, sample_time: 0.001, states: [x1, x2], input: u,
         plant: {{ dot(x1) = x2, dot(x2) = {f} + u + eta }},
         reference: {{ x1 = 0.75 + 0.25*sin(t) }},
         uncertainty: {{ |eta| <= 1 }}, surface: sigma = e2 + 2*e1,
         domain: {{ {domain} }},
         scheme: classic {{ k: 2, switching: sat {{ alpha: 0.05 }} }},"
    )
}

fn error_of(src: &str) -> String {
    match compile_str(src, CodegenOptions::default()) {
        Ok(_) => panic!("compiled:\n{src}"),
        Err(e) => e.to_string(),
    }
}

fn defined_check(src: &str) -> crate::design::Check {
    let c = compile_str(src, CodegenOptions::default()).unwrap_or_else(|e| panic!("{e}\n{src}"));
    c.design
        .report
        .checks
        .iter()
        .find(|c| c.id == super::defined::ID)
        .cloned()
        .expect("program.defined is reported")
}

/// Issue 13 item 6: `-x2/x1` over `x1 in [-2, 2]` passed every check; u_c divides by x1.
#[test]
fn division_by_a_state_crossing_zero_is_a_hard_error() {
    let e = error_of(&classic("-x2/x1", "x1 in [-2, 2], x2 in [-1, 1]"));
    assert!(e.contains("program.defined"), "{e}");
    assert!(e.contains("x1"), "names the divisor: {e}");
    assert!(e.contains("sub-box"), "names the sub-box: {e}");
}

/// The same law over a domain that excludes 0 is proven defined.
#[test]
fn division_by_a_state_away_from_zero_passes() {
    let c = defined_check(&classic("-x2/x1", "x1 in [0.5, 2], x2 in [-1, 1]"));
    assert!(c.pass, "{}", c.statement);
}

/// Issue 13 item 6: `-sqrt(x1)` over `x1 in [-2, 2]` passed and the state went non-finite.
#[test]
fn sqrt_of_a_state_below_zero_is_a_hard_error() {
    let e = error_of(&classic("-sqrt(x1)", "x1 in [-2, 2], x2 in [-1, 1]"));
    assert!(e.contains("program.defined") && e.contains("sqrt"), "{e}");
}

#[test]
fn ln_and_tan_are_checked() {
    let e = error_of(&classic("ln(x1)", "x1 in [-1, 2], x2 in [-1, 1]"));
    assert!(e.contains("program.defined") && e.contains("ln"), "{e}");
    let e = error_of(&classic("tan(x1)", "x1 in [0, 2], x2 in [-1, 1]"));
    assert!(e.contains("program.defined") && e.contains("tan"), "{e}");
    assert!(defined_check(&classic("tan(x1)", "x1 in [-1, 1], x2 in [-1, 1]")).pass);
    assert!(defined_check(&classic("ln(x1)", "x1 in [0.5, 2], x2 in [-1, 1]")).pass);
}

/// Without a declared domain a state is unbounded: a division by it is not proven.
#[test]
fn undeclared_domain_division_fails() {
    let src = classic("-x2/x1", "x2 in [-1, 1]");
    let e = error_of(&src);
    assert!(e.contains("program.defined"), "{e}");
}

/// A division that interval arithmetic over-approximates on the whole box (`x1/(1 + x1^2 - x1)`
/// never has a zero divisor, but the dependency problem hides it) is proven by bisection.
#[test]
fn over_approximation_is_refined_by_bisection() {
    let c = defined_check(&classic(
        "x2/(1 + x1^2 - x1)",
        "x1 in [-1, 2], x2 in [-1, 1]",
    ));
    assert!(c.pass, "{}", c.statement);
}

/// Issue 13 item 5 end to end: `1 + x1^2147483648` over `x1 in [-1.0000000001, 0.5]` was
/// bounded by 1 (the interval power dropped the negative half of the base), so a gain of 1.5
/// passed `reaching.gain` against a true bound of ≈ 2.24.
#[test]
fn huge_integer_power_in_a_bound_is_not_under_estimated() {
    let src = "name: T, sample_time: 0.001, states: [x1, x2], input: u,
         plant: { dot(x1) = x2, dot(x2) = u + eta },
         reference: { x1 = 0.1*sin(t) },
         uncertainty: { |eta| <= 1 + x1^2147483648 }, surface: sigma = e2 + 2*e1,
         domain: { x1 in [-1.0000000001, 0.5], x2 in [-1, 1] },
         scheme: classic { k: 1.5, switching: sat { alpha: 0.05 } },";
    let e = error_of(src);
    assert!(e.contains("reaching.gain"), "{e}");
}

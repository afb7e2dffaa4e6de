//! Snapshots of the code generated for every chapter-6 and chapter-2 controller, f32 and f64.
//!
//! A snapshot changes only when codegen changes; reviewing the diff is how a change to the
//! emitted code (a lost constant fold, a redundant evaluation, a relative path) is caught.
//! CI sets `CI=true`, so insta compares and never writes.

use smc_dsl::{CodegenOptions, Scalar};

/// The generated code of a description as a snapshot: formatted by prettyplease, with every
/// float literal of more than [`SIGNIFICANT`] significant digits cut to that many and marked `…`.
/// A snapshot pins the structure of the code (which expressions are evaluated, folded, shared);
/// the exact constants are pinned where they are the point: the report tests against the thesis
/// and the QEMU run, whose f32 outputs must equal the host's bit for bit. A last-digit change of
/// a solved constant (an interval product rounded outward, a Riccati refinement) therefore does
/// not churn dozens of snapshot files.
pub(crate) fn generated(source: &str, scalar: Scalar) -> String {
    let opts = CodegenOptions {
        scalar: Some(scalar),
    };
    let compiled = match smc_dsl::compile_str(source, opts) {
        Ok(c) => c,
        Err(e) => panic!("an example description failed to compile: {e}"),
    };
    match smc_dsl::format_code(&compiled.code) {
        Ok(s) => round_long_floats(&s),
        Err(e) => panic!("generated code does not parse as a file: {e}"),
    }
}

/// Significant digits a snapshot keeps of a float literal.
const SIGNIFICANT: usize = 8;

/// `text` with every decimal float literal (digits, a point or an exponent) that has more than
/// [`SIGNIFICANT`] significant digits rounded to that many and followed by `…`; integers,
/// identifiers (`__t12`) and short literals are left as they are.
fn round_long_floats(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        let starts_number = b[i].is_ascii_digit()
            && (i == 0
                || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.'));
        if !starts_number {
            let ch = text[i..].chars().next().expect("inside the text");
            out.push(ch);
            i += ch.len_utf8();
            continue;
        }
        let end = float_end(b, i);
        let lit = &text[i..end];
        out.push_str(&round_literal(lit).unwrap_or_else(|| lit.to_string()));
        i = end;
    }
    out
}

/// The end of the number starting at `i`: digits, an optional `.digits`, an optional exponent.
fn float_end(b: &[u8], mut i: usize) -> usize {
    let digits = |b: &[u8], mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    i = digits(b, i);
    if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
        i = digits(b, i + 1);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            i = digits(b, j);
        }
    }
    i
}

/// `lit` rounded to [`SIGNIFICANT`] digits with a `…`, or `None` when it is an integer or short.
fn round_literal(lit: &str) -> Option<String> {
    if !lit.contains(['.', 'e', 'E']) {
        return None;
    }
    let mantissa = lit.split(['e', 'E']).next().unwrap_or(lit);
    let significant = mantissa
        .trim_start_matches(['0', '.'])
        .chars()
        .filter(char::is_ascii_digit)
        .count();
    if significant <= SIGNIFICANT {
        return None;
    }
    let v: f64 = lit.parse().ok()?;
    let rounded: f64 = format!("{:.*e}", SIGNIFICANT - 1, v).parse().ok()?;
    Some(format!("{rounded:?}…"))
}

#[test]
fn long_float_literals_are_rounded_and_marked() {
    assert_eq!(
        round_long_floats("let a = 0.07500000000000001_f64 * __t12 + 2.0_f64;"),
        "let a = 0.075…_f64 * __t12 + 2.0_f64;"
    );
    assert_eq!(
        round_long_floats("x = 2.23606797749979e-7;"),
        "x = 2.236068e-7…;"
    );
    assert_eq!(
        round_long_floats("[f64; 12345678901usize] 1.5"),
        "[f64; 12345678901usize] 1.5"
    );
    assert_eq!(
        round_long_floats("β = 3.5934000000000004 (Exact)"),
        "β = 3.5934… (Exact)"
    );
}

#[test]
fn ch6_generated_code() {
    assert_eq!(
        smc_examples::ch6::SOURCES.len(),
        12,
        "every §6.4 controller is snapshotted"
    );
    for &(name, source) in smc_examples::ch6::SOURCES {
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

#[test]
fn ch5_generated_code() {
    assert_eq!(
        smc_examples::ch5::SOURCES.len(),
        5,
        "every §5.4 controller is snapshotted"
    );
    for &(name, source) in smc_examples::ch5::SOURCES {
        if name != "Ex54" && name != "SecondOrder" {
            // the *NegB descriptions give the same controllers (ch5_thesis checks it token for
            // token) and Ex54F32 is the f32 snapshot of Ex54 under another name
            continue;
        }
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

#[test]
fn ch2_generated_code() {
    assert_eq!(
        smc_examples::ch2::SOURCES.len(),
        4,
        "every §2.5 controller is snapshotted"
    );
    for &(name, source) in smc_examples::ch2::SOURCES {
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

#[test]
fn ch3_generated_code() {
    assert_eq!(
        smc_examples::ch3::SOURCES.len(),
        7,
        "every §3.5 controller and the nonlinear f1 / φ(x2) / B1(x1) examples are snapshotted"
    );
    for &(name, source) in smc_examples::ch3::SOURCES {
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

#[test]
fn ch4_generated_code() {
    assert_eq!(
        smc_examples::ch4::SOURCES.len(),
        5,
        "every §4.4 controller is snapshotted"
    );
    for &(name, source) in smc_examples::ch4::SOURCES {
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

#[test]
fn ch4_two_input_generated_code() {
    use smc_examples::ch4::mimo::{IsmcTwoInput, LinearTwoInput};
    for (name, source) in [
        ("IsmcTwoInput", IsmcTwoInput::SOURCE),
        ("LinearTwoInput", LinearTwoInput::SOURCE),
    ] {
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

#[test]
fn ch4_nonlinear_generated_code() {
    // case 2 differs from case 1 only in the declared truth (`sim_plant`), not in the law
    use smc_examples::ch4::nonlinear::{NlIsmcCase1, NlLinearCase1};
    for (name, source) in [
        ("NlIsmcCase1", NlIsmcCase1::SOURCE),
        ("NlLinearCase1", NlLinearCase1::SOURCE),
    ] {
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

#[test]
fn ch9_generated_code() {
    assert_eq!(
        smc_examples::ch9::SOURCES.len(),
        8,
        "every §9.4 controller is listed"
    );
    // the controllers differ in constants only; the two shapes are the delay-only loop (no
    // blocks: `sim_measure` is the identity) and the one with the actuator and both sensors
    for &(name, source) in smc_examples::ch9::SOURCES {
        if name != "ServoSign" && name != "ServoNew03" {
            continue;
        }
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

//! Snapshots of the code generated for every chapter-6 and chapter-2 controller, f32 and f64.
//!
//! A snapshot changes only when codegen changes; reviewing the diff is how a change to the
//! emitted code (a lost constant fold, a redundant evaluation, a relative path) is caught.
//! CI sets `CI=true`, so insta compares and never writes.

use smc_dsl::{CodegenOptions, Scalar};

fn generated(source: &str, scalar: Scalar) -> String {
    let opts = CodegenOptions {
        scalar: Some(scalar),
    };
    let compiled = match smc_dsl::compile_str(source, opts) {
        Ok(c) => c,
        Err(e) => panic!("an example description failed to compile: {e}"),
    };
    match smc_dsl::format_code(&compiled.code) {
        Ok(s) => s,
        Err(e) => panic!("generated code does not parse as a file: {e}"),
    }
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

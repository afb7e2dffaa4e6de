//! Hostile input never panics or hangs the CLI: every command returns an error exit code (not the
//! internal-error 101) and a message, within a time bound.

use crate::cli_common as common;
use common::{scratch, smc, smc_within, write};
use std::time::Duration;

/// Characters random text is drawn from: the DSL's punctuation, digits and keywords.
const ALPHABET: &[u8] = b" \n{}[]()<>|,:;=+-*/^.0123456789eabcdxyzu_name states plant scheme sigma";

/// Random bytes from a fixed-seed xorshift, optionally restricted to printable ASCII and newlines.
fn random_bytes(seed: u64, len: usize, printable: bool) -> Vec<u8> {
    let mut s = seed | 1;
    (0..len)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let b = (s >> 24) as u8;
            if printable {
                ALPHABET[b as usize % ALPHABET.len()]
            } else {
                b
            }
        })
        .collect()
}

fn assert_rejected(file: &str, what: &str) {
    for cmd in ["check", "gen", "sim"] {
        let r = smc_within(&[cmd, file], Duration::from_secs(120));
        assert_ne!(r.code, 0, "`smc {cmd}` accepted {what}: {}", r.out);
        assert_ne!(
            r.code, 101,
            "`smc {cmd}` hit an internal error on {what}: {}",
            r.err
        );
        assert!(
            r.err.contains("error"),
            "`smc {cmd}` on {what} printed no error: {:?}",
            r.err
        );
    }
}

#[test]
fn random_bytes_are_rejected() {
    let d = scratch("random");
    for seed in 1..4 {
        let f = write(
            &d,
            &format!("bin{seed}.smc"),
            random_bytes(seed, 4096, false),
        );
        assert_rejected(&f, "random bytes");
        let f = write(
            &d,
            &format!("txt{seed}.smc"),
            random_bytes(seed, 4096, true),
        );
        assert_rejected(&f, "random text");
    }
}

#[test]
fn deep_nesting_is_rejected() {
    let d = scratch("deep");
    let n = 100_000;
    let parens = format!("name: X, sample_time: {}1{},", "(".repeat(n), ")".repeat(n));
    assert_rejected(
        &write(&d, "parens.smc", parens),
        "100 000 nested parentheses",
    );
    let braces = format!("name: X, plant: {}", "{".repeat(n));
    assert_rejected(&write(&d, "braces.smc", braces), "100 000 unclosed braces");
    let unary = format!("name: X, sample_time: {}1,", "-".repeat(n));
    assert_rejected(&write(&d, "unary.smc", unary), "100 000 unary minus");
    let chain = format!("name: X, sample_time: 1{},", "+1".repeat(n));
    assert_rejected(&write(&d, "chain.smc", chain), "a 100 000-term sum");
}

#[test]
fn huge_numbers_are_rejected() {
    let d = scratch("huge");
    let f = write(
        &d,
        "big.smc",
        std::fs::read_to_string(common::chain3())
            .expect("fixture")
            .replace("0.001", "1e400"),
    );
    assert_rejected(&f, "a sample time of 1e400");
    let r = smc(&["check", &f]);
    assert!(
        r.err.contains("1e400") && r.err.contains("-->"),
        "{}",
        r.err
    );
    let f = write(
        &d,
        "long.smc",
        format!("name: X, sample_time: {},", "9".repeat(5000)),
    );
    assert_rejected(&f, "a 5000-digit number");
}

#[test]
fn a_one_megabyte_file_is_rejected_quickly() {
    let d = scratch("mega");
    let mut s =
        String::from("name: X, sample_time: 0.01, states: [x1], input: u, plant: { dot(x1) = u");
    while s.len() < 1 << 20 {
        s.push_str(" + x1*x1");
    }
    s.push_str(" },");
    let start = std::time::Instant::now();
    assert_rejected(&write(&d, "mega.smc", &s), "a 1 MB expression");
    assert!(
        start.elapsed() < Duration::from_secs(120),
        "took {:?}",
        start.elapsed()
    );
}

#[test]
fn empty_directory_and_missing_files_are_rejected() {
    let d = scratch("files");
    assert_rejected(&write(&d, "empty.smc", ""), "an empty file");
    assert_rejected(&d.display().to_string(), "a directory");
    assert_rejected(
        &d.join("missing.smc").display().to_string(),
        "a missing file",
    );
    let r = smc(&["check", &d.display().to_string()]);
    assert_eq!(r.code, 2);
    assert!(r.err.contains("directory"), "{}", r.err);
}

#[test]
fn hostile_options_are_rejected() {
    let f = common::chain3();
    for t in ["NaN", "-1", "0", "1e300", "inf"] {
        let r = smc(&["sim", &f, "--t-end", t]);
        assert_ne!(r.code, 0, "--t-end {t} accepted");
        assert_ne!(r.code, 101);
        assert!(r.err.contains("error"), "--t-end {t}: {}", r.err);
    }
    for args in [
        &["gen", f.as_str(), "--scalar", "f16"][..],
        &["frobnicate"],
        &[],
        &["check"],
    ] {
        let r = smc(args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.err);
    }
}

#[test]
fn the_built_binary_reports_errors_with_exit_codes() {
    // CARGO_BIN_EXE_smc is only set for the binary's own package: use the built one if present.
    let bin = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/debug/smc");
    if !bin.exists() {
        eprintln!(
            "skipped: {} not built (cargo build -p smc-dsl --features cli)",
            bin.display()
        );
        return;
    }
    let d = scratch("binary");
    let out = std::process::Command::new(&bin)
        .arg("check")
        .arg(d.join("missing.smc"))
        .output()
        .expect("spawn smc");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read"));
    let out = std::process::Command::new(&bin)
        .arg("check")
        .arg(common::chain3())
        .output()
        .expect("spawn smc");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The robot form through every command: cut at many points, characters swapped, and hostile
/// `simulate:` values (a blow-up, the run-length limit) give an exit code and a message, never
/// the internal error 101.
#[test]
fn robot_descriptions_cut_mutated_and_hostile_never_crash() {
    let f = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/cli_fixtures/arm_gain_shaped.smc"
    );
    let base = std::fs::read_to_string(f)
        .expect("fixture")
        .replace("t_end: 5", "t_end: 0.02");
    let d = scratch("robot-hostile");
    let mut variants: Vec<String> = Vec::new();
    let chars: Vec<char> = base.chars().collect();
    for k in 1..24 {
        let cut = chars.len() * k / 24;
        variants.push(chars[..cut].iter().collect());
        let mut swapped = chars.clone();
        swapped[cut] = ['}', ',', '[', '-', '0', 'q'][k % 6];
        variants.push(swapped.into_iter().collect());
    }
    variants.push(base.replace("q0: [deg(30), deg(120)]", "q0: [1e300, -1e300]"));
    variants.push(base.replace("t_end: 0.02", "t_end: 1e6"));
    variants.push(base.replace("saturation: [300, 300]", "saturation: [0, 0]"));
    variants.push(base.replace("T1: [0.1, 0.1]", "T1: [1e-300, 0.1]"));
    for (i, src) in variants.iter().enumerate() {
        let file = write(&d, &format!("v{i}.smc"), src);
        for cmd in ["check", "gen", "sim"] {
            let r = smc_within(&[cmd, &file], Duration::from_secs(120));
            assert_ne!(r.code, 101, "`smc {cmd}` on variant {i}: {}", r.err);
            if r.code != 0 {
                assert!(
                    r.err.contains("error"),
                    "`smc {cmd}` on variant {i}: {}",
                    r.err
                );
            }
        }
    }
}

/// The multi-input paths (`step_vec`, `plant_vec`, the scheduled-P lookup, the (n, m) dispatch):
/// both multi-input fixtures cut, mutated and given hostile `simulate:` values.
#[test]
fn multi_input_descriptions_cut_mutated_and_hostile_never_crash() {
    let d = scratch("mimo-hostile");
    for (fixture, t_end, x0, bad_x0) in [
        (
            "integral_mimo",
            "t_end: 20",
            "x0: [0.5, -0.5, 0.3]",
            ["x0: [0.5, -0.5]", "x0: [1e300, -1e300, 1e300]"],
        ),
        (
            "hinf_ex2",
            "t_end: 30",
            "x0: [0.5, 0.5, 0.2, 0.2]",
            ["x0: [0.5, 0.5, 0.2, 0.2, 0]", "x0: [1e300, 0.5, 0.2, 0.2]"],
        ),
    ] {
        let path = format!(
            "{}/tests/cli_fixtures/{fixture}.smc",
            env!("CARGO_MANIFEST_DIR")
        );
        let base = std::fs::read_to_string(path)
            .expect("fixture")
            .replace(t_end, "t_end: 0.02");
        let mut variants: Vec<String> = Vec::new();
        let chars: Vec<char> = base.chars().collect();
        for k in 1..16 {
            let cut = chars.len() * k / 16;
            variants.push(chars[..cut].iter().collect());
            let mut swapped = chars.clone();
            swapped[cut] = ['}', ',', '[', '-', '0', 'u'][k % 6];
            variants.push(swapped.into_iter().collect());
        }
        for bad in bad_x0 {
            variants.push(base.replace(x0, bad));
        }
        variants.push(base.replace("t_end: 0.02", "t_end: 1e6"));
        variants.push(base.replace("substeps: 4", "substeps: 0"));
        // a truth that divides by zero, and one input the plant no longer reads
        variants.push(base.replace("0.2*cos(x2)", "1/(x2 - x2)"));
        variants.push(base.replace("0.2*cos(x12)", "1/(x12 - x12)"));
        variants.push(base.replace("inputs: [u1, u2]", "inputs: [u1, u2, u3]"));
        for (i, src) in variants.iter().enumerate() {
            let file = write(&d, &format!("{fixture}_v{i}.smc"), src);
            for cmd in ["check", "gen", "sim"] {
                let r = smc_within(&[cmd, &file], Duration::from_secs(120));
                assert_ne!(
                    r.code, 101,
                    "`smc {cmd}` on {fixture} variant {i}: {}",
                    r.err
                );
                if r.code != 0 {
                    assert!(
                        r.err.contains("error"),
                        "`smc {cmd}` on {fixture} variant {i}: {}",
                        r.err
                    );
                }
            }
        }
        // the wrong-length x0 is a spanned compile error that names it; the 1e300 state is a
        // blow-up (exit 1) that says so on stderr
        let f = write(
            &d,
            &format!("{fixture}_short.smc"),
            base.replace(x0, bad_x0[0]),
        );
        let r = smc(&["sim", &f]);
        assert!(
            r.code == 1 && r.err.contains("`x0` is a list of") && r.err.contains(" --> "),
            "{fixture}: {}",
            r.err
        );
        let f = write(
            &d,
            &format!("{fixture}_huge.smc"),
            base.replace(x0, bad_x0[1]),
        );
        let r = smc(&["sim", &f]);
        // integral: e1 = 1e300 faults every sample (u = 0) and the 20 samples stay finite;
        // Example 2: x11 = 1e300 overflows the truth (x11² → ∞) and the run stops
        assert!(
            (r.code == 0 && r.out.contains("fault samples              20"))
                || (r.code == 1 && r.err.contains("error: simulating")),
            "{fixture}: {} {}",
            r.out,
            r.err
        );
    }
}

/// A truth that blows up exits 1 and says so on stderr (single-input path as the multi-input one).
#[test]
fn a_blow_up_is_reported_on_stderr() {
    let d = scratch("blow-up");
    let src = std::fs::read_to_string(common::chain3())
        .expect("fixture")
        .replace("w: 2*sin(3*t)", "w: 1/(p - p)");
    let f = write(&d, "blow.smc", src);
    let r = smc(&["sim", &f, "--t-end", "0.01"]);
    assert_eq!(r.code, 1, "{}", r.out);
    assert!(
        r.out.contains("the state became non-finite at t = 0")
            && r.err
                .contains("error: simulating Chain3: the state became non-finite"),
        "{} {}",
        r.out,
        r.err
    );
}

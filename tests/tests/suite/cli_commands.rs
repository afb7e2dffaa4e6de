//! `smc check`, `smc gen` and `smc sim` on a chapter 6 description and on a hand-written
//! three-state chain (nothing in the CLI is specific to the shipped examples), diagnostics
//! rendered like rustc's, and the same messages as the macro for every error class tried.

use crate::cli_common as common;
use common::{chain3, scratch, smc, write};
use smc_examples::ch6;

fn ch6_file(test: &str) -> (std::path::PathBuf, String) {
    let d = scratch(test);
    let f = write(&d, "case1_new.smc", ch6::Case1New::SOURCE);
    (d, f)
}

#[test]
fn check_prints_the_report_for_both_files() {
    let (_d, f) = ch6_file("check");
    let r = smc(&["check", &f]);
    assert_eq!(r.code, 0, "{}", r.err);
    assert!(
        r.out.contains("Case1New") && r.out.contains("prop6.1.P1") && r.out.contains("[pass]"),
        "{}",
        r.out
    );
    let r = smc(&["check", &chain3()]);
    assert_eq!(r.code, 0, "{}", r.err);
    // σ = e3 + 11 e2 + 6 e1 from `hurwitz [6, 11]`, on states p, v, a
    assert!(
        r.out.contains("Chain3") && r.out.contains("sigma = ") && r.out.contains("11*v"),
        "{}",
        r.out
    );
    // b ∈ [1.5, 2.5] enters β over the box (issue 13 item 3): an interval check, not a warning
    assert!(
        r.out.contains("[pass] reaching.gain") && r.out.contains("parameter box"),
        "{}",
        r.out
    );
}

#[test]
fn check_json_is_the_report() {
    let r = smc(&["check", &chain3(), "--json"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let v: serde_json::Value = serde_json::from_str(&r.out).expect("JSON");
    assert_eq!(v["ok"], true);
    assert_eq!(v["report"]["name"], "Chain3");
    let checks = v["report"]["checks"].as_array().expect("checks");
    let gain = checks
        .iter()
        .find(|c| c["id"] == "reaching.gain")
        .expect("reaching.gain");
    // β = 33.59 over the domain × b ∈ [1.5, 2.5] (3 from |w| alone at the nominal b), k = β + ε
    let (lhs, rhs) = (gain["lhs"].as_f64().unwrap(), gain["rhs"].as_f64().unwrap());
    assert!(
        (rhs - 33.5887).abs() < 1e-3 && (lhs - rhs - 0.5).abs() < 1e-9,
        "{gain}"
    );
    assert_eq!(
        (gain["pass"].as_bool(), gain["kind"].as_str()),
        (Some(true), Some("interval"))
    );
}

#[test]
fn a_failing_hard_condition_exits_1_with_the_table_and_the_numbers() {
    let d = scratch("fail");
    let src = std::fs::read_to_string(chain3())
        .expect("fixture")
        .replace("eps: 0.5", "k: 2.5");
    let f = write(&d, "weak.smc", src);
    let r = smc(&["check", &f]);
    assert_eq!(r.code, 1);
    assert!(r.out.contains("[FAIL] reaching.gain"), "{}", r.out);
    assert!(
        r.err.contains("design condition `reaching.gain`")
            && r.err.contains("lhs = 2.5, rhs = 33.58"),
        "{}",
        r.err
    );
    assert!(r.err.contains(&format!(" --> {f}:12:")), "{}", r.err);
    let j = smc(&["check", &f, "--json"]);
    assert_eq!(j.code, 1);
    let v: serde_json::Value = serde_json::from_str(&j.out).expect("JSON");
    assert_eq!(
        (v["ok"].as_bool(), v["hard_checks_pass"].as_bool()),
        (Some(false), Some(false))
    );
    assert_eq!(v["diagnostics"][0]["line"], 12);
}

#[test]
fn diagnostics_render_like_rustc() {
    let d = scratch("diag");
    let f = write(
        &d,
        "bad.smc",
        "name: X,\nsample_time: 0.02,\nstates: [x1],\ninput: u,\nplant: { dot(x1) = u + foo },\n",
    );
    let r = smc(&["check", &f]);
    assert_eq!(r.code, 1);
    let expected = format!(
        "error: unknown name `foo` in the plant; declare it (in `states`, `params`, `uncertainty` …) or use one of: t, x1, u\n --> {f}:5:24\n  |\n5 | plant: {{ dot(x1) = u + foo }},\n  |                        ^^^\n"
    );
    assert!(
        r.err.contains(&expected),
        "got:\n{}\nexpected:\n{expected}",
        r.err
    );
    assert!(r.err.contains("could not compile"), "{}", r.err);
}

#[test]
fn every_error_class_tried_has_the_macro_message() {
    let base = std::fs::read_to_string(chain3()).expect("fixture");
    let variants = [
        base.replace("sample_time: 0.001,", ""),
        base.replace("dot(p) = v", "dot(p) = a"),
        base.replace("b*(u + w)", "b*u*u + w"),
        base.replace("hurwitz [6, 11]", "sigma = e1 + e2"),
        base.replace("hurwitz [6, 11]", "hurwitz [-6, 11]"),
        base.replace("classic", "magic"),
        base.replace("b = 2 in [1.5, 2.5]", "b = 3 in [1.5, 2.5]"),
        base.replace("alpha: 0.05", "alpha: -1"),
        base.replace("eps: 0.5", "eps: 0.5, k: 3"),
        base.replace("|w| <= 3", "|w| <= zz"),
        base.replace("w: 2*sin(3*t)", "w: 2*sin(3*t, 1)"),
        base.replace("states: [p, v, a]", "states: [p, v, p]"),
        base.replace("0.001", "1e400"),
        base.replace("name: Chain3", "name: 3"),
    ];
    let d = scratch("classes");
    for (i, src) in variants.iter().enumerate() {
        let Err(e) = smc_dsl::compile_str(src, smc_dsl::CodegenOptions::default()) else {
            panic!("variant {i} compiled: the test no longer exercises an error");
        };
        let f = write(&d, &format!("v{i}.smc"), src);
        let r = smc(&["check", &f]);
        assert_eq!(r.code, 1, "variant {i}: {}", r.err);
        for m in e.into_iter() {
            assert!(
                r.err.contains(&format!("error: {m}\n")),
                "variant {i}: `{m}` missing from\n{}",
                r.err
            );
        }
    }
}

#[test]
fn gen_writes_code_that_parses_and_needs_only_smc_runtime() {
    let (d, f) = ch6_file("gen");
    for (file, scalar, name) in [
        (f.as_str(), "f32", "Case1New"),
        (chain3().as_str(), "f64", "Chain3"),
    ] {
        let out = d.join(format!("{name}.rs"));
        let r = smc(&[
            "gen",
            file,
            "-o",
            &out.display().to_string(),
            "--scalar",
            scalar,
        ]);
        assert_eq!(r.code, 0, "{}", r.err);
        let code = std::fs::read_to_string(&out).expect("written");
        assert!(
            code.starts_with("// @generated by smc")
                && code.contains("needs only the `smc-runtime`"),
            "{code}"
        );
        let parsed = syn::parse_file(&code).expect("the generated file parses");
        assert!(parsed.items.len() >= 3);
        assert!(
            code.contains(&format!("pub struct {name}"))
                && code.contains(&format!("pub fn step(&mut self, t: {scalar}")),
            "{code}"
        );
        assert!(
            !code.contains("smc_dsl") && !code.contains("std::"),
            "{code}"
        );
    }
    // without -o the code goes to stdout
    let r = smc(&["gen", &f]);
    assert_eq!(r.code, 0);
    syn::parse_file(&r.out).expect("stdout parses");
}

#[test]
fn sim_prints_metrics_and_writes_svg() {
    let (d, f) = ch6_file("sim");
    let svg = d.join("case1.svg");
    let r = smc(&["sim", &f, "--svg", &svg.display().to_string()]);
    assert_eq!(r.code, 0, "{}", r.err);
    assert!(
        r.out.contains("reaching time")
            && r.out.contains("chattering index")
            && r.out.contains("|σ| ≤ 0.1"),
        "{}",
        r.out
    );
    let s = std::fs::read_to_string(&svg).expect("svg written");
    assert!(
        s.starts_with("<svg")
            && s.matches("<polyline").count() == 2
            && s.trim_end().ends_with("</svg>")
    );

    let r = smc(&["sim", &f, "--json"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let v: serde_json::Value = serde_json::from_str(&r.out).expect("JSON");
    assert_eq!(v["samples"], 500);
    let m = &v["metrics"];
    // §6.4 case 1: the new interpolation keeps |σ| ≤ α = 0.1 after reaching
    let tr = m["reaching_time"].as_f64().expect("reaches the band");
    assert!(tr > 0.0 && tr < 5.0, "{tr}");
    assert!(m["max_abs_sigma_after_reach"].as_f64().expect("max") <= 0.1);
    assert!(m["rms_error_after_reach"].as_f64().expect("rms") < 0.05);
    assert!(m["chattering_index"].as_f64().expect("tv") > 0.0);

    let r = smc(&["sim", &chain3(), "--json", "--t-end", "4"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let v: serde_json::Value = serde_json::from_str(&r.out).expect("JSON");
    assert_eq!(v["samples"], 4000);
    assert_eq!(v["surge_time"], 2.5);
    assert_eq!(v["band"], 0.05);
    assert!(
        v["metrics"]["reaching_time"].as_f64().is_some(),
        "{}",
        r.out
    );
    assert!(
        v["metrics"]["recovery_time"].as_f64().is_some(),
        "{}",
        r.out
    );
}

#[test]
fn sim_without_simulate_entry_says_what_to_add() {
    let d = scratch("nosim");
    let src = std::fs::read_to_string(chain3()).expect("fixture");
    let src = &src[..src.find("simulate:").expect("has simulate")];
    let f = write(&d, "nosim.smc", src);
    let r = smc(&["sim", &f]);
    assert_eq!(r.code, 1);
    assert!(r.err.contains("simulate"), "{}", r.err);
}

#[test]
fn builder_writes_modules_and_reports_rendered_errors() {
    let d = scratch("builder");
    let good = write(
        &d,
        "chain3.smc",
        std::fs::read_to_string(chain3()).expect("fixture"),
    );
    let written = smc_dsl::build::Builder::new()
        .scalar(smc_dsl::Scalar::F32)
        .out_dir(&d)
        .emit_rerun_if_changed(false)
        .compile(&[&good])
        .expect("compiles");
    assert_eq!(written, vec![d.join("chain3.rs")]);
    let code = std::fs::read_to_string(&written[0]).expect("written");
    assert!(syn::parse_file(&code).is_ok() && code.contains("t: f32"));
    let default_scalar = smc_dsl::build::compile_file(&good).expect("compiles");
    assert!(default_scalar.contains("t: f64"));
    let bad = write(&d, "bad.smc", "name: X, sample_time: -1,");
    let e = smc_dsl::build::Builder::new()
        .out_dir(&d)
        .emit_rerun_if_changed(false)
        .compile(&[&good, &bad])
        .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("error: ") && text.contains(&format!(" --> {bad}:1:")) && text.contains('^'),
        "{text}"
    );
    assert!(matches!(
        smc_dsl::build::compile_file(d.join("missing.smc")),
        Err(smc_dsl::build::BuildError::Read { .. })
    ));
}

/// The shipped `.smc` descriptions check, generate and simulate.
#[test]
fn shipped_descriptions_work_with_every_command() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/smc");
    for f in [
        "vdp_filtering.smc",
        "ch6_case1_new.smc",
        "pendulum_super_twisting.smc",
        "servo_unmodelled.smc",
    ] {
        let path = format!("{dir}/{f}");
        for cmd in ["check", "gen", "sim"] {
            let (mut out, mut err) = (Vec::new(), Vec::new());
            let code = smc_dsl::cli::run(["smc", cmd, path.as_str()], &mut out, &mut err);
            assert_eq!(code, 0, "smc {cmd} {f}: {}", String::from_utf8_lossy(&err));
        }
    }
}

/// Chapter 9 through the CLI: `smc check` prints the frequency-domain checks with their numbers,
/// `smc sim` integrates the declared unmodelled dynamics (the fifth-order truth at the worst
/// vertex) and stays inside the precision bound, with no oscillation left.
#[test]
fn unmodelled_dynamics_are_checked_and_simulated() {
    let f = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/smc/servo_unmodelled.smc"
    );
    let r = smc(&["check", f]);
    assert_eq!(r.code, 0, "{}", r.err);
    for needle in [
        "[pass] unmodelled.stable",
        "[pass] thm9.1",
        "limit_cycle.gamma_upper",
        "limit_cycle.helper.alpha",
        "D2(s) = (125*s^2 + 13100*s + 75000)",
    ] {
        assert!(r.out.contains(needle), "{needle}: {}", r.out);
    }
    let r = smc(&["sim", f]);
    assert_eq!(r.code, 0, "{}", r.err);
    assert!(r.out.contains("completed"), "{}", r.out);
    // after reaching, |σ| stays inside the helper's α ≈ 0.73 (a limit cycle would leave it:
    // amplitude ≥ 0.4 on top of the reaching transient)
    let after = r
        .out
        .lines()
        .find(|l| l.contains("max |σ| after reaching"))
        .and_then(|l| l.split_whitespace().last())
        .and_then(|v| v.parse::<f64>().ok())
        .expect("max |σ| after reaching");
    assert!(after < 0.7327, "{}", r.out);
}

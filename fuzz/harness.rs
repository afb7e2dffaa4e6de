//! What the fuzz targets check, shared by `fuzz/fuzz_targets/*.rs` and the corpus replay in
//! `tests/tests/suite/fuzz_corpus.rs` (both include this file with `#[path]`), so the replay
//! runs exactly the fuzzed functions.
//!
//! Each function returns `Err(why)` when an input breaks a promise that is not a panic (an
//! error without a message, a macro expansion that is not Rust, an internal-error exit code);
//! a panic propagates (libFuzzer aborts on it, the replay catches it).
#![allow(dead_code)]

use std::io::Write as _;
use std::path::Path;

/// The parser + compiler target: `compile_str` on the text, and `expand` on its tokens, whose
/// output (the controller, or `compile_error!` plus a stub) must parse as a Rust file.
pub fn compile_text(src: &str) -> Result<(), String> {
    let r = match smc_dsl::compile_str(src, smc_dsl::CodegenOptions::default()) {
        Ok(c) => {
            // what `smc gen` and the build script print: the code must be a Rust file
            smc_dsl::format_code(&c.code)
                .map(drop)
                .map_err(|e| format!("compile_str produced code that is not a file: {e}"))
        }
        Err(e) => messages_present(&e, "compile_str"),
    };
    let r = r.and_then(|()| match src.parse::<proc_macro2::TokenStream>() {
        Err(_) => Ok(()),
        Ok(tokens) => syn::parse2::<syn::File>(smc_dsl::expand(tokens))
            .map(drop)
            .map_err(|e| format!("expand produced tokens that are not a file: {e}")),
    });
    // proc-macro2's span locations keep every parsed text in a thread-local source map that only
    // grows (and its u32 positions would overflow after 4 GiB of input); no span outlives this
    // call, so drop them.
    proc_macro2::extra::invalidate_current_thread_spans();
    r
}

/// The front-end target: `lower_str` (tokenize, parse, lower; no design). Cheap enough for
/// millions of executions, so the fuzzer explores the grammar far deeper than `compile_text`
/// (whose design and codegen cost milliseconds) can.
pub fn parse_text(src: &str) -> Result<(), String> {
    let r = match smc_dsl::lower_str(src) {
        Ok(_) => Ok(()),
        Err(e) => messages_present(&e, "lower_str"),
    };
    proc_macro2::extra::invalidate_current_thread_spans();
    r
}

fn messages_present(e: &syn::Error, what: &str) -> Result<(), String> {
    if e.clone()
        .into_iter()
        .any(|m| m.to_string().trim().is_empty())
    {
        return Err(format!("{what} returned an error with an empty message"));
    }
    Ok(())
}

/// RK4 steps a fuzzed `smc sim` may take: `--t-end` is cut to this many steps (samples ×
/// substeps) so one input runs in milliseconds; the CLI's own limits (10⁶ samples, 10⁷ steps)
/// allow runs of seconds, which would drown the fuzzer, not find a bug.
pub const SIM_STEPS: f64 = 2000.0;

/// The CLI target: `smc check`, `smc check --json`, `smc gen` and `smc sim` (shortened, see
/// [`SIM_STEPS`]) on `src` written to `file`, through `smc_dsl::cli::run` as the binary does.
/// Exit code 101 (a caught panic: a compiler bug) and a failing exit without a message are
/// errors; so is a successful `gen` that printed nothing.
pub fn cli_text(src: &str, file: &Path) -> Result<(), String> {
    std::fs::File::create(file)
        .and_then(|mut f| f.write_all(src.as_bytes()))
        .map_err(|e| format!("cannot write the scratch file {}: {e}", file.display()))?;
    let path = file.display().to_string();
    smc(&["check", &path])?;
    smc(&["check", "--json", &path])?;
    let (_, out) = smc(&["gen", &path])?;
    if let Some(out) = out {
        if out.trim().is_empty() {
            return Err("`smc gen` succeeded and printed nothing".into());
        }
    }
    if let Some(t_end) = short_t_end(src) {
        smc(&["sim", "--json", &format!("--t-end={t_end}"), &path])?;
    }
    Ok(())
}

/// The `--t-end` of a fuzzed `smc sim`: the description's own `t_end`, cut to [`SIM_STEPS`]
/// RK4 steps. `None` (no `sim`) when the description does not compile, has no `simulate:`, or
/// takes more than [`SIM_STEPS`] substeps per sample; an end time the CLI itself rejects
/// (non-finite, not positive) is passed on as written, to test that rejection.
fn short_t_end(src: &str) -> Option<String> {
    let c = smc_dsl::compile_str(src, smc_dsl::CodegenOptions::default()).ok();
    proc_macro2::extra::invalidate_current_thread_spans();
    let model = c?.model;
    let spec = model.simulate?;
    let substeps = f64::from(spec.substeps.max(1));
    let samples = (SIM_STEPS / substeps).floor();
    if samples < 1.0 {
        return None;
    }
    let ts = model.sample_time;
    let t_end = if spec.t_end.is_finite() && spec.t_end > 0.0 && ts.is_finite() && ts > 0.0 {
        spec.t_end.min(samples * ts)
    } else {
        spec.t_end
    };
    Some(format!("{t_end:e}"))
}

/// Run `smc <args>` in-process: `Ok((code, stdout if the code is 0))`, or why the run broke a
/// promise. A failing exit must say why on stderr, or on stdout for `smc check --json` (whose
/// diagnostics and failed checks are in the JSON) and `smc check` (a failed hard check is a row
/// of the report table).
fn smc(args: &[&str]) -> Result<(i32, Option<String>), String> {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let argv = std::iter::once("smc").chain(args.iter().copied());
    let code = smc_dsl::cli::run(argv, &mut out, &mut err);
    let (out, err) = (String::from_utf8_lossy(&out), String::from_utf8_lossy(&err));
    let said = !err.trim().is_empty() || (args[0] == "check" && !out.trim().is_empty());
    match code {
        0 => Ok((0, Some(out.into_owned()))),
        101 => Err(format!("`smc {}` panicked: {err}", args.join(" "))),
        _ if !said => Err(format!(
            "`smc {}` exited {code} without a message",
            args.join(" ")
        )),
        _ => Ok((code, None)),
    }
}

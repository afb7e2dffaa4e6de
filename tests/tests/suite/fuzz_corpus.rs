//! The fuzzers' minimised corpus (`fuzz/corpus/<target>/`, issue 13) replayed through the
//! functions the targets call (`fuzz/harness.rs`, included here): every input the fuzzers kept,
//! crash reproductions among them, must still compile or fail with messages, never panic.

#[path = "../../../fuzz/harness.rs"]
mod harness;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

fn corpus(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("the corpus {} is missing: {e}", dir.display()))
        .map(|e| e.expect("a corpus entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "the corpus {} is empty", dir.display());
    files
}

/// Run `f` on every UTF-8 input of `target`'s corpus (the targets skip other bytes too); collect
/// every failure with its file name.
fn replay(target: &str, f: impl Fn(&str) -> Result<(), String>) {
    let mut failures = Vec::new();
    for file in corpus(target) {
        let bytes = std::fs::read(&file).expect("a readable corpus file");
        let Ok(src) = std::str::from_utf8(&bytes) else {
            continue;
        };
        let why = match catch_unwind(AssertUnwindSafe(|| f(src))) {
            Ok(Ok(())) => continue,
            Ok(Err(why)) => why,
            Err(p) => format!(
                "panicked: {}",
                p.downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| p.downcast_ref::<String>().cloned())
                    .unwrap_or_default()
            ),
        };
        failures.push(format!("{}: {why}", file.display()));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_compile_corpus_compiles_or_fails_with_messages() {
    replay("compile", harness::compile_text);
}

#[test]
fn the_cli_corpus_runs_check_gen_sim_without_a_panic() {
    let dir = std::env::temp_dir().join(format!("smc-fuzz-corpus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let file = dir.join("input.smc");
    replay("cli", |src| harness::cli_text(src, &file));
}

#[test]
fn the_parse_corpus_lowers_or_fails_with_messages() {
    replay("parse", harness::parse_text);
}

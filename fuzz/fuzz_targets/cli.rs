//! Bytes → UTF-8 text → a `.smc` file → `smc check`, `smc check --json`, `smc gen`, `smc sim`
//! through `smc_dsl::cli::run` (see `harness.rs`).
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    // `smc` reads only UTF-8 files: other bytes take the read-error path, which
    // `cli_hostile.rs` covers
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let file = std::env::temp_dir().join(format!("smc-fuzz-cli-{}.smc", std::process::id()));
    if let Err(why) = harness::cli_text(src, &file) {
        panic!("{why}");
    }
});

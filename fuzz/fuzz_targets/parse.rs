//! Bytes → UTF-8 text → `smc_dsl::lower_str`: the front end alone (see `harness.rs`).
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    // the grammar is text: other bytes are rejected by the caller (`smc`, rustc) before us
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(why) = harness::parse_text(src) {
        panic!("{why}");
    }
});

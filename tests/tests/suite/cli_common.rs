//! Helpers shared by the CLI tests: run `smc_dsl::cli::run` in-process with a time limit.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

/// What a CLI run printed.
pub struct Run {
    pub code: i32,
    pub out: String,
    pub err: String,
}

/// Run `smc <args>` in-process; fails the test if it takes longer than `limit`.
pub fn smc_within(args: &[&str], limit: Duration) -> Run {
    let mut argv = vec!["smc".to_string()];
    argv.extend(args.iter().map(|s| s.to_string()));
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = smc_dsl::cli::run(argv, &mut out, &mut err);
        let _ = tx.send(Run {
            code,
            out: String::from_utf8_lossy(&out).into_owned(),
            err: String::from_utf8_lossy(&err).into_owned(),
        });
    });
    rx.recv_timeout(limit)
        .unwrap_or_else(|_| panic!("`smc {}` did not finish within {limit:?}", args.join(" ")))
}

/// Run with the default limit of 60 s.
pub fn smc(args: &[&str]) -> Run {
    smc_within(args, Duration::from_secs(60))
}

/// A fresh scratch directory for one test.
pub fn scratch(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("smc-cli-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// Write `contents` to `dir/name` and return the path as a string.
pub fn write(dir: &std::path::Path, name: &str, contents: impl AsRef<[u8]>) -> String {
    let p = dir.join(name);
    std::fs::write(&p, contents).expect("write fixture");
    p.display().to_string()
}

/// The hand-written three-state chain fixture.
pub fn chain3() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cli_fixtures/chain3.smc").to_string()
}

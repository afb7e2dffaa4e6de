//! Generates the controllers of `controllers/*.smc` into `OUT_DIR`, the way a firmware crate
//! would: the toolkit runs here, the firmware itself depends only on `smc-runtime`.
fn main() {
    println!("cargo:rerun-if-changed=controllers");
    let mut files: Vec<std::path::PathBuf> = match std::fs::read_dir("controllers") {
        Ok(dir) => dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "smc"))
            .collect(),
        Err(e) => {
            eprintln!("error: cannot list `controllers/`: {e}");
            std::process::exit(1);
        }
    };
    files.sort();
    if let Err(e) = smc_dsl::build::Builder::new().compile(&files) {
        // rustc-style diagnostics with file:line:col, then a clean failure instead of a panic
        eprintln!("{e}");
        std::process::exit(1);
    }
}

//! The `smc` command line: `check`, `gen` and `sim` on `.smc` files (see `smc_dsl::cli`).
fn main() {
    let code = smc_dsl::cli::run(
        std::env::args_os(),
        &mut std::io::stdout(),
        &mut std::io::stderr(),
    );
    std::process::exit(code);
}

//! Design time of each chapter-4 controller as the macro spends it: `smc_dsl::compile_str` on the
//! description (parse → IR → design with the LMI → codegen), and the LMI solver's share (the
//! `solver_seconds` the design records). Run: `cargo run --example ch4_expansion` (debug build, as
//! the proc macro runs, with dependencies at opt-level 2) or with `--release`.
fn main() {
    let all = smc_examples::ch4::SOURCES
        .iter()
        .chain(smc_examples::ch4::mimo::SOURCES);
    for &(name, src) in all {
        let reps = 5;
        let mut best = f64::INFINITY;
        let mut lmi = 0.0;
        for _ in 0..reps {
            let t0 = std::time::Instant::now();
            let c = smc_dsl::compile_str(src, smc_dsl::CodegenOptions::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let dt = t0.elapsed().as_secs_f64();
            if dt < best {
                best = dt;
                lmi = match &c.design.detail {
                    smc_dsl::Design::Integral(d) => d.solver_seconds,
                    _ => 0.0,
                };
            }
        }
        println!(
            "{name:<14} expansion {:>8.2} ms, LMI solver {:>7.2} ms ({:.0} %)",
            best * 1e3,
            lmi * 1e3,
            100.0 * lmi / best
        );
    }
}

//! Design time of each chapter-3 controller as the macro spends it: `smc_dsl::compile_str` on the
//! description (parse → IR → cascade extraction → design → codegen), and the numerical share
//! (`solver_seconds`: the λmax(C1C1ᵀ) bound and the CARE for a static P; the grid solve and the
//! interval certification for the scheduled P̂(x11) of Example 2). Run:
//! `cargo run --release --example ch3_expansion` (or without `--release`: the macro's own build).
fn main() {
    for &(name, src) in smc_examples::ch3::SOURCES {
        let reps = 5;
        let mut best = f64::INFINITY;
        let mut solver = 0.0;
        for _ in 0..reps {
            let t0 = std::time::Instant::now();
            let c = smc_dsl::compile_str(src, smc_dsl::CodegenOptions::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let dt = t0.elapsed().as_secs_f64();
            if dt < best {
                best = dt;
                solver = match &c.design.detail {
                    smc_dsl::Design::Hinf(d) => d.solver_seconds,
                    _ => 0.0,
                };
            }
        }
        println!(
            "{name:<14} expansion {:>8.2} ms, solver/certification {:>7.2} ms ({:.0} %)",
            best * 1e3,
            solver * 1e3,
            100.0 * solver / best
        );
    }
}

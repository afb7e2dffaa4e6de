//! Prints the CAREX table of the README (section "Numerics"): every case of the
//! collection (as scipy's test suite poses it), scipy's residual, smc's
//! status, residual, method, distance to scipy's X and the solve time.
//!
//! `cargo run --release -p solvers --example carex_table [-- case ...]`

#[path = "../tests/fixtures/carex/load.rs"]
mod load;

use solvers::riccati::solve_care;
use std::time::Instant;

fn main() {
    let only: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    println!("| case | CAREX | n | scipy residual | scipy | smc status | smc residual | method | ‖X−X_scipy‖/‖X_scipy‖ | max Re λ(A−SX) | time |");
    println!("|---:|---:|---:|---:|---|---|---:|---|---:|---:|---:|");
    for k in 0..load::FILES.len() {
        if !only.is_empty() && !only.contains(&k) {
            continue;
        }
        let c = load::case(k);
        let scipy_res = c
            .scipy_x
            .as_ref()
            .map_or(c.scipy_residual, |x| load::relative_residual(&c, x));
        // best of a few runs for the small cases, one for the large
        let reps = if c.a.nrows() > 100 { 1 } else { 5 };
        let verbose = std::env::var_os("CAREX_VERBOSE").is_some();
        let mut best = f64::INFINITY;
        let mut sol = None;
        for _ in 0..reps {
            let t = Instant::now();
            let s = solve_care(&c.a, &c.s, &c.q).expect("valid input");
            best = best.min(t.elapsed().as_secs_f64());
            sol = Some(s);
        }
        let sol = sol.expect("one run");
        if verbose {
            eprintln!(
                "case {k}: sign iterations {}, refinement steps {}, basis rcond {:.1e}, asymmetry {:.1e}, balanced {}",
                sol.sign_iterations, sol.refinement_steps, sol.basis_rcond, sol.asymmetry, sol.balanced
            );
        }
        let dist = c
            .scipy_x
            .as_ref()
            .map(|x| format!("{:.1e}", (&sol.x - x).norm() / x.norm()))
            .unwrap_or_else(|| "–".into());
        let max_re = sol
            .closed_loop_eigenvalues
            .iter()
            .map(|z| z.re)
            .fold(f64::NAN, f64::max);
        let time = if best < 1e-3 {
            format!("{:.0} µs", best * 1e6)
        } else {
            format!("{:.1} ms", best * 1e3)
        };
        println!(
            "| {k} | {} | {} | {:.1e} | {} | {:?} | {:.1e} | {:?} | {dist} | {max_re:.2e} | {time} |",
            k + 1,
            c.a.nrows(),
            scipy_res,
            c.scipy_known_failure
                .as_deref()
                .map_or("solved", |_| "known failure"),
            sol.status,
            sol.residual,
            sol.method,
        );
    }
}

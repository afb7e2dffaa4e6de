//! Dev aid: solves the care.json fixture problems many times (for
//! `valgrind --tool=callgrind`) and prints iteration counts and accuracy.
//!
//! `cargo run --release -p solvers --example care_profile -- [n] [reps]`

use nalgebra::DMatrix;
use serde_json::Value;
use solvers::riccati::solve_care;

fn mat(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .map(|r| {
            r.iter()
                .map(|row| {
                    row.as_array()
                        .map(|x| x.iter().filter_map(Value::as_f64).collect())
                        .unwrap_or_default()
                })
                .collect()
        })
        .unwrap_or_default();
    DMatrix::from_fn(rows.len(), rows.first().map_or(0, Vec::len), |i, j| {
        rows[i][j]
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let only: Option<usize> = args.get(1).and_then(|s| s.parse().ok());
    let reps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let v: Value =
        serde_json::from_str(include_str!("../fixtures/care.json")).expect("fixture json");
    for case in v["cases"].as_array().into_iter().flatten() {
        let n = case["n"].as_u64().unwrap_or(0) as usize;
        if only.is_some_and(|m| m != n) {
            continue;
        }
        let (a, s, q, xref) = (
            mat(&case["a"]),
            mat(&case["s"]),
            mat(&case["q"]),
            mat(&case["x"]),
        );
        let t0 = std::time::Instant::now();
        let mut last = None;
        for _ in 0..reps {
            last = solve_care(&a, &s, &q).ok();
        }
        let dt = t0.elapsed().as_secs_f64() / reps as f64;
        if let Some(sol) = last {
            let err = (&sol.x - &xref).norm() / xref.norm();
            println!(
                "{:8} {:?} sign_it={} nk={} res={:.1e} err={:.1e} t={:.1}us",
                case["name"].as_str().unwrap_or("?"),
                sol.status,
                sol.sign_iterations,
                sol.refinement_steps,
                sol.residual,
                err,
                dt * 1e6
            );
        }
    }
}

//! CARE against scipy's `solve_continuous_are` (fixtures/care.json, made by
//! fixtures/make_care_fixtures.py): n = 2..20, LQR-type and indefinite H∞ `S`.

use nalgebra::DMatrix;
use serde_json::Value;
use solvers::riccati::{solve_care, CareStatus};

fn mat(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("num"))
                .collect()
        })
        .collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn cases() -> Vec<Value> {
    let text = include_str!("../../fixtures/care.json");
    let v: Value = serde_json::from_str(text).expect("json");
    v["cases"].as_array().expect("cases").clone()
}

#[test]
fn matches_scipy_on_all_fixtures() {
    let cases = cases();
    assert_eq!(cases.len(), 38, "fixture set changed");
    let mut kinds = (0, 0);
    for c in &cases {
        let name = c["name"].as_str().unwrap_or("?");
        let (a, s, q, xref) = (mat(&c["a"]), mat(&c["s"]), mat(&c["q"]), mat(&c["x"]));
        let sol = solve_care(&a, &s, &q).expect("valid input");
        assert_eq!(
            sol.status,
            CareStatus::Stabilising,
            "{name}: {:?}",
            sol.status
        );
        assert!(sol.residual <= 1e-10, "{name}: residual {:e}", sol.residual);
        let err = (&sol.x - &xref).norm() / xref.norm();
        assert!(err <= 1e-9, "{name}: relative distance to scipy {err:e}");
        assert_eq!(sol.x, sol.x.transpose(), "{name}: not symmetric");
        // closed loop eigenvalues are those of A − SX and all stable
        let n = a.nrows();
        assert_eq!(sol.closed_loop_eigenvalues.len(), n);
        let ac = &a - &s * &sol.x;
        let tr: f64 = sol.closed_loop_eigenvalues.iter().map(|z| z.re).sum();
        assert!(
            (tr - ac.trace()).abs() <= 1e-8 * (1.0 + ac.norm()),
            "{name}: eig sum {tr} vs trace {}",
            ac.trace()
        );
        assert!(sol.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
        match c["kind"].as_str() {
            Some("lqr") => kinds.0 += 1,
            Some("hinf") => {
                kinds.1 += 1;
                let ev = s.clone().symmetric_eigenvalues();
                assert!(ev.min() < 0.0 && ev.max() > 0.0, "{name}: S not indefinite");
            }
            other => panic!("unknown kind {other:?}"),
        }
    }
    assert_eq!(kinds, (19, 19));
}

//! The CAREX benchmark collection (Benner, Laub, Mehrmann, SPC 95_23) as
//! scipy's test suite poses it (`TestSolveContinuousAre.cases`, fixtures in
//! `tests/fixtures/carex/`, converted by `convert.py` there; S = B R⁻¹ Bᵀ).
//!
//! One test per case. Each asserts
//! - status `Stabilising` (every case, including scipy's known failures),
//! - relative residual ≤ max(scipy's, 10⁻¹²), scipy's residual recomputed
//!   here from its stored X with the same S and the same formula,
//! - `X` symmetric, every closed-loop eigenvalue in the open left half plane
//!   and their sum equal to trace(A − SX),
//! - where scipy's X is accurate (its residual ≤ 10⁻⁶), the relative distance
//!   to it: ≤ max(10⁻⁹, 100 × scipy's residual) (SPEC §6), wider only for
//!   the two cases whose closed loop is nearly marginal (the Riccati solution
//!   is then ill-conditioned, and both solutions have residuals ~10⁻¹⁶).

#[path = "../fixtures/carex/load.rs"]
mod load;

use solvers::riccati::{solve_care, CareMethod, CareStatus};

/// Why a case gets a wider distance bound than the default.
fn distance_bound(k: usize, scipy_residual: f64) -> f64 {
    match k {
        // Hamiltonian eigenvalues −3.8e-8 ± i from the axis (a nearly
        // defective pair): smc and scipy differ by 1.3e-8 with residuals
        // 2.4e-17 and 2.4e-17
        10 => 1e-6,
        // closed-loop pair at −5e-13 ± i: smc and scipy differ by 3.9e-4 with
        // residuals 7.5e-17 and 3.4e-16
        13 => 1e-2,
        _ => (100.0 * scipy_residual).max(1e-9),
    }
}

fn check(k: usize) {
    let c = load::case(k);
    assert_eq!(c.index, k);
    let n = c.a.nrows();
    let sol = solve_care(&c.a, &c.s, &c.q).expect("valid input");
    assert_eq!(
        sol.status,
        CareStatus::Stabilising,
        "case {k}: {:?} (method {:?}, residual {:e})",
        sol.status,
        sol.method,
        sol.residual
    );
    // the bar holds for the reported residual and for one recomputed
    // independently (nalgebra; at this level the two differ by rounding)
    let res = load::relative_residual(&c, &sol.x);
    let scipy_res = c
        .scipy_x
        .as_ref()
        .map_or(c.scipy_residual, |x| load::relative_residual(&c, x));
    let bar = scipy_res.max(1e-12);
    for (what, r) in [("reported", sol.residual), ("recomputed", res)] {
        assert!(r <= bar, "case {k}: {what} residual {r:e} > {bar:e}");
    }
    assert_eq!(sol.x, sol.x.transpose(), "case {k}: not symmetric");
    assert_eq!(sol.closed_loop_eigenvalues.len(), n);
    assert!(
        sol.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0),
        "case {k}: closed loop not stable"
    );
    let ac = &c.a - &c.s * &sol.x;
    let tr: f64 = sol.closed_loop_eigenvalues.iter().map(|z| z.re).sum();
    let scale = c.a.abs().sum() + (&c.s * &sol.x).abs().sum();
    assert!(
        (tr - ac.trace()).abs() <= 1e3 * n as f64 * f64::EPSILON * scale,
        "case {k}: eigenvalue sum {tr:e} vs trace {:e}",
        ac.trace()
    );
    if let Some(xs) = c.scipy_x.as_ref().filter(|_| scipy_res <= 1e-6) {
        let dist = (&sol.x - xs).norm() / xs.norm();
        let bound = distance_bound(k, scipy_res);
        assert!(
            dist <= bound,
            "case {k}: distance to scipy {dist:e} > {bound:e}"
        );
    }
}

macro_rules! cases {
    ($($name:ident = $k:expr;)*) => {
        $(
            #[test]
            fn $name() {
                check($k);
            }
        )*
    };
}

cases! {
    case00_carex01_n2 = 0;
    case01_carex02_n2 = 1;
    case02_carex03_n4 = 2;
    case03_carex04_n8 = 3;
    case04_carex05_n9 = 4;
    case05_carex06_n30 = 5;
    case06_carex07_n2_scipy_fails = 6;
    case07_carex08_n2 = 7;
    case08_carex09_n2 = 8;
    case09_carex10_n2 = 9;
    case10_carex11_n2_near_axis = 10;
    case11_carex12_n3_scipy_fails = 11;
    case12_carex13_n4 = 12;
    case13_carex14_n4_near_axis = 13;
    case14_carex15_n39 = 14;
    case15_carex16_n64 = 15;
    case16_carex17_n21_scipy_fails = 16;
    case17_carex18_n100 = 17;
    case18_carex19_n60_scipy_fails = 18;
}

/// n = 421: ~8 s in a release build, minutes at the test profile's opt-level
/// 0; run with `cargo test -p solvers --release --test suite carex -- --ignored`.
/// [`case19_fixture_and_scipy_residual`] is its fast variant.
#[test]
#[ignore = "n = 421: release build only (cargo test -p solvers --release -- --ignored)"]
fn case19_carex20_n421_scipy_fails() {
    check(19);
}

/// Fast variant of case 19: the fixture decodes to the n = 421, m = 211
/// problem whose stored scipy residual is the known failure (3.8e-5).
#[test]
fn case19_fixture_and_scipy_residual() {
    let c = load::case(19);
    assert_eq!((c.a.nrows(), c.b.ncols(), c.r.nrows()), (421, 211, 211));
    assert!(c.scipy_x.is_none());
    assert!(c.scipy_known_failure.is_some());
    assert!(c.scipy_residual > 1e-6, "{:e}", c.scipy_residual);
    assert_eq!(c.s, c.s.transpose());
}

/// The fallback is exercised: the sign iteration stalls on case 10 and the
/// ordered Schur form solves it.
#[test]
fn near_axis_case_uses_the_ordered_schur_method() {
    let c = load::case(10);
    let sol = solve_care(&c.a, &c.s, &c.q).expect("valid input");
    assert_eq!(sol.method, CareMethod::OrderedSchur);
    assert_eq!(
        sol.sign_iterations,
        solvers::riccati::sign::MAX_SIGN_ITERATIONS
    );
}

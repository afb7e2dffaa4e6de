//! The two-input integral sliding-mode example (not in the thesis, §4.4 has m = 1): the design
//! numbers of the m×m HB and (4.15), and the closed loop on a hand-written truth.

use smc_examples::ch4::mimo::{self, IsmcTwoInput, LinearTwoInput};

#[test]
fn two_input_design_numbers() {
    let r = &IsmcTwoInput::REPORT;
    assert!(r.hard_checks_pass());
    for id in [
        "plant.affine",
        "plant.delta_b",
        "plant.matched",
        "plant.unmatched",
        "hb.invertible",
        "assumption4.1.beta_b",
        "p.positive_definite",
        "eq4.15",
    ] {
        assert!(r.check(id).is_some_and(|c| c.pass), "{id}");
    }
    let d = |n: &str| r.derived(n).unwrap_or_else(|| panic!("{n}"));
    // HB = [[1, 0], [½, 1]]: σ_min = √((2.25 − √1.0625)/2)
    let smin = ((2.25 - 1.0625f64.sqrt()) / 2.0).sqrt();
    assert!((d("hb_min") - smin).abs() < 1e-12, "{}", d("hb_min"));
    // (HB)⁻¹H = [[1, 1, 0], [−½, −½, 1]]: spectral norm √((3.5 + √4.25)/2), padded upwards
    let g = ((3.5 + 4.25f64.sqrt()) / 2.0).sqrt();
    let gd = d("hb_inv_h_norm");
    assert!(gd >= g && gd < g * (1.0 + 1e-8), "{gd} vs {g}");
    // N = [cos e3, −cos e3, 0]ᵀ: σ_max(N) = √2 (at e3 = 0, inside the domain)
    let smax = d("sigma_max_N_bound");
    assert!(smax >= 2f64.sqrt() && smax < 2f64.sqrt() + 1e-3, "{smax}");
    assert!(LinearTwoInput::REPORT.hard_checks_pass());
}

#[test]
fn two_input_closed_loop() {
    let runs = mimo::run_all();
    let (ismc, lin, ismc0) = (&runs[0], &runs[1], &runs[2]);
    for r in &runs {
        eprintln!(
            "{:<16} max‖e‖[10,20] = {:.4}  first ‖e‖≤0.1 at {:?}  max‖σ‖[0,20] = {:.4}  max‖σ‖[1,20] = {:.4}  ‖e(20)‖ = {:.3e}  faults = {}",
            r.name,
            r.max_norm(10.0, 20.0),
            r.first_below(0.1),
            r.max_sigma(0.0, 20.0),
            r.max_sigma(1.0, 20.0),
            r.max_norm(20.0, 20.0),
            r.faults
        );
    }
    for r in &runs {
        assert_eq!(r.faults, 0, "{}", r.name);
    }
    // σ(0) = 0 and the boundary layer keeps ‖σ‖ at the order of φ = 0.02 from t = 0 on
    assert!(
        ismc.max_sigma(0.0, 20.0) < 0.02,
        "{}",
        ismc.max_sigma(0.0, 20.0)
    );
    // bounded with w ∈ L∞, and smaller than with the linear surface
    let (bi, bl) = (ismc.max_norm(10.0, 20.0), lin.max_norm(10.0, 20.0));
    // (measured: ISMC 0.1200, linear 0.1326; w = 0.1 enters e1 and e2 through N = [c, −c, 0]ᵀ
    // at 0.5 rad/s, which neither surface can reject: both bounds are of the order of |w|)
    assert!(bi < 0.125, "ISMC bound {bi}");
    assert!(bi < bl, "ISMC {bi} vs linear {bl}");
    // and faster: first ‖e‖ ≤ 0.1 at 1.39 s vs 5.58 s (measured)
    let (ti, tl) = (ismc.first_below(0.1), lin.first_below(0.1));
    assert!(
        ti.zip(tl).is_some_and(|(a, b)| a < 2.0 && b > 2.0 * a),
        "{ti:?} vs {tl:?}"
    );
    // w = 0: the matched η_m is rejected up to the boundary layer (measured 6.4e-3)
    assert!(
        ismc0.max_norm(10.0, 20.0) < 1e-2,
        "{}",
        ismc0.max_norm(10.0, 20.0)
    );
}

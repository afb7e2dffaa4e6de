//! Thesis §4.4 reproduced: the design numbers of (4.15) and the closed-loop claims of
//! Figs. 4.1–4.4, on the controllers `controller!` generated (examples crate).

use smc_examples::ch4::{self, IsmcCase1, LinearCase1};

fn derived(name: &str) -> f64 {
    IsmcCase1::REPORT
        .derived(name)
        .unwrap_or_else(|| panic!("{name}"))
}

#[test]
fn design_numbers_of_section_4_4() {
    let r = &IsmcCase1::REPORT;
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
    // the thesis' reading NNᵀ = I reproduces its printed P to every digit
    let printed = [8.9774, 1.1376, 0.32734];
    for (name, p) in ["P11", "P12", "P22"].iter().zip(printed) {
        let v = derived(&format!("{name}_thesis_reading"));
        assert!((v - p).abs() < 1e-4 * p.max(1.0), "{name}: {v} vs {p}");
    }
    // but N = (I − b(Hb)⁻¹H)E has NNᵀ = [[1, −½], [−½, ¼]] (σ_max = √1.25, not 1): the
    // printed P violates (4.15) for the true N, the toolkit's P satisfies it
    let smax = derived("sigma_max_N_bound");
    assert!(
        smax >= 1.25f64.sqrt() && smax < 1.25f64.sqrt() + 1e-3,
        "{smax}"
    );
    assert!(derived("thesis_P_residual_max_eig") > 0.0);
    let (p11, p12, p22) = (derived("P[1][1]"), derived("P[1][2]"), derived("P[2][2]"));
    assert!((p11 - 6.557).abs() < 0.01 && (p12 - 0.778).abs() < 0.01 && (p22 - 0.274).abs() < 0.01);
    assert!(r.check("eq4.15").unwrap().lhs > 0.0);
    // the baseline has no LMI
    assert!(LinearCase1::REPORT.check("eq4.15").is_none());
    assert!(LinearCase1::REPORT.hard_checks_pass());
}

#[test]
fn closed_loop_claims_of_section_4_4() {
    let runs = ch4::run_all();
    let get = |n: &str| runs.iter().find(|r| r.name == n).unwrap();
    for r in &runs {
        println!(
            "{:<12} faults {} max|e| [10,20] {:.5} max|e| [40,60] {:.5} first ‖e‖<0.1 {:?} settle(0.01) {:?} max|σ| [1,20] {:.4} |e(end)| {:.2e}",
            r.name,
            r.faults,
            r.max_norm(10.0, 20.0),
            r.max_norm(40.0, 60.0),
            r.first_below(0.1),
            r.settling_time(0.01),
            r.max_sigma(1.0, 20.0),
            r.e.last().map(|e| e[0].hypot(e[1])).unwrap()
        );
        assert_eq!(r.faults, 0, "{}", r.name);
        // the integral surface starts at σ(0) = 0 and stays in the boundary layer; the linear
        // one starts at He(0) = 1.5 and reaches it
        let from = if r.name.starts_with("Ismc") { 0.0 } else { 2.0 };
        assert!(
            r.max_sigma(from, 60.0) < 0.02,
            "{}: {}",
            r.name,
            r.max_sigma(from, 60.0)
        );
    }
    let (i1, l1, i0, i2, l2) = (
        get("IsmcCase1"),
        get("LinearCase1"),
        get("IsmcNoW"),
        get("IsmcCase2"),
        get("LinearCase2"),
    );
    // case 1 (w ∈ L∞): bounded, not eliminated (Fig. 4.1)
    let b1 = i1.max_norm(10.0, 20.0);
    assert!(b1 < 0.1 && b1 > 0.01, "ISMC case 1 bound {b1}");
    // w = 0: the matched η_m is rejected (up to the boundary layer)
    assert!(i0.max_norm(10.0, 20.0) < 2e-3);
    // Fig. 4.2: the linear surface has the larger error bound and slower convergence
    assert!(l1.max_norm(10.0, 20.0) > 1.2 * b1);
    assert!(l1.first_below(0.1).unwrap() > i1.first_below(0.1).unwrap());
    // case 2 (w ∈ L2 ∩ L∞): e → 0 (Fig. 4.3); the linear surface is slower (Fig. 4.4)
    let end2 = i2.max_norm(50.0, 60.0);
    assert!(
        end2 < 0.2 * i2.max_norm(10.0, 20.0),
        "ISMC case 2 tail {end2}"
    );
    assert!(l2.max_norm(50.0, 60.0) > 1.5 * end2);
}

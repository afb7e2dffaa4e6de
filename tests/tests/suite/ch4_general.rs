//! The general form (4.1) beyond §4.4's printed example: a full input uncertainty ΔB(e, δ) with a
//! per-sample β_b(e), a time-varying drift f(e, t) and a state-dependent b(e). Design numbers, the closed loop against the §4.4 controller and the
//! linear-surface baseline, and snapshots of the generated code (f32/f64).

use smc_dsl::Scalar;
use smc_examples::ch4::general::{
    self, IsmcStateB, IsmcStateDb, IsmcTimeVarying, LinearStateB, LinearStateDb, LinearTimeVarying,
};
use smc_examples::ch4::{self, IsmcCase1};

use crate::snapshots::generated;

#[test]
fn state_dependent_delta_b_design_numbers() {
    let r = &IsmcStateDb::REPORT;
    assert!(r.hard_checks_pass());
    for id in [
        "plant.delta_b",
        "assumption4.1.beta_b",
        "p.positive_definite",
        "eq4.15",
    ] {
        assert!(r.check(id).is_some_and(|c| c.pass), "{id}");
    }
    // max β_b over the domain = 0.2 (e2 = 0), the thesis' constant β_b
    let bb = r.check("assumption4.1.beta_b").unwrap();
    println!("max β_b = {} ({:?})", bb.rhs, bb.kind);
    assert!((bb.rhs - 0.2).abs() < 1e-12);
    // P does not depend on ΔB: the same as §4.4's
    for n in ["P[1][1]", "P[1][2]", "P[2][2]"] {
        let (a, b) = (r.derived(n).unwrap(), IsmcCase1::REPORT.derived(n).unwrap());
        println!("{n}: {a} (constant-β_b §4.4: {b})");
        assert!((a - b).abs() < 1e-12, "{n}");
    }
    assert!(LinearStateDb::REPORT.hard_checks_pass());
}

#[test]
fn state_dependent_delta_b_closed_loop() {
    let runs = general::run_all();
    let base = ch4::run_all();
    let i1 = base.iter().find(|r| r.name == "IsmcCase1").unwrap();
    let (isd, lsd) = (&runs[0], &runs[1]);
    let effort = |r: &ch4::Ch4Run| {
        r.t.iter()
            .zip(&r.u)
            .filter(|(t, _)| **t >= 1.0)
            .map(|(_, u)| u.abs())
            .sum::<f64>()
            * 1e-3
    };
    for r in [isd, lsd, i1] {
        println!(
            "{:<14} faults {} max‖e‖[10,20] {:.5} first ‖e‖<0.1 {:?} max|σ|[1,20] {:.4} ∫|u|[1,20] {:.4}",
            r.name,
            r.faults,
            r.max_norm(10.0, 20.0),
            r.first_below(0.1),
            r.max_sigma(1.0, 20.0),
            effort(r)
        );
        assert_eq!(r.faults, 0, "{}", r.name);
    }
    // σ(0) = 0 and the boundary layer holds from t = 0 (integral surface)
    assert!(isd.max_sigma(0.0, 20.0) < 0.02);
    // the same truth as §4.4 case 1: the error bound is that of the constant-β_b design
    let (b, b1) = (isd.max_norm(10.0, 20.0), i1.max_norm(10.0, 20.0));
    assert!((b - b1).abs() < 0.05 * b1, "{b} vs {b1}");
    // and the linear surface is worse, as in Fig. 4.2
    assert!(lsd.max_norm(10.0, 20.0) > 1.2 * b);
}

#[test]
fn time_varying_drift_design_numbers() {
    let r = &IsmcTimeVarying::REPORT;
    assert!(r.hard_checks_pass());
    let f0 = r.check("remark4.4.f_zero").unwrap();
    let lmi = r.check("eq4.15").unwrap();
    println!("{}: {:?} {}", f0.statement, f0.kind, f0.pass);
    println!("{}: margin {} ({:?})", lmi.statement, lmi.lhs, lmi.kind);
    assert!(f0.pass && f0.statement.contains("t ∈ [0, ∞)"));
    assert!(lmi.pass && lmi.statement.contains("F(e, t)"));
    for n in ["P[1][1]", "P[1][2]", "P[2][2]"] {
        println!(
            "{n}: {} (time-invariant §4.4: {})",
            r.derived(n).unwrap(),
            IsmcCase1::REPORT.derived(n).unwrap()
        );
    }
    assert!(LinearTimeVarying::REPORT.hard_checks_pass());
}

#[test]
fn time_varying_drift_closed_loop() {
    let runs = general::run_all();
    let (itv, ltv) = (&runs[2], &runs[3]);
    for r in [itv, ltv] {
        println!(
            "{:<18} faults {} max‖e‖[10,20] {:.5} first ‖e‖<0.1 {:?} max|σ|[0,20] {:.4} max|σ|[2,20] {:.4}",
            r.name,
            r.faults,
            r.max_norm(10.0, 20.0),
            r.first_below(0.1),
            r.max_sigma(0.0, 20.0),
            r.max_sigma(2.0, 20.0)
        );
        assert_eq!(r.faults, 0, "{}", r.name);
    }
    // σ(0) = 0 and the boundary layer holds from t = 0: f(e, t) is integrated per sample
    assert!(
        itv.max_sigma(0.0, 20.0) < 0.02,
        "{}",
        itv.max_sigma(0.0, 20.0)
    );
    // bounded under w ∈ L∞, and better than the linear surface
    let b = itv.max_norm(10.0, 20.0);
    assert!(b < 0.1, "{b}");
    assert!(
        ltv.max_norm(10.0, 20.0) > 1.2 * b,
        "{}",
        ltv.max_norm(10.0, 20.0)
    );
}

#[test]
fn state_dependent_b_design_numbers() {
    let r = &IsmcStateB::REPORT;
    assert!(r.hard_checks_pass());
    let lmi = r.check("eq4.15").unwrap();
    assert!(lmi.pass && lmi.statement.contains("Loewner"));
    let d = |n: &str| r.derived(n).unwrap_or_else(|| panic!("{n}"));
    println!(
        "θ = {}, δ̄ = {}, margin {} ({:?})",
        d("b_loewner_theta"),
        d("b_variation_bound"),
        lmi.lhs,
        lmi.kind
    );
    for n in ["P[1][1]", "P[1][2]", "P[2][2]"] {
        println!(
            "{n}: {} (constant b, ρ = 1.2: {})",
            d(n),
            IsmcCase1::REPORT.derived(n).unwrap()
        );
    }
    assert!(LinearStateB::REPORT.hard_checks_pass());
}

#[test]
fn state_dependent_b_closed_loop() {
    let runs = general::run_all();
    let (isb, lsb) = (&runs[4], &runs[5]);
    for r in [isb, lsb] {
        println!(
            "{:<14} faults {} max‖e‖[10,20] {:.5} first ‖e‖<0.1 {:?} max|σ|[0,20] {:.4} max|σ|[2,20] {:.4}",
            r.name,
            r.faults,
            r.max_norm(10.0, 20.0),
            r.first_below(0.1),
            r.max_sigma(0.0, 20.0),
            r.max_sigma(2.0, 20.0)
        );
        assert_eq!(r.faults, 0, "{}", r.name);
    }
    assert!(
        isb.max_sigma(0.0, 20.0) < 0.02,
        "{}",
        isb.max_sigma(0.0, 20.0)
    );
    let b = isb.max_norm(10.0, 20.0);
    assert!(b < 0.1, "{b}");
    assert!(
        lsb.max_norm(10.0, 20.0) > 1.2 * b,
        "{}",
        lsb.max_norm(10.0, 20.0)
    );
}

#[test]
fn general_form_generated_code() {
    for &(name, source) in general::SOURCES {
        for (scalar, tag) in [(Scalar::F32, "f32"), (Scalar::F64, "f64")] {
            let code = generated(source, scalar);
            insta::assert_snapshot!(format!("{name}_{tag}"), code);
        }
    }
}

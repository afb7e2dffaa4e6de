//! Thesis §2.5 reproduced: the design numbers of Theorem 2.1 and the closed-loop claims of
//! Figs. 2.4–2.10, on the controllers `controller!` generated (examples crate).

use smc_examples::ch2::{self, VdpFiltering, VdpLpf1Only};

#[test]
fn theorem_2_1_design_numbers_match_the_thesis() {
    let r = &VdpFiltering::REPORT;
    assert!(r.hard_checks_pass());
    assert_eq!(r.derived("k0"), Some(35.0), "k(0) = β0 + βk = 35");
    let tr = r.derived("t_r_bound").unwrap();
    assert!((tr - 0.075).abs() < 1e-12, "t_r = {tr}");
    let alpha = r.derived("alpha_max").unwrap();
    assert!(alpha > 1.32 && alpha < 1.34, "α_max = {alpha}");
    let g = r.derived("gamma1").unwrap();
    let expected = 2.0 * (2.0 * 15.0 + (50.0 * std::f64::consts::PI + 5.0) * 0.1);
    assert!((g - expected).abs() < 1e-9, "γ1 = {g}");
    for id in [
        "thm2.1.tau",
        "thm2.1.gamma1",
        "thm2.1.alpha",
        "thm2.2.gamma1_gt_beta0",
        "remark2.4.tau1",
        "remark2.4.tau2",
    ] {
        assert!(r.check(id).is_some_and(|c| c.pass), "{id}");
    }
    // LPF1 alone has no LPF2 checks
    assert!(VdpLpf1Only::REPORT.check("thm2.1.tau").is_none());
}

#[test]
fn closed_loop_claims_of_section_2_5() {
    let runs = ch2::run_all();
    let get = |n: &str| runs.iter().find(|r| r.name == n).unwrap();
    let (conv, lpf1, prop, surge) = (
        get("VdpConventional"),
        get("VdpLpf1Only"),
        get("VdpFiltering"),
        get("VdpFilteringSurge"),
    );
    for r in &runs {
        assert!(r.run.completed && r.run.faults == 0, "{}", r.name);
    }
    // the worst-case reaching bound is what the controller used
    assert!((prop.t_r.unwrap() - 0.075).abs() < 1e-9);
    assert_eq!(prop.k[0], 35.0);
    // u_v tracks −η after reaching: RMS(u_v + η) far below the RMS of η (≈ 7.9)
    let rms = prop.rms_uv_plus_eta(0.6, 2.3);
    assert!(rms < 2.0, "RMS(u_v + η) = {rms}");
    assert!(
        lpf1.rms_uv_plus_eta(0.6, 2.3) > rms,
        "LPF1 without gain shaping estimates η worse"
    );
    // gain attenuation by LPF2
    let k_mean = prop.mean_gain(1.0, 2.3);
    assert!(k_mean < 0.1 * 35.0, "mean k = {k_mean}");
    // chattering: the proposed scheme far below the conventional and LPF1-only ones
    let (c, l, p) = (
        conv.run.metrics.chattering_index,
        lpf1.run.metrics.chattering_index,
        prop.run.metrics.chattering_index,
    );
    assert!(
        p * 10.0 < c && p * 10.0 < l,
        "TV(u)/s conventional {c}, LPF1 {l}, proposed {p}"
    );
    // the surge at 2.3 s: sliding is recovered, the gain rises and falls again
    let peak = surge.max_abs_sigma(2.3, 2.6);
    assert!(
        peak > 3.0 * surge.max_abs_sigma(1.3, 2.3),
        "the surge knocks σ out of its band: peak {peak}"
    );
    let rec = surge
        .recovery_after_surge(2.3)
        .expect("σ leaves the band after the surge");
    assert!(rec < 0.3, "recovery took {rec} s (thesis: about 0.1 s)");
    let k_after = surge.mean_gain(2.3, 2.5);
    assert!(
        k_after > surge.mean_gain(2.0, 2.3),
        "LPF2 scales the gain up after the surge"
    );
    let t32 = surge.report.derived("recovery_t3_minus_t2").unwrap();
    let t21 = surge.report.derived("recovery_t2_minus_t1").unwrap();
    assert!(
        rec <= t21 + t32,
        "observed recovery {rec} within Theorem 2.2's bound {}",
        t21 + t32
    );
}

/// §2.3 A: the filters start at the worst-case t_r = |σ(0)|/(βk|ρ|min) = 1.5 · 0.05 = 0.075 s,
/// i.e. at sample 75 of T_s = 1 ms, although 1.5 · 0.05 rounds to 0.07500000000000001 (issue 13:
/// `t >= t_r` started them one sample late; the f32 rule is tested in `smc_runtime::time`).
#[test]
fn the_phase_switch_happens_at_the_sample_of_the_worst_case_reaching_time() {
    let x0 = VdpFiltering::SIM_X0;
    let mut c = VdpFiltering::new();
    let first = (0..200u32).find(|&k| c.step(f64::from(k) * 1e-3, &x0).sliding);
    assert!(c.reaching_time() > 0.075, "t_r = {:e}", c.reaching_time());
    assert_eq!(first, Some(75), "t_r = {}", c.reaching_time());
}

//! Thesis §7.5 reproduced: the derivations of the robot form (E, r0, r̄, M ≻ 0, Ṁ − 2C skew),
//! Theorem 7.2's conditions, and the closed-loop numbers of Figs. 7.3–7.10 on the controllers
//! `controller!` generated (examples crate). Where the toolkit disagrees with the thesis the
//! assertion states the measured value and the comment the thesis' (see /work/notes/ch7.md).
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use smc_examples::ch7::{self, Arm3GainShaped, ArmConventional, ArmGainShaped};
use smc_runtime::report::CheckKind;
use std::sync::OnceLock;

fn runs() -> &'static ch7::Ch7Runs {
    static R: OnceLock<ch7::Ch7Runs> = OnceLock::new();
    R.get_or_init(ch7::run_all)
}

#[test]
fn robot_model_properties_are_proved() {
    for r in [
        &ArmGainShaped::REPORT,
        &ArmConventional::REPORT,
        &Arm3GainShaped::REPORT,
    ] {
        assert!(r.hard_checks_pass(), "{}", r.name);
    }
    let r = &ArmGainShaped::REPORT;
    let skew = r.check("robot.skew").unwrap();
    assert!(
        skew.pass && skew.kind == CheckKind::Exact,
        "Ṁ − 2C simplifies to skew exactly"
    );
    let pd = r.check("robot.M.posdef").unwrap();
    assert!(pd.pass && pd.kind == CheckKind::Interval && pd.lhs > 0.0);
    assert_eq!(r.check("robot.M.symmetric").unwrap().kind, CheckKind::Exact);
    // three links: skew-symmetry is sampled (the simplifier leaves sums of products); M ≻ 0 is
    // proved by the vertex argument (M affine in m3, I3) and interval Cholesky over q
    let r3 = &Arm3GainShaped::REPORT;
    assert!(r3.check("robot.skew").unwrap().pass);
    let pd3 = r3.check("robot.M.posdef").unwrap();
    assert!(pd3.pass && pd3.kind == CheckKind::Interval && pd3.lhs > 0.0);
}

#[test]
fn regressor_lumped_parameters_and_bounds() {
    // thesis c1…c6 regrouped: c5 = m1 lc1 g + m2 l1 g, c4 = m2 l1 lc2, c6 = m2 lc2 g, c3 = I2 + m2 lc2²,
    // and c1 − c3 = I1 + m1 lc1² + m2 l1² (c1 and c3 share the column q̈_r1 …, so c1 is split)
    let r = &ArmGainShaped::REPORT;
    let d = |n: &str| r.derived(n).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    assert!(close(d("r0_1"), 4.0 * 0.3 * 9.8 + 3.0 * 0.5 * 9.8));
    assert!(
        close(d("rbar_1"), 1.5 * 0.5 * 9.8),
        "only m2 is uncertain in c5"
    );
    assert!(close(d("r0_3"), 3.0 * 0.5 * 0.25) && close(d("rbar_3"), 1.5 * 0.5 * 0.25));
    assert!(close(d("r0_5"), 0.25 + 3.0 * 0.0625) && close(d("rbar_5"), 0.125 + 1.5 * 0.0625));
    assert!(r.derived("r0_6").is_none(), "five lumped parameters");
    assert!(r.check("regressor.identity").unwrap().pass);
}

#[test]
fn theorem_7_2_conditions() {
    let r = &ArmGainShaped::REPORT;
    for id in [
        "thm7.2.T1",
        "thm7.2.T2",
        "thm7.2.alpha",
        "thm7.2.rho1",
        "thm7.2.rho2",
        "eq7.9.eps1",
    ] {
        assert!(r.check(id).is_some_and(|c| c.pass), "{id}");
    }
    let e = smc_dsl::compile_str(
        &ArmGainShaped::SOURCE
            .replace("T2 : [0.1 , 0.1]", "T2 : [0.05 , 0.1]")
            .replace("T2: [0.1, 0.1]", "T2: [0.05, 0.1]"),
        Default::default(),
    );
    assert!(e.err().is_some_and(|e| e.to_string().contains("thm7.2.T1")));
}

#[test]
fn the_printed_coriolis_matrix_is_rejected() {
    // §7.5 prints C21 = −h q̇1; Ṁ − 2C is then not skew and the proof (7.16) does not hold
    let src = ArmGainShaped::SOURCE.replace(
        "[m2 * l1 * lc2 * sin(q2)* dq1, 0]",
        "[- m2 * l1 * lc2 * sin(q2)* dq1, 0]",
    );
    assert_ne!(src, ArmGainShaped::SOURCE, "the replacement must hit");
    let e = smc_dsl::compile_str(&src, Default::default()).expect_err("rejected");
    assert!(e.to_string().contains("robot.skew"), "{e}");
}

#[test]
fn reaching_phase_matches_the_thesis() {
    let g = &runs().gain_shaped;
    let tr = g.t_r.unwrap();
    // thesis: t_r = 0.475 s
    assert!((tr - 0.475).abs() < 0.02, "t_r = {tr}");
    let k = g.k_at_tr.unwrap();
    // thesis: K_l(t_r) = [27.8, 25.9]; joint 1 agrees, joint 2 is 14.3 here (see notes)
    assert!((k[0] - 27.8).abs() < 0.05 * 27.8, "k1(t_r) = {}", k[0]);
    assert!((k[1] - 14.33).abs() < 0.5, "k2(t_r) = {}", k[1]);
    // (7.19): t_r ≤ λ_max/ε_min ‖σ(0)‖ (conservative, as the thesis says)
    let bound = ArmGainShaped::REPORT.derived("reaching_factor").unwrap() * g.sigma0_norm;
    assert!(tr <= bound, "t_r = {tr} > {bound}");
}

#[test]
fn gain_shaping_and_chattering() {
    let r = runs();
    let (g, conv, s05, s005) = (&r.gain_shaped, &r.conventional, &r.sat05, &r.sat005);
    for x in [g, conv, s05, s005, &r.surge] {
        assert_eq!(x.faults(), 0);
    }
    let k0 = g.k_at_tr.unwrap();
    let k = g.mean_k(2.0, 2.5);
    for i in 0..2 {
        assert!(k[i] < 0.01 * k0[i], "K shaped down: {k:?} vs {k0:?}");
    }
    let (cg, cc, c05, c005) = (
        g.chattering(2.0, 2.5),
        conv.chattering(2.0, 2.5),
        s05.chattering(2.0, 2.5),
        s005.chattering(2.0, 2.5),
    );
    for i in 0..2 {
        assert!(
            cg[i] < cc[i] / 20.0,
            "TV(u)/s gain-shaped {cg:?} vs conventional {cc:?}"
        );
        // same order as the boundary layers: 546/218 vs φ=0.05 425/187 and φ=0.5 441/193
        assert!(cg[i] < 2.0 * c005[i] && cg[i] < 2.0 * c05[i]);
    }
    // tracking over [2, 2.5): better than φ = 0.5, but NOT one tenth of conventional SMC as
    // the thesis reports (measured: gain-shaped [0.0076, 0.019], conventional [0.0027, 0.0071])
    let (eg, ec, e05) = (
        g.max_abs_e(2.0, 2.5),
        conv.max_abs_e(2.0, 2.5),
        s05.max_abs_e(2.0, 2.5),
    );
    for i in 0..2 {
        assert!(eg[i] < e05[i] / 2.0, "{eg:?} vs φ=0.5 {e05:?}");
        assert!(eg[i] < 4.0 * ec[i], "{eg:?} vs conventional {ec:?}");
    }
}

#[test]
fn surge_keeps_the_sliding_band() {
    let s = &runs().surge;
    let before = s.max_abs_sigma(2.0, 2.5);
    let after = s.max_abs_sigma(2.5, 5.0);
    // the 40 % → 25 % surge does not push σ out of its pre-surge band (thesis: recovery ≈ 0.5 s)
    assert!(
        after <= 1.5 * before,
        "max|σ| before {before}, after {after}"
    );
    assert_eq!(s.recovery_after(2.5, 1.5 * before), None);
}

#[test]
fn three_link_arm() {
    let x = &runs().three_link;
    assert_eq!(x.faults(), 0);
    let tr = x.t_r.expect("reaches");
    assert!(tr < 1.0, "t_r = {tr}");
    let k0 = x.k_at_tr.unwrap();
    let k = x.mean_k(2.0, 2.5);
    for i in 0..3 {
        assert!(k[i] < 0.05 * k0[i], "{k:?} vs {k0:?}");
    }
    let e = x.max_abs_e(2.0, 2.5);
    assert!(e.iter().all(|v| *v < 0.1), "{e:?}");
}

#[test]
fn generated_law_equals_the_hand_written_one() {
    // an independent hand derivation of E, E_d and the law (examples/src/ch7/hand.rs) against the
    // generated controller along the closed-loop gain-shaped run, both phases
    let run = &runs().gain_shaped;
    let mut gen = ArmGainShaped::new();
    let mut hand = ch7::hand::HandGainShaped::new();
    let mut worst: f64 = 0.0;
    for (t, q) in run.t.iter().zip(&run.q).take(3000) {
        // velocities are not recorded; use a smooth stand-in, the same for both
        let dq = [(*t * 3.0).cos(), -(*t * 2.0).sin()];
        let a = gen.step(*t, q, &dq);
        let (u, s, k, f) = hand.step(*t, q, &dq);
        assert_eq!(a.fault, f);
        for i in 0..2 {
            for (x, y) in [(a.u[i], u[i]), (a.sigma[i], s[i]), (a.k[i], k[i])] {
                worst = worst.max((x - y).abs() / y.abs().max(1.0));
            }
        }
    }
    assert!(
        worst < 1e-9,
        "generated vs hand-written: max relative difference {worst}"
    );
}

#[test]
fn sigma_oscillation_is_the_sampled_lpf1_relay_cycle() {
    // After K is shaped to ≈ 0 the relay Γ1 sign σ through LPF1 and the sampling (effective delay
    // T_s) limit-cycles: harmonic balance ω ≈ 1/√(T1 T_s), A ≈ 4 Γ1 M⁻¹ T_s/π (oscillation.rs).
    use ch7::oscillation::{SAMPLE_TIMES, WINDOW};
    let s = &runs().oscillation;
    let o = s.by_ts();
    for (x, run) in o.iter().zip(&s.by_ts) {
        assert_eq!(run.faults(), 0);
        for j in 0..2 {
            let f = x.freq_hz[j] / x.pred_freq_hz;
            assert!((f - 1.0).abs() < 0.15, "Ts {} joint {j}: f {x:?}", x.ts);
            let a = x.amp[j] / x.pred_amp_coupled[j];
            assert!((a - 1.0).abs() < 0.25, "Ts {} joint {j}: A {x:?}", x.ts);
            // the relay K sign σ the model neglects is small next to Γ1
            assert!(x.k[j] < 0.01 * x.gamma1[j], "{x:?}");
        }
    }
    // the joint's own loop alone under-predicts: the other joint's relay couples in through M⁻¹
    for j in 0..2 {
        assert!(o[0].pred_amp[j] < 0.75 * o[0].amp[j], "{:?}", o[0]);
    }
    // scaling with T_s: frequency ∝ T_s^(−1/2), amplitude ∝ T_s
    for (x, ts) in o.iter().zip(SAMPLE_TIMES).skip(1) {
        let r = ts / SAMPLE_TIMES[0];
        for j in 0..2 {
            let fr = x.freq_hz[j] / o[0].freq_hz[j] * r.sqrt();
            assert!((fr - 1.0).abs() < 0.15, "f ∝ Ts^-1/2: {fr} at Ts {ts}");
            let ar = x.amp[j] / o[0].amp[j] / r;
            assert!((ar - 1.0).abs() < 0.25, "A ∝ Ts: {ar} at Ts {ts}");
        }
    }
    // amplitude grows with Γ1 (ρ = 31 raises Γ1 by 30) as the balance predicts; frequency does not
    let h = s.rho31();
    for j in 0..2 {
        let measured = h.amp[j] / o[0].amp[j];
        let predicted = h.pred_amp_coupled[j] / o[0].pred_amp_coupled[j];
        assert!(measured > 1.4, "A(ρ = 31)/A(ρ = 1) = {measured}");
        assert!(
            (measured / predicted - 1.0).abs() < 0.25,
            "{measured} vs {predicted}"
        );
        assert!((h.freq_hz[j] / h.pred_freq_hz - 1.0).abs() < 0.15, "{h:?}");
    }
    // tracking over [2, 2.5): the gain-shaped error scales with T_s like the conventional one, so
    // the thesis' "one tenth of conventional SMC" is not a sampling artefact; against sat φ = 0.05
    // (whose error is set by the boundary layer, not T_s) it holds once T_s is fine enough
    let w = (2.0, WINDOW.1);
    let (g1, g01) = (
        s.by_ts[0].max_abs_e(w.0, w.1),
        s.by_ts[3].max_abs_e(w.0, w.1),
    );
    let (c1, c01) = (
        runs().conventional.max_abs_e(w.0, w.1),
        s.conventional_fine.max_abs_e(w.0, w.1),
    );
    let sat01 = s.sat005_fine.max_abs_e(w.0, w.1);
    for j in 0..2 {
        assert!(
            g01[j] < 0.15 * g1[j] && c01[j] < 0.15 * c1[j],
            "{g1:?} {g01:?} {c1:?} {c01:?}"
        );
        assert!(
            g1[j] > 1.5 * c1[j] && g01[j] > 1.5 * c01[j],
            "{g1:?} {g01:?} {c1:?} {c01:?}"
        );
        assert!(g01[j] < 0.3 * sat01[j], "{g01:?} vs sat φ = 0.05 {sat01:?}");
    }
}

#[test]
fn reaching_gain_gap_of_joint_2() {
    // thesis K_l(t_r) = [27.8, 25.9]; toolkit [27.50, 14.33] (m2, I2 ± 50 %, sound interval r̄)
    use ch7::gain_gap::*;
    let g = &runs().gain_shaped;
    let (tr, (q, dq), k) = (g.t_r.unwrap(), g.x_at_tr.unwrap(), g.k_at_tr.unwrap());
    // the hand-written |E| at the recorded state reproduces the generated controller's K_l(t_r)
    let ours = reaching_gain(tr, &q, &dq, &rbar(0.5, 0.5, 0.0));
    for i in 0..2 {
        assert!((ours[i] - k[i]).abs() < 1e-9 * k[i], "{ours:?} vs {k:?}");
    }
    // at that state every column of |E| is at least as large in row 1 as in row 2, so no r̄ ≥ 0
    // gives k2 close to k1 unless m2 is nearly certain: the thesis' pair allows Δm2 ≤ 10 %
    let f = max_m2_fraction(tr, &q, &dq, [27.8, 25.9]).expect("row 1 dominates row 2");
    assert!(f < 0.1, "Δm2/m2 ≤ {f}");
    // lc2 ± 50 % too: far larger gains and a different reaching phase (t_r ≈ 0.115 s, not 0.475)
    let both = reaching_gain(tr, &q, &dq, &rbar(0.5, 0.5, 0.5));
    assert!(both[0] > 45.0 && both[1] > 30.0, "{both:?}");
    let l = run_lc2();
    assert!(l.t_r.unwrap() < 0.2, "{:?}", l.t_r);
    // the printed C21 = −h q̇1 (plant and law) does not explain it either: σ1 still reaches first
    let p = ch7::printed_c21::run();
    assert!(p.first_crossing(0).unwrap() < p.first_crossing(1).unwrap());
    assert!(
        (p.k_at_tr.unwrap()[1] - 14.33).abs() < 1.0,
        "{:?}",
        p.k_at_tr
    );
}

#[test]
fn surge_recovery_against_theorem_7_3() {
    let r = &ArmGainShaped::REPORT;
    let d = |n: &str| r.derived(n).unwrap();
    // T1 = 0.1, α = 1.1: t_γ = 0.1 ln 11, t_σ ≤ 0.1 ln 21, rate (1 − 1/21)ρ
    assert!((d("recovery_t_gamma") - 0.1 * 11f64.ln()).abs() < 1e-12);
    assert!((d("recovery_t_sigma") - 0.1 * 21f64.ln()).abs() < 1e-12);
    assert!((d("recovery_t2") - d("recovery_t_sigma")).abs() < 1e-15);
    assert!((d("recovery_rate") - 20.0 / 21.0).abs() < 1e-12);
    let lmax = d("lambda_max_bound");
    assert!((d("recovery_factor") - lmax * 21.0 / 20.0).abs() < 1e-9);
    for i in 1..=2 {
        assert!(r.check(&format!("thm7.3.saturation{i}")).unwrap().pass);
    }
    let surges = &runs().surges;
    let find = |ts: f64, after: f64| {
        surges
            .iter()
            .find(|s| s.ts == ts && s.dev_after == after)
            .unwrap()
    };
    // the thesis' reading (+40 % → +25 %): invisible at 1 ms, a clear excursion at 0.1 ms
    let coarse = find(1e-3, ch7::DEV_AFTER);
    assert!(coarse.peak_after() < 1.5 * coarse.band() && coarse.recovery().is_none());
    let fine = find(1e-4, ch7::DEV_AFTER);
    assert!(
        fine.peak_after() > 2.5 * fine.band(),
        "{} vs {}",
        fine.peak_after(),
        fine.band()
    );
    // recovered, within the thesis' ≈ 0.5 s and within Theorem 7.3's bound
    let rec = fine.recovery().expect("recovers");
    assert!(rec > 0.05 && rec < 0.5, "recovery {rec}");
    assert!(
        rec <= fine.theorem_bound(),
        "{rec} > {}",
        fine.theorem_bound()
    );
    // the harder reading (→ −25 %) knocks σ far out at either T_s and still recovers within the bound
    for ts in [1e-3, 1e-4] {
        let s = find(ts, -ch7::DEV_AFTER);
        assert!(
            s.peak_after() > 5.0 * s.band(),
            "{} vs {}",
            s.peak_after(),
            s.band()
        );
        let rec = s.recovery().expect("recovers");
        assert!(rec <= s.theorem_bound(), "{rec} > {}", s.theorem_bound());
        assert_eq!(s.run.faults(), 0);
    }
}

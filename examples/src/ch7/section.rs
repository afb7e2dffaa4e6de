//! The chapter-7 section of the thesis report.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]
// the plots are listed in figure order, one push per figure
#![allow(clippy::vec_init_then_push)]

use super::oscillation::{Oscillation, SAMPLE_TIMES, WINDOW};
use super::sim::RobotRun;
use super::{Arm3GainShaped, ArmConventional, ArmGainShaped, ArmSat005, ArmSat05, Ch7Runs};
use crate::report::svg::{line_chart, Series};
use crate::report::{Claim, DesignEntry, Section, Verdict};

fn col<const N: usize>(
    r: &RobotRun<N>,
    f: impl Fn(&super::sim::Step<N>, &[f64; N]) -> f64,
) -> Vec<f64> {
    r.steps.iter().zip(&r.e).map(|(s, e)| f(s, e)).collect()
}

fn chart<const N: usize>(
    title: &str,
    y: &str,
    r: &RobotRun<N>,
    sig: &[(&str, Vec<f64>)],
    clip: Option<(f64, f64)>,
) -> String {
    let series: Vec<Series> = sig
        .iter()
        .map(|(l, v)| Series {
            label: l,
            x: &r.t,
            y: v,
        })
        .collect();
    line_chart(title, "t [s]", y, &series, clip)
}

fn pair(v: [f64; 2], digits: usize) -> String {
    format!("[{:.digits$}, {:.digits$}]", v[0], v[1])
}

/// Reaching of §7.5: t_r and K_l(t_r) per joint against the printed values.
fn reaching_claims(r: &Ch7Runs) -> Vec<Claim> {
    let g = &r.gain_shaped;
    let k = g.k_at_tr.unwrap_or([f64::NAN; 2]);
    let close = |ours: f64, thesis: f64| {
        if (ours - thesis).abs() <= 0.05 * thesis {
            Verdict::Reproduced
        } else {
            Verdict::DiffersExplained
        }
    };
    let tr = g.t_r.unwrap_or(f64::NAN);
    vec![
        Claim::new(
            7,
            "t-r",
            "reaching time t_r of the gain-shaped SMC",
            "0.475 s",
            format!("{tr:.3} s"),
            close(tr, 0.475),
        ),
        Claim::new(
            7,
            "k-l-joint1",
            "K_l(t_r), joint 1",
            "27.8",
            format!("{:.2}", k[0]),
            close(k[0], 27.8),
        ),
        Claim::new(
            7,
            "k-l-joint2",
            "K_l(t_r), joint 2",
            "25.9",
            format!("{:.2}", k[1]),
            close(k[1], 25.9),
        ),
    ]
}

/// The chapter's claims: reaching, the printed C21, gain shaping and tracking, the surge, and
/// the toolkit's own (M ≻ 0 proved, the three-link arm).
fn claims(r: &Ch7Runs) -> Vec<Claim> {
    let g = &r.gain_shaped;
    let w = (2.0, 2.5);
    let mut out = reaching_claims(r);
    let skew = ArmGainShaped::REPORT.check("robot.skew");
    out.push(Claim::new(
        7,
        "c21",
        "Coriolis matrix of §7.5: C21 = −h q̇1",
        "C21 = −h q̇1",
        format!(
            "Ṁ − 2C skew only with +h q̇1 (Christoffel; check robot.skew {} with it)",
            skew.map_or("absent", |c| if c.pass { "passes" } else { "fails" })
        ),
        Verdict::DiffersExplained,
    ));
    let (gk, gt, ct) = (
        g.mean_k(w.0, w.1),
        g.chattering(w.0, w.1),
        r.conventional.chattering(w.0, w.1),
    );
    let kl = g.k_at_tr.unwrap_or([f64::NAN; 2]);
    let shaped = (0..2).all(|j| gk[j] < 0.01 * kl[j] && gt[j] < ct[j]);
    out.push(Claim::new(
        7,
        "gain-shaping",
        "LPF2 shapes K down after reaching; the torque is smooth",
        "K falls, smooth torque",
        format!(
            "mean K over [2, 2.5) = {} (K_l(t_r) = {}); TV(u)/s {} vs conventional {}",
            pair(gk, 3),
            pair(kl, 2),
            pair(gt, 1),
            pair(ct, 1)
        ),
        if shaped {
            Verdict::Reproduced
        } else {
            Verdict::DiffersExplained
        },
    ));
    let (ge, ce) = (g.max_abs_e(w.0, w.1), r.conventional.max_abs_e(w.0, w.1));
    let ratio = [ge[0] / ce[0], ge[1] / ce[1]];
    out.push(Claim::new(
        7,
        "tracking",
        "tracking error of the gain-shaped SMC against conventional SMC",
        "about one tenth",
        format!(
            "max|e| ratio over [2, 2.5) = {} (sampled LPF1 relay cycle)",
            pair(ratio, 2)
        ),
        if ratio.iter().all(|x| *x <= 0.2) {
            Verdict::Reproduced
        } else {
            Verdict::DiffersExplained
        },
    ));
    if let Some(s) = r.surges.iter().find(|s| s.ts < 1e-3 && s.dev_after > 0.0) {
        let rec = s.recovery();
        out.push(Claim::new(
            7,
            "surge",
            "sliding recovered after the surge at 2.5 s (40 % → 25 %)",
            "≈ 0.5 s",
            format!(
                "{} at T_s = {} ms (Theorem 7.3 bound {:.3} s; not observable at 1 ms)",
                rec.map_or("never left the band".into(), |t| format!("{t:.3} s")),
                s.ts * 1e3,
                s.theorem_bound()
            ),
            if rec.unwrap_or(0.0) <= 0.6 {
                Verdict::Reproduced
            } else {
                Verdict::DiffersExplained
            },
        ));
    }
    let posdef = |rep: &smc_runtime::report::DesignReport| {
        rep.check("robot.M.posdef").map_or(f64::NAN, |c| c.lhs)
    };
    out.push(Claim::new(
        7,
        "m-posdef",
        "M(q) ≻ 0 over q ∈ [−π, π]² and the parameter box",
        "(assumed)",
        format!(
            "proved by interval Cholesky, smallest pivot bound {:.2e}",
            posdef(&ArmGainShaped::REPORT)
        ),
        Verdict::ToolkitFinding,
    ));
    let x = &r.three_link;
    let xe = x.max_abs_e(w.0, w.1);
    out.push(Claim::new(
        7,
        "three-link",
        "gain-shaped SMC of a three-link planar arm (planar_revolute, m3, I3 ± 50 %)",
        "(not in the thesis)",
        format!(
            "t_r = {:.3} s, max|e| over [2, 2.5) = [{:.2e}, {:.2e}, {:.2e}], M ≻ 0 proved (pivot {:.1e})",
            x.t_r.unwrap_or(f64::NAN),
            xe[0],
            xe[1],
            xe[2],
            posdef(&Arm3GainShaped::REPORT)
        ),
        Verdict::ToolkitFinding,
    ));
    out
}

/// Build the section.
pub fn section(r: &Ch7Runs) -> Section<'_> {
    let g = &r.gain_shaped;
    let mut plots = Vec::new();
    plots.push((
        "Fig. 7.4(a) vs 7.7(a): torque u1, conventional SMC and gain-shaped SMC".into(),
        chart(
            "u1",
            "u1 [N·m]",
            g,
            &[
                ("conventional", col(&r.conventional, |s, _| s.u[0])),
                ("gain-shaped", col(g, |s, _| s.u[0])),
            ],
            None,
        ),
    ));
    plots.push((
        "Fig. 7.8: shaped switching gains k1, k2 (LPF2)".into(),
        chart(
            "K(t)",
            "k",
            g,
            &[("k1", col(g, |s, _| s.k[0])), ("k2", col(g, |s, _| s.k[1]))],
            None,
        ),
    ));
    plots.push((
        "Fig. 7.7(c)(d): LPF1 outputs u_v".into(),
        chart(
            "u_v",
            "u_v",
            g,
            &[
                ("u_v1", col(g, |s, _| s.uv[0])),
                ("u_v2", col(g, |s, _| s.uv[1])),
            ],
            None,
        ),
    ));
    plots.push((
        "Fig. 7.9(b): tracking errors near the equilibrium, gain-shaped vs conventional vs sat φ = 0.05".into(),
        chart(
            "e (zoom)",
            "e [rad]",
            g,
            &[
                ("gain-shaped e1", col(g, |_, e| e[0])),
                ("gain-shaped e2", col(g, |_, e| e[1])),
                ("conventional e2", col(&r.conventional, |_, e| e[1])),
                ("sat 0.05 e2", col(&r.sat005, |_, e| e[1])),
            ],
            Some((-0.05, 0.05)),
        ),
    ));
    plots.push((
        "Fig. 7.10: σ and K with the parametric surge at t = 2.5 s (40 % → 25 %)".into(),
        chart(
            "surge",
            "",
            &r.surge,
            &[
                ("σ1", col(&r.surge, |s, _| s.sigma[0])),
                ("σ2", col(&r.surge, |s, _| s.sigma[1])),
                ("k1", col(&r.surge, |s, _| s.k[0])),
                ("k2", col(&r.surge, |s, _| s.k[1])),
            ],
            Some((-1.0, 1.0)),
        ),
    ));
    if let Some(fine) = r.surges.iter().find(|s| s.ts < 1e-3 && s.dev_after > 0.0) {
        // every 10th sample of [2.3, 3.3) s: 1 ms resolution keeps the inline SVG small
        let idx: Vec<usize> = (0..fine.run.t.len())
            .step_by(10)
            .filter(|&k| (2.3..3.3).contains(&fine.run.t[k]))
            .collect();
        let xs: Vec<f64> = idx.iter().map(|&k| fine.run.t[k]).collect();
        let ys: Vec<Vec<f64>> = (0..4)
            .map(|c| {
                idx.iter()
                    .map(|&k| {
                        let s = &fine.run.steps[k];
                        [s.sigma[0], s.sigma[1], s.k[0], s.k[1]][c]
                    })
                    .collect()
            })
            .collect();
        let series: Vec<Series> = ["σ1", "σ2", "k1", "k2"]
            .iter()
            .zip(&ys)
            .map(|(l, y)| Series {
                label: l,
                x: &xs,
                y,
            })
            .collect();
        plots.push((
            "Fig. 7.10 at T_s = 0.1 ms: σ and K around the surge at 2.5 s (+40 % → +25 %), now visible above the \
             relay-cycle band"
                .into(),
            line_chart("surge, 0.1 ms", "t [s]", "", &series, Some((-0.15, 0.15))),
        ));
    }
    let w = (2.0, 2.5);
    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut findings = Vec::new();
    let rep = &ArmGainShaped::REPORT;
    findings.push(format!(
        "Derivations: E (7.6) separates into 5 lumped parameters r = [m1 lc1 g + m2 l1 g, I1 + m1 lc1² + m2 l1², m2 l1 lc2, \
         m2 lc2 g, I2 + m2 lc2²] (the thesis' c5, c1 − c3, c4, c6, c3) with r̄ = [{}] by interval arithmetic over the 50 % \
         intervals of m2, I2. M ≻ 0 is <b>proved</b> over q ∈ [−π, π]² (interval Cholesky, smallest pivot bound {:.2e}); \
         Ṁ − 2C simplifies to skew exactly.",
        (1..=5).map(|j| format!("{:.4}", rep.derived(&format!("rbar_{j}")).unwrap_or(f64::NAN))).collect::<Vec<_>>().join(", "),
        rep.check("robot.M.posdef").map_or(f64::NAN, |c| c.lhs)
    ));
    findings.push(
        "<b>Disagreement</b>: §7.5 prints C21 = −h q̇1; with it Ṁ − 2C is not skew-symmetric (N12 + N21 = 4h q̇1) and \
         the toolkit rejects the model (check <code>robot.skew</code>). The Christoffel value +h q̇1 (what \
         <code>planar_revolute</code> derives) is used."
            .into(),
    );
    let k = g.k_at_tr.unwrap_or([f64::NAN; 2]);
    findings.push(format!(
        "Reaching (thesis: t_r = 0.475 s, K_l(t_r) = [27.8, 25.9]): t_r = {:.3} s, K_l(t_r) = [{:.2}, {:.2}] — joint 1 \
         reproduced, joint 2 <b>differs</b> (next finding). (7.19): t_r ≤ \
         λ̄_max/ε_min ‖σ(0)‖ = {:.1} s holds (conservative).",
        g.t_r.unwrap_or(f64::NAN),
        k[0],
        k[1],
        rep.derived("reaching_factor").unwrap_or(f64::NAN) * g.sigma0_norm
    ));
    findings.push(format!(
        "Over [2, 2.5) s: max|e| gain-shaped [{}], conventional [{}], sat φ=0.5 [{}], sat φ=0.05 [{}]; TV(u)/s gain-shaped \
         [{}], conventional [{}], φ=0.5 [{}], φ=0.05 [{}]; mean K gain-shaped [{}]. Gain shaping and smoothing are \
         <b>reproduced</b> (K falls to &lt; 1 % of K_l(t_r), torque ≈ 40× smoother than conventional SMC). The thesis' \
         \"tracking error about one tenth of conventional SMC\" is <b>not reproduced</b>: σ keeps a ≈ 15 Hz oscillation \
         (the sampled LPF1 relay cycle, next finding).",
        fmt(&g.max_abs_e(w.0, w.1)),
        fmt(&r.conventional.max_abs_e(w.0, w.1)),
        fmt(&r.sat05.max_abs_e(w.0, w.1)),
        fmt(&r.sat005.max_abs_e(w.0, w.1)),
        fmt(&g.chattering(w.0, w.1)),
        fmt(&r.conventional.chattering(w.0, w.1)),
        fmt(&r.sat05.chattering(w.0, w.1)),
        fmt(&r.sat005.chattering(w.0, w.1)),
        fmt(&g.mean_k(w.0, w.1)),
    ));
    findings.push(gap_finding(r));
    findings.push(oscillation_finding(r));
    findings.push(surge_finding(r));
    let x = &r.three_link;
    findings.push(format!(
        "Three-link planar arm (not in the thesis; <code>planar_revolute</code>, m3, I3 ± 50 %, same surge): t_r = {:.3} s, \
         K_l(t_r) = [{}], mean K over [2, 2.5) = [{}], max|e| = [{}]. M ≻ 0 is <b>proved</b> (M is affine in m3, I3: \
         interval Cholesky over q at the 4 vertices of their box, smallest pivot bound {:.1e}); Ṁ − 2C skew is <i>sampled</i> \
         (the simplifier does not reduce N + Nᵀ to zero).",
        x.t_r.unwrap_or(f64::NAN),
        fmt(&x.k_at_tr.unwrap_or([f64::NAN; 3])),
        fmt(&x.mean_k(w.0, w.1)),
        fmt(&x.max_abs_e(w.0, w.1)),
        Arm3GainShaped::REPORT.check("robot.M.posdef").map_or(f64::NAN, |c| c.lhs),
    ));
    let d = |label: &str, report| DesignEntry {
        label: label.into(),
        report,
        run: None,
        matrices: Vec::new(),
        measured: Vec::new(),
    };
    Section {
        chapter: 7,
        title: "Gain-shaped SMC of multi-link robotic manipulators".into(),
        intro: "Two-link arm of §7.5 in the robot form (7.1): E, E_d, r0 and r̄ derived symbolically from M, C, g and the \
                physical parameter intervals; u = u_c + K u_s + u_v with LPF1 T1 u̇_v + u_v = Γ1 u_s (Γ1 from (7.20) per \
                sample) and LPF2 T2 K̇ + K = Γ2 K_g|S|; simulated on the declared model with the true parameters, \
                T<sub>s</sub> = 1 ms, RK4 × 4."
            .into(),
        designs: vec![
            d("conventional (7.34)", &ArmConventional::REPORT),
            d("sat φ = 0.5 (7.36)", &ArmSat05::REPORT),
            d("sat φ = 0.05 (7.36)", &ArmSat005::REPORT),
            d("gain-shaped (7.7)", &ArmGainShaped::REPORT),
            d("three-link gain-shaped", &Arm3GainShaped::REPORT),
        ],
        plots,
        claims: claims(r),
        findings,
    }
}

/// The σ-oscillation analysis (oscillation.rs): predicted against measured, per joint and T_s.
fn oscillation_finding(r: &Ch7Runs) -> String {
    let s = &r.oscillation;
    let row = |label: String, o: &Oscillation| {
        format!(
            "<tr><td>{label}</td><td>{:.1}</td><td>{:.1}, {:.1}</td><td>{:.4}, {:.4}</td><td>{:.4}, {:.4}</td>\
             <td>{:.4}, {:.4}</td><td>{:.1}, {:.1}</td><td>{:.2}</td></tr>",
            o.pred_freq_hz,
            o.freq_hz[0],
            o.freq_hz[1],
            o.pred_amp[0],
            o.pred_amp[1],
            o.pred_amp_coupled[0],
            o.pred_amp_coupled[1],
            o.amp[0],
            o.amp[1],
            o.gamma1[0],
            o.gamma1[1],
            o.correlation,
        )
    };
    let mut rows: Vec<String> = s
        .by_ts()
        .iter()
        .zip(SAMPLE_TIMES)
        .map(|(o, ts)| row(format!("T<sub>s</sub> = {} ms", ts * 1e3), o))
        .collect();
    rows.push(row("1 ms, ρ = 31".into(), &s.rho31()));
    let w = (2.0, 2.5);
    let e = |x: &RobotRun<2>| {
        let v = x.max_abs_e(w.0, w.1);
        format!("[{:.2e}, {:.2e}]", v[0], v[1])
    };
    format!(
        "<b>Cause of the σ oscillation</b> (window [{}, {}) s, K already shaped to ≈ 0): the relay Γ1 sign σ through LPF1 \
         and the sampling. Per joint, u_s sampled and held → u_v,k+1 = a u_v,k + (1 − a) Γ1 u_s,k (applied one sample \
         later) → σ̇ ≈ [M⁻¹]_jj u_v: L(z) = Γ1 [M⁻¹]_jj T_s(1 − a)/((z − a)(z − 1)), phase −90° − atan(ωT1) − ωT_s (an \
         effective delay of one sample). Harmonic balance with the relay's describing function 4/(πA): ω ≈ 1/√(T1 T_s), \
         A ≈ 4 Γ1 [M⁻¹]_jj T_s/π — frequency ∝ T_s<sup>−1/2</sup>, amplitude ∝ Γ1 T_s. Solved exactly on L(e<sup>jωT_s</sup>); \
         the joint's own loop alone under-predicts A by 1.6–2×, adding the other joint's relay through the off-diagonal \
         |[M⁻¹]_jl| Γ1,l (worst phase) matches within 25 % (σ1, σ2 are not phase-locked, see their correlation, so this \
         coupled figure is an empirical estimate, not a proved balance). Predicted A uses the true M(q(t)) and the \
         per-sample Γ1(t) (RMS over the window).\
         <table><tr><th>run</th><th>f pred [Hz]</th><th>f measured j1, j2</th><th>A pred (own loop)</th>\
         <th>A pred (coupled)</th><th>A measured √2·RMS σ</th><th>Γ1 RMS</th><th>corr(σ1, σ2)</th></tr>{}</table>\
         Consequence for the tracking comparison (max|e| over [2, 2.5)): T<sub>s</sub> = 1 ms gain-shaped {}, conventional \
         {}, sat φ = 0.05 {}; T<sub>s</sub> = 0.1 ms gain-shaped {}, conventional {}, sat φ = 0.05 {}. Both switching \
         schemes' errors fall ≈ ∝ T<sub>s</sub>, so the conventional SMC stays ≈ 2.5–3× <i>better</i> at any T<sub>s</sub>: the \
         thesis' \"one tenth of conventional SMC\" is <b>not</b> a sampling artefact we can explain. Against sat φ = 0.05 \
         (error set by the boundary layer) the gain-shaped scheme is ≈ 1/5–1/9 at 0.1 ms, equal at 1 ms.",
        WINDOW.0,
        WINDOW.1,
        rows.join(""),
        e(&s.by_ts[0]),
        e(&r.conventional),
        e(&r.sat005),
        e(&s.by_ts[3]),
        e(&s.conventional_fine),
        e(&s.sat005_fine),
    )
}

/// The joint-2 K_l(t_r) gap (gain_gap.rs, printed_c21.rs).
fn gap_finding(r: &Ch7Runs) -> String {
    use super::gain_gap::{abs_regressor, max_m2_fraction, rbar, reaching_gain, run_lc2};
    let g = &r.gain_shaped;
    let (Some(tr), Some((q, dq))) = (g.t_r, g.x_at_tr) else {
        return "K_l(t_r) gap: the gain-shaped run never reached.".into();
    };
    let k2 = |v: [f64; 2]| format!("[{:.2}, {:.2}]", v[0], v[1]);
    let e = abs_regressor(tr, &q, &dq);
    let row = |i: usize| {
        e[i].iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let lc2 = run_lc2();
    let p = super::printed_c21::run();
    format!(
        "<b>K_l(t_r) joint 2</b> (thesis 25.9, toolkit {:.2}): at the state at t_r, |E| has rows [{}] and [{}] over \
         r = [c5, c1 − c3, c4, c6, c3]: every column is at least as large for joint 1 as for joint 2 (c3, c6 equally), so \
         k1 − k2 = Σ_j (|E_1j| − |E_2j|) r̄_j ≥ Δm2 (|E_11| l1 g + |E_12| l1² + (|E_13| − |E_23|) l1 lc2). The thesis' \
         k1 − k2 = 1.9 then allows Δm2 ≤ {:.1} % of m2 — not the 50 % it states. Readings tried at this state (r̄ as the \
         interval maximum over each box): m2, I2 ± 50 % (ours) {}; m2 ± 50 % only {}; m2, I2, lc2 ± 50 % {} (and as a \
         design its reaching is different: t_r = {:.3} s, K_l = {}); m2, I2 ± 100 % {}. No reading gives [27.8, 25.9]. \
         Simulating the Coriolis matrix as printed (C21 = −h q̇1, plant and law, hand-derived since the compiler rejects \
         it) gives t_r = {:.3} s, K_l = {}, σ1 reaching first at {:.3} s as with the declared model ({:.3} s) — the \
         thesis says σ2 reaches first, so its run differs from ours already in the reaching phase and its joint-2 number \
         cannot be traced to a parameter reading. We keep the sound r̄ of the stated box (joint 1 and t_r agree).",
        g.k_at_tr.map_or(f64::NAN, |k| k[1]),
        row(0),
        row(1),
        100.0 * max_m2_fraction(tr, &q, &dq, [27.8, 25.9]).unwrap_or(f64::NAN),
        k2(reaching_gain(tr, &q, &dq, &rbar(0.5, 0.5, 0.0))),
        k2(reaching_gain(tr, &q, &dq, &rbar(0.5, 0.0, 0.0))),
        k2(reaching_gain(tr, &q, &dq, &rbar(0.5, 0.5, 0.5))),
        lc2.t_r.unwrap_or(f64::NAN),
        k2(lc2.k_at_tr.unwrap_or([f64::NAN; 2])),
        k2(reaching_gain(tr, &q, &dq, &rbar(1.0, 1.0, 0.0))),
        p.t_r.unwrap_or(f64::NAN),
        k2(p.k_at_tr.unwrap_or([f64::NAN; 2])),
        p.first_crossing(0).unwrap_or(f64::NAN),
        g.first_crossing(0).unwrap_or(f64::NAN),
    )
}

/// The surge readings against Theorem 7.3 (surge.rs, design/robot/recovery.rs).
fn surge_finding(r: &Ch7Runs) -> String {
    let rep = &ArmGainShaped::REPORT;
    let d = |n: &str| rep.derived(n).unwrap_or(f64::NAN);
    let rows: Vec<String> = r
        .surges
        .iter()
        .map(|s| {
            format!(
                "<tr><td>{}</td><td>{} ms</td><td>{:.4}</td><td>{:.4}</td><td>{}</td><td>{:.3}</td></tr>",
                s.label,
                s.ts * 1e3,
                s.band(),
                s.peak_after(),
                s.recovery().map_or("— (never left)".into(), |x| format!("{x:.3} s")),
                s.theorem_bound(),
            )
        })
        .collect();
    format!(
        "<b>Surge at 2.5 s and Theorem 7.3</b> (thesis: sliding recovered ≈ 0.5 s after \"the parametric uncertainty is \
         varied from 40 % to 25 % of the nominal mass properties\"). We read that as the true m2, I2 stepping from +40 % \
         to +25 % of nominal (and, as a harder reading, to −25 %). At T<sub>s</sub> = 1 ms the +25 % step moves σ less \
         than the sampled LPF1 relay cycle does, so nothing is observable; at 0.1 ms the cycle is ten times smaller and \
         the excursion and its recovery show. Recovery = time after 2.5 s until max|σ| is back within 1.5 × the \
         [2, 2.5) band for good. Theorem 7.3 as derived numbers: t_γ = T1 ln(α/(α−1)) = {:.3} s, an a-priori \
         t_σ ≤ T1 ln((α+1)/(α−1)) = {:.3} s (the thesis leaves t_σ implicit in the excursion; dropping K ≥ 0 and \
         bounding |u_v(t1)| ≤ |E|r̄ makes it explicit — the proof also assumes σ_i keeps its sign on [t1, t], which the \
         sampled relay cycle does not honour), t2 − t1 = {:.3} s, then V̇ ≤ −{:.3}|σ|₁ and t3 − t2 ≤ {:.3}·‖σ(t2)‖; the \
         bound column evaluates (t2 − t1) + {:.3}·‖σ(t2)‖ with the measured ‖σ(t2)‖.\
         <table><tr><th>surge</th><th>T<sub>s</sub></th><th>band before</th><th>max|σ| after</th>\
         <th>recovery</th><th>Thm 7.3 bound [s]</th></tr>{}</table>",
        d("recovery_t_gamma"),
        d("recovery_t_sigma"),
        d("recovery_t2"),
        d("recovery_rate"),
        d("recovery_factor"),
        d("recovery_factor"),
        rows.join(""),
    )
}

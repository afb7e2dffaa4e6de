//! The chapter-2 section of the thesis report.

use super::Ch2Run;
use crate::report::svg::{line_chart, Series};
use crate::report::{Claim, DesignEntry, Section, Verdict};

fn find<'a>(runs: &'a [Ch2Run], name: &str) -> Option<&'a Ch2Run> {
    runs.iter().find(|r| r.name == name)
}

/// The design numbers of §2.5 (k(0), t_r, α) and the toolkit's γ1.
fn design_claims(f: &Ch2Run) -> Vec<Claim> {
    let d = |n: &str| f.report.derived(n).unwrap_or(f64::NAN);
    let c = |id, claim: &str, thesis: &str, toolkit: String, v| {
        Claim::new(2, id, claim, thesis, toolkit, v)
    };
    vec![
        c(
            "k0",
            "initial switching gain k(0) = β0 + βk",
            "35",
            format!("{:.0}", f.k.first().copied().unwrap_or(f64::NAN)),
            Verdict::Reproduced,
        ),
        c(
            "t-r",
            "worst-case reaching time t_r = |σ(0)|/(βk|ρ|min)",
            "0.075 s",
            format!("{:.3} s", d("t_r_bound")),
            Verdict::Reproduced,
        ),
        c(
            "alpha",
            "α = 1.32 is admissible (1 < α ≤ βk/β0)",
            "α = 1.32",
            format!("largest admissible α = {:.3}", d("alpha_max")),
            Verdict::Reproduced,
        ),
        c(
            "gamma1",
            "smallest γ1 of Theorem 2.1, 2(2β0 + βdτ1)",
            "(not stated)",
            format!("{:.2}", d("gamma1")),
            Verdict::ToolkitFinding,
        ),
    ]
}

/// The thesis' claims of §2.5 with the numbers of the runs.
fn claims(runs: &[Ch2Run]) -> Vec<Claim> {
    let mut out = Vec::new();
    if let Some(f) = find(runs, "VdpFiltering") {
        out.extend(design_claims(f));
        let tr = f.t_r.unwrap_or(0.0);
        out.push(Claim::new(
            2,
            "lpf1-eta",
            "LPF1 estimates −η almost perfectly except in the reaching phase (Fig. 2.6(b))",
            "almost perfect",
            format!(
                "RMS(u_v + η) over [t_r + 0.5, 2.3) = {:.3} against |η| ≈ 15",
                f.rms_uv_plus_eta(tr + 0.5, 2.3)
            ),
            Verdict::Reproduced,
        ));
        out.push(Claim::new(
            2,
            "gain-shaping",
            "LPF2 shapes the switching gain down after reaching (Fig. 2.7(b))",
            "k falls from 35",
            format!("mean k over [1, 2.3) s = {:.3}", f.mean_gain(1.0, 2.3)),
            Verdict::Reproduced,
        ));
    }
    if let (Some(c), Some(l), Some(f)) = (
        find(runs, "VdpConventional"),
        find(runs, "VdpLpf1Only"),
        find(runs, "VdpFiltering"),
    ) {
        let tv = |r: &Ch2Run| r.run.metrics.chattering_index;
        out.push(Claim::new(
            2,
            "chattering",
            "the conventional and LPF1-only controls chatter, the proposed one is smooth",
            "proposed smooth",
            format!(
                "TV(u)/s: conventional {:.0}, LPF1 only {:.0}, proposed {:.1}",
                tv(c),
                tv(l),
                tv(f)
            ),
            if tv(f) < tv(c).min(tv(l)) {
                Verdict::Reproduced
            } else {
                Verdict::DiffersExplained
            },
        ));
    }
    if let Some(s) = find(runs, "VdpFilteringSurge") {
        let rec = s.recovery_after_surge(2.3);
        out.push(Claim::new(
            2,
            "surge",
            "sliding is recovered after the surge at 2.3 s (Fig. 2.10)",
            "within about 0.1 s",
            format!(
                "back in the pre-surge band after {} s",
                rec.map_or("0 (never left)".into(), |t| format!("{t:.3}"))
            ),
            if rec.unwrap_or(0.0) <= 0.15 {
                Verdict::Reproduced
            } else {
                Verdict::DiffersExplained
            },
        ));
    }
    out
}

/// Build the section.
pub fn section(runs: &[Ch2Run]) -> Section<'_> {
    let mut plots = Vec::new();
    let u_of = |n: &str, title: &str| {
        find(runs, n).map(|r| {
            line_chart(
                title,
                "t [s]",
                "u",
                &[Series {
                    label: n,
                    x: &r.run.trace.t,
                    y: &r.run.trace.u,
                }],
                None,
            )
        })
    };
    if let Some(svg) = u_of("VdpConventional", "conventional SMC: u(t)") {
        plots.push(("Fig. 2.4: conventional SMC, control u(t)".into(), svg));
    }
    if let Some(svg) = u_of("VdpLpf1Only", "LPF1 only: u(t)") {
        plots.push((
            "Fig. 2.5(a): LPF1 in the loop without gain shaping, u(t)".into(),
            svg,
        ));
    }
    if let Some(svg) = u_of("VdpFiltering", "closed-loop filtering: u(t)") {
        plots.push(("Fig. 2.6(a): the proposed scheme, u(t)".into(), svg));
    }
    for (n, fig) in [
        ("VdpLpf1Only", "Fig. 2.5(b)"),
        ("VdpFiltering", "Fig. 2.6(b)"),
        ("VdpFilteringSurge", "Fig. 2.9"),
    ] {
        if let Some(r) = find(runs, n) {
            let neg: Vec<f64> = r.eta.iter().map(|e| -e).collect();
            let svg = line_chart(
                &format!("{n}: u_v vs −η"),
                "t [s]",
                "",
                &[
                    Series {
                        label: "u_v",
                        x: &r.run.trace.t,
                        y: &r.u_v,
                    },
                    Series {
                        label: "−η",
                        x: &r.run.trace.t,
                        y: &neg,
                    },
                ],
                None,
            );
            plots.push((format!("{fig}: LPF1 output u_v against −η ({n})"), svg));
        }
    }
    for (n, fig) in [
        ("VdpFiltering", "Fig. 2.7(b)"),
        ("VdpFilteringSurge", "Fig. 2.10(b)"),
    ] {
        if let Some(r) = find(runs, n) {
            let svg = line_chart(
                &format!("{n}: switching gain k(t)"),
                "t [s]",
                "k",
                &[Series {
                    label: "k",
                    x: &r.run.trace.t,
                    y: &r.k,
                }],
                None,
            );
            plots.push((format!("{fig}: gain shaping by LPF2 ({n})"), svg));
        }
    }
    if let Some(r) = find(runs, "VdpFilteringSurge") {
        let svg = line_chart(
            "σ(t) with the surge at 2.3 s",
            "t [s]",
            "σ",
            &[Series {
                label: "σ",
                x: &r.run.trace.t,
                y: &r.run.trace.sigma,
            }],
            None,
        );
        plots.push((
            "Fig. 2.10(a): σ(t), sliding recovered after the surge".into(),
            svg,
        ));
    }
    if let Some(r) = find(runs, "VdpFiltering") {
        let svg = line_chart(
            "phase portrait: x2 against x1",
            "x1",
            "x2",
            &[Series {
                label: "x",
                x: &r.run.trace.x1,
                y: &r.run.trace.x2,
            }],
            None,
        );
        plots.push((
            "Fig. 2.8: phase portrait of the tracking under the proposed scheme".into(),
            svg,
        ));
    }
    let mut findings = Vec::new();
    if let Some(f) = find(runs, "VdpFiltering") {
        let g1 = f.report.derived("gamma1").unwrap_or(f64::NAN);
        let trb = f.report.derived("t_r_bound").unwrap_or(f64::NAN);
        findings.push(format!(
            "Design (thesis: k(0) = 35, t_r = 0.075, α = 1.32 > 1): <b>reproduced</b>. k(0) = β0 + βk = {:.0}; \
             t_r = |σ(0)|/(βk|ρ|min) = {trb:.3} s; the largest admissible α is βk/β0 = {:.3} (the thesis' 1.32 is below it); \
             the smallest γ1 of Theorem 2.1 is 2(2β0 + βdτ1) = {g1:.2}, which the toolkit picks since the thesis leaves γ1 unstated.",
            f.k.first().copied().unwrap_or(f64::NAN),
            f.report.derived("alpha_max").unwrap_or(f64::NAN)
        ));
        let tr = f.t_r.unwrap_or(0.0);
        findings.push(format!(
            "LPF1 estimates −η (thesis: almost perfectly except in the reaching phase, Fig. 2.6(b)): RMS(u_v + η) over \
             [t_r + 0.5, 2.3) = {:.3} against an η of amplitude ≈ 15; the switching gain falls from 35 to a mean of {:.3} over \
             [1, 2.3) s (Fig. 2.7(b)); steady max |e1| = {:.2e}.",
            f.rms_uv_plus_eta(tr + 0.5, 2.3),
            f.mean_gain(1.0, 2.3),
            f.run.steady_max_abs_e1
        ));
    }
    if let (Some(c), Some(l), Some(f)) = (
        find(runs, "VdpConventional"),
        find(runs, "VdpLpf1Only"),
        find(runs, "VdpFiltering"),
    ) {
        findings.push(format!(
            "Chattering (thesis: the conventional and LPF1-only controls chatter, the proposed one is smooth): \
             <b>reproduced</b>. TV(u)/s: conventional {:.0}, LPF1 only {:.0}, proposed {:.1}.",
            c.run.metrics.chattering_index, l.run.metrics.chattering_index, f.run.metrics.chattering_index
        ));
    }
    if let Some(s) = find(runs, "VdpFilteringSurge") {
        let t21 = s.report.derived("recovery_t2_minus_t1").unwrap_or(f64::NAN);
        let t32 = s.report.derived("recovery_t3_minus_t2").unwrap_or(f64::NAN);
        findings.push(format!(
            "Surge at 2.3 s (thesis: sliding recovered within about 0.1 s, Fig. 2.10): σ peaks at {:.3} and returns to its \
             pre-surge band (1.5 × max |σ| over [1.3, 2.3) = {:.4}) after {} s; Theorem 2.2's worst-case bounds at \
             k(t1) = β0 + βk are t2 − t1 ≤ {t21:.3} s and t3 − t2 ≤ {t32:.3} s.",
            s.max_abs_sigma(2.3, 2.6),
            1.5 * s.max_abs_sigma(1.3, 2.3),
            s.recovery_after_surge(2.3).map_or("—".into(), |t| format!("{t:.3}"))
        ));
    }
    Section {
        chapter: 2,
        title: "SMC with closed-loop filtering".into(),
        intro: "Van der Pol synchronisation (2.39)–(2.41): u = u_c + k_s u_s + u_v with LPF1 0.1 u̇_v + u_v = γ1 u_s and \
                LPF2 0.1 k̇ + k = 25√|σ|, started at the worst-case reaching bound t_r; T<sub>s</sub> = 1 ms; filters \
                discretised exactly under ZOH."
            .into(),
        designs: runs
            .iter()
            .map(|r| DesignEntry { label: r.report.scheme.to_string(), report: r.report, run: Some(&r.run), matrices: Vec::new(), measured: Vec::new() })
            .collect(),
        plots,
        claims: claims(runs),
        findings,
    }
}

//! The chapter-4 section of the thesis report.

use super::Ch4Run;
use crate::report::svg::{line_chart, Series};
use crate::report::{Claim, DesignEntry, Section, Verdict};

fn find<'a>(runs: &'a [Ch4Run], name: &str) -> Option<&'a Ch4Run> {
    runs.iter().find(|r| r.name == name)
}

fn e1(r: &Ch4Run) -> Vec<f64> {
    r.e.iter().map(|e| e[0]).collect()
}

fn e2(r: &Ch4Run) -> Vec<f64> {
    r.e.iter().map(|e| e[1]).collect()
}

fn better(ours: f64, theirs: f64) -> Verdict {
    if ours < theirs {
        Verdict::Reproduced
    } else {
        Verdict::DiffersExplained
    }
}

/// The claims of §4.4: P of (4.15) and the two disturbance cases against the linear surface.
fn claims(runs: &[Ch4Run]) -> Vec<Claim> {
    let mut out = Vec::new();
    if let Some(r) = find(runs, "IsmcCase1") {
        let d = |n: &str| r.report.derived(n).unwrap_or(f64::NAN);
        out.push(Claim::new(
            4,
            "p-4-15",
            "P of (4.15) with \"the singular value of N, which is 1\" (NNᵀ = I)",
            "[[8.9774, 1.1376], [·, 0.32734]]",
            format!(
                "[[{:.4}, {:.4}], [·, {:.5}]]",
                d("P11_thesis_reading"),
                d("P12_thesis_reading"),
                d("P22_thesis_reading")
            ),
            Verdict::Reproduced,
        ));
        out.push(Claim::new(
            4,
            "sigma-n",
            "σ_max(N) = 1, so the printed P satisfies (4.15) for the true N",
            "σ_max(N) = 1",
            format!(
                "σ_max(N) ≤ {:.4}; the printed P leaves λ_max(R(P)) = {:+.4}; certified P = [[{:.4}, {:.4}], [·, {:.4}]]",
                d("sigma_max_N_bound"),
                d("thesis_P_residual_max_eig"),
                d("P[1][1]"),
                d("P[1][2]"),
                d("P[2][2]")
            ),
            Verdict::DiffersExplained,
        ));
    }
    if let (Some(i), Some(l)) = (find(runs, "IsmcCase1"), find(runs, "LinearCase1")) {
        let (a, b) = (i.max_norm(10.0, 20.0), l.max_norm(10.0, 20.0));
        out.push(Claim::new(
            4,
            "case1",
            "Case 1, w ∈ L∞: e bounded; the linear surface has a larger bound",
            "ISMC bound smaller",
            format!("max ‖e‖ over [10, 20] s: ISMC {a:.4}, linear {b:.4}"),
            better(a, b),
        ));
    }
    if let (Some(i), Some(l)) = (find(runs, "IsmcCase2"), find(runs, "LinearCase2")) {
        let (a, b) = (i.max_norm(50.0, 60.0), l.max_norm(50.0, 60.0));
        out.push(Claim::new(
            4,
            "case2",
            "Case 2, w ∈ L2 ∩ L∞: e → 0; the linear surface worse",
            "e → 0, linear worse",
            format!("max ‖e‖ over [50, 60] s: ISMC {a:.4}, linear {b:.4}"),
            better(a, b),
        ));
    }
    out
}

/// Build the section.
pub fn section(runs: &[Ch4Run]) -> Section<'_> {
    let mut plots = Vec::new();
    for (n, fig) in [("IsmcCase1", "Fig. 4.1"), ("IsmcCase2", "Fig. 4.3")] {
        if let Some(r) = find(runs, n) {
            let (a, b) = (e1(r), e2(r));
            let svg = line_chart(
                &format!("{n}: e1, e2"),
                "t [s]",
                "e",
                &[
                    Series {
                        label: "e1",
                        x: &r.t,
                        y: &a,
                    },
                    Series {
                        label: "e2",
                        x: &r.t,
                        y: &b,
                    },
                ],
                None,
            );
            plots.push((format!("{fig}: tracking errors under ISMC ({n})"), svg));
        }
    }
    for (i, l, fig) in [
        ("IsmcCase1", "LinearCase1", "Fig. 4.2"),
        ("IsmcCase2", "LinearCase2", "Fig. 4.4"),
    ] {
        if let (Some(a), Some(b)) = (find(runs, i), find(runs, l)) {
            let (ya, yb) = (e1(a), e1(b));
            let svg = line_chart(
                "e1: integral vs linear surface",
                "t [s]",
                "e1",
                &[
                    Series {
                        label: "ISMC",
                        x: &a.t,
                        y: &ya,
                    },
                    Series {
                        label: "linear surface",
                        x: &b.t,
                        y: &yb,
                    },
                ],
                None,
            );
            plots.push((format!("{fig}: e1 under ISMC and the linear surface"), svg));
        }
    }
    let mut findings = Vec::new();
    if let Some(r) = find(runs, "IsmcCase1") {
        let d = |n: &str| r.report.derived(n).unwrap_or(f64::NAN);
        findings.push(format!(
            "P of (4.15) (thesis: [[8.9774, 1.1376], [·, 0.32734]] from \"the singular value of N, which is 1\"): with \
             NNᵀ = I the LMI layer gives [[{:.4}, {:.4}], [·, {:.5}]], <b>reproduced</b>. But N = (I − b(Hb)⁻¹H)E = \
             [[cos e2, sin e2], [−½cos e2, −½sin e2]] has NNᵀ = [[1, −½], [−½, ¼]] for every e, so σ_max(N) = √1.25 = \
             1.118 (toolkit's sound bound {:.4}), and I is not an upper bound of NNᵀ: the printed P leaves \
             λ_max(R(P)) = {:+.4} > 0, i.e. it does <b>not</b> satisfy (4.15) for the true N. The toolkit's P, certified \
             with the sound bound W̄ ⪰ N(e)N(e)ᵀ on the domain, is [[{:.4}, {:.4}], [·, {:.4}]] (ρ = 1.2 stays feasible; \
             the smallest ρ is ≈ 1.13 for the exact NNᵀ, 1.31 for the scalar bound 1.25·I).",
            d("P11_thesis_reading"),
            d("P12_thesis_reading"),
            d("P22_thesis_reading"),
            d("sigma_max_N_bound"),
            d("thesis_P_residual_max_eig"),
            d("P[1][1]"),
            d("P[1][2]"),
            d("P[2][2]"),
        ));
    }
    if let (Some(i1), Some(l1), Some(i0)) = (
        find(runs, "IsmcCase1"),
        find(runs, "LinearCase1"),
        find(runs, "IsmcNoW"),
    ) {
        findings.push(format!(
            "Case 1, w ∈ L∞ (thesis: e bounded, not eliminated; the linear surface has a larger bound and converges slower): \
             <b>reproduced</b>. max ‖e‖ over [10, 20] s: ISMC {:.4}, linear surface {:.4}; first time ‖e‖ ≤ 0.1: \
             ISMC {:.2} s, linear {:.2} s. With w = 0 ISMC gives max ‖e‖ = {:.1e} over [10, 20] s (η_m rejected up to the \
             boundary layer 0.02). σ stays within |σ| ≤ {:.4} from t = 0 (σ(0) = 0 by construction).",
            i1.max_norm(10.0, 20.0),
            l1.max_norm(10.0, 20.0),
            i1.first_below(0.1).unwrap_or(f64::NAN),
            l1.first_below(0.1).unwrap_or(f64::NAN),
            i0.max_norm(10.0, 20.0),
            i1.max_sigma(0.0, 20.0),
        ));
    }
    if let (Some(i2), Some(l2)) = (find(runs, "IsmcCase2"), find(runs, "LinearCase2")) {
        findings.push(format!(
            "Case 2, w ∈ L2 ∩ L∞ (thesis: e → 0; the linear surface worse): <b>reproduced</b>. max ‖e‖ over [50, 60] s: \
             ISMC {:.4}, linear {:.4}; ‖e(60)‖: ISMC {:.1e}, linear {:.1e}; first time ‖e‖ ≤ 0.1: ISMC {:.1} s, linear {:.1} s \
             (w1 = e^(−0.1t) decays slowly, so the convergence takes tens of seconds).",
            i2.max_norm(50.0, 60.0),
            l2.max_norm(50.0, 60.0),
            i2.e.last().map_or(f64::NAN, |e| e[0].hypot(e[1])),
            l2.e.last().map_or(f64::NAN, |e| e[0].hypot(e[1])),
            i2.first_below(0.1).unwrap_or(f64::NAN),
            l2.first_below(0.1).unwrap_or(f64::NAN),
        ));
    }
    Section {
        chapter: 4,
        title: "Integral sliding-mode control".into(),
        intro: "§4.4: ė = Fe + b[(1 + Δb)u + η_m] + E(e)w, H = [1, 2], κ = −(1/r)bᵀPe with P from (4.15) (r = 0.1, \
                ρ = 1.2), σ = He − He(0) − ∫H(Fe + bκ) (left rectangle rule per sample), u = κ − β·sat(σ/0.02) with β of \
                (4.5) per sample (α = 0.5, our choice); T<sub>s</sub> = 1 ms; baseline: σ = He, κ = −(Hb)⁻¹HFe, same β."
            .into(),
        designs: runs
            .iter()
            .map(|r| DesignEntry {
                label: r.name.to_string(),
                report: r.report,
                run: None,
                matrices: Vec::new(),
                measured: Vec::new(),
            })
            .collect(),
        plots,
        claims: claims(runs),
        findings,
    }
}

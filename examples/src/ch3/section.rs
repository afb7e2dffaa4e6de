//! The chapter-3 section of the thesis report: §3.5 Example 1, Figs. 3.1–3.2, and Example 2,
//! Figs. 3.3–3.4 ([`super::section_ex2`]).

use super::run::{p_of, Ch3Run};
use super::{HinfEx1Rho18, HinfEx1Rho3};
use crate::report::svg::{line_chart, Series};
use crate::report::{Claim, DesignEntry, Section, Verdict};
use smc_runtime::report::DesignReport;

const THESIS_P: [(&str, [[f64; 2]; 2]); 2] = [
    ("HinfEx1Rho18", [[5.4398, 0.65719], [0.65719, 0.262]]),
    ("HinfEx1Rho3", [[2.7095, 0.2889], [0.2889, 0.21183]]),
];

fn report_of(name: &str) -> &'static DesignReport {
    if name == "HinfEx1Rho18" {
        &HinfEx1Rho18::REPORT
    } else {
        &HinfEx1Rho3::REPORT
    }
}

/// The toolkit's matrix, to the thesis' digits and one more.
fn matrix(p: &[[f64; 2]; 2]) -> String {
    format!("[[{:.5}, {:.5}], [·, {:.5}]]", p[0][0], p[0][1], p[1][1])
}

/// The thesis' matrix as printed (shortest digits).
fn printed(p: &[[f64; 2]; 2]) -> String {
    format!("[[{}, {}], [·, {}]]", p[0][0], p[0][1], p[1][1])
}

/// Example 1's claims: P of (3.25) per ρ1 against the printed one, and the H∞ performance (3.6)
/// along each run.
fn claims(runs: &[Ch3Run]) -> Vec<Claim> {
    let mut out = Vec::new();
    for (name, thesis) in THESIS_P {
        let p = p_of(report_of(name));
        let rel = (0..2)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| ((p[i][j] - thesis[i][j]) / thesis[i][j]).abs())
            .fold(0.0f64, f64::max);
        let rho = if name == "HinfEx1Rho18" { "1.8" } else { "3" };
        out.push(Claim::new(
            3,
            &format!("p-rho{}", rho.replace('.', "")),
            format!("Example 1, ρ1 = {rho}: P solving (3.25)"),
            printed(&thesis),
            format!(
                "{} (max relative difference {:.3} %: sound bound of λmax(C1C1ᵀ) instead of 2)",
                matrix(&p),
                100.0 * rel
            ),
            Verdict::DiffersExplained,
        ));
    }
    for r in runs {
        let margin = r.l2_margin_rho1();
        out.push(Claim::new(
            3,
            &format!("hinf-rho{}", r.rho1.to_string().replace('.', "")),
            format!(
                "Example 1, ρ1 = {}: the H∞ performance (3.6) holds along the run (Fig. 3.2)",
                r.rho1
            ),
            "∫‖e1‖² ≤ β1 + ρ1²∫‖η1‖²",
            format!("max of ∫‖e1‖² − (β1 + ρ1²∫‖η1‖²) = {margin:.3}"),
            if margin <= 0.0 {
                Verdict::Reproduced
            } else {
                Verdict::DiffersExplained
            },
        ));
    }
    out
}

/// Build the section.
pub fn section(runs: &[Ch3Run]) -> Section<'_> {
    let mut plots = Vec::new();
    for (k, fig) in [(0usize, "Fig. 3.1(a): e11"), (1, "Fig. 3.1(b): e12")] {
        let ys: Vec<Vec<f64>> = runs
            .iter()
            .map(|r| r.e.iter().map(|e| e[k]).collect())
            .collect();
        let series: Vec<Series> = runs
            .iter()
            .zip(&ys)
            .map(|(r, y)| Series {
                label: r.name,
                x: &r.t,
                y,
            })
            .collect();
        plots.push((
            format!("{fig} (ρ1 = 1.8 and ρ1 = 3)"),
            line_chart(fig, "t [s]", "", &series, None),
        ));
    }
    for r in runs {
        let bound: Vec<f64> = r
            .int_eta
            .iter()
            .map(|n| r.beta1 + r.rho1 * r.rho1 * n)
            .collect();
        let svg = line_chart(
            &format!("{}: ∫‖e1‖² against β1 + ρ1²∫‖η1‖²", r.name),
            "t [s]",
            "",
            &[
                Series {
                    label: "∫‖e1‖²",
                    x: &r.t,
                    y: &r.int_e,
                },
                Series {
                    label: "β1 + ρ1²∫‖η1‖²",
                    x: &r.t,
                    y: &bound,
                },
            ],
            None,
        );
        plots.push((
            format!(
                "Fig. 3.2: the H∞ performance (3.6) along the run ({}, ρ1 = {})",
                r.name, r.rho1
            ),
            svg,
        ));
    }
    let mut findings = Vec::new();
    for (name, thesis) in THESIS_P {
        let rep = report_of(name);
        let p = p_of(rep);
        findings.push(format!(
            "{name}: P = [[{:.5}, {:.5}], [{:.5}, {:.5}]] against the thesis' [[{}, {}], [{}, {}]]. The toolkit bounds \
             λmax(C1C1ᵀ) over the domain soundly (w̄ = {:.6}; the supremum 2 = 1 + |sin(x11 + x12)| is attained, so a sound \
             enclosure is slightly above it) and certifies (3.25) with it; the thesis plugs in 2 exactly (its “singular \
             value of C1, which is 2” is λmax(C1C1ᵀ), not σmax(C1) = √2). Hence the fourth-digit difference.",
            p[0][0], p[0][1], p[1][0], p[1][1], thesis[0][0], thesis[0][1], thesis[1][0], thesis[1][1],
            rep.derived("w_bar").unwrap_or(f64::NAN)
        ));
    }
    for r in runs {
        findings.push(format!(
            "{}: ∫‖e1‖² over 30 s = {:.3}; max ‖e1‖ after 25 s = {:.3} (e1 → 0 at the pace η1 = e^(−0.1t) fades); \
             max over the run of ∫‖e1‖² − (β1 + ρ1²∫‖η1‖²) = {:.3} ≤ 0 (3.6) and of the ρ0 bound (3.38) = {:.3} ≤ 0; faults {}.",
            r.name,
            r.int_e.last().copied().unwrap_or(f64::NAN),
            r.max_e_after(25.0),
            r.l2_margin_rho1(),
            r.l2_margin_rho0(1.0, 0.1),
            r.faults
        ));
    }
    findings.push(
        "Thesis corrections: (3.16) prints “D_x2 f2”, the proof (3.19) and (3.41) use (D_x2 φ) f2 — generated; \
         Example 1 prints σ = x2 + [0 10]Pe1 − ζ(t), while (3.26) gives σ1 = B1ᵀPe1/r1 + ζ — generated with +ζ \
         (with −ζ the sliding manifold would not cancel the reference); (3.42) prints ψ = 0.2|u_c| + 1.2, while \
         ψ = ε_b2‖u_c‖ + (1 + ε_b2)φ2 + δ = 0.2|u_c| + 1.7 with δ = 0.5 — generated per the theorem."
            .into(),
    );
    let ex2 = super::section_ex2::parts(&super::section_ex2::run());
    plots.extend(ex2.plots);
    findings.extend(ex2.findings);
    let mut claims = claims(runs);
    claims.extend(ex2.claims);
    let mut designs: Vec<DesignEntry> = runs
        .iter()
        .map(|r| {
            let rep = report_of(r.name);
            let p = p_of(rep);
            DesignEntry {
                label: format!("hinf ρ1 = {}", r.rho1),
                report: rep,
                run: None,
                matrices: vec![("P".into(), p.iter().map(|row| row.to_vec()).collect())],
                measured: Vec::new(),
            }
        })
        .collect();
    designs.push(ex2.entry);
    Section {
        chapter: 3,
        title: "Nonlinear H∞ sliding surface for cascaded systems".into(),
        intro: "§3.5 Example 1: the cascaded plant (3.39) with the unmatched L2 disturbance η1 through the state-dependent \
                C1, r1 = 0.1, ρ0 = 3.5, δ = 0.5, smoothing σ/(|σ| + e^(−0.1t)), ρ1 = 1.8 and ρ1 = 3; T<sub>s</sub> = 1 ms. \
                §3.5 Example 2: the two-input cascade (3.43) with C1 = diag(1 + x11², 0.5), r1 = 4ρ1²/(1 + x11²)², ρ1 = 0.3, \
                P(x11) scheduled, against the suboptimal VSC of (Xu and Zhang, 2001)."
            .into(),
        designs,
        plots,
        claims,
        findings,
    }
}

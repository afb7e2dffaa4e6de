//! The chapter-5 section of the thesis report: σ(t) (Fig. 5.1), k(t) (Fig. 5.2) and u(t) for
//! b = +1 (the thesis) and b = −1, one controller.

use super::Ch5Run;
use crate::report::svg::{line_chart, Series};
use crate::report::{Claim, DesignEntry, Section, Verdict};

/// The §5.4 runs (the first-order example; the second-order runs only add findings).
fn thesis_runs(runs: &[Ch5Run]) -> impl Iterator<Item = &Ch5Run> {
    runs.iter().filter(|r| r.label.starts_with("b ="))
}

fn chart(runs: &[Ch5Run], title: &str, y: &str, pick: impl Fn(&Ch5Run) -> &[f64]) -> String {
    let series: Vec<Series> = thesis_runs(runs)
        .map(|r| Series {
            label: r.label,
            x: &r.run.trace.t,
            y: pick(r),
        })
        .collect();
    line_chart(title, "t [s]", y, &series, None)
}

/// Per run: σ → 0 (Fig. 5.1) and k bounded (Fig. 5.2); the thesis' b = +1 is its claim, the
/// other runs are the toolkit's.
fn claims(runs: &[Ch5Run]) -> Vec<Claim> {
    let mut out = Vec::new();
    for r in runs {
        let t_end = r.run.trace.t.last().copied().unwrap_or(0.0);
        let sigma = r.max_abs_sigma(t_end - 2.0, t_end);
        let thesis = r.label == "b = +1";
        let slug: String = r
            .label
            .chars()
            .filter_map(|c| match c {
                '+' => Some('p'),
                '−' | '-' => Some('m'),
                c if c.is_ascii_alphanumeric() => Some(c),
                _ => None,
            })
            .collect();
        out.push(Claim::new(
            5,
            &format!("sigma-k-{slug}"),
            format!("{}: σ → 0 (Fig. 5.1) with k(t) bounded (Fig. 5.2)", r.label),
            if thesis {
                "σ → 0, k bounded"
            } else {
                "(not in the thesis)"
            },
            format!(
                "max |σ| over the last 2 s = {sigma:.2e}; max |k| = {:.3}, final k = {:.3}",
                r.max_abs_k(),
                r.final_k()
            ),
            match (thesis, sigma < 0.01 && r.max_abs_k().is_finite()) {
                (false, _) => Verdict::ToolkitFinding,
                (true, true) => Verdict::Reproduced,
                (true, false) => Verdict::DiffersExplained,
            },
        ));
    }
    out
}

/// Build the section from the §5.4 runs ([`super::run_all`]) and, optionally, the second-order
/// runs of Remark 5.1 ([`super::run_second_order`]), which add findings but no plots.
pub fn section(runs: &[Ch5Run]) -> Section<'_> {
    let plots = vec![
        (
            "Fig. 5.1: σ(t) → 0 for b = +1 (thesis) and b = −1 (same controller)".to_string(),
            chart(runs, "σ(t)", "σ", |r| &r.run.trace.sigma),
        ),
        (
            "Fig. 5.2: the adaptive gain k(t) stays bounded".to_string(),
            chart(runs, "k(t)", "k", |r| &r.k),
        ),
        (
            "u(t) = v(k)·z".to_string(),
            chart(runs, "u(t)", "u", |r| &r.run.trace.u),
        ),
    ];
    let mut findings = Vec::new();
    for r in runs {
        let t_end = r.run.trace.t.last().copied().unwrap_or(0.0);
        findings.push(format!(
            "{}: max |σ| over the last 2 s = {:.2e}; |σ| ≤ 0.01 for good after t = {}; k bounded, max |k| = {:.3}, \
             final k = {:.3} with v(k) = {:.3}, so b·v(k) = {:.3} (the proof needs b·v(k) &lt; 0 in sliding); {} faults.",
            r.label,
            r.max_abs_sigma(t_end - 2.0, t_end),
            r.settled_into(0.01).map_or("0".into(), |t| format!("{t:.2} s")),
            r.max_abs_k(),
            r.final_k(),
            r.v.last().copied().unwrap_or(f64::NAN),
            r.b * r.v.last().copied().unwrap_or(f64::NAN),
            r.run.faults
        ));
    }
    if runs.iter().any(|r| r.label.starts_with("n = 2")) {
        findings.push(
            "Remark 5.1 for n = 2 (not in the thesis, which gives no example): ẍ = η + b·u, σ = e2 + 2e1, x1d = sin t, \
             β_η = 0.5 + 0.5x1², ε = 0.5, the same generated controller for b = ±2 (findings above)."
                .into(),
        );
    }
    findings.push(
        "Thesis: σ = 0 is achieved (Fig. 5.1) and k(t) is bounded (Fig. 5.2), b = 1 only: <b>reproduced</b>, and for b = −1 with \
         the same controller. The directions are not symmetric for v = k²cos k started at k(0) = 0: b = +1 needs v(k) &lt; 0, \
         reached in the lobe (π/2, 3π/2) where |v| ≈ 4; b = −1 needs v(k) &gt; 0, but the first positive lobe peaks at \
         v ≈ 0.56, too small to dominate ẋ_d and η here, so k crosses the negative lobe into (3π/2, 5π/2) where |v| ≈ 40: a longer \
         transient and, with sign switching, a sampled-data chattering band ∝ T<sub>s</sub>·|b·v(k)|·(β_η + ε) about ten times wider."
            .into(),
    );
    findings.push(
        "Remark 5.1 as printed is not consistent with (5.2)–(5.3): its g = (∂σ/∂e<sub>n</sub>)⁻¹ Σ (∂σ/∂e<sub>n</sub>) e<sub>i+1</sub> \
         must read (∂σ/∂e<sub>n</sub>)⁻¹ Σ (∂σ/∂e<sub>i</sub>) e<sub>i+1</sub> (chain rule), and with the errors it defines, \
         e<sub>1</sub> = x<sub>1</sub> − x<sub>1d</sub>, its k̇ = −αzσ and −(β_η + ε)sign(ασ) do not reduce to (5.2)–(5.3) at n = 1 \
         (α = −1 there). It holds with the chapter's convention e = x_d − x and α &gt; 0 only. The toolkit derives the law \
         itself: k̇ = aσz, z = (σ + θ)/a + (β_η + ε)sign(aσ) with θ = σ̇|<sub>u=η=0</sub> and a = ∂σ̇/∂(b·u), valid for either \
         sign of a, and exactly (5.2)–(5.3) for σ = x_d − x."
            .into(),
    );
    Section {
        chapter: 5,
        title: "Adaptive VSC without a priori knowledge of the control direction".into(),
        intro: "ẋ = η + b·u with the sign of b unknown (declared `b in [-2, 2]`, never used by the controller), \
                η = 2x²sin(πt), β_η = 2x², x_d = 0.2 + 0.2 sin²(πt), σ = x_d − x, ε = 0.5, x(0) = 0.5; u = v(k)z, \
                v(k) = k²cos k, k̇ = −zσ integrated by forward Euler per sample; T<sub>s</sub> = 0.1 ms (the thesis gives none), \
                k(0) = 0."
            .into(),
        designs: runs
            .iter()
            .map(|r| DesignEntry {
                label: format!("{} ({})", r.report.scheme, r.label),
                report: r.report,
                run: Some(&r.run),
                matrices: Vec::new(),
                measured: Vec::new(),
            })
            .collect(),
        plots,
        claims: claims(runs),
        findings,
    }
}

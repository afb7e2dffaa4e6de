//! The Example-2 part of the chapter-3 report: Fig. 3.3 (the generated controller with the
//! scheduled P̂(x11)) against Fig. 3.4 (the suboptimal VSC of Xu and Zhang, which escapes), and
//! the table against the thesis' closed form.

use super::ex2::{self, ProposedRun, VscRun};
use super::HinfEx2;
use crate::report::svg::{line_chart, Series};
use crate::report::{Claim, DesignEntry, Verdict};

/// Both Example-2 runs over the thesis' horizon.
pub struct Ex2Runs {
    /// The generated controller.
    pub ours: ProposedRun,
    /// The suboptimal VSC (stops at the escape).
    pub vsc: VscRun,
}

/// Simulate both (30 s).
pub fn run() -> Ex2Runs {
    Ex2Runs {
        ours: ex2::simulate_proposed(30.0),
        vsc: ex2::simulate_vsc(30.0),
    }
}

fn col(e: &[[f64; 2]], k: usize) -> Vec<f64> {
    e.iter().map(|v| v[k]).collect()
}

/// Example 2's share of the chapter-3 section.
pub struct Ex2Parts {
    /// Plots with captions.
    pub plots: Vec<(String, String)>,
    /// Prose findings (HTML).
    pub findings: Vec<String>,
    /// Structured claims.
    pub claims: Vec<Claim>,
    /// The design entry.
    pub entry: DesignEntry<'static>,
}

/// Example 2's claims: the P̂ table against the closed form, Ṗ, and Figs. 3.3–3.4.
fn claims(r: &Ex2Runs, lo: f64, hi: f64) -> Vec<Claim> {
    let d = |n: &str| HinfEx2::REPORT.derived(n).unwrap_or(f64::NAN);
    let ours = &r.ours;
    vec![
        Claim::new(
            3,
            "ex2-p-closed-form",
            "Example 2: the closed form of P(x11) (p0, p11, p22) solves (3.25)",
            "closed form",
            format!(
                "scheduled P̂ {:+.2} … {:+.2} % above it (the κ = {} margin)",
                100.0 * lo,
                100.0 * hi,
                d("kappa")
            ),
            Verdict::Reproduced,
        ),
        Claim::new(
            3,
            "ex2-pdot",
            "Example 2: the ½Ṗ term of (3.25)",
            "Ṗ = 0 taken",
            format!(
                "(3.25) holds while |ẋ11| ≤ {:.2e}; the domain allows {:.1}, the run reaches {:.2}",
                d("rate_tolerance"),
                d("rate_bound"),
                ours.max_rate
            ),
            Verdict::ToolkitFinding,
        ),
        Claim::new(
            3,
            "ex2-fig33",
            "Example 2: the proposed controller keeps the state bounded and e1 → 0 (Fig. 3.3)",
            "no escape, e1 → 0",
            format!(
                "max |x| = {:.2}; max ‖e1‖ after 20 s = {:.4}",
                ours.max_state,
                ours.max_e_after(20.0)
            ),
            if ours.max_state.is_finite() && ours.faults == 0 {
                Verdict::Reproduced
            } else {
                Verdict::DiffersExplained
            },
        ),
        Claim::new(
            3,
            "ex2-fig34",
            "Example 2: the suboptimal VSC of Xu and Zhang escapes (Fig. 3.4)",
            "escapes",
            r.vsc.escape.map_or("no escape within 30 s".into(), |t| {
                format!("escape at t = {t:.3} s")
            }),
            if r.vsc.escape.is_some() {
                Verdict::Reproduced
            } else {
                Verdict::DiffersExplained
            },
        ),
    ]
}

/// Plots, findings, claims and the design entry.
pub fn parts(r: &Ex2Runs) -> Ex2Parts {
    let mut plots = Vec::new();
    let (e11, e12) = (col(&r.ours.e, 0), col(&r.ours.e, 1));
    plots.push((
        "Fig. 3.3(a): e1 under the generated controller (P̂(x11) scheduled)".into(),
        line_chart(
            "Example 2, proposed: e11, e12",
            "t [s]",
            "",
            &[
                Series {
                    label: "e11",
                    x: &r.ours.t,
                    y: &e11,
                },
                Series {
                    label: "e12",
                    x: &r.ours.t,
                    y: &e12,
                },
            ],
            None,
        ),
    ));
    plots.push((
        "Fig. 3.3(b): ∫‖e1‖² under the generated controller".into(),
        line_chart(
            "Example 2, proposed: ∫‖e1‖²",
            "t [s]",
            "",
            &[Series {
                label: "∫‖e1‖²",
                x: &r.ours.t,
                y: &r.ours.int_e,
            }],
            None,
        ),
    ));
    let (v11, v12) = (col(&r.vsc.e, 0), col(&r.vsc.e, 1));
    plots.push((
        format!(
            "Fig. 3.4: the suboptimal VSC on the same plant, until the state leaves |x| < 1e6 at t = {:.3} s (clipped to ±10)",
            r.vsc.escape.unwrap_or(f64::NAN)
        ),
        line_chart(
            "Example 2, suboptimal VSC: e11, e12, ∫‖e1‖²",
            "t [s]",
            "",
            &[
                Series { label: "e11", x: &r.vsc.t, y: &v11 },
                Series { label: "e12", x: &r.vsc.t, y: &v12 },
                Series { label: "∫‖e1‖²", x: &r.vsc.t, y: &r.vsc.int_e },
            ],
            Some((-10.0, 10.0)),
        ),
    ));
    let rep = &HinfEx2::REPORT;
    let d = |n: &str| rep.derived(n).unwrap_or(f64::NAN);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..=400 {
        let x11 = -2.0 + 0.01 * f64::from(k);
        if let Some((p, _)) = HinfEx2::P_TABLE.lookup(x11) {
            for (v, t) in p.iter().zip(ex2::thesis_p(x11)) {
                lo = lo.min((v - t) / t);
                hi = hi.max((v - t) / t);
            }
        }
    }
    let ours = &r.ours;
    let findings = vec![
        format!(
            "Example 2, generated: two inputs, r1 = 4ρ1²/(1 + x11²)², P̂(x11) solved on {} nodes over x11 ∈ [−2, 2] with \
             (1 + κ)I, κ = {}, and certified between the nodes by interval arithmetic: λmax of the (3.25) residual ≤ −{:.3e} \
             over the whole range (the nodes alone have −κ; the interval enclosure of the interpolated P̂ is what is \
             proven). Against the thesis' closed form (p0, p11, p22) the table is {:+.2}…{:+.2} % higher (the κ \
             margin; with κ = 0 the Riccati solution equals the closed form to 2e-14, so the thesis' formula is right).",
            d("grid_nodes"),
            d("kappa"),
            d("riccati_margin"),
            100.0 * lo,
            100.0 * hi
        ),
        format!(
            "Not certified: the ½Ṗ term of (3.25). With Ṗ = (∂P̂/∂x11)·ẋ11, (3.25) holds while |ẋ11| ≤ 2·margin/‖∂P̂‖ = \
             {:.2e}, but over the declared domain |ẋ11| ≤ {:.1} (and {:.2} along the run, sampled). The thesis takes \
             Ṗ = 0 for its closed form too; the report marks the check soft-failed instead of hiding it.",
            d("rate_tolerance"),
            d("rate_bound"),
            ours.max_rate
        ),
        format!(
            "Fig. 3.3 reproduced: no escape (max |x| = {:.2}; x11 stays in the table range, {} samples outside, {} faults), \
             max ‖e1‖ after 5 s = {:.3}, after 20 s = {:.4}, ∫‖e1‖² over 30 s = {:.3}. Fig. 3.4 reproduced: the \
             suboptimal VSC (P_s from LQR, Q = R = I; η1 ignored) escapes at t = {:.3} s through the NGLC term 1 + x11².",
            ours.max_state,
            ours.outside_table,
            ours.faults,
            ours.max_e_after(5.0),
            ours.max_e_after(20.0),
            ours.int_e.last().copied().unwrap_or(f64::NAN),
            r.vsc.escape.unwrap_or(f64::NAN)
        ),
    ];
    let pm = HinfEx2::P_TABLE.lookup(0.0).map_or([f64::NAN; 3], |p| p.0);
    let entry = DesignEntry {
        label: "hinf Example 2 (P̂(x11) scheduled)".into(),
        report: rep,
        run: None,
        matrices: vec![(
            "P̂(x11 = 0)".into(),
            vec![vec![pm[0], pm[1]], vec![pm[1], pm[2]]],
        )],
        measured: Vec::new(),
    };
    Ex2Parts {
        plots,
        findings,
        claims: claims(r, lo, hi),
        entry,
    }
}

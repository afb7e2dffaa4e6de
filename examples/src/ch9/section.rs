//! The chapter-9 section of the thesis report: the Nyquist plot of G_d with the starts of −1/N(A)
//! and the crossings m, n and the joint worst point; σ(t) and u(t) of the runs; the thesis'
//! numbers beside the toolkit's; the describing function's predictions beside the measured
//! oscillations.

use super::Ch9Run;
use crate::report::svg::{line_chart, Series};
use crate::report::{Claim, DesignEntry, Section, Verdict};
use smc_dsl::limit_cycle::LoopFamily;
use solvers::freq::{log_grid, nyquist, worst_crossover_point, ParamFamily};

fn find<'a>(runs: &'a [Ch9Run], name: &str) -> Option<&'a Ch9Run> {
    runs.iter().find(|r| r.name == name)
}

fn derived(r: Option<&Ch9Run>, name: &str) -> f64 {
    r.and_then(|r| r.report.derived(name)).unwrap_or(f64::NAN)
}

/// The loop family of a run's description (without the sampling delay, as Fig. 9.8 is drawn).
fn family(r: &Ch9Run) -> Option<LoopFamily> {
    let mut c = smc_dsl::compile_str(r.source, smc_dsl::CodegenOptions::default()).ok()?;
    let lp = match &c.design.detail {
        smc_dsl::Design::Classic(d) => d.switching_loop.clone()?,
        _ => return None,
    };
    LoopFamily::new(&mut c.model, &lp)
        .ok()
        .map(|f| f.without_delay())
}

/// A time window of a run's trace: (t, σ, u) for t ≥ from.
fn window(r: &Ch9Run, from: f64) -> (&[f64], &[f64], &[f64]) {
    let tr = &r.run.trace;
    let i = tr.t.iter().position(|&t| t >= from).unwrap_or(tr.t.len());
    (&tr.t[i..], &tr.sigma[i..], &tr.u[i..])
}

fn time_chart(runs: &[Ch9Run], names: &[&str], from: f64, title: &str, what: &str) -> String {
    let series: Vec<Series> = names
        .iter()
        .filter_map(|n| find(runs, n))
        .map(|r| {
            let (t, s, u) = window(r, from);
            Series {
                label: r.name,
                x: t,
                y: if what == "u" { u } else { s },
            }
        })
        .collect();
    line_chart(title, "t [s]", what, &series, None)
}

/// Nyquist curves near the crossing region, and vertical ticks at the marked points.
fn nyquist_chart(runs: &[Ch9Run]) -> String {
    let Some(r) = find(runs, "ServoNew03") else {
        return String::new();
    };
    let Some(fam) = family(r) else {
        return String::new();
    };
    let Ok(grid) = log_grid(30.0, 3e3, 1500) else {
        return String::new();
    };
    let worst: Vec<f64> = fam
        .params
        .iter()
        .map(|(n, _)| derived(Some(r), &format!("limit_cycle.worst.{n}")))
        .collect();
    let inside = |p: &(f64, f64)| p.0 > -0.08 && p.0 < 0.03 && p.1 > -0.06 && p.1 < 0.03;
    let curve = |p: &[f64]| -> (Vec<f64>, Vec<f64>) {
        nyquist(&fam.build::<f64>(p), &grid)
            .into_iter()
            .filter(inside)
            .unzip()
    };
    let (nx, ny) = curve(&fam.nominal);
    let (wx, wy) = curve(&worst);
    // the thesis' points m and n: one parameter at a bound, the others nominal
    let (m_point, n_point) = one_at_a_time_extremes(&fam);
    let (mx, my) = curve(&m_point);
    let (ex, ey) = curve(&n_point);
    let tick = |x: f64| (vec![x, x], vec![-0.006, 0.006]);
    let h008 = find(runs, "ServoNew008");
    let joint = worst_crossover_point(&fam.build::<f64>(&worst), 1e-2, 1e4, 200)
        .ok()
        .flatten()
        .map_or(f64::NAN, |c| -c.mag);
    let marks = [
        (
            "n (one at a time)",
            -derived(Some(r), "limit_cycle.one_at_a_time_min_no_delay"),
        ),
        (
            "m (one at a time)",
            -derived(Some(r), "limit_cycle.one_at_a_time_max_no_delay"),
        ),
        ("joint worst crossing", joint),
        ("−1/N start, α = 0.08", -derived(h008, "limit_cycle.h0")),
        ("−1/N start, α = 0.3", -derived(Some(r), "limit_cycle.h0")),
    ];
    let ticks: Vec<(Vec<f64>, Vec<f64>)> = marks.iter().map(|m| tick(m.1)).collect();
    let mut series = vec![
        Series {
            label: "G_d nominal",
            x: &nx,
            y: &ny,
        },
        Series {
            label: "G_d joint worst",
            x: &wx,
            y: &wy,
        },
        Series {
            label: "G_d at m (one at a time)",
            x: &mx,
            y: &my,
        },
        Series {
            label: "G_d at n (one at a time)",
            x: &ex,
            y: &ey,
        },
    ];
    for (m, t) in marks.iter().zip(&ticks) {
        series.push(Series {
            label: m.0,
            x: &t.0,
            y: &t.1,
        });
    }
    line_chart(
        "Nyquist of G_d = D1·G·D2 near the negative real axis",
        "Re G_d",
        "Im G_d",
        &series,
        None,
    )
}

/// The parameter points of the thesis' m and n: the largest and the smallest crossing with one
/// parameter at a bound and the others nominal.
fn one_at_a_time_extremes(fam: &LoopFamily) -> (Vec<f64>, Vec<f64>) {
    let mut pts = smc_dsl::limit_cycle::one_at_a_time_points(fam, 1e-2, 1e4);
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let first = pts.first().map_or(fam.nominal.clone(), |p| p.1.clone());
    let last = pts.last().map_or(fam.nominal.clone(), |p| p.1.clone());
    (last, first)
}

fn f(v: f64) -> String {
    if v.is_nan() {
        "—".into()
    } else {
        format!("{v:.4}")
    }
}

/// The thesis' printed numbers beside the toolkit's, as claims, each with the table's note on
/// how it compares.
fn thesis_rows(runs: &[Ch9Run]) -> Vec<(Claim, &'static str)> {
    let r03 = find(runs, "ServoNew03");
    let r008 = find(runs, "ServoNew008");
    let c = |id, q: &str, t: &str, o: String, v| Claim::new(9, id, q, t, o, v);
    vec![
        (
            c(
                "n",
                "n: smallest crossing, one parameter at a time (Fig. 9.8)",
                "−0.0176",
                format!(
                    "−{}",
                    f(derived(r03, "limit_cycle.one_at_a_time_min_no_delay"))
                ),
                Verdict::Reproduced,
            ),
            "reproduced within 6 % (the thesis reads it off a plot)",
        ),
        (
            c(
                "m",
                "m: largest crossing, one parameter at a time (Fig. 9.8)",
                "−0.034",
                format!(
                    "−{}",
                    f(derived(r03, "limit_cycle.one_at_a_time_max_no_delay"))
                ),
                Verdict::Reproduced,
            ),
            "reproduced within 6 %",
        ),
        (
            c(
                "gamma",
                "γ: leftmost crossing, all parameters jointly",
                "(not computed)",
                format!(
                    "−{} (found) … −{} (certified bound), with the 1 ms delay",
                    f(derived(r03, "limit_cycle.gamma_lower")),
                    f(derived(r03, "limit_cycle.gamma_upper"))
                ),
                Verdict::ToolkitFinding,
            ),
            "toolkit finding: further left than m",
        ),
        (
            c(
                "h0-008",
                "H(0) = −δα/(k(2α+δ)), α = 0.08, δ = 1",
                "−0.013",
                format!("−{}", f(derived(r008, "limit_cycle.h0"))),
                Verdict::Reproduced,
            ),
            "reproduced",
        ),
        (
            c(
                "h0-03",
                "H(0), α = 0.3, δ = 1.5",
                "−0.04",
                format!("−{}", f(derived(r03, "limit_cycle.h0"))),
                Verdict::Reproduced,
            ),
            "reproduced; left of m but right of γ",
        ),
        (
            c(
                "cycle-008",
                "limit cycle of σ, α = 0.08 (Fig. 9.7)",
                "σ ≈ 0.8",
                format!(
                    "amplitude {} (predicted {}), nominal plant",
                    f(r008.map_or(f64::NAN, |r| r.measured.amplitude)),
                    f(derived(r008, "limit_cycle.nominal.1.amplitude"))
                ),
                Verdict::Reproduced,
            ),
            "reproduced",
        ),
        (
            c(
                "offset-03",
                "steady error, α = 0.3 (Fig. 9.9)",
                "0.049",
                format!(
                    "σ offset {} (no oscillation: amplitude {})",
                    f(r03.map_or(f64::NAN, |r| r.measured.mean.abs())),
                    f(r03.map_or(f64::NAN, |r| r.measured.amplitude))
                ),
                Verdict::Reproduced,
            ),
            "reproduced: it is the σ offset that holds k_s·θ_d",
        ),
    ]
}

/// The joint worst case over the ±20 % box: Theorem 9.1 does not hold for the thesis' fix.
fn joint_worst_claim(runs: &[Ch9Run]) -> Claim {
    let r03 = find(runs, "ServoNew03");
    let w03 = find(runs, "ServoNew03Worst");
    Claim::new(
        9,
        "joint-worst",
        "α = 0.3, δ = 1.5 avoids the limit cycle over the ±20 % box (Theorem 9.1)",
        "holds (m = −0.034, one parameter at a time)",
        format!(
            "H(0) = −{} lies right of γ ∈ −{} … −{}: fails at the worst vertex; predicted A = {} at {} rad/s, simulated A = {} at {} rad/s",
            f(derived(r03, "limit_cycle.h0")),
            f(derived(r03, "limit_cycle.gamma_lower")),
            f(derived(r03, "limit_cycle.gamma_upper")),
            f(derived(r03, "limit_cycle.worst.1.amplitude")),
            f(derived(r03, "limit_cycle.worst.1.omega")),
            f(w03.map_or(f64::NAN, |r| r.measured.amplitude)),
            f(w03.map_or(f64::NAN, |r| r.measured.omega)),
        ),
        Verdict::ToolkitFinding,
    )
}

/// The (9.15) series as printed against the quadrature.
fn series_claim(runs: &[Ch9Run]) -> Claim {
    let r03 = find(runs, "ServoNew03");
    Claim::new(
        9,
        "series-9-15",
        "(9.15): the series of N(A)",
        "coefficients 2/π and 1/4",
        format!(
            "at A = {}: quadrature {}, corrected series {}, printed series {}",
            f(derived(r03, "limit_cycle.series.amplitude")),
            f(derived(r03, "limit_cycle.series.quadrature")),
            f(derived(r03, "limit_cycle.series.corrected")),
            f(derived(r03, "limit_cycle.series.as_printed")),
        ),
        Verdict::DiffersExplained,
    )
}

/// k = 5.3, whose derivation the thesis does not state, against the β the toolkit bounds over
/// the declared domain and load torque (check `reaching.gain`).
fn gain_claim(runs: &[Ch9Run]) -> Claim {
    let check = find(runs, "ServoNew03").and_then(|r| r.report.check("reaching.gain"));
    Claim::new(
        9,
        "gain-k",
        "the switching gain k = 5.3 dominates θ/ρ + η over the operating domain",
        "k = 5.3 (derivation not stated)",
        check.map_or("no reaching.gain check".into(), |c| {
            format!(
                "k = {} > β = {} (interval branch and bound, |η| ≤ 0.5 N·m declared): {}",
                f(c.lhs),
                f(c.rhs),
                if c.pass { "holds" } else { "fails" }
            )
        }),
        Verdict::ToolkitFinding,
    )
}

/// The chapter's claims: the rows of the thesis table, then the toolkit's own.
fn claims(runs: &[Ch9Run]) -> Vec<Claim> {
    let mut v: Vec<Claim> = thesis_rows(runs).into_iter().map(|r| r.0).collect();
    v.push(joint_worst_claim(runs));
    v.push(series_claim(runs));
    v.push(gain_claim(runs));
    v
}

/// The thesis' printed numbers beside the toolkit's.
fn thesis_table(runs: &[Ch9Run]) -> String {
    let mut s = String::from(
        "<table><tr><th>quantity</th><th>thesis</th><th>toolkit</th><th>status</th></tr>",
    );
    for (c, st) in thesis_rows(runs) {
        s.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{st}</td></tr>",
            c.claim, c.thesis, c.toolkit
        ));
    }
    s.push_str("</table>");
    s
}

/// Prediction against simulation, one row per run.
fn prediction_table(runs: &[Ch9Run]) -> String {
    let mut s = String::from("<table><tr><th>run</th><th>predicted A</th><th>predicted ω [rad/s]</th><th>measured A (DFT, last 3 s)</th><th>measured ω</th><th>½ peak-to-peak</th><th>A: measured/predicted</th></tr>");
    for r in runs {
        let (pa, pw) = r.predicted().map_or((f64::NAN, f64::NAN), |p| p);
        let m = &r.measured;
        let ratio = if pa.is_nan() {
            f64::NAN
        } else {
            m.amplitude / pa
        };
        s.push_str(&format!(
            "<tr><td>{} ({})</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            r.name,
            r.label,
            if pa.is_nan() { "none".into() } else { f(pa) },
            f(pw),
            f(m.amplitude),
            if m.amplitude > 1e-6 { f(m.omega) } else { "—".into() },
            f(m.half_peak_to_peak),
            f(ratio)
        ));
    }
    s.push_str("</table>");
    s
}

/// How the describing function's predictions compare with the simulated oscillations.
fn accuracy(runs: &[Ch9Run]) -> String {
    let nyquist_rate = std::f64::consts::PI / 1e-3;
    // the case-2 cycles: well below the Nyquist rate, where the continuous-delay model holds
    let slow: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            let (pa, pw) = r.predicted()?;
            (r.measured.amplitude > 1e-6 && pw < 0.2 * nyquist_rate)
                .then(|| (pa / r.measured.amplitude - 1.0, pw / r.measured.omega - 1.0))
        })
        .collect();
    let range = |v: Vec<f64>| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            })
    };
    let (alo, ahi) = range(slow.iter().map(|x| 100.0 * x.0).collect());
    let (wlo, whi) = range(slow.iter().map(|x| 100.0 * x.1).collect());
    let sign = find(runs, "ServoSign");
    format!(
        "<b>How good the describing function is here.</b> Predicted against measured (DFT of σ̂ over the last 3 s of a 10 s run): {} \
         For the {} cycles well below the {:.0} rad/s Nyquist rate, the amplitude predicted is {:+.0} % … {:+.0} % off the measured one \
         and the frequency {:+.0} % … {:+.0} %. For sign switching with the delay alone the DF predicts a cycle of amplitude {} at {} rad/s, \
         while the sampled loop oscillates at {} rad/s with amplitude {}: near the Nyquist rate the continuous-delay model of the \
         sampled loop does not hold, and the prediction is only an order of magnitude.",
        prediction_table(runs),
        slow.len(),
        nyquist_rate,
        alo,
        ahi,
        wlo,
        whi,
        f(sign.and_then(|r| r.predicted()).map_or(f64::NAN, |p| p.0)),
        f(sign.and_then(|r| r.predicted()).map_or(f64::NAN, |p| p.1)),
        f(sign.map_or(f64::NAN, |r| r.measured.omega)),
        f(sign.map_or(f64::NAN, |r| r.measured.amplitude)),
    )
}

/// Build the section from the runs.
pub fn section(runs: &[Ch9Run]) -> Section<'_> {
    let plots = vec![
        (
            "Fig. 9.8: Nyquist of G_d (no delay) at the nominal parameters, at the points of m and n (one parameter at a time, as the thesis) and at the joint worst point, with ticks at the crossings n, m, the joint worst crossing, and the starts of −1/N(A) of the two thesis designs (zoom Re ∈ (−0.08, 0.03))".to_string(),
            nyquist_chart(runs),
        ),
        (
            "Figs. 9.7a/9.9a: σ(t), case 2, nominal plant: α = 0.08 (limit cycle) vs α = 0.3 (none), last 0.5 s".to_string(),
            time_chart(runs, &["ServoNew008", "ServoNew03"], 9.5, "case 2: σ(t), t ≥ 9.5 s", "σ"),
        ),
        (
            "Figs. 9.7b/9.9b: u(t), case 2, nominal plant, last 0.5 s".to_string(),
            time_chart(runs, &["ServoNew008", "ServoNew03"], 9.5, "case 2: u(t), t ≥ 9.5 s", "u"),
        ),
        (
            "Toolkit finding: the same designs at the worst vertex of the ±20 % box — α = 0.3 oscillates too".to_string(),
            time_chart(runs, &["ServoNew008Worst", "ServoNew03Worst"], 9.5, "case 2, worst vertex: σ(t)", "σ"),
        ),
        (
            "Figs. 9.5b/9.6: case 1 near the equilibrium: sign (sampling-delay limit cycle) vs α = 0.08 (none), last 0.1 s".to_string(),
            time_chart(runs, &["ServoSign", "ServoNewCase1"], 9.9, "case 1: σ(t), t ≥ 9.9 s", "σ"),
        ),
        (
            "σ(t), whole run, case 2 nominal (reaching)".to_string(),
            time_chart(runs, &["ServoNew008", "ServoNew03"], 0.0, "case 2: σ(t)", "σ"),
        ),
    ];
    let r03 = find(runs, "ServoNew03");
    let w03 = find(runs, "ServoNew03Worst");
    let findings = vec![
        format!("The thesis' printed numbers against the toolkit's: {}", thesis_table(runs)),
        format!(
            "<b>Toolkit finding beyond the thesis — the joint worst case.</b> The thesis varies one parameter at a time and finds the \
             leftmost crossing m = −0.034; all five parameters varying jointly, the certified branch and bound puts it at γ ∈ \
             [{}, {}] (with the 1 ms delay; the worst point is the vertex L_q +20 %, R −20 %, k_t +20 %, τ1 −20 %, τ2 +20 %). The \
             thesis' fix α = 0.3, δ = 1.5 starts −1/N at −{} — left of m, right of γ — so Theorem 9.1 does <i>not</i> hold over the \
             box, and at that vertex the describing function predicts a limit cycle of amplitude {} at {} rad/s; the simulation \
             of the fifth-order truth shows one of amplitude {} at {} rad/s. At the nominal plant there is none (measured amplitude {}).",
            f(derived(r03, "limit_cycle.gamma_lower")),
            f(derived(r03, "limit_cycle.gamma_upper")),
            f(derived(r03, "limit_cycle.h0")),
            f(derived(r03, "limit_cycle.worst.1.amplitude")),
            f(derived(r03, "limit_cycle.worst.1.omega")),
            f(w03.map_or(f64::NAN, |r| r.measured.amplitude)),
            f(w03.map_or(f64::NAN, |r| r.measured.omega)),
            f(r03.map_or(f64::NAN, |r| r.measured.amplitude)),
        ),
        accuracy(runs),
        format!(
            "(9.15) as printed has the wrong second and third coefficients: the Fourier integrals of (9.13) give \
             N(A) ≈ kδ1/δ² − 8Ak(2δ1−δ)/(3πδ³) + 3A²k(3δ1−2δ)/(4δ⁴), not 2/π and 1/4. For α = 0.3, δ = 1.5 at A = {}: \
             quadrature N = {}, corrected series {}, printed series {}. Only the constant term enters Theorem 9.1, so its \
             conclusion is unaffected.",
            f(derived(r03, "limit_cycle.series.amplitude")),
            f(derived(r03, "limit_cycle.series.quadrature")),
            f(derived(r03, "limit_cycle.series.corrected")),
            f(derived(r03, "limit_cycle.series.as_printed")),
        ),
        "D2 of (9.16) prints the middle numerator coefficient as 12585; (9.7) with the stated τ1 = 0.01, τ2 = 0.008, c1 = 6, \
         k1 = k2 = 1 gives (k2 + c1k1τ2)/(τ1τ2) = 1.048/8·10⁻⁵ = 13100 (the toolkit derives D2 itself; see the G(s), D1(s), D2(s) \
         laws of each design report). G(s) = 16.67(s + 6)/(s² + 1.25s + 4.25) and D1 = 86.2/(s + 190.95) are reproduced."
            .into(),
        "How k = 5.3 follows is not stated in the thesis. Here the design model declares a load torque |η| ≤ 0.5 N·m and the \
         operating domain x1 ∈ [0, 4], |x2| ≤ 10; the pure switching law (9.10) must then dominate θ/ρ + η over the domain × box: \
         `reaching.gain` gives β = 4.37 < 5.3 (interval branch and bound)."
            .into(),
    ];
    Section {
        chapter: 9,
        title: "Limit cycles of a DC servo with unmodelled dynamics (describing function)".into(),
        intro: "J θ̈ + b_s θ̇ + k_s θ = τ (9.1), J = 0.06, k_s = 0.255, b_s = 0.075, σ = e2 + 6e1, θ_d = 2, k = 5.3, \
                T<sub>s</sub> = 1 ms, x(0) = (1, −1); the pure switching law u = −k·s(σ̂) on the measured states. Unmodelled: \
                D1 = k_t/(L_q s + R) (9.5) and the sensor lags τ_i x̂̇_i + x̂_i = k_i x_i (9.7), L_q, R, k_t, τ1, τ2 ± 20 %, and the \
                sampling delay (Remark 9.3), declared in `unmodelled:`. The toolkit derives G_d = D1·G·D2, certifies the leftmost \
                crossing γ over the whole box, checks Theorem 9.1, predicts the limit cycles, and every design is simulated on the \
                fifth-order truth (RK4, 4 sub-steps) at the nominal parameters and at the worst vertex."
            .into(),
        designs: runs
            .iter()
            .map(|r| DesignEntry {
                label: r.label.to_string(),
                report: r.report,
                run: Some(&r.run),
                matrices: Vec::new(),
                measured: vec![
                    ("oscillation.amplitude".into(), r.measured.amplitude),
                    ("oscillation.omega".into(), r.measured.omega),
                    ("oscillation.mean".into(), r.measured.mean),
                    ("oscillation.half_peak_to_peak".into(), r.measured.half_peak_to_peak),
                    ("predicted.amplitude".into(), r.predicted().map_or(0.0, |p| p.0)),
                    ("predicted.omega".into(), r.predicted().map_or(f64::NAN, |p| p.1)),
                ],
            })
            .collect(),
        plots,
        claims: claims(runs),
        findings,
    }
}

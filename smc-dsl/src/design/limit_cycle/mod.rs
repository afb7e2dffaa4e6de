//! Limit cycles of a switching loop with unmodelled dynamics (thesis chapter 9): a shared
//! service for every scheme whose law is one switching function on a linear surface.
//!
//! What it decides: with the declared actuator and sensor blocks (and the sampling delay of
//! Remark 9.3) the loop's linear part is G_d(s; p) ([`family`]); a limit cycle σ̂ ≈ A sin ωt is
//! predicted where G_d(jω) = −1/N(A), N the describing function of k·s(σ). For the switching
//! functions of chapter 6, s(x)/x is non-increasing in |x|, so N(A) ≤ N(0⁺) = k·s′(0) and −1/N
//! lies on the negative real axis left of h0 = −1/(k·s′(0)) (Theorem 9.1: −δα/(k(2α + δ)) for the
//! new fractional interpolation; 0 for sign). No intersection — hence no limit cycle in the
//! describing-function sense — when h0 exceeds γ, the leftmost crossing of the negative real axis
//! over the whole parameter box, all parameters varying jointly: γ is certified by interval
//! branch and bound ([`solvers::freq::worst_crossover`]), never taken from vertices or from one
//! parameter at a time (the thesis' m and n are reported beside it, for comparison).
//!
//! The describing function is an approximation (it keeps the fundamental only); the check is
//! labelled with the theorem, and the examples compare its predictions with simulation.

pub mod family;
mod stability;
mod tape;

pub use family::{LoopFamily, SwitchingLoop};

use super::checks::{Check, CheckKind, Derived};
use super::smoothing::{max_slope, Switching};
use crate::ir::unmodelled::LimitCyclePolicy;
use crate::ir::Model;
use solvers::describing::{
    design_alpha, predict_limit_cycles, Fractional, LimitCycle, LimitCycleOptions, OddNonlinearity,
    Saturation, Sign, Zinober,
};
use solvers::freq::{
    worst_crossover, worst_crossover_point, ParamFamily, Tf, WorstCase, WorstCaseOptions,
    WorstCaseStatus,
};

/// What the analysis adds to a design report.
#[derive(Clone, Debug, Default)]
pub struct Analysis {
    /// Block stability and the no-limit-cycle condition.
    pub checks: Vec<Check>,
    /// γ (certified bound, best point, vertex and one-at-a-time values), h0, predicted cycles,
    /// the helper's α.
    pub derived: Vec<Derived>,
    /// G(s), the blocks and G_d at the nominal parameters, readable.
    pub laws: Vec<(String, String)>,
}

/// The search options: the band scanned in detail covers the sampling rate (a delay adds
/// crossings up to every frequency; the tail bound covers the rest soundly). The point scans step
/// at most 0.25 rad of delay phase, so the band is capped at 500/T: a long delay (a hostile or a
/// thermal one) costs at most ~2000 points per scan, never a hang, and `upper` stays sound (the
/// crossings above the band, of a proper loop the smaller ones, are bounded by the tail).
fn search_options(delay: f64) -> WorstCaseOptions {
    let hi = if delay > 0.0 {
        (20.0 / delay).max(1e4).min(500.0 / delay)
    } else {
        1e4
    };
    WorstCaseOptions {
        omega_range: (1e-2f64.min(1e-2 * hi), hi),
        rel_tol: 1e-2,
        ..WorstCaseOptions::default()
    }
}

/// The switching function times k as an odd nonlinearity, and N(0⁺) = k·s′(0), the slope at
/// the origin the chapter-6 checks already use ([`max_slope`]; ∞ for sign).
fn nonlinearity(sw: &Switching, k: f64) -> Result<(Box<dyn OddNonlinearity>, f64), String> {
    let e = |e: solvers::describing::DescribingError| e.to_string();
    let f: Box<dyn OddNonlinearity> = match *sw {
        Switching::Sign => Box::new(Sign::new(k).map_err(e)?),
        Switching::Sat { alpha } => Box::new(Saturation::new(k, alpha).map_err(e)?),
        Switching::Zinober { delta, .. } => Box::new(Zinober::new(k, delta).map_err(e)?),
        Switching::NewFractional { delta, alpha, .. } => {
            Box::new(Fractional::new(k, delta, alpha).map_err(e)?)
        }
    };
    Ok((f, max_slope(sw).map_or(f64::INFINITY, |s| k * s)))
}

fn derived(name: &str, value: f64, reference: &str) -> Derived {
    Derived {
        name: name.into(),
        value,
        reference: reference.into(),
    }
}

fn poly_text(c: &[f64]) -> String {
    let n = c.len().saturating_sub(1);
    let mut terms = Vec::new();
    for (i, &v) in c.iter().enumerate() {
        if v == 0.0 {
            continue;
        }
        let p = n - i;
        // 12 significant digits: 1.048/8e-5 prints as 13100, not 13099.999999999998
        let v = crate::sym::format_num(format!("{v:.11e}").parse().unwrap_or(v));
        terms.push(match p {
            0 => v,
            1 => format!("{v}*s"),
            _ => format!("{v}*s^{p}"),
        });
    }
    if terms.is_empty() {
        "0".into()
    } else {
        terms.join(" + ").replace("+ -", "- ")
    }
}

/// The leftmost crossing at one parameter point (grid scan refined by bisection: a sample).
fn crossing_at(fam: &LoopFamily, p: &[f64], opts: &WorstCaseOptions) -> Option<(f64, f64)> {
    let tf = fam.build::<f64>(p);
    let (lo, hi) = opts.omega_range;
    worst_crossover_point(&tf, lo, hi, opts.per_decade)
        .ok()
        .flatten()
        .map(|c| (c.mag, c.w))
}

/// The thesis' way: each parameter at each of its bounds with the others nominal; the leftmost
/// crossing of each such point that has one, `(magnitude, parameters)`. Its smallest and largest
/// are the thesis' n and m of Fig. 9.8 (the report draws G_d at those points too).
pub fn one_at_a_time_points(fam: &LoopFamily, lo: f64, hi: f64) -> Vec<(f64, Vec<f64>)> {
    let mut out = Vec::new();
    for (k, (_, iv)) in fam.params.iter().enumerate() {
        for v in [iv.lo, iv.hi] {
            let mut p = fam.nominal.clone();
            p[k] = v;
            let scan = WorstCaseOptions::default().per_decade;
            if let Ok(Some(c)) = worst_crossover_point(&fam.build::<f64>(&p), lo, hi, scan) {
                out.push((c.mag, p));
            }
        }
    }
    out
}

/// (n, m): the smallest and largest of [`one_at_a_time_points`].
fn one_at_a_time(fam: &LoopFamily, opts: &WorstCaseOptions) -> Option<(f64, f64)> {
    let (lo, hi) = opts.omega_range;
    let mags = one_at_a_time_points(fam, lo, hi).into_iter().map(|p| p.0);
    mags.fold(None, |acc, m| {
        Some(acc.map_or((m, m), |(a, b): (f64, f64)| (a.min(m), b.max(m))))
    })
}

fn cycles_derived(out: &mut Vec<Derived>, tag: &str, cycles: &[LimitCycle], reference: &str) {
    out.push(derived(
        &format!("limit_cycle.{tag}.count"),
        cycles.len() as f64,
        reference,
    ));
    // the largest amplitudes first: those are the ones a run shows
    let mut c = cycles.to_vec();
    c.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
    for (i, lc) in c.iter().take(3).enumerate() {
        let p = format!("limit_cycle.{tag}.{}", i + 1);
        out.push(derived(&format!("{p}.amplitude"), lc.amplitude, reference));
        out.push(derived(&format!("{p}.omega"), lc.omega, reference));
        out.push(derived(
            &format!("{p}.stable"),
            if lc.dn_da < 0.0 { 1.0 } else { 0.0 },
            "Loeb's criterion: dN/dA < 0 at the intersection (1 = self-sustained)",
        ));
    }
}

/// The block stability checks (Kharitonov over the box).
fn stability_checks(m: &Model, fam: &LoopFamily) -> Vec<Check> {
    let Some(um) = &m.unmodelled else {
        return Vec::new();
    };
    let spans = um
        .actuator
        .iter()
        .map(|b| ("the actuator".to_string(), b.span))
        .chain(um.sensors.iter().map(|s| {
            (
                format!("the sensor of `{}`", m.states[s.state].name),
                s.block.span,
            )
        }));
    spans
        .zip(fam.block_denominators())
        .filter(|(_, den)| den.len() > 1)
        .map(|((what, span), den)| {
            let (worst, poly) = stability::kharitonov(&den);
            Check::greater(if worst.is_nan() { f64::NEG_INFINITY } else { worst }, 0.0)
                .id("unmodelled.stable")
                .reference("§9.2 B: stable unmodelled dynamics (Kharitonov)")
                .statement(&format!(
                    "{what} is stable for every parameter in the box: the smallest Routh entry of the four Kharitonov polynomials of its denominator (coefficients enclosed over the box) is > 0; worst polynomial (ascending) {poly:?}"
                ))
                .kind(CheckKind::Interval)
                .hard()
                .span(span)
                .remedy("a block of unmodelled dynamics must be stable (poles in the open left half-plane) for every parameter value; check the signs of its denominator coefficients and the parameter intervals")
        })
        .collect()
}

/// The no-limit-cycle condition h0 > (1 + margin)·γ, and the remedy with the number that passes.
fn no_cycle_check(m: &Model, lp: &SwitchingLoop, h0: f64, w: &WorstCase) -> Check {
    let um = m.unmodelled.as_ref();
    let margin = um.map_or(0.0, |u| u.margin);
    let forbid = um.is_none_or(|u| u.policy == LimitCyclePolicy::Forbid);
    let need = (1.0 + margin) * w.upper;
    let budget = if w.status == WorstCaseStatus::CellBudget {
        " (search budget spent: γ's bound is valid but loose)"
    } else {
        ""
    };
    let (id, reference) = match lp.switching {
        Switching::NewFractional { .. } => ("thm9.1", "Theorem 9.1: δα/(k(2α+δ)) > γ"),
        _ => ("df.no_limit_cycle", "Theorem 9.1's argument: 1/N(0⁺) > γ"),
    };
    let mut c = if w.upper == 0.0 {
        Check::at_least(h0, 0.0).statement(
            "G_d never crosses the negative real axis over the parameter box (certified): the describing function predicts no limit cycle for any switching function",
        )
    } else if h0 == 0.0 {
        Check::greater(h0, need).statement(&format!(
            "sign switching: −1/N(A) = −πA/(4k) covers the whole negative real axis from the origin, so every crossing of G_d is a limit cycle; the leftmost over the box is γ ≤ {:.6} (certified; best point found {:.6}){budget}",
            w.upper, w.lower
        ))
    } else {
        Check::greater(h0, need).statement(&format!(
            "the start of −1/N(A), −1/(k·s′(0)) = −{h0:.6}, lies left of the leftmost crossing of G_d(jω) with the negative real axis over the whole parameter box, all parameters jointly: γ ≤ {:.6} (certified, interval branch and bound{budget}; best point found {:.6}, vertices alone {:.6}){}",
            w.upper,
            w.lower,
            w.vertex_value,
            if margin > 0.0 { format!(", with the required margin {margin}") } else { String::new() }
        ))
    };
    c = c
        .id(id)
        .reference(reference)
        .kind(CheckKind::Interval)
        .span(lp.span)
        .remedy(remedy(lp, need));
    if forbid {
        c.hard()
    } else {
        c.soft()
    }
}

fn remedy(lp: &SwitchingLoop, need: f64) -> String {
    let k = lp.k;
    let tail = "or give `limit_cycles: report` in `unmodelled` to accept the predicted limit cycle (a warning)";
    match lp.switching {
        Switching::Sign => format!("sign switching has an infinite slope at σ = 0, so −1/N(A) starts at the origin and meets every crossing: use a smoothing function with k·s′(0) < {:.6} (sat, zinober, new_fractional), {tail}", 1.0 / need),
        Switching::Sat { .. } => format!("raise the boundary layer: `alpha` > k·γ = {:.6}, {tail}", k * need),
        Switching::Zinober { .. } => format!("raise `delta` above k·γ = {:.6}, {tail}", k * need),
        Switching::NewFractional { delta, .. } => match design_alpha(k, delta, need, 0.0) {
            Ok(a) => format!("raise `alpha` to at least {a:.6} for delta = {delta} (the smallest precision bound Theorem 9.1 allows against γ ≤ {need:.6}), {tail}"),
            Err(_) => format!("no alpha helps at delta = {delta} (δ ≤ 2kγ = {:.6}): raise `delta` first, {tail}", 2.0 * k * need),
        },
    }
}

/// Run the analysis for the loop `lp` of model `m` (which has an `unmodelled:` entry).
pub fn analyse(m: &mut Model, lp: &SwitchingLoop) -> Result<Analysis, String> {
    let fam = LoopFamily::new(m, lp)?;
    let mut out = Analysis {
        checks: stability_checks(m, &fam),
        ..Analysis::default()
    };
    let opts = search_options(fam.delay);
    let w = match &lp.worst {
        Some(w) => w.clone(),
        None => worst_crossover(&fam, &fam.domain(), &opts).map_err(|e| e.to_string())?,
    };
    let (f, n0) = nonlinearity(&lp.switching, lp.k)?;
    let h0 = if n0.is_finite() { 1.0 / n0 } else { 0.0 };
    out.checks.push(no_cycle_check(m, lp, h0, &w));
    let d = &mut out.derived;
    d.push(derived(
        "limit_cycle.gamma_upper",
        w.upper,
        "Theorem 9.1's γ: certified upper bound over the box (interval branch and bound)",
    ));
    d.push(derived(
        "limit_cycle.gamma_lower",
        w.lower,
        "γ: the worst crossing found (a real crossing at the point below)",
    ));
    d.push(derived(
        "limit_cycle.gamma_vertices",
        w.vertex_value,
        "γ over the box vertices alone",
    ));
    d.push(derived(
        "limit_cycle.cells",
        w.cells as f64,
        "cells bounded by the search",
    ));
    d.push(derived(
        "limit_cycle.h0",
        h0,
        "Theorem 9.1: |−1/N(0⁺)| = 1/(k·s′(0))",
    ));
    d.push(derived(
        "limit_cycle.delay",
        fam.delay,
        "Remark 9.3: pure delay in the loop [s]",
    ));
    for (i, (name, _)) in fam.params.iter().enumerate() {
        if let Some(b) = &w.best {
            d.push(derived(
                &format!("limit_cycle.worst.{name}"),
                b.params[i],
                "the parameter point of the worst crossing found",
            ));
        }
    }
    if let Some(b) = &w.best {
        d.push(derived(
            "limit_cycle.worst.omega",
            b.w,
            "frequency of the worst crossing [rad/s]",
        ));
    }
    let nominal_tf = fam.build::<f64>(&fam.nominal);
    if let Some((mag, wc)) = crossing_at(&fam, &fam.nominal, &opts) {
        d.push(derived(
            "limit_cycle.nominal_crossing",
            mag,
            "leftmost crossing at the nominal parameters (sampled scan, refined)",
        ));
        d.push(derived(
            "limit_cycle.nominal_omega",
            wc,
            "its frequency [rad/s]",
        ));
    }
    if let Some((lo, hi)) = one_at_a_time(&fam, &opts) {
        d.push(derived(
            "limit_cycle.one_at_a_time_min",
            lo,
            "the thesis' n: one parameter at a bound, the others nominal (smallest crossing)",
        ));
        d.push(derived(
            "limit_cycle.one_at_a_time_max",
            hi,
            "the thesis' m: one parameter at a bound, the others nominal (largest crossing)",
        ));
    }
    if fam.delay > 0.0 {
        // the thesis' m and n are read off Fig. 9.8, drawn without the delay
        if let Some((lo, hi)) = one_at_a_time(&fam.without_delay(), &search_options(0.0)) {
            d.push(derived(
                "limit_cycle.one_at_a_time_min_no_delay",
                lo,
                "n without the sampling delay (as the thesis' Fig. 9.8)",
            ));
            d.push(derived(
                "limit_cycle.one_at_a_time_max_no_delay",
                hi,
                "m without the sampling delay (as the thesis' Fig. 9.8)",
            ));
        }
    }
    let lco = LimitCycleOptions {
        omega_range: opts.omega_range,
        ..LimitCycleOptions::default()
    };
    let predict =
        |tf: &Tf<f64>| predict_limit_cycles(tf, f.as_ref(), &lco).map_err(|e| e.to_string());
    cycles_derived(
        d,
        "nominal",
        &predict(&nominal_tf)?,
        "describing function: G_d(jω) = −1/N(A) at the nominal parameters",
    );
    if let Some(b) = &w.best {
        let worst_tf = fam.build::<f64>(&b.params);
        cycles_derived(
            d,
            "worst",
            &predict(&worst_tf)?,
            "describing function: G_d(jω) = −1/N(A) at the worst parameter point found",
        );
    }
    if let Switching::NewFractional { delta, alpha, .. } = lp.switching {
        let margin = m.unmodelled.as_ref().map_or(0.0, |u| u.margin);
        helper(d, &fam, lp.k, delta, &w, margin);
        if let Ok(f) = Fractional::new(lp.k, delta, alpha) {
            series_derived(d, &f);
        }
    }
    out.laws = laws(&fam, &nominal_tf);
    Ok(out)
}

/// The small-amplitude expansion of N(A) exactly as the thesis prints it in (9.15), with the
/// coefficients 2/π and 1/4 where the Fourier integrals of (9.13) give 8/(3π) and 3/4
/// ([`Fractional::series3`]): kept to show the discrepancy in the report.
pub fn series_as_printed(f: &Fractional, a: f64) -> f64 {
    let (k, d, d1) = (f.k, f.delta, f.delta1());
    k * d1 / (d * d) - 2.0 * a * k * (2.0 * d1 - d) / (std::f64::consts::PI * d.powi(3))
        + a * a * k * (3.0 * d1 - 2.0 * d) / (4.0 * d.powi(4))
}

/// (9.15) against the quadrature at A = δ/20: the corrected and the printed series.
fn series_derived(d: &mut Vec<Derived>, f: &Fractional) {
    let a = 0.05 * f.delta;
    if let Ok(q) = solvers::describing::describing_function(f, a) {
        d.push(derived(
            "limit_cycle.series.amplitude",
            a,
            "(9.15) compared at A = δ/20",
        ));
        d.push(derived(
            "limit_cycle.series.quadrature",
            q.n,
            "N(A) by adaptive Gauss–Kronrod quadrature of the Fourier integral",
        ));
        d.push(derived(
            "limit_cycle.series.corrected",
            f.series3(a),
            "(9.15) with the coefficients 8/(3π) and 3/4 the integrals of (9.13) give",
        ));
        d.push(derived(
            "limit_cycle.series.as_printed",
            series_as_printed(f, a),
            "(9.15) as printed (2/π and 1/4)",
        ));
    }
}

/// `alpha: auto`: the helper's smallest α for the loop's δ and the declared margin against the
/// certified γ, rounded up to four significant digits (so the generated constant reads well and
/// the margin is kept). An error says why no α works (δ ≤ 2kγ(1 + margin)) and which δ would.
pub fn helper_alpha(m: &mut Model, lp: &SwitchingLoop) -> Result<(f64, WorstCase), String> {
    let Switching::NewFractional { delta, .. } = lp.switching else {
        return Err(
            "only the new fractional interpolation has a precision bound α to choose".into(),
        );
    };
    if lp.sigma.is_empty() {
        return Err("the limit-cycle analysis needs σ linear in the errors".into());
    }
    let margin = m.unmodelled.as_ref().map_or(0.0, |u| u.margin);
    let fam = LoopFamily::new(m, lp)?;
    let w = worst_crossover(&fam, &fam.domain(), &search_options(fam.delay))
        .map_err(|e| e.to_string())?;
    let need = (1.0 + margin) * w.upper;
    match design_alpha(lp.k, delta, need.max(f64::MIN_POSITIVE), 0.0) {
        Ok(a) => {
            let scale = 10f64.powi(3 - a.log10().floor() as i32);
            Ok(((a * scale).ceil() / scale, w))
        }
        Err(_) => Err(format!(
            "no α clears γ ≤ {:.6} (with the margin {margin}) at delta = {delta}: δα/(k(2α+δ)) < δ/(2k) for every α; raise `delta` above 2k(1 + margin)γ = {:.6}",
            w.upper,
            2.0 * lp.k * need
        )),
    }
}

/// The design helper: the smallest α (best precision) that clears γ with the margin, for the
/// declared δ, with and without the delay; and the limit k(1 + margin)γ as δ → ∞.
fn helper(d: &mut Vec<Derived>, fam: &LoopFamily, k: f64, delta: f64, w: &WorstCase, margin: f64) {
    let r = "design helper: smallest α with δα/(k(2α+δ)) ≥ (1 + margin)·γ for the declared δ";
    if let Ok(a) = design_alpha(k, delta, w.upper.max(f64::MIN_POSITIVE), margin) {
        d.push(derived("limit_cycle.helper.alpha", a, r));
    }
    d.push(derived(
        "limit_cycle.helper.alpha_limit",
        k * (1.0 + margin) * w.upper,
        "design helper: inf α over all δ (δ → ∞), k(1 + margin)γ",
    ));
    if fam.delay > 0.0 {
        let nd = fam.without_delay();
        if let Ok(w0) = worst_crossover(&nd, &nd.domain(), &search_options(0.0)) {
            d.push(derived(
                "limit_cycle.helper.gamma_no_delay",
                w0.upper,
                "γ without the sampling delay (certified)",
            ));
            if let Ok(a) = design_alpha(k, delta, w0.upper.max(f64::MIN_POSITIVE), margin) {
                d.push(derived(
                    "limit_cycle.helper.alpha_no_delay",
                    a,
                    "design helper without the sampling delay",
                ));
            }
        }
    }
}

fn laws(fam: &LoopFamily, nominal: &Tf<f64>) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = fam
        .printed_parts(&fam.nominal)
        .into_iter()
        .map(|(name, n, dd)| (name, format!("({})/({})", poly_text(&n), poly_text(&dd))))
        .collect();
    let num: Vec<f64> = nominal.num().c.iter().rev().copied().collect();
    let den: Vec<f64> = nominal.den().c.iter().rev().copied().collect();
    let delay = if fam.delay > 0.0 {
        format!("·exp(-{}*s)", crate::sym::format_num(fam.delay))
    } else {
        String::new()
    };
    out.push((
        "G_d(s)".into(),
        format!("({})/({}){delay}", poly_text(&num), poly_text(&den)),
    ));
    if !fam.exact {
        out.push((
            "linearisation".into(),
            format!(
                "the plant is nonlinear: G(s) is its linearisation at the set point x_d(0) = {:?}",
                fam.set_point
            ),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use solvers::describing::describing_function;

    /// The corrected series matches the quadrature to O(A³); the printed one misses by a
    /// first-order term (the test fails if the printed coefficients were right).
    #[test]
    fn the_printed_series_9_15_misses_by_a_first_order_term() {
        for (delta, alpha) in [(1.0, 0.08), (1.5, 0.3)] {
            let f = Fractional::new(5.3, delta, alpha).unwrap();
            for a in [1e-3, 1e-2, 0.05] {
                let a = a * delta;
                let v = describing_function(&f, a).unwrap().n;
                let (d, d1) = (f.delta, f.delta1());
                let rem = 2.0 * f.k * (4.0 * d1 - 3.0 * d) * a.powi(3) / d.powi(5);
                assert!((v - f.series3(a)).abs() < rem, "A={a}");
                let t = series_as_printed(&f, a);
                assert!((v - t).abs() > 0.1 * f.k * (a / d) / d, "A={a} {v} {t}");
            }
        }
    }
}

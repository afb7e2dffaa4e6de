//! Refuters of the bounds a report certifies: the underlying quantity is evaluated from the
//! [`Case`] model in plain f64 at dense random points of domain × parameter box × time (box
//! vertices and faces included), never through the compiler's own bound code, and a PASS whose
//! certified number a sample beats by more than rounding is refuted.
//!
//! What each check id is tested against (the formulas are those of README "What a PASS covers"):
//! - `reaching.gain`, `sat.outside_gain`, `reaching.outside_alpha` (classic), `beta0` of
//!   closed-loop filtering and super-twisting: β = sup |u_c(p̂) − u_c(p)| + Σ |c_j(p)|·β_j(x, t)
//!   with u_c = −θ/ρ, c_j = (∂σ̇/∂η_j)/ρ.
//! - `beta_d` (filtering, super-twisting): sup |d/dt (u_c(p̂) − u_c(p))| + Σ |c_j(p)|·βd_j, the
//!   time derivative along ẋ_i = x_{i+1} by central differences.
//! - `control.rho`: its lhs is a lower bound of ρ (classic, super-twisting) or of |ρ|
//!   (filtering) over domain × box.
//! - `thm2.1.gamma1`, `thm2.1.alpha`, `thm2.2.gamma1_gt_beta0`, `st.k2`: recomputed from the
//!   sampled β0, βd, ρ; refuted when the sampled numbers flip the verdict.
//! - `reference.in_domain`: x_id(t) for every boxed state over the declared time range (the
//!   `t` box, else [0, ∞): dense on [0, 2000] plus times up to 10⁷).
//! - `remark5.1.alpha`, `ass5.b.unknown_sign`, `def5.1.even`, `def5.1.limsup`/`liminf`
//!   (Nussbaum): the constant a = λ_n, the sign change of b's interval, v(−k) = v(k) at sampled
//!   k, the running mean of k²cos k by quadrature at s = π/2 (3π/2) + 60π.
//! - `program.defined`: the interpreted law at 200 random points of domain × time (fresh
//!   controller memory), u finite and no fault; `surface.hurwitz`: λ's signs; Proposition 6.1
//!   and (6.9) on the runtime's `new_fractional_unit` with the reported δ1;
//!   `sampling.boundary_layer` with the sampled ρ; the filter and Nussbaum constants.
//! - Not tested (listed by the summary line): `def5.1.smooth`, and `program.defined` of a
//!   design that did not compile (no interpreter).

use super::generator::{Case, Scheme, Switching};
use super::Rng;
use smc_dsl::DesignReport;

/// Relative slack for "more than rounding".
pub const REL: f64 = 1e-9;

/// One sampled point of domain × box × time.
#[derive(Clone, Debug)]
pub struct Point {
    pub x: Vec<f64>,
    pub t: f64,
    pub p: Vec<f64>,
}

fn pick(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    match rng.below(8) {
        0 => lo,
        1 => hi,
        _ => rng.range(lo, hi),
    }
}

/// A random time of the declared range: the `t` box, else [0, ∞).
pub fn random_time(c: &Case, rng: &mut Rng) -> f64 {
    match c.t_box {
        Some(tb) => pick(rng, 0.0, tb),
        None => match rng.below(4) {
            0 => rng.range(0.0, 10.0),
            1 => rng.range(0.0, 2000.0),
            2 => 10f64.powf(rng.range(3.0, 7.0)),
            _ => rng.range(0.0, 100.0),
        },
    }
}

/// A random point; a state without a box is drawn from [−10, 10] (such a case's bounds need
/// no box, so they do not depend on it).
pub fn random_point(c: &Case, rng: &mut Rng) -> Point {
    let x = c
        .domain
        .iter()
        .map(|d| {
            let (lo, hi) = d.unwrap_or((-10.0, 10.0));
            pick(rng, lo, hi)
        })
        .collect();
    let p = c.params.iter().map(|q| pick(rng, q.lo, q.hi)).collect();
    Point {
        x,
        t: random_time(c, rng),
        p,
    }
}

/// u_c(p̂) − u_c(p) at a point.
pub fn mismatch(c: &Case, x: &[f64], t: f64, p: &[f64]) -> f64 {
    let ph = c.nominal();
    let uc = |p: &[f64]| -c.theta(x, t, p) / c.rho(x, p);
    uc(&ph) - uc(p)
}

/// |η_eff| at its worst over the admissible η: |u_c(p̂) − u_c(p)| + Σ |c_j(p)|·β_j(x).
pub fn beta_at(c: &Case, pt: &Point) -> f64 {
    let (x, t, p) = (&pt.x, pt.t, &pt.p);
    let rho = c.rho(x, p);
    let mut s = mismatch(c, x, t, p).abs();
    for j in 0..c.etas.len() {
        s += (c.eta_gain(j, x, p) * c.lambda[c.n - 1] / rho).abs() * c.eta_bound(j, x);
    }
    s
}

/// |η̇_eff| at its worst: |d/dt (u_c(p̂) − u_c(p))| + Σ |c_j|·βd_j. With ρ independent of x,
/// t and p (the input gain of these cases is a point), u_c(p̂) − u_c(p) = −λ_n(f(p̂) − f(p))/ρ,
/// whose rate is −λ_n Σ (a(p̂) − a(p))·ṁ/ρ over the monomials m of f (exact, no differences).
pub fn beta_d_at(c: &Case, pt: &Point) -> f64 {
    let point_gain = match c.b {
        super::generator::Coef::Param(i) => c.params[i].lo == c.params[i].hi,
        super::generator::Coef::Const(_) => true,
    };
    assert!(
        point_gain && c.g == 0.0,
        "beta_d_at needs a constant input gain (the generator gives rate-bounded schemes one)"
    );
    let (x, t, p) = (&pt.x, pt.t, &pt.p);
    let ph = c.nominal();
    let rho = c.rho(x, p);
    let rate: f64 =
        c.f.iter()
            .map(|&(a, m)| (c.coef(a, &ph) - c.coef(a, p)) * c.term_rate(m, x, t))
            .sum::<f64>()
            * -c.lambda[c.n - 1]
            / rho;
    let mut s = rate.abs();
    for (j, e) in c.etas.iter().enumerate() {
        s += (c.eta_gain(j, x, p) * c.lambda[c.n - 1] / rho).abs() * e.rate.unwrap_or(0.0);
    }
    s
}

/// Sampled extremes of the quantities the reports bound.
#[derive(Clone, Debug, Default)]
pub struct Sampled {
    pub beta: f64,
    pub beta_at: Option<Point>,
    pub beta_d: f64,
    pub rho_min: f64,
    pub rho_max: f64,
    pub rho_min_abs: f64,
}

/// Sample `count` points (and record where β is largest).
pub fn sample(c: &Case, rng: &mut Rng, count: usize, rates: bool) -> Sampled {
    let mut s = Sampled {
        rho_min: f64::INFINITY,
        rho_max: f64::NEG_INFINITY,
        rho_min_abs: f64::INFINITY,
        ..Sampled::default()
    };
    for _ in 0..count {
        let pt = random_point(c, rng);
        let r = c.rho(&pt.x, &pt.p);
        s.rho_min = s.rho_min.min(r);
        s.rho_max = s.rho_max.max(r);
        s.rho_min_abs = s.rho_min_abs.min(r.abs());
        let b = beta_at(c, &pt);
        if b > s.beta {
            s.beta = b;
            s.beta_at = Some(pt.clone());
        }
        if rates {
            s.beta_d = s.beta_d.max(beta_d_at(c, &pt));
        }
    }
    s
}

/// A refuted claim: which check, what was certified, what a sample shows.
#[derive(Clone, Debug)]
pub struct Refutation {
    pub check: String,
    pub what: String,
}

fn exceeds(sampled: f64, certified: f64) -> bool {
    sampled > certified + REL * certified.abs().max(1.0)
}

fn below(sampled: f64, certified: f64) -> bool {
    sampled < certified - REL * certified.abs().max(1.0)
}

fn derived(r: &DesignReport, name: &str) -> Option<f64> {
    r.derived.iter().find(|d| d.name == name).map(|d| d.value)
}

/// Whether every x_id(t) of a boxed state stays in its box over the declared time range;
/// `Err` names the first escape found.
pub fn reference_escape(c: &Case, rng: &mut Rng, count: usize) -> Option<String> {
    let horizon = c.t_box.unwrap_or(2000.0);
    for k in 0..count {
        let t = if k < count / 2 {
            horizon * k as f64 / (count / 2) as f64
        } else {
            random_time(c, rng)
        };
        for (i, d) in c.domain.iter().enumerate() {
            if let Some((lo, hi)) = *d {
                let v = c.reference.d(i, t);
                let tol = REL * (hi - lo).abs().max(1.0);
                if v < lo - tol || v > hi + tol {
                    return Some(format!(
                        "x{}d({t}) = {v} outside x{} ∈ [{lo}, {hi}]",
                        i + 1,
                        i + 1
                    ));
                }
            }
        }
    }
    None
}

/// The counters of the bound refuters.
#[derive(Clone, Debug, Default)]
pub struct BoundStats {
    /// PASS checks tested by a refuter.
    pub tested: usize,
    /// PASS checks with no refuter here (id listed).
    pub untested: Vec<String>,
    /// Tightness: the largest certified/sampled ratio of β seen, and the smallest.
    pub beta_ratio: Vec<f64>,
}

/// Try to refute every PASS check of `report` for case `c` by sampling; returns the
/// refutations and updates the counters.
pub fn refute_bounds(
    c: &Case,
    report: &DesignReport,
    interp: Option<&smc_dsl::interp::Interpreter>,
    rng: &mut Rng,
    samples: usize,
    stats: &mut BoundStats,
) -> Vec<Refutation> {
    let rates = matches!(
        c.scheme,
        Scheme::Filtering { .. } | Scheme::SuperTwisting { .. }
    );
    let s = sample(c, rng, samples, rates);
    let mut out = Vec::new();
    let mut refute = |check: &str, what: String| {
        out.push(Refutation {
            check: check.into(),
            what,
        })
    };
    let at = |s: &Sampled| {
        s.beta_at
            .as_ref()
            .map(|p| format!(" at x = {:?}, t = {}, p = {:?}", p.x, p.t, p.p))
            .unwrap_or_default()
    };
    for ch in report.checks.iter().filter(|ch| ch.pass) {
        let tested = match (ch.id.as_str(), &c.scheme) {
            (
                "reaching.gain" | "sat.outside_gain" | "reaching.outside_alpha",
                Scheme::Classic { .. },
            ) => {
                stats
                    .beta_ratio
                    .push(ch.rhs / s.beta.max(f64::MIN_POSITIVE));
                if exceeds(s.beta, ch.rhs) {
                    refute(
                        &ch.id,
                        format!(
                            "certified β = {} but a sample gives |η_eff| = {}{}",
                            ch.rhs,
                            s.beta,
                            at(&s)
                        ),
                    );
                }
                true
            }
            ("control.rho", Scheme::Filtering { .. }) => {
                if below(s.rho_min_abs, ch.lhs) {
                    refute(
                        &ch.id,
                        format!(
                            "certified |ρ|min = {} but a sample gives |ρ| = {}",
                            ch.lhs, s.rho_min_abs
                        ),
                    );
                }
                true
            }
            ("control.rho", _) => {
                if below(s.rho_min, ch.lhs) {
                    refute(
                        &ch.id,
                        format!(
                            "certified ρ ≥ {} but a sample gives ρ = {}",
                            ch.lhs, s.rho_min
                        ),
                    );
                }
                true
            }
            (
                "thm2.1.gamma1" | "thm2.1.alpha" | "thm2.2.gamma1_gt_beta0" | "thm2.1.beta_k",
                Scheme::Filtering {
                    tau1,
                    gamma1,
                    beta_k,
                    ..
                },
            ) => {
                let b0 = derived(report, "beta0").unwrap_or(f64::NAN);
                let bd = derived(report, "beta_d").unwrap_or(f64::NAN);
                if exceeds(s.beta, b0) {
                    refute(
                        &ch.id,
                        format!(
                            "certified β0 = {b0} but a sample gives |η_eff| = {}{}",
                            s.beta,
                            at(&s)
                        ),
                    );
                }
                if exceeds(s.beta_d, bd) {
                    refute(
                        &ch.id,
                        format!(
                            "certified βd = {bd} but a sample gives |η̇_eff| = {}",
                            s.beta_d
                        ),
                    );
                }
                // the verdict with the sampled numbers
                let g1 = gamma1.unwrap_or(2.0 * (2.0 * b0 + bd * tau1));
                let holds = match ch.id.as_str() {
                    "thm2.1.gamma1" => g1 >= 2.0 * (2.0 * s.beta + s.beta_d * tau1) * (1.0 - REL),
                    "thm2.1.alpha" => *beta_k / s.beta.max(f64::MIN_POSITIVE) > 1.0,
                    _ => g1 > s.beta,
                };
                if !holds {
                    refute(
                        &ch.id,
                        format!("fails with the sampled β0 = {}, βd = {}", s.beta, s.beta_d),
                    );
                }
                true
            }
            ("st.k2", Scheme::SuperTwisting { k1, k2 }) => {
                let b0 = derived(report, "beta0").unwrap_or(f64::NAN);
                let bd = derived(report, "beta_d").unwrap_or(f64::NAN);
                let gmin = derived(report, "gamma_min").unwrap_or(f64::NAN);
                if exceeds(s.beta, b0) {
                    refute(
                        &ch.id,
                        format!(
                            "certified β0 = {b0} but a sample gives |η_eff| = {}{}",
                            s.beta,
                            at(&s)
                        ),
                    );
                }
                if exceeds(s.beta_d, bd) {
                    refute(
                        &ch.id,
                        format!(
                            "certified βd = {bd} but a sample gives |η̇_eff| = {}",
                            s.beta_d
                        ),
                    );
                }
                let rho_hat = c.rho(&vec![0.0; c.n], &c.nominal());
                let g_sampled = s.rho_min / rho_hat;
                if below(g_sampled, gmin) {
                    refute(
                        &ch.id,
                        format!("certified γ_min = {gmin} but a sample gives γ = {g_sampled}"),
                    );
                }
                let l = s.rho_max.abs().max(s.rho_min.abs()) * s.beta_d;
                let need = l / g_sampled + 2.0 * l * l / (g_sampled.powi(3) * k1 * k1);
                if need.is_nan() || *k2 <= need * (1.0 - REL) {
                    refute(&ch.id, format!("k2 = {k2} ≤ {need}, the bound with the sampled L = {l}, γ_min = {g_sampled}"));
                }
                true
            }
            ("reference.in_domain", _) => {
                if let Some(e) = reference_escape(c, rng, 20_000) {
                    refute(&ch.id, e);
                }
                true
            }
            ("remark5.1.alpha", Scheme::Nussbaum { .. }) => {
                // a = ∂σ̇/∂(b·u) = λ_n: a nonzero constant by construction of the surface
                if c.lambda[c.n - 1] == 0.0 {
                    refute(&ch.id, "λ_n = 0".into());
                }
                true
            }
            ("ass5.b.unknown_sign", Scheme::Nussbaum { .. }) => {
                let b = c.params.iter().find(|q| q.name == "b");
                if !b.is_some_and(|b| b.lo < 0.0 && 0.0 < b.hi) {
                    refute(&ch.id, "b's interval does not contain both signs".into());
                }
                true
            }
            ("def5.1.even", Scheme::Nussbaum { .. }) => {
                for _ in 0..1000 {
                    let k = rng.range(0.0, 50.0);
                    let v = |k: f64| k * k * k.cos();
                    if (v(k) - v(-k)).abs() > 1e-12 * v(k).abs().max(1.0) {
                        refute(&ch.id, format!("v({k}) ≠ v(−{k})"));
                    }
                }
                true
            }
            ("program.defined", _) => {
                // the claim covers every register value; fresh controllers are a subset of it
                if let Some(ip) = interp {
                    for _ in 0..200 {
                        let pt = random_point(c, rng);
                        match ip.control_vec(pt.t, &pt.x) {
                            Ok(o) if !o.fault && o.u.iter().all(|u| u.is_finite()) => {}
                            other => {
                                refute(
                                    &ch.id,
                                    format!("u at t = {}, x = {:?}: {other:?}", pt.t, pt.x),
                                );
                                break;
                            }
                        }
                    }
                    true
                } else {
                    false
                }
            }
            ("surface.hurwitz", _) => {
                // λ_n s^(n−1) + … + λ_1: Hurwitz iff (n ≤ 3) every coefficient has λ_n's sign
                let l = &c.lambda;
                let hurwitz = l.iter().all(|v| v * l[c.n - 1] > 0.0);
                if !hurwitz {
                    refute(
                        &ch.id,
                        format!("σ = Σ λ_i e_i with λ = {l:?} is not Hurwitz"),
                    );
                }
                true
            }
            ("sampling.boundary_layer", Scheme::Classic { k, switching }) => {
                let slope = match *switching {
                    Switching::Sign => f64::NAN,
                    Switching::Sat { alpha } => 1.0 / alpha,
                    Switching::Zinober { delta } => 1.0 / delta,
                    Switching::NewFractional { delta, alpha } => {
                        (2.0 * delta + delta * delta / alpha) / (delta * delta)
                    }
                };
                let need = c.ts * s.rho_max.abs().max(s.rho_min.abs()) * k * slope;
                if exceeds(need, ch.rhs) || need > 2.0 * (1.0 + REL) {
                    refute(
                        &ch.id,
                        format!(
                            "T_s·|ρ|·k·s′(0) = {need} with a sampled ρ (reported {})",
                            ch.rhs
                        ),
                    );
                }
                true
            }
            (
                "eq6.9" | "prop6.1.P1" | "prop6.1.P2" | "prop6.1.P2.slope" | "prop6.1.P3",
                Scheme::Classic {
                    k,
                    switching: Switching::NewFractional { delta, alpha },
                },
            ) => {
                let d1 = derived(report, "delta1").unwrap_or(f64::NAN);
                let want = 2.0 * delta + delta * delta / alpha;
                let unit = |s: f64| smc_runtime::switching::new_fractional_unit(s, *delta, d1);
                match ch.id.as_str() {
                    "eq6.9" => {
                        if (d1 - want).abs() > 1e-9 * want {
                            refute(&ch.id, format!("δ1 = {d1}, (6.9) gives {want}"));
                        }
                    }
                    "prop6.1.P1" => {
                        // k·|s(σ)| ≥ k for |σ| ≥ α, on the runtime function
                        for _ in 0..2000 {
                            let sg = alpha
                                * 10f64.powf(rng.range(0.0, 8.0))
                                * if rng.below(2) == 0 { 1.0 } else { -1.0 };
                            if unit(sg).abs() < 1.0 - 1e-12 {
                                refute(
                                    &ch.id,
                                    format!(
                                        "|s({sg})| = {} < 1 outside α = {alpha}",
                                        unit(sg).abs()
                                    ),
                                );
                                break;
                            }
                        }
                    }
                    "prop6.1.P2" | "prop6.1.P2.slope" => {
                        let h = 1e-7 * delta;
                        let (l, r) = (
                            (unit(0.0) - unit(-h)) / h * k,
                            (unit(h) - unit(0.0)) / h * k,
                        );
                        let slope = k * d1 / (delta * delta);
                        if (l - slope).abs() > 1e-5 * slope || (r - slope).abs() > 1e-5 * slope {
                            refute(
                                &ch.id,
                                format!("one-sided slopes k·s′ = {l}, {r}, (6.13) gives {slope}"),
                            );
                        }
                    }
                    _ => {
                        let far = unit(1e12);
                        if (far - 1.0).abs() > 1e-9 {
                            refute(&ch.id, format!("s(10¹²) = {far}, not → 1"));
                        }
                    }
                }
                true
            }
            (
                "thm2.1.tau",
                Scheme::Filtering {
                    tau1,
                    lpf2: Some((tau2, _)),
                    ..
                },
            ) => {
                if tau2 < tau1 {
                    refute(&ch.id, format!("τ2 = {tau2} < τ1 = {tau1}"));
                }
                true
            }
            ("remark2.4.tau1" | "remark2.4.tau2", Scheme::Filtering { tau1, lpf2, .. }) => {
                let tau = if ch.id.ends_with("tau1") {
                    *tau1
                } else {
                    lpf2.map_or(f64::INFINITY, |l| l.0)
                };
                if tau < 10.0 * c.ts * (1.0 - REL) {
                    refute(&ch.id, format!("τ = {tau} < 10·T_s"));
                }
                true
            }
            ("st.k1", Scheme::SuperTwisting { k1, .. }) => {
                if *k1 <= 0.0 || s.rho_min <= 0.0 {
                    refute(&ch.id, format!("k1 = {k1}, ρ_min sampled {}", s.rho_min));
                }
                true
            }
            ("thm5.1.eps", Scheme::Nussbaum { eps }) => {
                if *eps <= 0.0 {
                    refute(&ch.id, format!("ε = {eps}"));
                }
                true
            }
            ("def5.1.limsup" | "def5.1.liminf", Scheme::Nussbaum { .. }) => {
                // (1/s)∫₀ˢ k² cos k = s sin s + 2 cos s − 2 sin s / s, by quadrature at s_m
                let up = ch.id.ends_with("limsup");
                let s_m = if up { 0.5 } else { 1.5 } * std::f64::consts::PI
                    + 2.0 * std::f64::consts::PI * 30.0;
                let steps = 200_000;
                let h = s_m / steps as f64;
                let mut acc = 0.0;
                for i in 0..steps {
                    let k = (i as f64 + 0.5) * h;
                    acc += k * k * k.cos() * h;
                }
                let mean = acc / s_m;
                if (up && mean < 100.0) || (!up && mean > -100.0) {
                    refute(&ch.id, format!("the running mean at s = {s_m} is {mean}"));
                }
                true
            }
            _ => false,
        };
        if tested {
            stats.tested += 1;
        } else if !stats.untested.contains(&ch.id) {
            stats.untested.push(ch.id.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::generator::generate;
    use super::*;

    /// The harness can fail: a β computed from the nominal parameters only (what a compiler that
    /// forgot the intervals would certify) is refuted on a case with an interval in θ.
    #[test]
    fn a_bound_from_the_nominal_point_is_refuted() {
        let mut rng = Rng::new(7);
        let mut tried = 0;
        for seed in 0..200u64 {
            let c = generate(0x5eed_0000 + seed, 0);
            // a case whose compensation error is not identically zero
            let wide = c.params.iter().any(|q| q.lo < q.hi);
            if !wide {
                continue;
            }
            // the "wrong compiler": β at p = p̂, sup over x and t only
            let mut wrong = 0.0f64;
            for _ in 0..4000 {
                let mut pt = random_point(&c, &mut rng);
                pt.p = c.nominal();
                wrong = wrong.max(beta_at(&c, &pt));
            }
            let s = sample(&c, &mut rng, 4000, false);
            if exceeds(s.beta, wrong) {
                tried += 1;
                if tried >= 3 {
                    return;
                }
            }
        }
        panic!("the nominal-point β was never refuted: the refuter cannot fail");
    }

    /// A reference box fitted to the nominal time range [0, 1000] of a drifting reference is
    /// refuted over t ∈ [0, ∞).
    #[test]
    fn a_box_fitted_to_a_finite_horizon_is_refuted() {
        let mut rng = Rng::new(11);
        let mut c = generate(0x5eed_0001, 0);
        c.t_box = None;
        c.reference.drift = 0.5;
        c.reference.a = 0.0;
        let (lo, hi) = c.reference_range(0, 1000.0);
        c.domain[0] = Some((lo - 1e-6, hi + 1e-6));
        for i in 1..c.n {
            c.domain[i] = None;
        }
        assert!(reference_escape(&c, &mut rng, 20_000).is_some());
        c.domain[0] = Some((lo - 1.0, hi + 1.0));
        assert!(reference_escape(&c, &mut rng, 20_000).is_none());
    }
}

//! Closed-loop refuters: the interpreted controller (`smc_dsl::interp`, the program the code
//! generator prints) sampled at T_s with zero-order hold, the [`Case`] plant integrated by RK4
//! sub-steps at true parameters drawn in their intervals (vertices half the time), from a random
//! x0 in the domain, with an admissible disturbance: adversarial (η_j = ±β_j(x) opposing the
//! switching action, rate-limited to |η̇_j| ≤ βd_j where the scheme declares rates) or a random
//! sum of sinusoids within the bounds.
//!
//! The promise tested is a sampled-data corollary of the checked hypotheses (k > β, ρ ∈
//! [ρ_min, ρ_max]) that holds for any T_s, so a violation is a false certificate, not a sampling
//! artefact. With η_eff = u_c(x_k, t_k; p̂) − u_c(x, t; p) + Σ c_j η_j over a sample (the held
//! compensation), split as the certified part (≤ β) plus the hold error h = |u_c(x_k, t_k; p̂) −
//! u_c(x, t; p̂)| measured on the sub-steps, and β' = β + max h:
//! - while |σ_k| is above the level ℓ (sign: 0; sat, new fractional: α, where k·|s| ≥ k), σ moves
//!   toward 0 at a rate ≥ ρ_min(k − β'), so |σ(t)| ≤ |σ0| − ρ_min(k − β')t;
//! - once below, |σ| ≤ ℓ + ρ_max(k·s_max + β')T_s for good (one sample of overshoot);
//! - Zinober: |σ| ≤ max(|σ0|, β'δ/(k − β')) + ρ_max(k + β')T_s (no rate: the approach is
//!   asymptotic);
//! - closed-loop filtering, reaching phase t < t_r: the same envelope with k = β0 + βk, rate
//!   ρ_min(βk − h); after t_r only finiteness is tested (Theorem 2.1's sliding is continuous-time);
//! - super-twisting and Nussbaum: finiteness of u and σ = the description's surface (their
//!   convergence is asymptotic or O(T_s²) without a stated constant; not refutable here).
//!
//! Every scheme: the controller's σ and u_c equal the description's σ(x, t) and −θ(x, t; p̂)/ρ
//! (computed here), and u is finite with no fault, while the state is in the domain. A run that
//! leaves the domain (or the `t` box) stops there and is counted, not judged.

use super::generator::{Case, Scheme, Switching};
use super::refuters::Refutation;
use super::Rng;
use smc_dsl::interp::Interpreter;
use smc_dsl::{Compiled, DesignReport};

/// The outcome of one closed-loop run.
#[derive(Clone, Debug, Default)]
pub struct RunStats {
    pub runs: usize,
    pub left_domain: usize,
    /// Runs whose reaching promise could not be tested (k ≤ β + max hold error).
    pub hold_dominated: usize,
}

fn derived(r: &DesignReport, name: &str) -> Option<f64> {
    r.derived.iter().find(|d| d.name == name).map(|d| d.value)
}

fn check_rhs(r: &DesignReport, id: &str) -> Option<f64> {
    r.checks.iter().find(|c| c.id == id).map(|c| c.rhs)
}

fn check_lhs(r: &DesignReport, id: &str) -> Option<f64> {
    r.checks.iter().find(|c| c.id == id).map(|c| c.lhs)
}

/// An upper bound of |ρ| over the domain × box, exact for ρ = λ_n·b·(1 + g·x1²).
pub fn rho_max(c: &Case) -> f64 {
    let b = match c.b {
        super::generator::Coef::Param(i) => c.params[i].lo.abs().max(c.params[i].hi.abs()),
        super::generator::Coef::Const(v) => v.abs(),
    };
    let x1 = c.domain[0].map_or(0.0, |(lo, hi)| lo.abs().max(hi.abs()));
    c.lambda[c.n - 1].abs() * b * (1.0 + c.g * x1 * x1)
}

/// sup |s(σ)| of a switching function.
fn s_max(sw: &Switching) -> f64 {
    match *sw {
        // g − 1 peaks at σ = δ + 2α with δ²/(4α(α + δ)) (δ1 of (6.9))
        Switching::NewFractional { delta, alpha } => {
            1.0 + delta * delta / (4.0 * alpha * (alpha + delta))
        }
        _ => 1.0,
    }
}

fn in_domain(c: &Case, x: &[f64]) -> bool {
    x.iter().zip(&c.domain).all(|(v, d)| match d {
        Some((lo, hi)) => *v >= *lo && *v <= *hi,
        None => v.is_finite(),
    })
}

/// Simulate one closed loop; refutations are returned, the counters updated.
pub fn run(
    c: &Case,
    compiled: &Compiled,
    rng: &mut Rng,
    t_end: f64,
    stats: &mut RunStats,
) -> Vec<Refutation> {
    let mut out = Vec::new();
    let report = &compiled.design.report;
    let Ok(mut ip) = Interpreter::new(compiled) else {
        out.push(Refutation {
            check: "interp".into(),
            what: "no interpreter for a compiled design".into(),
        });
        return out;
    };
    let ts = c.ts;
    let sub = 4;
    let h = ts / sub as f64;
    let ph = c.nominal();
    // true parameters: a vertex or a uniform draw per parameter
    let vertex = rng.below(2) == 0;
    let p: Vec<f64> = c
        .params
        .iter()
        .map(|q| {
            if vertex {
                if rng.below(2) == 0 {
                    q.lo
                } else {
                    q.hi
                }
            } else {
                rng.range(q.lo, q.hi)
            }
        })
        .collect();
    if matches!(c.scheme, Scheme::Nussbaum { .. }) {
        // the true b must be nonzero (5.1): keep it away from 0
        if let Some(i) = c.params.iter().position(|q| q.name == "b") {
            if p[i].abs() < 0.1 {
                return out;
            }
        }
    }
    stats.runs += 1;
    // x0: uniform in the box, or near the reference
    let near = rng.below(2) == 0;
    let mut x: Vec<f64> = (0..c.n)
        .map(|i| {
            let (lo, hi) = c.domain[i].unwrap_or((-1.0, 1.0));
            if near {
                let r = c.reference.d(i, 0.0);
                (r + 0.2 * (hi - lo) * rng.range(-0.5, 0.5)).clamp(lo, hi)
            } else {
                rng.range(lo, hi)
            }
        })
        .collect();
    // disturbance: adversarial or random sinusoids
    let adversarial = rng.below(2) == 0;
    let waves: Vec<Vec<(f64, f64, f64)>> = c
        .etas
        .iter()
        .map(|e| {
            let mut ws = Vec::new();
            let mut left = 1.0;
            for _ in 0..3 {
                let a = left * rng.range(0.2, 1.0);
                left -= a;
                let mut w = rng.range(0.5, 20.0);
                if let Some(rate) = e.rate {
                    // |η̇| ≤ Σ a·β·ω ≤ rate
                    w = w.min(rate / (e.b0 * 1.0001));
                }
                ws.push((a, w, rng.range(0.0, 6.3)));
            }
            ws
        })
        .collect();
    let mut eta_now: Vec<f64> = vec![0.0; c.etas.len()];
    let lam_n = c.lambda[c.n - 1];
    let rmax = rho_max(c);
    let (mut hold_max, mut sigma0, mut worst_env) = (0.0f64, f64::NAN, (0.0f64, 0.0f64, 0.0f64));
    let mut samples: Vec<(f64, f64)> = Vec::new();
    let steps = (t_end / ts).round() as usize;
    let mut t_r = f64::INFINITY;
    let mut left = false;
    for k in 0..steps {
        let t = k as f64 * ts;
        if c.t_box.is_some_and(|tb| t > tb) {
            break;
        }
        if !in_domain(c, &x) {
            stats.left_domain += 1;
            break;
        }
        let o = match ip.step_fields(t, &x) {
            Ok(o) => o,
            Err(e) => {
                out.push(Refutation {
                    check: "interp".into(),
                    what: format!("evaluation failed at t = {t}, x = {x:?}: {e}"),
                });
                break;
            }
        };
        let u = o.reals("u").first().copied().unwrap_or(f64::NAN);
        let sigma = o.reals("sigma").first().copied().unwrap_or(f64::NAN);
        if o.fault || !u.is_finite() {
            out.push(Refutation {
                check: "finite".into(),
                what: format!(
                    "u = {u} (fault {}) at t = {t}, x = {x:?} in the domain",
                    o.fault
                ),
            });
            break;
        }
        let mine = c.sigma(&x, t);
        if (mine - sigma).abs() > 1e-9 * (1.0 + mine.abs()) {
            out.push(Refutation {
                check: "sigma".into(),
                what: format!(
                    "controller σ = {sigma}, the description's σ = {mine} at t = {t}, x = {x:?}"
                ),
            });
            break;
        }
        let uc_hat = |x: &[f64], t: f64| -c.theta(x, t, &ph) / c.rho(x, &ph);
        let uc_k = uc_hat(&x, t);
        if !matches!(c.scheme, Scheme::Nussbaum { .. }) {
            if let Some(uc) = o.reals("u_c").first().copied() {
                if (uc - uc_k).abs() > 1e-8 * (1.0 + uc_k.abs()) {
                    out.push(Refutation {
                        check: "u_c".into(),
                        what: format!(
                            "controller u_c = {uc}, −θ(p̂)/ρ(p̂) = {uc_k} at t = {t}, x = {x:?}"
                        ),
                    });
                    break;
                }
            }
        }
        if k == 0 {
            sigma0 = sigma;
            if let Scheme::Filtering { beta_k, .. } = c.scheme {
                let rmin = check_lhs(report, "control.rho").unwrap_or(f64::NAN);
                t_r = sigma.abs() / (beta_k * rmin);
            }
        }
        samples.push((t, sigma));
        // the adversary opposes the switching action: η_eff takes the sign of σ
        let want: Vec<f64> = (0..c.etas.len())
            .map(|j| {
                let cj = c.eta_gain(j, &x, &p) * lam_n / c.rho(&x, &p);
                sigma.signum() * cj.signum()
            })
            .collect();
        let start = eta_now.clone();
        let eta_at = |j: usize, xx: &[f64], tt: f64| -> f64 {
            let e = &c.etas[j];
            let bound = c.eta_bound(j, xx);
            if adversarial {
                let target = want[j] * bound;
                match e.rate {
                    Some(rate) => {
                        let dt = tt - t;
                        let v = if target > start[j] {
                            (start[j] + rate * dt).min(target)
                        } else {
                            (start[j] - rate * dt).max(target)
                        };
                        v.clamp(-e.b0, e.b0)
                    }
                    None => target,
                }
            } else {
                let w: f64 = waves[j]
                    .iter()
                    .map(|(a, om, ph)| a * (om * tt + ph).sin())
                    .sum();
                bound * w
            }
        };
        let f = |tt: f64, xx: &[f64]| -> Vec<f64> {
            let eta: Vec<f64> = (0..c.etas.len()).map(|j| eta_at(j, xx, tt)).collect();
            c.plant(xx, tt, &p, u, &eta)
        };
        for j in 0..sub {
            let tj = t + j as f64 * h;
            let k1 = f(tj, &x);
            let x2: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
            let k2 = f(tj + 0.5 * h, &x2);
            let x3: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
            let k3 = f(tj + 0.5 * h, &x3);
            let x4: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
            let k4 = f(tj + h, &x4);
            for i in 0..c.n {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if !in_domain(c, &x) {
                left = true;
                break;
            }
            hold_max = hold_max.max((uc_k - uc_hat(&x, tj + h)).abs());
        }
        if left {
            // σ_k of this sample was measured in the domain, on a trajectory that stayed there
            stats.left_domain += 1;
            break;
        }
        for (j, e) in eta_now.iter_mut().enumerate() {
            *e = eta_at(j, &x, t + ts);
        }
    }
    // judge the σ samples against the envelope of the scheme
    let beta = match &c.scheme {
        Scheme::Classic { .. } => check_rhs(report, "reaching.gain"),
        Scheme::Filtering { .. } => derived(report, "beta0"),
        _ => None,
    };
    let Some(beta) = beta else {
        return out;
    };
    let rmin = match c.scheme {
        Scheme::Filtering { .. } => check_lhs(report, "control.rho"),
        _ => check_lhs(report, "control.rho"),
    }
    .unwrap_or(f64::NAN);
    let b1 = beta + hold_max * 1.01 + 1e-12;
    let (gain, rate_gain, level, smax, zinober) = match c.scheme {
        Scheme::Classic { k, switching } => {
            let (level, z) = match switching {
                Switching::Sign => (0.0, None),
                Switching::Sat { alpha } | Switching::NewFractional { alpha, .. } => (alpha, None),
                Switching::Zinober { delta } => (0.0, Some(delta)),
            };
            (k, k - b1, level, s_max(&switching), z)
        }
        Scheme::Filtering { beta_k, .. } => {
            (beta + beta_k, beta_k - hold_max * 1.01, 0.0, 1.0, None)
        }
        _ => return out,
    };
    if rate_gain <= 0.0 {
        stats.hold_dominated += 1;
        return out;
    }
    let overshoot = rmax * (gain * smax + b1) * ts;
    for &(t, s) in &samples {
        if t >= t_r {
            break;
        }
        let env = match zinober {
            Some(delta) => sigma0.abs().max(b1 * delta / rate_gain) + overshoot,
            None => (sigma0.abs() - rmin * rate_gain * t).max(level) + overshoot,
        };
        let env = env * (1.0 + 1e-6) + 1e-9;
        if s.abs() > env {
            worst_env = (t, s, env);
            break;
        }
    }
    if worst_env.2 > 0.0 {
        let (t, s, env) = worst_env;
        out.push(Refutation {
            check: match c.scheme {
                Scheme::Classic { .. } => "reaching.gain".into(),
                _ => "thm2.1.alpha".into(),
            },
            what: format!(
                "|σ({t})| = {} above the envelope {env} (σ0 = {sigma0}, β = {beta}, hold error ≤ {hold_max}, ρ ∈ [{rmin}, {rmax}], true p = {p:?}, {} disturbance)",
                s.abs(),
                if adversarial { "adversarial" } else { "sinusoidal" }
            ),
        });
    }
    out
}

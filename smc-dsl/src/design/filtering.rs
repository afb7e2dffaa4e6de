//! SMC with closed-loop filtering (thesis chapter 2, (2.5)–(2.9)): u = u_c + k_s·u_s + u_v with
//! u_s = −sign(σρ), LPF1 τ1 u̇_v + u_v = γ1 u_s started at t_r with u_v(t_r) = 0, and LPF2
//! τ2 k̇ + k = γ2 k_g |σ|^q started at k(t_r) = β0 + βk; before t_r, k_s = β0 + βk and u_v = 0.
//!
//! Checks: Theorem 2.1 (2.10), the reaching-time bound, Theorem 2.2's recovery quantities
//! (2.34)–(2.36) as functions of k(t1), and Remark 2.4 (τ ≥ 10 T_s).

use super::checks::{Check, CheckKind, Derived, DesignReport, Severity};
use super::classic::{compensation, eval_over_domain, rho_bounds, surface_dynamics};
use super::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{Model, OptionValue};
use crate::sym::Id;

/// How the reaching phase ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reaching {
    /// At the thesis' worst-case bound t_r = |σ(0)|/(βk|ρ|min), computed at the first sample.
    WorstCaseBound,
    /// At the first sample with |σ| ≤ ε.
    Detect {
        /// ε.
        eps: f64,
    },
}

/// LPF2 (gain shaping) constants; `None` in the design means "LPF1 only", k stays β0 + βk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GainShaping {
    /// τ2.
    pub tau: f64,
    /// γ2.
    pub gamma: f64,
    /// k_g.
    pub kg: f64,
    /// q in g(σ) = k_g|σ|^q.
    pub q: f64,
}

/// The designed closed-loop-filtering controller.
#[derive(Clone, Debug)]
pub struct FilteringDesign {
    /// σ(x, x_d, t).
    pub sigma: Id,
    /// u_c = −θ/ρ.
    pub u_c: Id,
    /// ρ (for the sign of σρ).
    pub rho: Id,
    /// β0 + βk: the reaching-phase gain and k(t_r).
    pub k0: f64,
    /// βk.
    pub beta_k: f64,
    /// |ρ|min (for the worst-case reaching bound).
    pub rho_min: f64,
    /// τ1.
    pub tau1: f64,
    /// γ1.
    pub gamma1: f64,
    /// LPF2, if gain shaping is on.
    pub lpf2: Option<GainShaping>,
    /// Reaching rule.
    pub reaching: Reaching,
    /// Report.
    pub report: DesignReport,
}

fn block<'a>(
    o: &Options<'a>,
    key: &str,
    diags: &mut Diagnostics,
) -> Option<(&'a [crate::ir::SchemeOption], SpanRange)> {
    let opt = o.get(key)?;
    match &opt.value {
        OptionValue::Block(_, inner) => Some((inner.as_slice(), opt.span)),
        OptionValue::Name(n) if n == "none" => None,
        _ => {
            diags.error(
                opt.span,
                format!("`{key}` takes a block `{{ tau: …, … }}` (or `none`)"),
            );
            None
        }
    }
}

/// Design `scheme: closed_loop_filtering { lpf1: { tau, gamma? }, lpf2: { tau, gamma, kg?, q? } | none,
/// beta_k, alpha?, reaching: worst_case_bound | detect { eps } }`.
pub fn design_filtering(m: &mut Model, diags: &mut Diagnostics) -> Option<FilteringDesign> {
    let scheme = m.scheme.clone();
    let o = Options::new(
        &scheme.options,
        scheme.span,
        "scheme `closed_loop_filtering`",
    );
    let lpf1 = block(&o, "lpf1", diags);
    let lpf2 = block(&o, "lpf2", diags);
    let beta_k = o.positive("beta_k", diags);
    let alpha_given = o.optional_positive("alpha", diags);
    let reaching = match o.get("reaching") {
        None => Some(Reaching::WorstCaseBound),
        Some(opt) => match &opt.value {
            OptionValue::Name(n) if n == "worst_case_bound" => Some(Reaching::WorstCaseBound),
            OptionValue::Block(n, inner) if n == "detect" => {
                let d = Options::new(inner, opt.span, "reaching rule `detect`");
                let eps = d.positive("eps", diags);
                d.finish(diags);
                eps.map(|eps| Reaching::Detect { eps })
            }
            _ => {
                diags.error(
                    opt.span,
                    "`reaching` is `worst_case_bound` or `detect { eps: … }`",
                );
                None
            }
        },
    };
    o.finish(diags);
    let Some((lpf1, lpf1_span)) = lpf1 else {
        diags.error(scheme.span, "scheme `closed_loop_filtering` needs `lpf1: { tau: τ1, gamma: γ1 }` (2.6); γ1 may be left out to get the smallest admissible value");
        return None;
    };
    let l1 = Options::new(lpf1, lpf1_span, "`lpf1`");
    let tau1 = l1.positive("tau", diags);
    let gamma1_given = l1.optional_positive("gamma", diags);
    l1.finish(diags);
    let shaping = match lpf2 {
        None => None,
        Some((inner, span)) => {
            let l2 = Options::new(inner, span, "`lpf2`");
            let tau = l2.positive("tau", diags);
            let gamma = l2.positive("gamma", diags);
            let kg = l2.optional_positive("kg", diags).unwrap_or(1.0);
            let q = l2.optional_positive("q", diags).unwrap_or(1.0);
            l2.finish(diags);
            match (tau, gamma) {
                (Some(tau), Some(gamma)) => Some((GainShaping { tau, gamma, kg, q }, span)),
                _ => return None,
            }
        }
    };
    let dynamics = surface_dynamics(m, diags)?;
    let (tau1, beta_k, reaching) = (tau1?, beta_k?, reaching?);
    // β0 and βd (Assumption 2.1): constants, or bounded over the domain
    let Some(w) = m.uncertainties.first().cloned() else {
        diags.error(m.span, "closed-loop filtering needs a bounded uncertainty: `uncertainty: { |eta| <= β0, |dot(eta)| <= βd }`");
        return None;
    };
    let bound_of = |m: &Model,
                    id: Option<(Id, SpanRange)>,
                    what: &str,
                    diags: &mut Diagnostics|
     -> Option<(f64, CheckKind)> {
        let Some((b, span)) = id else {
            diags.error(
                w.sym.span,
                format!(
                    "closed-loop filtering needs `{what}` for `{}` (Assumption 2.1)",
                    w.sym.name
                ),
            );
            return None;
        };
        match m.arena.as_const(b) {
            Some(v) => Some((v, CheckKind::Exact)),
            None => match eval_over_domain(m, b) {
                Ok(iv) => Some((iv.hi, CheckKind::Interval)),
                Err(msg) => {
                    diags.error(span, msg);
                    None
                }
            },
        }
    };
    let (beta0, k0_kind) = bound_of(m, w.bound, &format!("|{}| <= β0", w.sym.name), diags)?;
    let (beta_d, kd_kind) = bound_of(
        m,
        w.rate_bound,
        &format!("|dot({})| <= βd", w.sym.name),
        diags,
    )?;
    let (rho_min, rho_max, rho_kind) = rho_bounds(m, &dynamics, diags)?;
    let bound_kind = if k0_kind == CheckKind::Exact && kd_kind == CheckKind::Exact {
        CheckKind::Exact
    } else {
        CheckKind::Interval
    };
    let gamma1_min = 2.0 * (2.0 * beta0 + beta_d * tau1);
    let gamma1 = gamma1_given.unwrap_or(gamma1_min);
    let k0 = beta0 + beta_k;
    let mut checks = Vec::new();
    let mut derived = Vec::new();
    checks.push(Check::greater(
        "control.rho",
        "(2.3): ρ = (D_en σ)·b ≠ 0",
        "|ρ|_min > 0",
        rho_min,
        0.0,
        rho_kind,
        Severity::Hard,
        m.plant_span,
    ));
    if let Some((g, span)) = &shaping {
        checks.push(Check::at_least(
            "thm2.1.tau",
            "Theorem 2.1 (2.10)",
            "τ2 ≥ τ1",
            g.tau,
            tau1,
            CheckKind::Exact,
            Severity::Hard,
            *span,
        ));
    }
    let g1_span = l1_span_of(lpf1, "gamma", lpf1_span);
    checks.push(Check::at_least(
        "thm2.1.gamma1",
        "Theorem 2.1 (2.10)",
        "γ1 ≥ 2(2β0 + βd·τ1)",
        gamma1,
        gamma1_min,
        bound_kind,
        Severity::Hard,
        g1_span,
    ));
    let alpha_max = beta_k / beta0;
    let alpha = alpha_given.unwrap_or(alpha_max);
    checks.push(Check::greater(
        "thm2.1.alpha",
        "Theorem 2.1 (2.10)",
        "βk ≥ αβ0 with α > 1: the largest admissible α = βk/β0 exceeds 1",
        alpha_max,
        1.0,
        bound_kind,
        Severity::Hard,
        o.span_of("beta_k"),
    ));
    if alpha_given.is_some() {
        checks.push(Check::at_least(
            "thm2.1.beta_k",
            "Theorem 2.1 (2.10)",
            "βk ≥ αβ0 for the given α",
            beta_k,
            alpha * beta0,
            bound_kind,
            Severity::Hard,
            o.span_of("beta_k"),
        ));
        checks.push(Check::greater(
            "thm2.1.alpha_gt_1",
            "Theorem 2.1 (2.10)",
            "α > 1",
            alpha,
            1.0,
            CheckKind::Exact,
            Severity::Hard,
            o.span_of("alpha"),
        ));
    }
    checks.push(Check::greater(
        "thm2.2.gamma1_gt_beta0",
        "Theorem 2.2 (2.33)",
        "γ1 > β0: after a surge, V̇ ≤ −(γ1 − β0)|σρ| eventually (recovery)",
        gamma1,
        beta0,
        bound_kind,
        Severity::Hard,
        g1_span,
    ));
    let ts = m.sample_time;
    checks.push(Check::at_least(
        "remark2.4.tau1",
        "Remark 2.4",
        "τ1 ≥ 10·T_s (LPF1 within the sampled bandwidth)",
        tau1,
        10.0 * ts,
        CheckKind::Exact,
        Severity::Soft,
        lpf1_span,
    ));
    if let Some((g, span)) = &shaping {
        checks.push(Check::at_least(
            "remark2.4.tau2",
            "Remark 2.4",
            "τ2 ≥ 10·T_s",
            g.tau,
            10.0 * ts,
            CheckKind::Exact,
            Severity::Soft,
            *span,
        ));
    }
    if gamma1_given.is_none() {
        derived.push(Derived {
            name: "gamma1".into(),
            value: gamma1,
            reference: "chosen: the smallest γ1 of Theorem 2.1, 2(2β0 + βdτ1)".into(),
        });
    } else {
        derived.push(Derived {
            name: "gamma1".into(),
            value: gamma1,
            reference: "(2.6)".into(),
        });
    }
    derived.push(Derived {
        name: "gamma1_min".into(),
        value: gamma1_min,
        reference: "Theorem 2.1: 2(2β0 + βdτ1)".into(),
    });
    derived.push(Derived {
        name: "alpha_max".into(),
        value: alpha_max,
        reference: "Theorem 2.1: βk/β0".into(),
    });
    derived.push(Derived {
        name: "beta0".into(),
        value: beta0,
        reference: "Assumption 2.1".into(),
    });
    derived.push(Derived {
        name: "beta_d".into(),
        value: beta_d,
        reference: "Assumption 2.1".into(),
    });
    derived.push(Derived {
        name: "k0".into(),
        value: k0,
        reference: "(2.7): k_s = β0 + βk before t_r, k(t_r) = β0 + βk".into(),
    });
    derived.push(Derived {
        name: "rho_min".into(),
        value: rho_min,
        reference: "(2.3)".into(),
    });
    // reaching bound (§2.3 A) for the simulated initial state, when there is one
    if let Some(sim) = &m.simulate {
        let mut env: Vec<(Id, f64)> = m
            .states
            .iter()
            .zip(&sim.x0)
            .map(|(s, v)| (s.id, *v))
            .collect();
        env.push((m.t, 0.0));
        if let Some(r) = &m.reference {
            if let Some(model) = &r.model {
                env.extend(r.syms.iter().zip(&model.init).map(|(s, v)| (s.id, *v)));
            }
        }
        if let Ok(s0) = m.arena.eval(dynamics.sigma, &|id| {
            env.iter().find(|(s, _)| *s == id).map(|(_, v)| *v)
        }) {
            derived.push(Derived {
                name: "sigma0".into(),
                value: s0,
                reference: "σ(e(0), 0) of the simulated initial state".into(),
            });
            derived.push(Derived {
                name: "t_r_bound".into(),
                value: s0.abs() / (beta_k * rho_min),
                reference: "§2.3 A: t_r ≤ |σ(0)|/(βk|ρ|min)".into(),
            });
        }
    }
    // Theorem 2.2 recovery quantities at the largest k(t1) the gain shaping can hold, k(t_r) = β0 + βk
    let k1 = k0;
    let t21 = tau1 * ((beta0 + k1 + gamma1) / (gamma1 - beta0)).ln();
    let excursion = tau1 * rho_max * (beta0 + k1 + gamma1);
    let t32 = (excursion + tau1 * (beta0 + k1 + gamma1)) / ((gamma1 - beta0) * rho_min);
    derived.push(Derived {
        name: "recovery_t2_minus_t1".into(),
        value: t21,
        reference: "Theorem 2.2: τ1 ln((β0 + k(t1) + γ1)/(γ1 − β0)) at k(t1) = β0 + βk".into(),
    });
    derived.push(Derived {
        name: "recovery_excursion".into(),
        value: excursion,
        reference: "(2.36): |σ(t2)| ≤ τ1ρmax(β0 + k(t1) + γ1) at k(t1) = β0 + βk".into(),
    });
    derived.push(Derived {
        name: "recovery_t3_minus_t2".into(),
        value: t32,
        reference: "(2.34): t3 − t2 ≤ (σ(t2) + τ1(β0 + k(t1) + γ1))/((γ1 − β0)|ρ|min)".into(),
    });
    let u_c = compensation(m, &dynamics);
    let laws = vec![
        ("sigma".to_string(), m.arena.display(dynamics.sigma)),
        ("theta".to_string(), m.arena.display(dynamics.theta)),
        ("rho".to_string(), m.arena.display(dynamics.rho)),
        ("u_c".to_string(), m.arena.display(u_c)),
        (
            "u".to_string(),
            "u_c + k_s*u_s + u_v, u_s = -sign(sigma*rho)".to_string(),
        ),
    ];
    let scheme_name = if shaping.is_some() {
        "closed_loop_filtering"
    } else {
        "closed_loop_filtering/lpf1_only"
    };
    let report = DesignReport {
        name: m.name.clone(),
        chapter: 2,
        scheme: scheme_name.into(),
        checks,
        derived,
        laws,
    };
    Some(FilteringDesign {
        sigma: dynamics.sigma,
        u_c,
        rho: dynamics.rho,
        k0,
        beta_k,
        rho_min,
        tau1,
        gamma1,
        lpf2: shaping.map(|s| s.0),
        reaching,
        report,
    })
}

fn l1_span_of(opts: &[crate::ir::SchemeOption], key: &str, default: SpanRange) -> SpanRange {
    opts.iter()
        .find(|o| o.key == key)
        .map_or(default, |o| o.span)
}

//! SMC with closed-loop filtering (thesis chapter 2, (2.5)–(2.9)): u = u_c + k_s·u_s + u_v with
//! u_s = −sign(σρ), LPF1 τ1 u̇_v + u_v = γ1 u_s started at t_r with u_v(t_r) = 0, and LPF2
//! τ2 k̇ + k = γ2 k_g |σ|^q started at k(t_r) = β0 + βk; before t_r, k_s = β0 + βk and u_v = 0.
//!
//! Checks: Theorem 2.1 (2.10), the reaching-time bound, Theorem 2.2's recovery quantities
//! (2.34)–(2.36) as functions of k(t1), and Remark 2.4 (τ ≥ 10 T_s).

use super::checks::{Check, CheckKind, Derived, DesignReport};
use super::classic::{compensation, surface_dynamics};
use super::common::bounds;
use crate::design::scheme::{Design, Designed, PlantForm, Scheme};
use crate::diag::Diagnostics;
use crate::ir::Model;
use crate::program::{ConstValue, Expr, Program, Stmt};
use crate::sym::Id;

pub mod options;
pub use options::FilteringOptions;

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
}

/// SMC with closed-loop filtering (chapter 2).
pub struct Filtering;

impl Scheme for Filtering {
    type Options = FilteringOptions;
    fn name(&self) -> &'static str {
        "closed_loop_filtering"
    }
    fn form(&self) -> PlantForm {
        PlantForm::StateSpace
    }
    fn parse(
        &self,
        o: &super::options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<FilteringOptions> {
        options::parse(o, m, diags)
    }
    fn design(
        &self,
        m: &mut Model,
        opts: FilteringOptions,
        diags: &mut Diagnostics,
    ) -> Option<Designed> {
        design_filtering(m, opts, diags)
    }
}

/// Design `scheme: closed_loop_filtering { lpf1: { tau, gamma? }, lpf2: { tau, gamma, kg?, q? } | none,
/// beta_k, alpha?, reaching: worst_case_bound | detect { eps } }`.
pub fn design_filtering(
    m: &mut Model,
    opts: FilteringOptions,
    diags: &mut Diagnostics,
) -> Option<Designed> {
    let scheme_span = m.scheme.span;
    let (tau1, gamma1_given, lpf1_span, g1_span) = (
        opts.lpf1.tau,
        opts.lpf1.gamma,
        opts.lpf1.span,
        opts.lpf1.gamma_span,
    );
    let (beta_k, alpha_given, reaching, shaping) =
        (opts.beta_k, opts.alpha, opts.reaching, opts.lpf2);
    let dynamics = surface_dynamics(m, diags)?;
    // β0 and βd (Assumption 2.1) of the effective disturbance η_eff of [`bounds`]: every
    // uncertainty with its coefficient, and the compensation error of the nominal u_c
    if m.uncertainties.is_empty() {
        diags.error(m.span, "closed-loop filtering needs a bounded uncertainty: `uncertainty: { |eta| <= β0, |dot(eta)| <= βd }`");
        return None;
    }
    let etas = bounds::declared_bounds(m, false, "Assumption 2.1: |η| ≤ β0", diags)?;
    let rates = bounds::declared_bounds(m, true, "Assumption 2.1: |η̇| ≤ βd", diags)?;
    let u_c = compensation(m, &dynamics);
    let rho = match bounds::rho_range(m, &dynamics.boxed) {
        Ok(r) => r,
        Err(msg) => {
            diags.error(m.plant_span, format!("cannot bound ρ = ∂σ̇/∂u: {msg}"));
            return None;
        }
    };
    let (rho_min, rho_max, rho_kind) = (rho.min_abs(), rho.max_abs(), rho.kind);
    if rho_min <= 0.0 {
        diags.error(m.plant_span, format!("design condition `control.rho` ((2.3): ρ ≠ 0) violated: ρ = ∂σ̇/∂u ranges over [{}, {}] on the domain × parameter box, so u_s = −sign(σρ̂) may push σ the wrong way; {}", rho.lo, rho.hi, super::classic::RHO_REMEDY));
        return None;
    }
    let (beta0, beta_d, bound_kind) = match bounds::effective_rate(
        m,
        &dynamics.boxed,
        u_c,
        &etas,
        &rates,
    ) {
        Ok(b) => b,
        Err(msg) => {
            diags.error(m.plant_span, format!("bounding the disturbance σ̇ sees over the domain × parameter box (β0, βd of Assumption 2.1): {msg}"));
            return None;
        }
    };
    let gamma1_min = 2.0 * (2.0 * beta0 + beta_d * tau1);
    let gamma1 = gamma1_given.unwrap_or(gamma1_min);
    let k0 = beta0 + beta_k;
    let mut checks = Vec::new();
    if let Some(c) = super::common::reference::scheme_check(m) {
        checks.push(c);
    }
    checks.push(super::classic::surface_check(m, &dynamics));
    let mut derived = Vec::new();
    checks.push(
        Check::greater(rho_min, 0.0)
            .id("control.rho")
            .remedy(super::classic::RHO_REMEDY)
            .reference("(2.3): ρ = (D_en σ)·b ≠ 0")
            .statement("|ρ|_min > 0")
            .kind(rho_kind)
            .hard()
            .span(m.plant_span),
    );
    if let Some((g, span)) = &shaping {
        checks.push(
            Check::at_least(g.tau, tau1)
                .id("thm2.1.tau")
                .reference("Theorem 2.1 (2.10)")
                .statement("τ2 ≥ τ1")
                .kind(CheckKind::Exact)
                .hard()
                .span(*span),
        );
    }
    checks.push(
        Check::at_least(gamma1, gamma1_min)
            .id("thm2.1.gamma1")
            .reference("Theorem 2.1 (2.10)")
            .statement("γ1 ≥ 2(2β0 + βd·τ1)")
            .kind(bound_kind)
            .hard()
            .span(g1_span),
    );
    let alpha_max = beta_k / beta0;
    let alpha = alpha_given.unwrap_or(alpha_max);
    checks.push(
        Check::greater(alpha_max, 1.0)
            .id("thm2.1.alpha")
            .reference("Theorem 2.1 (2.10)")
            .statement("βk ≥ αβ0 with α > 1: the largest admissible α = βk/β0 exceeds 1")
            .kind(bound_kind)
            .hard()
            .span(opts.beta_k_span),
    );
    if alpha_given.is_some() {
        checks.push(
            Check::at_least(beta_k, alpha * beta0)
                .id("thm2.1.beta_k")
                .reference("Theorem 2.1 (2.10)")
                .statement("βk ≥ αβ0 for the given α")
                .kind(bound_kind)
                .hard()
                .span(opts.beta_k_span),
        );
        checks.push(
            Check::greater(alpha, 1.0)
                .id("thm2.1.alpha_gt_1")
                .reference("Theorem 2.1 (2.10)")
                .statement("α > 1")
                .kind(CheckKind::Exact)
                .hard()
                .span(opts.alpha_span),
        );
    }
    checks.push(
        Check::greater(gamma1, beta0)
            .id("thm2.2.gamma1_gt_beta0")
            .reference("Theorem 2.2 (2.33)")
            .statement("γ1 > β0: after a surge, V̇ ≤ −(γ1 − β0)|σρ| eventually (recovery)")
            .kind(bound_kind)
            .hard()
            .span(g1_span),
    );
    let ts = m.sample_time;
    checks.push(
        Check::at_least(tau1, 10.0 * ts)
            .id("remark2.4.tau1")
            .reference("Remark 2.4")
            .statement("τ1 ≥ 10·T_s (LPF1 within the sampled bandwidth)")
            .kind(CheckKind::Exact)
            .soft()
            .span(lpf1_span),
    );
    if let Some((g, span)) = &shaping {
        checks.push(
            Check::at_least(g.tau, 10.0 * ts)
                .id("remark2.4.tau2")
                .reference("Remark 2.4")
                .statement("τ2 ≥ 10·T_s")
                .kind(CheckKind::Exact)
                .soft()
                .span(*span),
        );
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
    let d = FilteringDesign {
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
    };
    let program = match filtering_program(m, &d, &report.laws) {
        Ok(p) => p,
        Err(e) => {
            diags.error(scheme_span, e);
            return None;
        }
    };
    Some(Designed {
        report,
        program,
        detail: Design::Filtering(d),
    })
}

/// `(a, b)` of the exact ZOH discretisation of τẏ + y = γ·input: y ← a·y + b·input.
fn zoh(tau: f64, gamma: f64, ts: f64) -> ConstValue {
    ConstValue::LowPass {
        a: (-ts / tau).exp(),
        b: -(-ts / tau).exp_m1() * gamma,
    }
}

/// The law of (2.5)–(2.9): the reaching phase with k_s = β0 + βk, the phase switch at t_r, then
/// LPF1 and LPF2 (runtime `LowPass` blocks, coefficients folded).
fn filtering_program(
    m: &Model,
    d: &FilteringDesign,
    laws: &[(String, String)],
) -> Result<Program, String> {
    use super::common::program::{all_finite, standard_outputs, ModelProgram};
    let doc = if d.lpf2.is_some() {
        "SMC with closed-loop filtering, thesis (2.5)–(2.9)"
    } else {
        "SMC with LPF1 only, no gain shaping"
    };
    let mut mp = ModelProgram::new(m, doc, laws);
    let (prologue, epilogue) = (mp.prologue(), mp.epilogue());
    let b = &mut mp.b;
    let started = match d.reaching {
        Reaching::WorstCaseBound => Some(b.bool_reg("started", false)),
        Reaching::Detect { .. } => None,
    };
    let t_r = b.real_reg("t_r", 0.0);
    // the sample from which t_r counts as reached (`smc_runtime::time::onset`)
    let t_on = started.map(|_| b.real_reg("t_on", 0.0));
    let sliding = b.bool_reg("sliding", false);
    let u_v = b.real_reg("u_v", 0.0);
    let k = b.real_reg("k", d.k0);
    let lpf1 = b.constant("LPF1", "", zoh(d.tau1, d.gamma1, m.sample_time));
    let lpf2 = d
        .lpf2
        .map(|g| b.constant("LPF2", "", zoh(g.tau, g.gamma * g.kg, m.sample_time)));
    let (sigma, u_c, rho) = (b.real("sigma"), b.real("u_c"), b.real("__rho"));
    let reached = b.local("__reached", crate::program::Ty::Bool);
    let (u_sw, k_s, uv_now) = (b.real("__u_sw"), b.real("__k_s"), b.real("__u_v"));
    let (u_s, u) = (b.real("u_s"), b.real("__u"));
    let s = || Expr::local(sigma);
    let abs_sigma = || s().un(crate::program::Un::Abs);
    let mut body = prologue;
    body.push(Stmt::Eval(vec![
        (sigma, d.sigma),
        (u_c, d.u_c),
        (rho, d.rho),
    ]));
    match (d.reaching, started, t_on) {
        (Reaching::WorstCaseBound, Some(started), Some(t_on)) => {
            // §2.3 A: t_r = |σ(0)|/(βk|ρ|min) from the first sample
            body.push(Stmt::If(
                Expr::reg(started).not(),
                vec![
                    Stmt::Set(started, Expr::Bool(true)),
                    Stmt::Set(
                        t_r,
                        Expr::time().add(abs_sigma().mul(Expr::Real(1.0 / (d.beta_k * d.rho_min)))),
                    ),
                    Stmt::Set(
                        t_on,
                        Expr::call(
                            crate::program::Call::Onset,
                            vec![Expr::reg(t_r), Expr::Real(m.sample_time)],
                        ),
                    ),
                ],
                Vec::new(),
            ));
            body.push(Stmt::Let(
                reached,
                Expr::time().bin(crate::program::Bin::Ge, Expr::reg(t_on)),
            ));
        }
        (Reaching::Detect { eps }, ..) => {
            body.push(Stmt::Let(
                reached,
                abs_sigma().bin(crate::program::Bin::Le, Expr::Real(eps)),
            ));
            body.push(Stmt::If(
                Expr::local(reached).and(Expr::reg(sliding).not()),
                vec![Stmt::Set(t_r, Expr::time())],
                Vec::new(),
            ));
        }
        _ => return Err("the reaching rule has no start flag".into()),
    }
    // LPF1 starts from u_v(t_r) = 0, LPF2 from k(t_r) = β0 + βk (2.6)–(2.8)
    body.push(Stmt::If(
        Expr::reg(sliding).not().and(Expr::local(reached)),
        vec![
            Stmt::Set(sliding, Expr::Bool(true)),
            Stmt::Set(u_v, Expr::Real(0.0)),
            Stmt::Set(k, Expr::Real(d.k0)),
        ],
        Vec::new(),
    ));
    body.push(Stmt::Let(
        u_sw,
        Expr::call(crate::program::Call::Sign, vec![s().mul(Expr::local(rho))]).neg(),
    ));
    body.push(Stmt::Let(
        k_s,
        Expr::reg(sliding).select(Expr::reg(k), Expr::Real(d.k0)),
    ));
    body.push(Stmt::Let(
        uv_now,
        Expr::reg(sliding).select(Expr::reg(u_v), Expr::Real(0.0)),
    ));
    body.push(Stmt::Let(u_s, Expr::local(k_s).mul(Expr::local(u_sw))));
    body.push(Stmt::Let(
        u,
        Expr::local(u_c)
            .add(Expr::local(u_s))
            .add(Expr::local(uv_now)),
    ));
    body.push(Stmt::FaultUnless(all_finite(&[u, sigma, u_c])));
    let mut filters = vec![Stmt::Set(
        u_v,
        Expr::filter(lpf1, Expr::reg(u_v), Expr::local(u_sw)),
    )];
    if let (Some(g), Some(lpf2)) = (d.lpf2, lpf2) {
        let g_sigma = if g.q == 1.0 {
            abs_sigma()
        } else if g.q == 0.5 {
            abs_sigma().un(crate::program::Un::Sqrt)
        } else {
            abs_sigma().bin(crate::program::Bin::Powf, Expr::Real(g.q))
        };
        filters.push(Stmt::Set(k, Expr::filter(lpf2, Expr::reg(k), g_sigma)));
    }
    body.push(Stmt::If(Expr::reg(sliding), filters, Vec::new()));
    body.extend(epilogue);
    b.task("control", 1, body);
    standard_outputs(
        b,
        u,
        sigma,
        u_c,
        u_s,
        "Compensation (equivalent) control u_c = −θ/ρ.",
    );
    b.output(
        "u_v",
        "LPF1 output u_v (the equivalent-control estimate, ≈ −η in sliding).",
        crate::program::Ty::Real,
        Expr::local(uv_now),
    )
    .output(
        "k",
        "Switching gain k_s in force.",
        crate::program::Ty::Real,
        Expr::local(k_s),
    )
    .output(
        "sliding",
        "Whether the reaching phase is over.",
        crate::program::Ty::Bool,
        Expr::reg(sliding),
    );
    b.accessor(
        "reaching_time",
        "The reaching time t_r in force (the worst-case bound from the first sample, or the detection time); 0 before the first sample.",
        crate::program::Ty::Real,
        Expr::reg(t_r),
    );
    mp.b.finish().map_err(|e| e.to_string())
}

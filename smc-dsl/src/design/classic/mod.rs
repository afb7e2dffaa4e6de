//! Classic sliding-mode control for chain-of-integrator plants (thesis (6.1)–(6.2), (2.1)–(2.3)).
//!
//! σ̇ is derived symbolically along the plant, split as σ̇ = θ + ρ(u + c·η) (2.3), and the
//! compensation u_c = −θ/ρ cancels the nominal part; u = u_c − k·s(σ) with a switching function s.

use super::checks::{Check, CheckKind, Derived, DesignReport};
use super::common::bounds::{self, BoxedDynamics};
use super::limit_cycle::SwitchingLoop;
use super::scheme::{Design, Designed, PlantForm, Scheme};
use super::smoothing::{smoothing_checks, Switching};
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;
use crate::program::{Expr, Program, Stmt};
use crate::sym::{Arena, Id};

pub mod options;
pub use options::{ClassicOptions, Gain};

/// The remedy of an input that does not act on σ̇ with one sign (`control.rho`, shared with closed-loop filtering).
pub(crate) const RHO_REMEDY: &str = "the input must act on σ̇ with one sign over the whole domain × parameter box: an input gain whose interval contains 0 or both signs needs `scheme: nussbaum` (unknown control direction, chapter 5); for `classic` a ρ < 0 everywhere needs σ written with the opposite sign";

/// The designed classic controller: expressions in states and `t` (parameters folded to their
/// nominal values), the switching function and the report.
#[derive(Clone, Debug)]
pub struct ClassicDesign {
    /// σ(x, t).
    pub sigma: Id,
    /// u_c(x, t) = −θ/ρ.
    pub u_c: Id,
    /// The switching gain k (constant or in x, t).
    pub gain: Id,
    /// The switching function.
    pub switching: Switching,
    /// The loop the limit-cycle analysis studies (a linear surface only).
    pub switching_loop: Option<SwitchingLoop>,
}

/// Classic SMC with a switching function (chapter 6).
pub struct Classic;

impl Scheme for Classic {
    type Options = ClassicOptions;
    fn name(&self) -> &'static str {
        "classic"
    }
    fn form(&self) -> PlantForm {
        PlantForm::StateSpace
    }
    fn parse(
        &self,
        o: &super::options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<ClassicOptions> {
        options::parse(o, m, diags)
    }
    fn design(
        &self,
        m: &mut Model,
        opts: ClassicOptions,
        diags: &mut Diagnostics,
    ) -> Option<Designed> {
        design_classic(m, opts, diags)
    }
}

/// Pieces shared by the schemes that start from σ̇ = θ + ρ(u + η) (2.3).
#[derive(Clone, Debug)]
pub struct SurfaceDynamics {
    /// σ in states and `t`.
    pub sigma: Id,
    /// θ: σ̇ with u = 0, η = 0.
    pub theta: Id,
    /// ρ = ∂σ̇/∂u.
    pub rho: Id,
    /// ∂σ̇/∂η_j / ρ for each uncertainty when it is constant; `None` for a matched uncertainty
    /// through a state-dependent input gain (the bound services bound it over the box).
    pub eta_gain: Vec<Option<f64>>,
    /// ∂σ/∂e_i for linear surfaces (None when σ is nonlinear in e).
    pub linear_coeffs: Option<Vec<f64>>,
    /// ∂σ/∂e_i at e = 0 for a nonlinear surface, when constant (the linearisation that
    /// decides local stability of the sliding motion, [`common::surface`](super::common::surface)).
    pub linearised: Option<Vec<f64>>,
    /// θ, ρ, ∂σ̇/∂η with the interval parameters symbolic: what the checks bound over the box.
    pub boxed: BoxedDynamics,
}

fn sym_err(diags: &mut Diagnostics, at: SpanRange, what: &str, e: impl std::fmt::Display) {
    diags.error(at, format!("{what}: {e}"));
}

/// Derive σ(x, t), θ and ρ for a chain-of-integrator plant with one input.
pub fn surface_dynamics(m: &mut Model, diags: &mut Diagnostics) -> Option<SurfaceDynamics> {
    let n = m.states.len();
    if m.inputs.len() != 1 {
        diags.error(
            m.span,
            format!(
                "this scheme is single-input; found {} inputs",
                m.inputs.len()
            ),
        );
        return None;
    }
    let u = m.inputs[0].id;
    // chain of integrators: dot(x_i) = x_{i+1}
    for i in 0..n.saturating_sub(1) {
        if m.rhs()[i] != m.states[i + 1].id {
            let (a, b) = (&m.states[i].name, &m.states[i + 1].name);
            diags.error(
                m.plant_span,
                format!(
                    "the plant is not a chain of integrators (thesis (2.1)/(6.1)): `dot({a})` must be `{b}`, found `{}`",
                    m.arena.display(m.rhs()[i])
                ),
            );
            return None;
        }
    }
    let Some(surface) = m.surface.clone() else {
        diags.error(
            m.span,
            "missing `surface: sigma = …` (or `surface: hurwitz [c1, …]`)",
        );
        return None;
    };
    let Some(reference) = m.reference.clone() else {
        diags.error(
            m.span,
            "missing `reference: { x1 = f(t) }`: the trajectory to track",
        );
        return None;
    };
    let rhs = m.rhs().to_vec();
    let a = &mut m.arena;
    // ∂σ/∂e_n must be a nonzero constant (thesis §2.2 B)
    let den = match a.diff(surface.in_errors, m.errors[n - 1].id) {
        Ok(d) => d,
        Err(e) => {
            sym_err(diags, surface.span, "cannot differentiate the surface", e);
            return None;
        }
    };
    match a.as_const(den) {
        Some(c) if c != 0.0 && c.is_finite() => {}
        Some(_) => {
            diags.error(
                surface.span,
                format!(
                    "∂σ/∂e{n} = 0: the surface must contain e{n} (the highest error) with a nonzero constant coefficient, \
                     otherwise σ̇ does not contain u (thesis §2.2 B)"
                ),
            );
            return None;
        }
        None => {
            diags.error(
                surface.span,
                format!(
                    "∂σ/∂e{n} = {} is not constant; the thesis requires D_en σ to be a nonzero constant (§2.2 B) — make σ linear in e{n}",
                    a.display(den)
                ),
            );
            return None;
        }
    }
    let error_ids: Vec<Id> = m.errors.iter().map(|e| e.id).collect();
    let linear_coeffs = linear_coefficients(a, surface.in_errors, &error_ids);
    let linearised = match linear_coeffs {
        Some(_) => None,
        None => super::common::surface::linearised_coefficients(a, surface.in_errors, &error_ids),
    };
    // σ(x, t): e_i = x_i − x_id(t)
    let mut subst = Vec::new();
    for i in 0..n {
        let e = a.sub(m.states[i].id, reference.signals[i]);
        subst.push((m.errors[i].id, e));
    }
    let sigma = a.substitute(surface.in_errors, &subst).ok()?;
    // σ and a reference model are the controller's: their parameters at the nominal values
    let psub: Vec<(Id, Id)> = m
        .params
        .iter()
        .map(|p| (p.sym.id, a.num(p.nominal)))
        .collect();
    let sigma = a.substitute(sigma, &psub).ok()?;
    // σ̇ = Σ ∂σ/∂x_i · ẋ_i + ∂σ/∂t
    let mut sdot = match a.diff(sigma, m.t) {
        Ok(d) => d,
        Err(e) => {
            sym_err(diags, surface.span, "cannot differentiate σ in t", e);
            return None;
        }
    };
    for (state, &f) in m.states.iter().zip(&rhs) {
        let d = a.diff(sigma, state.id).ok()?;
        let term = a.mul(d, f);
        sdot = a.add(sdot, term);
    }
    // a reference model moves x_d along ψ (2.2): σ̇ gains Σ ∂σ/∂x_id · ψ_i
    if let Some(model) = &reference.model {
        for (sym, &psi) in reference.syms.iter().zip(&model.rhs) {
            let d = a.diff(sigma, sym.id).ok()?;
            let psi = a.substitute(psi, &psub).ok()?;
            let term = a.mul(d, psi);
            sdot = a.add(sdot, term);
        }
    }
    // the plant's truth: parameters with an interval stay symbolic, points are folded
    let point = super::common::params::point_substitution(&m.params, a);
    let sdot_p = a.substitute(sdot, &point).ok()?;
    // the law: parameters at their nominal values
    let sdot = a.substitute(sdot, &psub).ok()?;
    let rho = a.diff(sdot, u).ok()?;
    if a.depends_on(rho, u) {
        diags.error(
            m.plant_span,
            format!(
                "the plant is not affine in `{}`: ∂σ̇/∂{} = {} still depends on it; write the plant as f(x, t) + b(x, t)·u",
                m.inputs[0].name,
                m.inputs[0].name,
                a.display(rho)
            ),
        );
        return None;
    }
    let zero = a.num(0.0);
    let mut zero_sub = vec![(u, zero)];
    zero_sub.extend(m.uncertainties.iter().map(|w| (w.sym.id, zero)));
    let theta = a.substitute(sdot, &zero_sub).ok()?;
    let mut nominal_rhs = Vec::with_capacity(rhs.len());
    for &f in &rhs {
        nominal_rhs.push(a.substitute(f, &psub).ok()?);
    }
    let mut eta_gain = Vec::new();
    for w in &m.uncertainties {
        let d = a.diff(sdot, w.sym.id).ok()?;
        let ratio = a.div(d, rho);
        let ratio = a.simplify(ratio).map(|r| r.0).unwrap_or(ratio);
        match a.as_const(ratio) {
            Some(c) => eta_gain.push(Some(c)),
            None if matched_in_plant(a, &nominal_rhs, u, w.sym.id) => eta_gain.push(None),
            None => {
                diags.error(
                    m.plant_span,
                    format!(
                        "uncertainty `{}` is not matched: it must enter as b(x, t)·(u + c(x, t)·{}) (thesis (2.1)), in the rows of the input only and parallel to it; here ∂σ̇/∂{} / ρ = {}",
                        w.sym.name,
                        w.sym.name,
                        w.sym.name,
                        a.display(ratio)
                    ),
                );
                return None;
            }
        }
    }
    let theta = a.simplify(theta).map(|r| r.0).unwrap_or(theta);
    let rho = a.simplify(rho).map(|r| r.0).unwrap_or(rho);
    let sigma = a.simplify(sigma).map(|r| r.0).unwrap_or(sigma);
    let boxed = boxed_dynamics(
        a,
        sdot_p,
        u,
        &zero_sub,
        m.uncertainties.iter().map(|w| w.sym.id),
    )?;
    Some(SurfaceDynamics {
        sigma,
        theta,
        rho,
        eta_gain,
        linear_coeffs,
        linearised,
        boxed,
    })
}

/// Whether `eta` enters the plant through the input channel: every row that contains `eta`
/// contains `u`, with one common ratio c(x, t) = (∂f_i/∂η)/(∂f_i/∂u) (so f = f0 + b(u + c·η)).
/// This admits a state-dependent input gain such as `(1 + 0.5*sin(x1))*(u + eta)`, whose σ̇
/// ratio the simplifier may not cancel to a constant.
fn matched_in_plant(a: &mut Arena, rhs: &[Id], u: Id, eta: Id) -> bool {
    let simp = |a: &mut Arena, e: Id| a.simplify(e).map(|r| r.0).unwrap_or(e);
    let mut common: Option<Id> = None;
    for &f in rhs {
        let (Ok(de), Ok(du)) = (a.diff(f, eta), a.diff(f, u)) else {
            return false;
        };
        let (de, du) = (simp(a, de), simp(a, du));
        if a.as_const(de) == Some(0.0) {
            continue;
        }
        if a.as_const(du) == Some(0.0) {
            return false;
        }
        let r = a.div(de, du);
        let r = simp(a, r);
        match common {
            None => common = Some(r),
            Some(c) => {
                let d = a.sub(r, c);
                let d = simp(a, d);
                if a.as_const(d) != Some(0.0) {
                    return false;
                }
            }
        }
    }
    true
}

/// θ, ρ and ∂σ̇/∂η_j of σ̇ with the interval parameters still symbolic.
fn boxed_dynamics(
    a: &mut Arena,
    sdot: Id,
    u: Id,
    zero_sub: &[(Id, Id)],
    etas: impl Iterator<Item = Id>,
) -> Option<BoxedDynamics> {
    let simp = |a: &mut Arena, e: Id| a.simplify(e).map(|r| r.0).unwrap_or(e);
    let rho = a.diff(sdot, u).ok()?;
    let rho = simp(a, rho);
    let theta = a.substitute(sdot, zero_sub).ok()?;
    let theta = simp(a, theta);
    let mut eta = Vec::new();
    for w in etas {
        let d = a.diff(sdot, w).ok()?;
        eta.push(simp(a, d));
    }
    Some(BoxedDynamics { theta, rho, eta })
}

/// The compensation control u_c = −θ/ρ (2.3), simplified.
pub fn compensation(m: &mut Model, dynamics: &SurfaceDynamics) -> Id {
    let a = &mut m.arena;
    let q = a.div(dynamics.theta, dynamics.rho);
    let n = a.neg(q);
    a.simplify(n).map(|r| r.0).unwrap_or(n)
}

/// Coefficients of σ in e_1…e_n when σ is linear in the errors with constant coefficients.
fn linear_coefficients(a: &mut Arena, sigma: Id, errors: &[Id]) -> Option<Vec<f64>> {
    let mut cs = Vec::new();
    for &e in errors {
        let d = a.diff(sigma, e).ok()?;
        cs.push(a.as_const(d)?);
    }
    Some(cs)
}

/// Design the classic scheme: `scheme: classic { k: …, switching: … }` or `eps: …` for k = β + ε.
pub fn design_classic(
    m: &mut Model,
    opts: ClassicOptions,
    diags: &mut Diagnostics,
) -> Option<Designed> {
    let scheme_span = m.scheme.span;
    let (mut switching, sw_span) = (opts.switching, opts.switching_span);
    let dynamics = surface_dynamics(m, diags)?;
    let u_c = if opts.compensation {
        compensation(m, &dynamics)
    } else {
        m.arena.num(0.0)
    };
    let mut derived = Vec::new();
    let mut searched = None;
    if switching.alpha_pending() {
        let k = match opts.gain {
            Gain::K(k) => k,
            Gain::Eps(_) => {
                diags.error(sw_span, "`alpha: auto` needs the switching gain as `k: value` (the helper's α depends on k, and k = β + ε on the α it picks)");
                return None;
            }
        };
        let lp = SwitchingLoop {
            sigma: dynamics.linear_coeffs.clone().unwrap_or_default(),
            compensation: u_c,
            k,
            switching,
            span: sw_span,
            worst: None,
        };
        match super::limit_cycle::helper_alpha(m, &lp) {
            Ok((alpha, w)) => {
                searched = Some(w);
                switching = switching.with_alpha(alpha);
                derived.push(Derived {
                    name: "alpha".into(),
                    value: alpha,
                    reference: "`alpha: auto`: the limit-cycle design helper's smallest α for δ against the certified γ (rounded up to 4 digits)".into(),
                });
            }
            Err(e) => {
                diags.error(sw_span, format!("`alpha: auto`: {e}"));
                return None;
            }
        }
    }
    let rho = match bounds::rho_range(m, &dynamics.boxed) {
        Ok(r) => r,
        Err(msg) => {
            diags.error(m.plant_span, format!("cannot bound ρ = ∂σ̇/∂u: {msg}"));
            return None;
        }
    };
    if rho.lo <= 0.0 {
        let c = rho_check(&rho, m.plant_span);
        diags.error(
            c.span,
            format!(
                "design condition `control.rho` ({}) violated: {} — lhs = {}, rhs = 0; {}",
                c.reference, c.statement, c.lhs, c.remedy
            ),
        );
        return None;
    }
    let etas = bounds::declared_bounds(m, false, "Assumption 6.1", diags)?;
    let eff = match bounds::effective_bound(m, &dynamics.boxed, u_c, &etas) {
        Ok(e) => e,
        Err(msg) => {
            diags.error(m.plant_span, format!("bounding the uncertainty σ̇ sees over the domain × parameter box (β of `reaching.gain`): {msg}"));
            return None;
        }
    };
    let (beta, beta_kind) = (eff.beta.upper, eff.beta.kind);
    let k = match opts.gain {
        Gain::K(k) => k,
        Gain::Eps(eps) => beta + eps,
    };
    let mut checks = Vec::new();
    if let Some(c) = super::common::reference::scheme_check(m) {
        checks.push(c);
    }
    checks.push(surface_check(m, &dynamics));
    checks.push(rho_check(&rho, m.plant_span));
    checks.push(
        Check::greater(k, beta)
            .id("reaching.gain")
            .remedy(super::smoothing::GAIN_REMEDY)
            .reference("(6.2), Assumption 6.1: k = β + ε, ε > 0")
            .statement(&reaching_statement(m, &eff, u_c))
            .kind(beta_kind)
            .hard()
            .span(opts.gain_span),
    );
    derived.push(Derived {
        name: "k".into(),
        value: k,
        reference: "(6.2)".into(),
    });
    derived.push(Derived {
        name: "beta".into(),
        value: beta,
        reference: "Assumption 6.1".into(),
    });
    derived.push(Derived {
        name: "eps".into(),
        value: k - beta,
        reference: "(6.2): ε = k − β".into(),
    });
    smoothing_checks(
        &switching,
        k,
        beta,
        beta_kind,
        sw_span,
        &mut checks,
        &mut derived,
    );
    if let Some(c) = super::smoothing::sampling_check(
        &switching,
        k,
        rho.max_abs(),
        rho.kind,
        m.sample_time,
        sw_span,
    ) {
        checks.push(c);
    }
    let gain = m.arena.num(k);
    let laws = vec![
        ("sigma".to_string(), m.arena.display(dynamics.sigma)),
        ("theta".to_string(), m.arena.display(dynamics.theta)),
        ("rho".to_string(), m.arena.display(dynamics.rho)),
        ("u_c".to_string(), m.arena.display(u_c)),
        (
            "u_s".to_string(),
            format!("-{k}*{}(sigma)", switching.name()),
        ),
    ];
    let program = match classic_program(m, dynamics.sigma, u_c, k, &switching, &laws) {
        Ok(p) => p,
        Err(e) => {
            diags.error(scheme_span, e);
            return None;
        }
    };
    let report = DesignReport {
        name: m.name.clone(),
        chapter: 6,
        scheme: format!("classic/{}", switching.name()),
        checks,
        derived,
        laws,
    };
    Some(Designed {
        report,
        program,
        detail: Design::Classic(ClassicDesign {
            sigma: dynamics.sigma,
            u_c,
            gain,
            switching,
            switching_loop: dynamics.linear_coeffs.clone().map(|sigma| SwitchingLoop {
                sigma,
                compensation: u_c,
                k,
                switching,
                span: sw_span,
                worst: searched,
            }),
        }),
    })
}

/// `surface.hurwitz` ([`common::surface`](super::common::surface)) for the surface of
/// `dynamics`: the Routh test of a linear surface, the linearisation at e = 0 of a nonlinear one.
/// Shared by the schemes built on [`surface_dynamics`].
pub(crate) fn surface_check(m: &Model, dynamics: &SurfaceDynamics) -> Check {
    let span = m.surface.as_ref().map_or(m.span, |s| s.span);
    super::common::surface::stability_check(
        dynamics.linear_coeffs.as_deref(),
        dynamics.linearised.as_deref(),
        span,
    )
}

/// `control.rho`: u = u_c − k·s(σ) drives σ to 0 only where ρ(p) > 0, for every p in the box.
fn rho_check(rho: &bounds::RhoRange, span: SpanRange) -> Check {
    let statement = if rho.lo > 0.0 {
        "ρ = ∂σ̇/∂u > 0 over the domain × parameter box: the input acts on σ̇ with one sign everywhere".to_string()
    } else if rho.hi >= 0.0 {
        format!("ρ = ∂σ̇/∂u ranges over [{}, {}] on the domain × parameter box: the input gain may vanish or change sign, which `classic` cannot handle — use `scheme: nussbaum` (unknown control direction, chapter 5) or narrow the interval so that ρ > 0", rho.lo, rho.hi)
    } else {
        format!("ρ = ∂σ̇/∂u ∈ [{}, {}] < 0: u = u_c − k·s(σ) pushes σ away from 0; write σ with the opposite sign", rho.lo, rho.hi)
    };
    Check::greater(rho.lo, 0.0)
        .id("control.rho")
        .remedy(RHO_REMEDY)
        .reference("(2.3): ρ = (D_en σ)·b > 0")
        .statement(&statement)
        .kind(rho.kind)
        .hard()
        .span(span)
}

/// What `reaching.gain` bounds: with u_c at the nominal p̂, σ̇ = ρ(p)(−k·s(σ) + η_eff)
/// ([`bounds`]), so k > sup |η_eff| over the domain × box × t makes σσ̇ < 0 outside the layer.
fn reaching_statement(m: &Model, eff: &bounds::Effective, u_c: Id) -> String {
    let mut s = "switching gain k exceeds β = sup |Σ c_j(p)·η_j".to_string();
    if eff.mismatch.is_some() {
        s.push_str(" + u_c(p̂) − u_c(p)");
    }
    if m.arena.as_const(u_c) == Some(0.0) {
        s.push_str(" (no compensation in the law: u_c(p̂) = 0, so the term is θ(p)/ρ(p))");
    }
    s.push_str(
        "| over the domain × parameter box × t (σσ̇ ≤ −(k − β)|σ|·ρ(p) outside the boundary layer)",
    );
    if eff.beta.kind == CheckKind::Interval {
        s.push_str(&format!(
            "; branch and bound, largest value found {:.6}",
            eff.beta.found
        ));
        let w = eff.beta.witness(&m.arena);
        if !w.is_empty() {
            s.push_str(&format!(" at {w}"));
        }
    }
    s
}

/// u = u_c − k·s(σ): σ and u_c from one block, the switching call, the fault test.
fn classic_program(
    m: &Model,
    sigma: Id,
    u_c: Id,
    k: f64,
    switching: &Switching,
    laws: &[(String, String)],
) -> Result<Program, String> {
    use super::common::program::{all_finite, standard_outputs, ModelProgram};
    let mut mp = ModelProgram::new(m, "classic sliding-mode control", laws);
    let b = &mut mp.b;
    let (s, uc, us, u) = (b.real("sigma"), b.real("u_c"), b.real("u_s"), b.real("__u"));
    let mut body = mp.prologue();
    body.push(Stmt::Eval(vec![(s, sigma), (uc, u_c)]));
    body.push(Stmt::Let(
        us,
        Expr::Real(-k).mul(switching.call(Expr::local(s))),
    ));
    body.push(Stmt::Let(u, Expr::local(uc).add(Expr::local(us))));
    body.push(Stmt::FaultUnless(all_finite(&[u, s, uc])));
    body.extend(mp.epilogue());
    let b = &mut mp.b;
    b.task("control", 1, body);
    standard_outputs(
        b,
        u,
        s,
        uc,
        us,
        "Compensation (equivalent) control u_c = −θ/ρ.",
    );
    mp.b.finish().map_err(|e| e.to_string())
}

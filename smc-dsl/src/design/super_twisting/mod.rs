//! Super-twisting sliding-mode control (Levant 1993) for a chain-of-integrator plant with one
//! input, the second-order sliding algorithm whose control is continuous:
//!
//! ```text
//! u = u_c + (1/ρ̂)·(−k1·|σ|^{1/2}·sign σ + v),   v̇ = −k2·sign σ,   v(0) = 0,
//! ```
//!
//! with σ, θ, ρ and the compensation u_c = −θ(p̂)/ρ̂ from the same [`surface_dynamics`] and
//! [`compensation`] `classic` uses, ρ̂ = ρ(p̂). The controller integrates v with the explicit
//! Euler step v ← v − T_s·k2·sign σ(t_k) once per sample (a register of the program).
//!
//! # The condition
//!
//! Along the true plant (see [`bounds`]) σ̇ = γ·w + d with w = −k1|σ|^{1/2}sign σ + v,
//! γ = ρ(p)/ρ̂ and d = ρ(p)·η_eff. When ρ depends on the parameters only (not on the states or
//! t), γ is a constant in [γ_min, γ_max] = [ρ_min/ρ̂, ρ_max/ρ̂] and, with z = γv + d,
//!
//! ```text
//! σ̇ = −γk1·|σ|^{1/2}·sign σ + z,   ż = −γk2·sign σ + ḋ,   |ḋ| ≤ L = |ρ|max·βd,
//! ```
//!
//! the super-twisting algorithm with gains (γk1, γk2), βd = sup |η̇_eff| over the domain ×
//! parameter box × t ([`bounds::effective_rate`], the βd of closed-loop filtering). Moreno and
//! Osorio's quadratic Lyapunov function (Strict Lyapunov functions for the super-twisting
//! algorithm, IEEE TAC 57(4):1035–1040, 2012), V = ζᵀPζ with ζ = (|σ|^{1/2}sign σ, z) and
//! P = [[2K2 + K1²/2, −K1/2], [−K1/2, 1]] for gains (K1, K2), gives V̇ = −|ζ1|⁻¹ζᵀQ(ϑ)ζ with
//! ϑ = ḋ·sign(σ)/L ∈ [−1, 1] and
//!
//! ```text
//! Q(ϑ) = [[K1(K2 + K1²/2 + ϑL), −(K1²/2 + ϑL)], [−(K1²/2 + ϑL), K1/2]],
//! det Q(ϑ) = K1²K2/2 − ϑLK1²/2 − ϑ²L²,
//! ```
//!
//! so Q(ϑ) ≻ 0 for every |ϑ| ≤ 1 iff K1 > 0 and K2 > L + 2L²/K1² (det Q is concave in ϑ, its
//! minimum is at ϑ = 1). Then V̇ ≤ −λ_min(Q)·λ_max(P)^{-1/2}·V^{1/2}: σ = σ̇ = 0 after a finite
//! time (in continuous time; sampled at T_s, |σ| = O(T_s²), Levant 1993). With K1 = γk1,
//! K2 = γk2 and γ ∈ [γ_min, γ_max] the left side grows and the right side falls with γ, so the
//! sound condition is the one at γ_min:
//!
//! ```text
//! k2 > L/γ_min + 2L²/(γ_min³·k1²)          (`st.k2`)
//! ```
//!
//! A ρ that depends on the states or t is refused: γ would vary along the motion and ḋ would
//! contain ρ̇, whose bound needs ẋ (and u); neither is covered by the condition above.

pub mod options;

use super::checks::{Check, CheckKind, Derived, DesignReport};
use super::classic::{compensation, surface_check, surface_dynamics};
use super::common::bounds;
use super::scheme::{Design, Designed, PlantForm, Scheme};
use crate::diag::Diagnostics;
use crate::ir::Model;
use crate::program::{Call, Expr, Program, Stmt, Ty, Un};
use crate::sym::Id;
pub use options::SuperTwistingOptions;

/// The reference of `st.k2`.
const REFERENCE: &str =
    "Moreno & Osorio 2012 (IEEE TAC 57(4)), V = ζᵀPζ: Q ≻ 0 iff K2 > L + 2L²/K1²";

/// The designed super-twisting controller.
#[derive(Clone, Debug)]
pub struct SuperTwistingDesign {
    /// σ(x, t).
    pub sigma: Id,
    /// u_c(x, t) = −θ/ρ at the nominal parameters.
    pub u_c: Id,
    /// ρ̂ = ρ(p̂), a constant.
    pub rho_hat: f64,
    /// k1.
    pub k1: f64,
    /// k2.
    pub k2: f64,
    /// L ≥ |ḋ|.
    pub l: f64,
}

/// Super-twisting SMC (Levant's second-order sliding algorithm).
pub struct SuperTwisting;

impl Scheme for SuperTwisting {
    type Options = SuperTwistingOptions;
    fn name(&self) -> &'static str {
        "super_twisting"
    }
    fn form(&self) -> PlantForm {
        PlantForm::StateSpace
    }
    fn parse(
        &self,
        o: &super::options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<SuperTwistingOptions> {
        options::parse(o, m, diags)
    }
    fn design(
        &self,
        m: &mut Model,
        opts: SuperTwistingOptions,
        diags: &mut Diagnostics,
    ) -> Option<Designed> {
        design_super_twisting(m, opts, diags)
    }
}

/// The smallest k2 of `st.k2` for the given k1, L and γ_min.
pub fn k2_min(k1: f64, l: f64, gamma_min: f64) -> f64 {
    l / gamma_min + 2.0 * l * l / (gamma_min.powi(3) * k1 * k1)
}

/// Design `scheme: super_twisting { k1, k2 }`.
pub fn design_super_twisting(
    m: &mut Model,
    opts: SuperTwistingOptions,
    diags: &mut Diagnostics,
) -> Option<Designed> {
    let SuperTwistingOptions {
        k1,
        k1_span,
        k2,
        k2_span,
    } = opts;
    let dynamics = surface_dynamics(m, diags)?;
    // ρ must not move with the states or t (module docs): γ constant, ḋ = ρ(p)·η̇_eff
    let moving: Vec<Id> = m.states.iter().map(|s| s.id).chain([m.t]).collect();
    let a = &m.arena;
    let rho_hat = a.as_const(dynamics.rho);
    let moves = moving.iter().any(|&x| a.depends_on(dynamics.boxed.rho, x));
    let rho_hat = match rho_hat {
        Some(r) if !moves && r.is_finite() => r,
        _ => {
            diags.error(
                m.plant_span,
                format!(
                    "scheme `super_twisting` needs ρ = ∂σ̇/∂u independent of the states and t (here ρ = {}): \
                     with a moving ρ the perturbation's rate contains ρ̇, which the super-twisting condition does not bound; \
                     write the input with a constant (or parameter) gain, or use `scheme: classic`",
                    a.display(dynamics.boxed.rho)
                ),
            );
            return None;
        }
    };
    let u_c = compensation(m, &dynamics);
    let rho = match bounds::rho_range(m, &dynamics.boxed) {
        Ok(r) => r,
        Err(msg) => {
            diags.error(m.plant_span, format!("cannot bound ρ = ∂σ̇/∂u: {msg}"));
            return None;
        }
    };
    let rho_check = Check::greater(rho.lo, 0.0)
        .id("control.rho")
        .remedy(super::classic::RHO_REMEDY)
        .reference("(2.3): ρ = (D_en σ)·b > 0")
        .statement(&format!(
            "ρ = ∂σ̇/∂u ∈ [{}, {}] over the parameter box: the input acts on σ̇ with one sign (γ = ρ/ρ̂ > 0)",
            rho.lo, rho.hi
        ))
        .kind(rho.kind)
        .hard()
        .span(m.plant_span);
    if !rho_check.pass || rho_hat <= 0.0 {
        diags.error(
            rho_check.span,
            format!(
                "design condition `control.rho` ({}) violated: {} — lhs = {}, rhs = 0; {}",
                rho_check.reference, rho_check.statement, rho_check.lhs, rho_check.remedy
            ),
        );
        return None;
    }
    let why = "the super-twisting condition bounds |ḋ| by the declared rates";
    let etas = bounds::declared_bounds(m, false, why, diags)?;
    let rates = bounds::declared_bounds(m, true, why, diags)?;
    let (beta0, beta_d, kind) = match bounds::effective_rate(m, &dynamics.boxed, u_c, &etas, &rates)
    {
        Ok(b) => b,
        Err(msg) => {
            diags.error(m.plant_span, format!("bounding the rate of the perturbation σ̇ sees over the domain × parameter box (L of `st.k2`): {msg}"));
            return None;
        }
    };
    let (gamma_min, gamma_max) = (rho.lo / rho_hat, rho.hi / rho_hat);
    let l = rho.max_abs() * beta_d;
    let k2_req = k2_min(k1, l, gamma_min);
    let mut checks = Vec::new();
    if let Some(c) = super::common::reference::scheme_check(m) {
        checks.push(c);
    }
    checks.push(surface_check(m, &dynamics));
    checks.push(rho_check);
    checks.push(
        Check::greater(gamma_min * k1, 0.0)
            .id("st.k1")
            .reference(REFERENCE)
            .statement("K1 = γ_min·k1 > 0 (Q₂₂ = K1/2 > 0)")
            .kind(CheckKind::Exact)
            .hard()
            .span(k1_span),
    );
    let mut statement = format!(
        "k2 > L/γ_min + 2L²/(γ_min³·k1²): Q(ϑ) ≻ 0 for every |ḋ| ≤ L and γ = ρ(p)/ρ̂ ∈ [{gamma_min}, {gamma_max}], \
         L = |ρ|max·βd = {l} (βd = sup |η̇_eff| over the domain × parameter box × t), so σ = σ̇ = 0 in finite time"
    );
    if l == 0.0 {
        statement.push_str(" (no uncertainty reaches σ̇: any k2 > 0)");
    }
    checks.push(
        Check::greater(k2, k2_req)
            .id("st.k2")
            .reference(REFERENCE)
            .statement(&statement)
            .kind(kind)
            .hard()
            .span(k2_span)
            .remedy(format!(
                "raise `k2` above {k2_req} (for k1 = {k1}), or raise `k1`: the bound falls to L/γ_min = {} as k1 grows",
                l / gamma_min
            )),
    );
    let derived = vec![
        Derived {
            name: "L".into(),
            value: l,
            reference: "|ḋ| ≤ L = |ρ|max·βd".into(),
        },
        Derived {
            name: "beta0".into(),
            value: beta0,
            reference: "sup |η_eff| over the domain × parameter box × t".into(),
        },
        Derived {
            name: "beta_d".into(),
            value: beta_d,
            reference: "sup |η̇_eff| over the domain × parameter box × t".into(),
        },
        Derived {
            name: "gamma_min".into(),
            value: gamma_min,
            reference: "ρ_min/ρ̂".into(),
        },
        Derived {
            name: "k2_min".into(),
            value: k2_req,
            reference: "L/γ_min + 2L²/(γ_min³·k1²)".into(),
        },
    ];
    let laws = vec![
        ("sigma".to_string(), m.arena.display(dynamics.sigma)),
        ("theta".to_string(), m.arena.display(dynamics.theta)),
        ("rho".to_string(), m.arena.display(dynamics.rho)),
        ("u_c".to_string(), m.arena.display(u_c)),
        (
            "u_s".to_string(),
            format!("(-{k1}*sqrt(|sigma|)*sign(sigma) + v)/{rho_hat}, dot(v) = -{k2}*sign(sigma)"),
        ),
    ];
    let d = SuperTwistingDesign {
        sigma: dynamics.sigma,
        u_c,
        rho_hat,
        k1,
        k2,
        l,
    };
    let program = match super_twisting_program(m, &d, &laws) {
        Ok(p) => p,
        Err(e) => {
            diags.error(m.scheme.span, e);
            return None;
        }
    };
    let report = DesignReport {
        name: m.name.clone(),
        chapter: 0,
        scheme: "super_twisting".into(),
        checks,
        derived,
        laws,
    };
    Some(Designed {
        report,
        program,
        detail: Design::SuperTwisting(d),
    })
}

/// u = u_c + (−k1·√|σ|·sign σ + v)/ρ̂, then v ← v − T_s·k2·sign σ (kept only when finite).
fn super_twisting_program(
    m: &Model,
    d: &SuperTwistingDesign,
    laws: &[(String, String)],
) -> Result<Program, String> {
    use super::common::program::{all_finite, standard_outputs, ModelProgram};
    let mut mp = ModelProgram::new(
        m,
        "super-twisting sliding-mode control (Levant 1993; condition: Moreno & Osorio 2012)",
        laws,
    );
    let (prologue, epilogue) = (mp.prologue(), mp.epilogue());
    let b = &mut mp.b;
    let v = b.real_reg("v", 0.0);
    let (s, uc, sw, v_now, us, u, v_next) = (
        b.real("sigma"),
        b.real("u_c"),
        b.real("__sw"),
        b.real("__v"),
        b.real("u_s"),
        b.real("__u"),
        b.real("__v_next"),
    );
    let mut body = prologue;
    body.push(Stmt::Eval(vec![(s, d.sigma), (uc, d.u_c)]));
    body.push(Stmt::Let(sw, Expr::call(Call::Sign, vec![Expr::local(s)])));
    body.push(Stmt::Let(v_now, Expr::reg(v)));
    let root = Expr::local(s).un(Un::Abs).un(Un::Sqrt);
    let w = Expr::Real(-d.k1)
        .mul(root)
        .mul(Expr::local(sw))
        .add(Expr::local(v_now));
    let w = if d.rho_hat == 1.0 {
        w
    } else {
        w.div(Expr::Real(d.rho_hat))
    };
    body.push(Stmt::Let(us, w));
    body.push(Stmt::Let(u, Expr::local(uc).add(Expr::local(us))));
    body.push(Stmt::FaultUnless(all_finite(&[u, s, uc])));
    body.push(Stmt::Let(
        v_next,
        Expr::local(v_now).sub(Expr::Real(m.sample_time * d.k2).mul(Expr::local(sw))),
    ));
    body.push(Stmt::If(
        Expr::local(v_next).is_finite(),
        vec![Stmt::Set(v, Expr::local(v_next))],
        Vec::new(),
    ));
    body.extend(epilogue);
    b.task("control", 1, body);
    standard_outputs(
        b,
        u,
        s,
        uc,
        us,
        "Compensation (equivalent) control u_c = −θ/ρ.",
    );
    b.output(
        "v",
        "The super-twisting integrator v used in this sample (v̇ = −k2·sign σ).",
        Ty::Real,
        Expr::local(v_now),
    );
    b.accessor(
        "integrator",
        "The integrator v the next sample will use.",
        Ty::Real,
        Expr::reg(v),
    );
    mp.b.finish().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::k2_min;

    /// Q(ϑ) of the module docs for gains (K1, K2) and the rate bound L.
    fn q(k1: f64, k2: f64, l: f64, th: f64) -> [[f64; 2]; 2] {
        let off = -(k1 * k1 / 2.0 + th * l);
        [[k1 * (k2 + k1 * k1 / 2.0 + th * l), off], [off, k1 / 2.0]]
    }

    /// Q = −(AᵀP + PA) for A = [[−K1/2, 1/2], [−K2 + ϑL, 0]] and Moreno–Osorio's P, computed
    /// from the matrices rather than the closed form.
    fn q_from_lyapunov(k1: f64, k2: f64, l: f64, th: f64) -> [[f64; 2]; 2] {
        let a = [[-k1 / 2.0, 0.5], [-k2 + th * l, 0.0]];
        let p = [[2.0 * k2 + k1 * k1 / 2.0, -k1 / 2.0], [-k1 / 2.0, 1.0]];
        let mut out = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                let mut s = 0.0;
                for k in 0..2 {
                    s += a[k][i] * p[k][j] + p[i][k] * a[k][j];
                }
                out[i][j] = -s;
            }
        }
        out
    }

    fn positive_definite(m: [[f64; 2]; 2]) -> bool {
        m[1][1] > 0.0 && m[0][0] * m[1][1] - m[0][1] * m[1][0] > 0.0
    }

    #[test]
    fn the_condition_is_exactly_where_q_stops_being_positive_definite() {
        for &(k1, l) in &[(2.0, 2.0), (0.5, 1.0), (4.0, 0.3), (10.0, 50.0)] {
            let k2 = k2_min(k1, l, 1.0);
            for i in 0..=20 {
                let th = -1.0 + 0.1 * f64::from(i);
                let (a, b) = (
                    q(k1, k2 * 1.001, l, th),
                    q_from_lyapunov(k1, k2 * 1.001, l, th),
                );
                for r in 0..2 {
                    for c in 0..2 {
                        assert!((a[r][c] - b[r][c]).abs() < 1e-9 * (1.0 + a[r][c].abs()));
                    }
                }
                assert!(positive_definite(a), "k1 {k1} L {l} ϑ {th}");
            }
            assert!(
                !positive_definite(q(k1, k2 * 0.999, l, 1.0)),
                "k1 {k1} L {l}"
            );
        }
    }

    /// With γ = ρ/ρ̂ ∈ [γ_min, γ_max] the gains are (γk1, γk2): the bound at γ_min covers every γ.
    #[test]
    fn the_bound_at_gamma_min_covers_the_whole_interval() {
        let (k1, l, gmin) = (3.0, 2.0, 0.6);
        let k2 = k2_min(k1, l, gmin) * 1.0001;
        for i in 0..=10 {
            let g = gmin + 0.1 * f64::from(i);
            assert!(g * k2 > k2_min(g * k1, l, 1.0), "γ = {g}");
        }
    }
}

//! Disturbance torques of the robot form, M q̈ + C q̇ + g = ψ(u) + τ_d, as per-joint bounds.
//!
//! The thesis' (7.1) has no disturbance: the uncertainty of (7.13)–(7.14) is η = E r̃ alone, and
//! every bound of chapter 7 is [|E| r̄]_i (for η) or [|E_d| r̄]_i (for η̇). A disturbance torque adds
//! to η, so with τ_d,i = Σ_j c_ij w_j, |w_j| ≤ β_j(q, q̇, t), |ẇ_j| ≤ β̇_j(q, q̇, t) and constant
//! coefficients c_ij (over the parameter box),
//!
//! |η_i| ≤ [|E| r̄]_i + β_d,i,  β_d,i = Σ_j max|c_ij| β_j,
//! |η̇_i| ≤ [|E_d| r̄]_i + β_ḋ,i,  β_ḋ,i = Σ_j max|c_ij| β̇_j,
//!
//! and the proofs go through unchanged with these sums where the thesis has its bounds: the
//! reaching gain k_i ≥ |η_i| + ε_i of (7.9) (hence (7.19)), Γ1θ ≥ α|η| + T1|η̇| + ρ of (7.20), and
//! |u_v(t1)| ≤ |η| in the recovery argument of Theorem 7.3. The bounds may depend on the joint
//! state and t (the program evaluates them per sample, as it does [|E| r̄]_i).

use crate::design::checks::Derived;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;
use crate::sym::{Arena, Id};
use solvers::interval::Interval;

/// The bounds of joint i's disturbance torque, expressions in q, q̇ and t (constant 0 when the
/// joint has none).
#[derive(Clone, Debug)]
pub struct TorqueBound {
    /// β_d,i ≥ |τ_d,i|.
    pub bound: Id,
    /// β_ḋ,i ≥ |τ̇_d,i| (only when the law needs it: the gain-shaped one).
    pub rate: Option<Id>,
}

/// The per-joint bounds of the declared disturbance torques; `None` with spanned errors when an
/// entry is not linear in the uncertainties, an uncertainty lacks the bound the law needs
/// (`need_rate`: |d/dt w| for (7.20)), or a bound uses a parameter that carries an interval.
pub fn torque_bounds(
    m: &mut Model,
    need_rate: bool,
    diags: &mut Diagnostics,
) -> Option<Vec<TorqueBound>> {
    let plant = m.robot_plant();
    let (torques, spans) = (plant.disturbance, plant.disturbance_spans);
    let nominal: Vec<(Id, Id)> = m
        .params
        .iter()
        .map(|p| (p.sym.id, p.nominal))
        .collect::<Vec<_>>()
        .into_iter()
        .map(|(s, v)| (s, m.arena.num(v)))
        .collect();
    let boxes: Vec<(Id, Interval)> = m.params.iter().map(|p| (p.sym.id, p.interval)).collect();
    let zero = m.arena.num(0.0);
    // each uncertainty's (β, β̇) once, so its errors are reported once however many joints it
    // acts on (lowering has refused an uncertainty that acts on none)
    let mut ok = true;
    let mut declared = Vec::new();
    for j in 0..m.uncertainties.len() {
        let b = uncertainty_bound(m, j, false, &nominal, diags);
        let r = if need_rate {
            uncertainty_bound(m, j, true, &nominal, diags)
        } else {
            Some(zero)
        };
        ok &= b.is_some() && r.is_some();
        declared.push(b.zip(r));
    }
    let mut out = Vec::new();
    for (i, &tau) in torques.iter().enumerate() {
        let at = spans.get(i).copied().unwrap_or(m.plant_span);
        let (mut bound, mut rate) = (zero, zero);
        for (j, w) in declared.iter().enumerate() {
            let sym = m.uncertainties[j].sym.id;
            if !m.arena.depends_on(tau, sym) {
                continue;
            }
            let Some(c) = coefficient(m, tau, sym, &boxes, at, diags) else {
                ok = false;
                continue;
            };
            if let Some((b, r)) = *w {
                let c = m.arena.num(c);
                let cb = m.arena.mul(c, b);
                bound = m.arena.add(bound, cb);
                let cr = m.arena.mul(c, r);
                rate = m.arena.add(rate, cr);
            }
        }
        if let (true, Some(rest)) = (ok, offset(m, tau, &boxes)) {
            let text = m.arena.display(tau);
            diags.error(
                at,
                format!("the disturbance torque of joint {} (`{text}`) is not linear in the uncertainties: with every uncertainty at 0 it is `{rest}`, not 0; a known torque belongs in `g`, an unknown one is a declared uncertainty times a coefficient", i + 1),
            );
            ok = false;
        }
        out.push(TorqueBound {
            bound,
            rate: need_rate.then_some(rate),
        });
    }
    ok.then_some(out)
}

/// max |∂τ/∂w| over the parameter box, when τ is linear in w with a coefficient free of every
/// uncertainty (the coefficients may use parameters, never the state: lowering allows none).
fn coefficient(
    m: &mut Model,
    tau: Id,
    w: Id,
    boxes: &[(Id, Interval)],
    at: SpanRange,
    diags: &mut Diagnostics,
) -> Option<f64> {
    let name = m.arena.sym_name(w).unwrap_or("?").to_owned();
    let not_linear = |m: &Model, diags: &mut Diagnostics| {
        let text = m.arena.display(tau);
        diags.error(
            at,
            format!("the disturbance torque `{text}` is not linear in the uncertainty `{name}`: write it as coefficient × `{name}` (a coefficient in numbers and parameters), so that |τ_d| ≤ |coefficient|·β"),
        );
    };
    let Ok(c) = m.arena.diff(tau, w) else {
        not_linear(m, diags);
        return None;
    };
    let us: Vec<Id> = m.uncertainties.iter().map(|u| u.sym.id).collect();
    if us.iter().any(|&u| m.arena.depends_on(c, u)) {
        not_linear(m, diags);
        return None;
    }
    let iv = m
        .arena
        .eval_interval(c, &|s| boxes.iter().find(|b| b.0 == s).map(|b| b.1))
        .unwrap_or(Interval::ENTIRE);
    let mag = iv.lo.abs().max(iv.hi.abs());
    if !mag.is_finite() {
        not_linear(m, diags);
        return None;
    }
    Some(mag)
}

/// τ(w = 0) as text when it is not 0 over the parameter box (a known torque in the entry).
fn offset(m: &mut Model, tau: Id, boxes: &[(Id, Interval)]) -> Option<String> {
    let zero = m.arena.num(0.0);
    let map: Vec<(Id, Id)> = m.uncertainties.iter().map(|u| (u.sym.id, zero)).collect();
    let Ok(rest) = m.arena.substitute(tau, &map) else {
        return Some(m.arena.display(tau));
    };
    let rest = m.arena.simplify(rest).map_or(rest, |r| r.0);
    let zero_over_box = m
        .arena
        .eval_interval(rest, &|s| boxes.iter().find(|b| b.0 == s).map(|b| b.1))
        .is_ok_and(|iv| iv.lo == 0.0 && iv.hi == 0.0);
    (!zero_over_box).then(|| m.arena.display(rest))
}

/// The declared bound of uncertainty `j` (|w| or, with `rate`, |ẇ|) with the parameters at
/// their values; an error when it is missing or uses a parameter with an interval (the
/// controller evaluates the bound per sample at the nominal value, which would not cover it).
fn uncertainty_bound(
    m: &mut Model,
    j: usize,
    rate: bool,
    nominal: &[(Id, Id)],
    diags: &mut Diagnostics,
) -> Option<Id> {
    let u = &m.uncertainties[j];
    let name = u.sym.name.clone();
    let Some((b, span)) = (if rate { u.rate_bound } else { u.bound }) else {
        let (what, why) = if rate {
            (
                format!("|dot({name})| <= …"),
                "Theorem 7.2's Γ1 (7.20) bounds the rate of the uncertainty",
            )
        } else {
            (
                format!("|{name}| <= …"),
                "the reaching gain (7.9) bounds the uncertainty itself",
            )
        };
        diags.error(
            u.sym.span,
            format!("the disturbance `{name}` needs a bound `{what}` in `uncertainty:`: {why}"),
        );
        return None;
    };
    if let Some(p) = m
        .params
        .iter()
        .find(|p| p.varies() && m.arena.depends_on(b, p.sym.id))
    {
        diags.error(
            span,
            format!(
                "the bound on `{name}` uses parameter `{}` ∈ [{}, {}]: the controller evaluates the bound at the nominal value, which does not cover the interval; bound it by its worst case over the interval (a number, or an expression in the joint states and t)",
                p.sym.name, p.interval.lo, p.interval.hi
            ),
        );
        return None;
    }
    m.arena.substitute(b, nominal).ok()
}

/// The bounds as derived values, per joint with a disturbance: the number when it is constant
/// (a state- or time-dependent bound is evaluated per sample and has none).
pub fn derived(a: &Arena, bounds: &[TorqueBound]) -> Vec<Derived> {
    let constant = |e: Id| a.eval(e, &|_| None).ok().filter(|v| *v != 0.0);
    let mut out = Vec::new();
    for (i, b) in bounds.iter().enumerate() {
        if let Some(v) = constant(b.bound) {
            out.push(Derived {
                name: format!("beta_d_{}", i + 1),
                value: v,
                reference: format!(
                    "β_d,{} = Σ_j |c_j| β_j ≥ |τ_d,{}|, added to [|E| r̄]_{} in (7.9), (7.20)",
                    i + 1,
                    i + 1,
                    i + 1
                ),
            });
        }
        if let Some(v) = b.rate.and_then(constant) {
            out.push(Derived {
                name: format!("beta_ddot_{}", i + 1),
                value: v,
                reference: format!(
                    "β_ḋ,{} = Σ_j |c_j| β̇_j ≥ |τ̇_d,{}|, added to [|E_d| r̄]_{} in (7.20)",
                    i + 1,
                    i + 1,
                    i + 1
                ),
            });
        }
    }
    out
}

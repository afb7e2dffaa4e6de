//! A declared φ(x2) in the sliding variable σ = σ1 + φ(x2) (3.8) (`phi:`, one input).
//!
//! The cascaded form (3.1) has ẋ1 = f1 + B1·φ(x2) + C1η1; the thesis' examples take φ(x2) = x2.
//! With `phi: expr` the x1 rows must be f1(x1, t) + B1·φ(x2) + C1η1 with a constant B1, read off
//! as B1 = (∂ẋ1/∂x2)/φ'(x2) (constant, else an error) and verified with the whole identity in
//! [`super::cascade`]. Γ = (D_x2φ)B2 (Assumption 3.3) must be non-singular over the domain: its
//! interval enclosure excludes 0 (check `ass3.3.gamma`), and separately min |φ'(x2)| over the
//! domain of x2 is > 0, so φ is strictly monotone, hence invertible, on that interval (check
//! `phi.invertible`): on σ = 0, x2 = φ⁻¹(−σ1) is well defined. u_c (3.16) carries (D_x2φ)f2 and
//! Γ⁻¹ with this Γ; u_s (3.34) uses Γᵀσ.

use super::cascade::is_zero;
use super::enclose;
use crate::design::checks::{Check, CheckKind};
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;
use crate::sym::{Arena, Id};

fn simp(a: &mut Arena, e: Id) -> Id {
    a.simplify(e).map(|r| r.0).unwrap_or(e)
}

/// φ and φ' after checking that φ is a function of the single range-space state.
pub fn check_form(
    m: &mut Model,
    diags: &mut Diagnostics,
    x2: &[usize],
    e: Id,
    sp: SpanRange,
) -> Option<(Id, Id)> {
    if x2.len() != 1 {
        diags.error(sp, format!("`phi:` is implemented for one input (a scalar x2); with {} inputs the `hinf` scheme takes φ(x2) = x2 — drop `phi`", x2.len()));
        return None;
    }
    let (xs, name) = (m.states[x2[0]].id, m.states[x2[0]].name.clone());
    for s in m.arena.free_syms(e) {
        if s != xs {
            let other = m.arena.sym_name(s).unwrap_or("?").to_string();
            diags.error(sp, format!("`phi` may depend on the range-space state `{name}` only (φ(x2) of (3.8)), but it uses `{other}`: write φ as a function of `{name}`"));
            return None;
        }
    }
    let d = match m.arena.diff(e, xs) {
        Ok(d) => simp(&mut m.arena, d),
        Err(err) => {
            diags.error(sp, format!("differentiating `phi` in `{name}`: {err}"));
            return None;
        }
    };
    if m.arena.as_const(d) == Some(0.0) {
        diags.error(sp, format!("`phi` does not depend on `{name}`: D_x2φ = 0 makes Γ = (D_x2φ)B2 singular (Assumption 3.3); give an invertible φ({name}) such as `phi: {name} + {name}^3/3`"));
        return None;
    }
    Some((simp(&mut m.arena, e), d))
}

/// The entry of B1 from ∂ẋ1/∂x2 = B1·φ'(x2): the ratio as a number when it is constant (at 64
/// sample points; the identity ẋ1 = f1 + B1φ + C1η1 is verified afterwards), else the ratio
/// itself (the caller reports it as not constant).
pub fn b1_entry(a: &mut Arena, d: Id, dphi: Id, x2: Id) -> Id {
    let ratio = a.div(d, dphi);
    let ratio = simp(a, ratio);
    if a.as_const(ratio).is_some() {
        return ratio;
    }
    let Ok(v) = a.eval(ratio, &|s| (s == x2).then_some(0.5)) else {
        return ratio;
    };
    let k = a.num(v);
    let diff = a.sub(ratio, k);
    if v.is_finite() && is_zero(a, diff).is_some() {
        k
    } else {
        ratio
    }
}

/// min |φ'(x2)| > 0 over the domain of x2 (interval enclosure on 256 sub-intervals): φ is
/// strictly monotone there, so σ = σ1 + φ(x2) determines x2.
pub fn invertible(
    m: &mut Model,
    diags: &mut Diagnostics,
    x2: usize,
    dphi: Id,
    sp: SpanRange,
    checks: &mut Vec<Check>,
) -> Option<()> {
    let (xs, name) = (m.states[x2].id, m.states[x2].name.clone());
    let Some(dom) = super::domain_of(m, xs).filter(|d| d.is_finite()) else {
        diags.error(sp, format!("`phi` needs the range of `{name}` to check that φ is invertible and Γ = φ'({name})·B2 non-singular (Assumption 3.3): declare `domain: {{ {name} in [lo, hi] }}`"));
        return None;
    };
    let pieces = 256;
    let mut mig = f64::INFINITY;
    for k in 0..pieces {
        let lo = dom.lo + dom.width() * k as f64 / pieces as f64;
        let hi = if k + 1 == pieces {
            dom.hi
        } else {
            dom.lo + dom.width() * (k + 1) as f64 / pieces as f64
        };
        let iv = solvers::interval::Interval::new(lo, hi);
        match enclose(m, dphi, &[(xs, iv)]) {
            Ok(v) => mig = mig.min(if v.is_finite() { v.mig() } else { 0.0 }),
            Err(e) => {
                diags.error(sp, format!("bounding φ'({name}) over the domain: {e}"));
                return None;
            }
        }
    }
    checks.push(Check::greater(mig, 0.0)
        .id("phi.invertible")
        .remedy("choose a φ that is strictly monotone over the domain of x2 (φ'(x2) ≠ 0 there, e.g. `phi: x2 + x2^3/3`), or narrow the domain of x2 to where it is")
        .reference("(3.8), Assumption 3.3")
        .statement(&format!(
            "min |φ'({name})| over {name} ∈ [{}, {}] > 0 (interval, 256 sub-intervals): φ strictly monotone, invertible there",
            dom.lo, dom.hi
        ))
            .kind(CheckKind::Interval)
            .hard()
            .span(sp));
    Some(())
}

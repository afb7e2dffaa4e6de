//! A nonlinear drift f(e, t) in the integral design (Remark 4.4: f = F(e, t)e, constant P).
//!
//! With f(0, t) = 0 for every t and a domain box that contains 0, f(e, t) = F(e, t)e with the
//! mean-value Jacobian F(e, t) = ∫₀¹ ∂f/∂e(se, t) ds, and every entry of F(e, t) lies in the
//! interval enclosure of the same entry of ∂f/∂e over the state box × the time range (the segment
//! [0, e] stays in the box). The residual of (4.15), ½(PF + FᵀP) − P(BBᵀ/r − W/(4ρ²))P + γ3·I, is
//! affine in F for a fixed P, so its largest eigenvalue (a convex function) is largest at a vertex
//! of that interval matrix: a P that certifies (4.15) at every vertex certifies it for every e in
//! the domain and every t in the range. With a constant P, Ṗ = 0 and D_tV = 0, so (4.15) with
//! Ṗ = 0 is the whole condition. This is what the toolkit does (at most 2⁸ vertices; the hull is
//! [`crate::design::jacobian_hull`], shared with chapter 3);
//! κ = −(1/r)BᵀPe and the integrand H(f + Bκ) keep the nonlinear f(e, t), evaluated per sample.
//!
//! The time range is `t in [lo, hi]` of `domain` when declared (the certificate then holds on that
//! range only, and the check says so) and t ∈ [0, ∞) otherwise: interval sin/cos of an unbounded
//! t is [−1, 1], so f = … + 0.5·sin(t)·e1 is certified for all t, while a term growing with t is
//! unbounded and an error that asks for a time range. f(0, t) = 0 is checked symbolically (f with
//! e = 0 simplifies to 0: `Exact`) or by the interval enclosure of f(0, t) over the time range
//! being {0} (`Interval`); otherwise it is an error with a time at which f(0, t) ≠ 0.
//!
//! A state-dependent B(e) is handled in `b_state` (a Loewner lower bound of B(e)B(e)ᵀ).

use crate::design::checks::{Check, CheckKind};
use crate::design::jacobian_hull::{self, HullError, MAX_VARYING};
use crate::diag::SpanRange;
use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;
use solvers::interval::Interval;

/// The vertices of the interval hull of ∂f/∂e over the domain.
#[derive(Clone, Debug)]
pub struct FVertices {
    /// The midpoint matrix (F itself when f is linear).
    pub centre: DMatrix<f64>,
    /// Every vertex (one matrix when f is linear).
    pub vertices: Vec<DMatrix<f64>>,
    /// The structural check f(0) = 0.
    pub checks: Vec<Check>,
    /// The time range the hull covers, when f depends on t.
    pub time: Option<String>,
}

/// f(0) = 0 and the Jacobian hull's vertices, or what would fix the plant.
pub fn f_vertices(m: &mut Model, f: &[Id], span: SpanRange) -> Result<FVertices, String> {
    let xs: Vec<Id> = m.states.iter().map(|s| s.id).collect();
    let (tb, t_declared) = time_box(m);
    let t_text = if t_declared {
        format!("t ∈ [{}, {}] (the declared time range)", tb.lo, tb.hi)
    } else {
        "t ∈ [0, ∞)".to_string()
    };
    let zero = m.arena.num(0.0);
    let at0: Vec<(Id, Id)> = xs.iter().map(|&x| (x, zero)).collect();
    let mut f0 = 0.0f64;
    let mut f0_kind = CheckKind::Exact;
    for (i, &e) in f.iter().enumerate() {
        let e0 = m.arena.substitute(e, &at0).map_err(|x| x.to_string())?;
        let e0 = m.arena.simplify(e0).map(|r| r.0).unwrap_or(e0);
        if !m.arena.depends_on(e0, m.t) {
            let v = m.arena.eval(e0, &|_| None).map_err(|err| {
                format!("f(0) cannot be evaluated ({err}); f may use the states and t only")
            })?;
            f0 = f0.max(v.abs());
            continue;
        }
        let iv = enclose(m, e0, tb).unwrap_or(Interval::ENTIRE);
        if iv.lo == 0.0 && iv.hi == 0.0 {
            f0_kind = CheckKind::Interval;
            continue;
        }
        // a witness: the first sampled time with f_i(0, t) ≠ 0
        let hi = if tb.hi.is_finite() {
            tb.hi
        } else {
            tb.lo + 100.0
        };
        let witness = (0..=1000)
            .map(|k| tb.lo + (hi - tb.lo) * f64::from(k) / 1000.0)
            .find_map(|t| {
                let env = |s: Id| (s == m.t).then_some(t);
                m.arena
                    .eval(e0, &env)
                    .ok()
                    .filter(|v| v.abs() > 1e-12)
                    .map(|v| (t, v))
            });
        return Err(match witness {
            Some((t, v)) => format!(
                "f(0, t) ≠ 0: f{} at e = 0 is {} (= {v:e} at t = {t}); (4.15) needs f = F(e, t)e (Remark 4.4), so e = 0 must be an equilibrium of the nominal plant for every t — move the time-varying term into an uncertainty (a component of w or η_m) with its bound",
                i + 1,
                m.arena.display(e0)
            ),
            None => format!(
                "f(0, t) = 0 could not be shown for {t_text}: f{} at e = 0 is {}, which neither simplifies to 0 nor has the interval enclosure {{0}} — rewrite the term so that it visibly vanishes at e = 0 (a factor of a state)",
                i + 1,
                m.arena.display(e0)
            ),
        });
    }
    if f0 > 1e-12 {
        return Err(format!(
            "f(0) ≠ 0 (max |f_i(0)| = {f0:e}): (4.15) needs f = F(e)e (Remark 4.4), so e = 0 must be an equilibrium of the nominal plant — write the plant in the errors about an equilibrium"
        ));
    }
    let depends_t = f.iter().any(|&e| m.arena.depends_on(e, m.t));
    let xs_names: Vec<String> = m.states.iter().map(|s| s.name.clone()).collect();
    let t_msg = t_text.clone();
    let encl = move |m: &Model, d: Id, i: usize, j: usize| -> Result<Interval, String> {
        enclose(m, d, tb).map_err(|msg| {
            if m.arena.depends_on(d, m.t) {
                format!(
                    "∂f{}/∂{} = {} is unbounded over the domain × {t_msg}, so F(e, t) has no interval hull: a term that grows with t needs a time range, `domain: {{ …, t in [0, T] }}` (the certificate then holds for t ≤ T only)",
                    i + 1,
                    xs_names.get(j).map_or("?", String::as_str),
                    m.arena.display(d)
                )
            } else {
                msg
            }
        })
    };
    let h = match jacobian_hull::hull_with(m, f, &xs, &encl) {
        Ok(h) => h,
        Err(HullError::Eval(e)) => return Err(e),
        Err(HullError::TooMany(k)) => {
            return Err(format!(
                "∂f/∂e has {k} state-dependent entries; the vertex enclosure of F(e) handles at most {MAX_VARYING} (2^{MAX_VARYING} LMI points) — simplify f or shrink the model"
            ))
        }
    };
    if !h.varying.is_empty() {
        for s in &m.states {
            let iv = m.domain.iter().find(|(d, _)| *d == s.id).map(|d| d.1);
            if !iv.is_some_and(|iv| iv.lo <= 0.0 && iv.hi >= 0.0) {
                return Err(format!(
                    "f is nonlinear and the domain of `{}` does not contain 0: f = F(e)e with F in the Jacobian's interval hull needs a domain box about e = 0",
                    s.name
                ));
            }
        }
    }
    let (centre, vertices) = (h.centre, h.vertices);
    let checks = vec![if depends_t {
        Check::at_least(0.0, f0)
            .id("remark4.4.f_zero")
            .reference("Remark 4.4: f = F(e, t)e")
            .statement(&format!(
                "0 ≥ max |f_i(0, t)| for {t_text} (e = 0 is an equilibrium of the nominal plant)"
            ))
            .kind(f0_kind)
            .hard()
            .span(span)
    } else {
        Check::at_least(0.0, f0)
            .id("remark4.4.f_zero")
            .reference("Remark 4.4: f = F(e)e")
            .statement("0 ≥ max |f_i(0)| (e = 0 is an equilibrium of the nominal plant)")
            .kind(CheckKind::Exact)
            .hard()
            .span(span)
    }];
    Ok(FVertices {
        centre,
        vertices,
        checks,
        time: depends_t.then_some(t_text),
    })
}

/// The time range of the certificate: `t in [lo, hi]` of `domain`, or [0, ∞).
fn time_box(m: &Model) -> (Interval, bool) {
    match m.domain.iter().find(|(d, _)| *d == m.t) {
        Some((_, iv)) => (*iv, true),
        None => (Interval::new(0.0, f64::INFINITY), false),
    }
}

/// The shared enclosure over the domain, the parameter box and `t ∈ tb`.
fn enclose(m: &Model, e: Id, tb: Interval) -> Result<Interval, String> {
    crate::design::common::bounds::enclose(m, e, Some(tb))
}

#[cfg(test)]
#[path = "time_tests.rs"]
mod tests;

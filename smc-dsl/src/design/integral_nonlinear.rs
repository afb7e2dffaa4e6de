//! A nonlinear drift f(e) in the integral design (Remark 4.4: f = F(e)e, constant P).
//!
//! With f(0) = 0 and a domain box that contains 0, f(e) = F(e)e with the mean-value Jacobian
//! F(e) = ∫₀¹ ∂f/∂e(se) ds, and every entry of F(e) lies in the interval enclosure of the same
//! entry of ∂f/∂e over the whole box (the segment [0, e] stays in the box). The residual of
//! (4.15), ½(PF + FᵀP) − P(BBᵀ/r − W/(4ρ²))P + γ3·I, is affine in F for a fixed P, so its
//! largest eigenvalue (a convex function) is largest at a vertex of that interval matrix: a P
//! that certifies (4.15) at every vertex certifies it for every e in the domain. This is what the
//! toolkit does (at most 2⁸ vertices; the hull is [`super::jacobian_hull`], shared with chapter 3); κ = −(1/r)BᵀPe and the integrand H(f + Bκ) keep the
//! nonlinear f.
//!
//! What the theorem allows and this does not implement is rejected with an error: f depending
//! on t (a constant P would need (4.15) for all t, and `domain` has no time box in this scheme),
//! and — in `integral.rs` — a state-dependent B(e) (the LMI would need a Loewner lower bound of
//! B(e)B(e)ᵀ; the linear-surface baseline supports B(e)).

use super::checks::{Check, CheckKind, Severity};
use super::jacobian_hull::{self, HullError, MAX_VARYING};
use crate::diag::SpanRange;
use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;

/// The vertices of the interval hull of ∂f/∂e over the domain.
#[derive(Clone, Debug)]
pub struct FVertices {
    /// The midpoint matrix (F itself when f is linear).
    pub centre: DMatrix<f64>,
    /// Every vertex (one matrix when f is linear).
    pub vertices: Vec<DMatrix<f64>>,
    /// The structural check f(0) = 0.
    pub checks: Vec<Check>,
}

/// f(0) = 0 and the Jacobian hull's vertices, or what would fix the plant.
pub fn f_vertices(m: &mut Model, f: &[Id], span: SpanRange) -> Result<FVertices, String> {
    let xs: Vec<Id> = m.states.iter().map(|s| s.id).collect();
    if let Some(i) = f.iter().position(|&e| m.arena.depends_on(e, m.t)) {
        return Err(format!(
            "f{} = {} depends on t: the integral design uses a constant P (Remark 4.4), for which (4.15) would have to hold for every t; a time-varying f(e, t) is not implemented — move the time dependence into an uncertainty (a component of w or η_m) with its bound",
            i + 1,
            m.arena.display(f[i])
        ));
    }
    let at0 = |s: Id| xs.contains(&s).then_some(0.0);
    let mut f0 = 0.0f64;
    for &e in f {
        let v = m.arena.eval(e, &at0).map_err(|err| {
            format!("f(0) cannot be evaluated ({err}); f may use the states only")
        })?;
        f0 = f0.max(v.abs());
    }
    if f0 > 1e-12 {
        return Err(format!(
            "f(0) ≠ 0 (max |f_i(0)| = {f0:e}): (4.15) needs f = F(e)e (Remark 4.4), so e = 0 must be an equilibrium of the nominal plant — write the plant in the errors about an equilibrium"
        ));
    }
    let h = match jacobian_hull::hull(m, f, &xs) {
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
    let checks = vec![Check::at_least(
        "remark4.4.f_zero",
        "Remark 4.4: f = F(e)e",
        "0 ≥ max |f_i(0)| (e = 0 is an equilibrium of the nominal plant)",
        0.0,
        f0,
        CheckKind::Exact,
        Severity::Hard,
        span,
    )];
    Ok(FVertices {
        centre: h.centre,
        vertices: h.vertices,
        checks,
    })
}

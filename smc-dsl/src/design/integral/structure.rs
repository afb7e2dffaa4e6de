//! Structural claims about the plant of (4.1) (affine in u, the roles of the uncertainties): a
//! claim is an expression that must vanish, checked symbolically where it folds to a constant and
//! otherwise at a grid of the domain (reported `Sampled`).

use crate::design::checks::{Check, CheckKind};
use crate::diag::SpanRange;
use crate::ir::Model;
use crate::sym::Id;
use solvers::interval::Interval;

/// Points of the domain grid (3 per state) for sampled structural checks.
fn grid(m: &Model) -> Vec<Vec<(Id, f64)>> {
    let mut pts: Vec<Vec<(Id, f64)>> = vec![Vec::new()];
    for s in &m.states {
        let iv = m
            .domain
            .iter()
            .find(|(d, _)| *d == s.id)
            .map_or(Interval::new(-1.0, 1.0), |d| d.1);
        let vals = [iv.lo, 0.5 * (iv.lo + iv.hi), iv.hi];
        pts = pts
            .into_iter()
            .flat_map(|p| {
                vals.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push((s.id, *v));
                    q
                })
            })
            .collect();
    }
    pts
}

/// Whether `e` is zero: symbolically (Exact), or at every grid point with u = 1.3, t = 0.7 and
/// the other symbols 0.4 (Sampled).
pub(super) fn is_zero(m: &Model, e: Id) -> (bool, CheckKind) {
    if let Some(c) = m.arena.as_const(e) {
        return (c == 0.0, CheckKind::Exact);
    }
    let ok = grid(m).iter().all(|p| {
        let env = |s: Id| -> Option<f64> {
            Some(p.iter().find(|(d, _)| *d == s).map_or(
                if m.inputs.iter().any(|u| u.id == s) {
                    1.3
                } else if s == m.t {
                    0.7
                } else {
                    0.4
                },
                |d| d.1,
            ))
        };
        m.arena.eval(e, &env).is_ok_and(|v| v.abs() <= 1e-12)
    });
    (ok, CheckKind::Sampled)
}

/// The weaker of two check kinds (Sampled < Interval < Exact).
pub(super) fn worse(a: CheckKind, b: CheckKind) -> CheckKind {
    if a == CheckKind::Sampled || b == CheckKind::Sampled {
        CheckKind::Sampled
    } else if a == CheckKind::Interval || b == CheckKind::Interval {
        CheckKind::Interval
    } else {
        CheckKind::Exact
    }
}

/// A pass/fail structural check.
pub(super) fn flag(
    id: &str,
    reference: &str,
    statement: &str,
    (ok, kind): (bool, CheckKind),
    span: SpanRange,
) -> Check {
    Check::at_least(if ok { 1.0 } else { 0.0 }, 1.0)
        .id(id)
        .reference(reference)
        .statement(statement)
        .kind(kind)
        .hard()
        .span(span)
}

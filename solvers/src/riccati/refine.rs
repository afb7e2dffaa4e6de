//! Newton–Kleinman refinement of a stabilising CARE solution.
//!
//! With `R(X) = AᵀX + XA − XSX + Q` and `A_c = A − SX`,
//! `R(X + Δ) = R(X) + A_cᵀΔ + ΔA_c − ΔSΔ`; Newton's step solves the Lyapunov
//! equation `A_cᵀΔ + ΔA_c + R(X) = 0`. This is Newton's method on the
//! Riccati map itself, so it needs no sign condition on `S` (it works for the
//! indefinite H∞ case) — only that `A_c` is Hurwitz, which holds near the
//! stabilising solution. A step is accepted only if it lowers the relative
//! residual; refinement stops after [`MAX_REFINEMENT_STEPS`], at a residual
//! of 4ε, or when a step gains less than a factor 2.

use super::residual::care_residual;
use crate::lyapunov::{lyapunov_faer, mul, symmetrise};
use faer::{Mat, MatRef};

/// Cap on Newton–Kleinman steps after the sign function (one or two are
/// normally enough: the iteration converges quadratically).
pub const MAX_REFINEMENT_STEPS: usize = 3;

/// Refines `x` in place; returns the final relative residual and the number
/// of accepted steps.
pub(crate) fn newton_kleinman(
    a: MatRef<'_, f64>,
    s: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: &mut Mat<f64>,
) -> (f64, usize) {
    let (mut r, mut rel) = care_residual(a, s, q, x.as_ref());
    let mut steps = 0;
    while steps < MAX_REFINEMENT_STEPS && rel > 4.0 * f64::EPSILON {
        let ac = a - mul(s, x.as_ref());
        let Some((delta, _)) = lyapunov_faer(ac.as_ref(), r.as_ref()) else {
            break;
        };
        let mut xn = &*x + &delta;
        symmetrise(&mut xn);
        let (rn, reln) = care_residual(a, s, q, xn.as_ref());
        if reln.is_nan() || reln >= rel {
            break;
        }
        let gain = rel / reln;
        *x = xn;
        r = rn;
        rel = reln;
        steps += 1;
        if gain < 2.0 {
            break;
        }
    }
    (rel, steps)
}

//! The CARE residual and its relative size.

use crate::lyapunov::{fro, mul, mul3};
use faer::{Mat, MatRef};

/// Returns `R = AᵀX + XA − XSX + Q` and
/// `‖R‖_F / (‖AᵀX‖_F + ‖XA‖_F + ‖XSX‖_F + ‖Q‖_F)` (0 if the denominator is 0).
///
/// The denominator is the size of the terms that cancel, so the ratio is a
/// backward-error-like measure: ~ε for a backward-stable solve regardless of
/// the scaling of the problem.
pub(crate) fn care_residual(
    a: MatRef<'_, f64>,
    s: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> (Mat<f64>, f64) {
    let atx = mul(a.transpose(), x);
    let xa = mul(x, a);
    let xsx = mul3(x, s, x);
    let r = &atx + &xa - &xsx + q;
    let den = fro(atx.as_ref()) + fro(xa.as_ref()) + fro(xsx.as_ref()) + fro(q.as_ref());
    let rel = if den == 0.0 {
        0.0
    } else {
        fro(r.as_ref()) / den
    };
    (r, rel)
}

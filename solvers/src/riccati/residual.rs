//! The CARE residual and its relative size.

use crate::lyapunov::{fro, mul, mul3};
use faer::{Mat, MatRef};

/// Returns `R = AᵀX + XA − XSX + Q` and
/// `‖R‖_F / (‖AᵀX‖_F + ‖XA‖_F + ‖XSX‖_F + ‖Q‖_F)` (0 if the denominator is 0).
///
/// The denominator is the size of the terms that cancel, so the ratio is a
/// backward-error-like measure: ~ε for a backward-stable solve regardless of
/// the scaling of the problem.
///
/// For a balanced problem (`Ã = D⁻¹AD`, `S̃ = D⁻¹SD⁻¹`, `Q̃ = DQD`,
/// `X̃ = DXD`, see [`balance`](super::balance)) pass `d`: every term is then
/// `D·(term of the given problem)·D`, so `R` is returned for the balanced
/// problem (what Newton's step needs) while the ratio is measured on the
/// given one, entry (i, j) divided by `dᵢdⱼ`. With `d` a power of 2 that is
/// the given problem's residual bit for bit (the scaling commutes with
/// rounding).
pub(crate) fn care_residual(
    a: MatRef<'_, f64>,
    s: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
    d: Option<&[f64]>,
) -> (Mat<f64>, f64) {
    let atx = mul(a.transpose(), x);
    let xa = mul(x, a);
    let xsx = mul3(x, s, x);
    let r = &atx + &xa - &xsx + q;
    let norm = |m: MatRef<'_, f64>| match d {
        None => fro(m),
        Some(d) => {
            fro(Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] / (d[i] * d[j])).as_ref())
        }
    };
    let den = norm(atx.as_ref()) + norm(xa.as_ref()) + norm(xsx.as_ref()) + norm(q);
    let rel = if den == 0.0 {
        0.0
    } else {
        norm(r.as_ref()) / den
    };
    (r, rel)
}

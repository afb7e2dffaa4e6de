//! Continuous Lyapunov equation `AᵀX + XA + Q = 0` by Bartels–Stewart.
//!
//! `A = Z T Zᵀ` (real Schur form, computed in the private `schur` module), then `TᵀY + YT = −ZᵀQZ` is solved
//! block by block (1×1 and 2×2 diagonal blocks of `T`, each a Sylvester
//! equation of size ≤ 4 solved by Gaussian elimination with complete
//! pivoting) and `X = Z Y Zᵀ`. The cost is O(n³) for any `n`; there is no size
//! limit. The equation has a unique solution iff `λᵢ(A) + λⱼ(A) ≠ 0` for all
//! pairs; when a block system is (numerically) singular the solver perturbs
//! the pivot as LAPACK's `dlasy2` does and reports
//! [`LyapunovStatus::NearlySingular`] so the caller can judge the residual.

mod dense;
pub(crate) mod reorder;
pub(crate) mod schur;
pub(crate) use dense::{
    fro, fro_slice, invert_blocked, invert_in_place, lstsq_col_piv, mul, mul3, BlockedInverse,
};
mod sylvester;

use faer::{Mat, MatRef};
use nalgebra::DMatrix;

/// Bad input to [`solve_lyapunov`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LyapunovError {
    /// A matrix that must be square is not.
    #[error("matrix {name} must be square, got {rows}×{cols}")]
    NotSquare {
        /// Which argument.
        name: &'static str,
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
    },
    /// `A` and `Q` have different sizes.
    #[error("A is {a}×{a} but Q is {q}×{q}")]
    DimensionMismatch {
        /// Order of `A`.
        a: usize,
        /// Order of `Q`.
        q: usize,
    },
    /// An entry is NaN or infinite.
    #[error("matrix {name} has a non-finite entry")]
    NonFinite {
        /// Which argument.
        name: &'static str,
    },
}

/// Numerical outcome of [`solve_lyapunov`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LyapunovStatus {
    /// Every block system was well posed.
    Solved,
    /// Some `λᵢ(A) + λⱼ(A)` is (numerically) zero: the solution is not unique
    /// or does not exist; `x` is a least-effort candidate, judge it by the
    /// residual.
    NearlySingular,
    /// The Schur decomposition of `A` did not converge; `x` is zero.
    SchurFailed,
}

/// Solution of `AᵀX + XA + Q = 0`.
#[derive(Debug, Clone)]
pub struct LyapunovSolution {
    /// The solution (exactly symmetric when `Q` is symmetric).
    pub x: DMatrix<f64>,
    /// `‖AᵀX + XA + Q‖_F / (‖AᵀX‖_F + ‖XA‖_F + ‖Q‖_F)` (0 when all vanish).
    pub residual: f64,
    /// Whether the computation was well posed.
    pub status: LyapunovStatus,
}

/// Solves `AᵀX + XA + Q = 0` for square `A` and `Q` of the same order.
///
/// `Q` need not be symmetric; when it is, the returned `X` is symmetrised.
/// For a Hurwitz `A` and `Q ⪰ 0`, `X ⪰ 0` (the observability Gramian form).
pub fn solve_lyapunov(
    a: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<LyapunovSolution, LyapunovError> {
    check_square("A", a)?;
    check_square("Q", q)?;
    if a.nrows() != q.nrows() {
        return Err(LyapunovError::DimensionMismatch {
            a: a.nrows(),
            q: q.nrows(),
        });
    }
    let af = to_faer(a);
    let qf = to_faer(q);
    let (x, status) = match lyapunov_faer(af.as_ref(), qf.as_ref()) {
        Some((mut x, singular)) => {
            if q == &q.transpose() {
                symmetrise(&mut x);
            }
            let st = if singular {
                LyapunovStatus::NearlySingular
            } else {
                LyapunovStatus::Solved
            };
            (x, st)
        }
        None => (
            Mat::zeros(a.nrows(), a.nrows()),
            LyapunovStatus::SchurFailed,
        ),
    };
    let residual = lyapunov_residual(af.as_ref(), x.as_ref(), qf.as_ref());
    Ok(LyapunovSolution {
        x: to_nalgebra(x.as_ref()),
        residual,
        status,
    })
}

/// Relative residual `‖AᵀX + XA + Q‖ / (‖AᵀX‖ + ‖XA‖ + ‖Q‖)` (Frobenius).
pub(crate) fn lyapunov_residual(a: MatRef<'_, f64>, x: MatRef<'_, f64>, q: MatRef<'_, f64>) -> f64 {
    let atx = mul(a.transpose(), x);
    let xa = mul(x, a);
    let r = &atx + &xa + q;
    let den = atx.norm_l2() + xa.norm_l2() + q.norm_l2();
    if den == 0.0 {
        0.0
    } else {
        r.norm_l2() / den
    }
}

/// Core solver on faer matrices (inputs assumed square, same order, finite).
/// Returns `None` if the Schur form fails; the flag says whether a block
/// system needed a perturbed pivot.
pub(crate) fn lyapunov_faer(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Option<(Mat<f64>, bool)> {
    let s = schur::real_schur(a)?;
    Some(lyapunov_with_schur(&s, q))
}

/// Bartels–Stewart given the real Schur form of `A` already computed (the
/// CARE refinement needs that form for the closed-loop eigenvalues too, so
/// it is computed once per step and shared).
pub(crate) fn lyapunov_with_schur(s: &schur::RealSchur, q: MatRef<'_, f64>) -> (Mat<f64>, bool) {
    let n = s.t.nrows();
    let c = mul3(s.z.transpose(), q, s.z.as_ref());
    let (y, singular) = sylvester::solve_quasi_triangular_lyapunov(s.t.as_ref(), c.as_ref());
    let x = mul3(s.z.as_ref(), y.as_ref(), s.z.transpose());
    debug_assert_eq!(x.nrows(), n);
    (x, singular)
}

/// Replaces `x` by `(x + xᵀ)/2`.
pub(crate) fn symmetrise(x: &mut Mat<f64>) {
    let n = x.nrows();
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (x[(i, j)] + x[(j, i)]);
            x[(i, j)] = v;
            x[(j, i)] = v;
        }
    }
}

/// Copies a nalgebra matrix into a faer one (small matrices; a copy is cheaper
/// to reason about than a strided view).
pub(crate) fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Copies a faer matrix into a nalgebra one.
pub(crate) fn to_nalgebra(m: MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn check_square(name: &'static str, m: &DMatrix<f64>) -> Result<(), LyapunovError> {
    if m.nrows() != m.ncols() {
        return Err(LyapunovError::NotSquare {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(LyapunovError::NonFinite { name });
    }
    Ok(())
}

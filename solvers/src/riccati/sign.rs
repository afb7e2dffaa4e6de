//! Stable invariant subspace of the Hamiltonian by the matrix sign function.
//!
//! For `H = [[A, −S], [−Q, −Aᵀ]]` with no eigenvalue on the imaginary axis,
//! `W = sign(H)` has `W + I` of rank `n`, its null space is the stable
//! invariant subspace, and if that subspace is a graph `[I; X]` then
//! `[W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁]` (an overdetermined, consistent
//! system, solved here by column-pivoted QR). Newton's iteration
//! `Z ← (Z/c + c Z⁻¹)/2` with determinant scaling `c = |det Z|^{1/2n}`
//! (Byers 1987) converges quadratically once close; scaling is switched off
//! when the relative step drops below 10⁻², and the iteration stops at a
//! relative step ≤ 10⁻¹² or when the step stops shrinking below 10⁻⁶
//! (rounding level reached). A singular or non-finite iterate, or no
//! convergence within [`MAX_SIGN_ITERATIONS`], means the Hamiltonian has
//! eigenvalues on (or numerically on) the imaginary axis.

use crate::lyapunov::{fro_slice, invert_blocked, invert_in_place, lstsq_col_piv, BlockedInverse};
use faer::{Mat, MatRef};

/// Iteration cap for the sign function (quadratic convergence needs ~10
/// steps for well-separated spectra; 100 leaves room for hard cases).
pub const MAX_SIGN_ITERATIONS: usize = 100;

/// Order of the Hamiltonian (2n) from which the iterate is inverted by
/// faer's blocked LU instead of in-cache Gauss–Jordan.
pub const BLOCKED_INVERSE_MIN: usize = 96;

/// What the sign-function stage produced.
pub(crate) enum SignOutcome {
    /// A candidate `X` (not yet symmetrised) with the basis conditioning.
    Basis {
        x: Mat<f64>,
        /// `|r_nn| / |r_11|` of the column-pivoted QR of `[W₁₂; W₂₂ + I]`.
        rcond: f64,
        iterations: usize,
    },
    /// Singular/non-finite iterate or no convergence.
    Failed { iterations: usize },
}

/// Builds the Hamiltonian and runs the sign iteration and the extraction.
pub(crate) fn stable_subspace(
    a: MatRef<'_, f64>,
    s: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> SignOutcome {
    let n = a.nrows();
    let m = 2 * n;
    // Column-major buffers reused by every iteration: no allocation inside
    // the loop, and the inverse is computed in place (Gauss–Jordan).
    let mut z: Vec<f64> = (0..m * m)
        .map(|k| {
            let (i, j) = (k % m, k / m);
            match (i < n, j < n) {
                (true, true) => a[(i, j)],
                (true, false) => -s[(i, j - n)],
                (false, true) => -q[(i - n, j)],
                (false, false) => -a[(j - n, i - n)],
            }
        })
        .collect();
    let mut zinv = vec![0.0f64; m * m];
    let mut piv = vec![0usize; m];
    let mut blocked = (m >= BLOCKED_INVERSE_MIN).then(|| BlockedInverse::new(m));
    let mut scaling = true;
    let mut prev = f64::INFINITY;
    let mut converged = false;
    let mut iterations = 0;
    while iterations < MAX_SIGN_ITERATIONS {
        iterations += 1;
        zinv.copy_from_slice(&z);
        let inverted = match blocked.as_mut() {
            Some(ws) => invert_blocked(&mut zinv, ws),
            None => invert_in_place(&mut zinv, m, &mut piv),
        };
        let Some(logdet) = inverted else {
            return SignOutcome::Failed { iterations };
        };
        let c = if scaling {
            (logdet / m as f64).exp()
        } else {
            1.0
        };
        // z ← (z/c + c z⁻¹)/2, accumulating ‖step‖² and ‖z_new‖² on the way
        let (mut step2, mut size2) = (0.0f64, 0.0f64);
        for (zv, &iv) in z.iter_mut().zip(zinv.iter()) {
            let next = 0.5 * (*zv / c + c * iv);
            let d = next - *zv;
            step2 += d * d;
            size2 += next * next;
            *zv = next;
        }
        // plain sums of squares can only misbehave for entries beyond ~1e150
        // or below ~1e-150; recompute those rare cases with scaling
        let (step, size) = if step2.is_finite() && size2.is_finite() && size2 > f64::MIN_POSITIVE {
            (step2.sqrt(), size2.sqrt())
        } else {
            let size = fro_slice(&z);
            // step = ‖z_new − z_old‖ with z_old = (z_new·2 − c·z⁻¹)·c
            let old: Vec<f64> = z
                .iter()
                .zip(zinv.iter())
                .map(|(&zn, &iv)| (2.0 * zn - c * iv) * c)
                .collect();
            let diff: Vec<f64> = z.iter().zip(old.iter()).map(|(x, y)| x - y).collect();
            (fro_slice(&diff), size)
        };
        if !size.is_finite() || size == 0.0 {
            return SignOutcome::Failed { iterations };
        }
        let rel = step / size;
        if rel < 1e-2 {
            scaling = false;
        }
        if rel <= 1e-12 || (rel < 1e-6 && rel >= prev) {
            converged = true;
            break;
        }
        prev = if scaling { f64::INFINITY } else { rel };
    }
    if !converged {
        return SignOutcome::Failed { iterations };
    }
    let z = Mat::<f64>::from_fn(m, m, |i, j| z[i + j * m]);
    // [W12; W22 + I] X = -[W11 + I; W21]
    let lhs = Mat::<f64>::from_fn(m, n, |i, j| {
        z[(i, j + n)] + if i == j + n { 1.0 } else { 0.0 }
    });
    let rhs = Mat::<f64>::from_fn(m, n, |i, j| -(z[(i, j)] + if i == j { 1.0 } else { 0.0 }));
    let (x, rcond) = lstsq_col_piv(lhs.as_ref(), rhs.as_ref());
    if rcond == 0.0 || !rcond.is_finite() {
        return SignOutcome::Basis {
            x: Mat::from_fn(n, n, |_, _| f64::NAN),
            rcond: 0.0,
            iterations,
        };
    }
    SignOutcome::Basis {
        x,
        rcond,
        iterations,
    }
}

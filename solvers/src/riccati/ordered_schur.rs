//! Stable invariant subspace of the Hamiltonian by an ordered real Schur form
//! (Laub's Schur method).
//!
//! `H = [[A, −S], [−Q, −Aᵀ]] = U T Uᵀ` (faer's Hessenberg reduction and this
//! crate's Francis QR); the diagonal blocks are standardised
//! and the blocks with negative real part are moved to the top by adjacent
//! swaps (the algorithm of LAPACK's `dtrsen`, in `lyapunov::reorder`). The first `n`
//! columns `[U₁₁; U₂₁]` of `U` then span the stable invariant subspace and
//! `X = U₂₁U₁₁⁻¹`, solved as `U₁₁ᵀXᵀ = U₂₁ᵀ` by column-pivoted QR (whose
//! `|r_nn|/|r_11|` is the basis conditioning reported).
//!
//! Unlike the sign iteration this needs no convergence rate: eigenvalues at a
//! distance `δ` from the imaginary axis cost the sign function ~log₂(1/δ)
//! iterations and stall it below `δ ≈ 10⁻⁸` (CAREX examples 11 and 14), while
//! QR finds them at its usual cost. It is the fallback of
//! [`solve_care`](super::solve_care) when the sign function fails or its
//! candidate does not pass the checks. Its cost is one Schur form of order
//! `2n` (≈ 25·(2n)³ flops here, unblocked), so it is not the default for
//! large `n`.

use crate::lyapunov::reorder::{block_size, reorder, standardise};
use crate::lyapunov::schur::real_schur;
use crate::lyapunov::{fro, lstsq_col_piv};
use faer::{Mat, MatRef};

/// What the Schur method produced.
pub(crate) enum SchurOutcome {
    /// A candidate `X` (not yet symmetrised) with the basis conditioning.
    Basis { x: Mat<f64>, rcond: f64 },
    /// Eigenvalues on the imaginary axis (within `2n·ε·‖H‖_F`), or not `n`
    /// of them in the open left half plane.
    ImaginaryAxis,
    /// The QR iteration did not converge.
    SchurFailed,
    /// An adjacent swap was rejected as unstable (a stable and an unstable
    /// eigenvalue too close to be told apart).
    ReorderFailed,
}

/// Builds the Hamiltonian, orders its Schur form and extracts `X`.
pub(crate) fn stable_subspace(
    a: MatRef<'_, f64>,
    s: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> SchurOutcome {
    let n = a.nrows();
    let m = 2 * n;
    let h = Mat::<f64>::from_fn(m, m, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => -s[(i, j - n)],
        (false, true) => -q[(i - n, j)],
        (false, false) => -a[(j - n, i - n)],
    });
    let Some(sch) = real_schur(h.as_ref()) else {
        return SchurOutcome::SchurFailed;
    };
    let (mut t, mut u) = (sch.t, sch.z);
    standardise(&mut t, &mut u);
    // every eigenvalue must be clearly off the axis, n of them on each side
    let axis_tol = m as f64 * f64::EPSILON * fro(h.as_ref());
    let (mut k, mut stable) = (0, 0);
    while k < m {
        let re = t[(k, k)];
        let size = block_size(&t, k);
        if re.abs() <= axis_tol {
            return SchurOutcome::ImaginaryAxis;
        }
        if re < 0.0 {
            stable += size;
        }
        k += size;
    }
    if stable != n {
        return SchurOutcome::ImaginaryAxis;
    }
    match reorder(&mut t, &mut u, |re| re < 0.0) {
        None => return SchurOutcome::ReorderFailed,
        Some(got) if got != n => return SchurOutcome::ImaginaryAxis,
        Some(_) => {}
    }
    let u11t = Mat::<f64>::from_fn(n, n, |i, j| u[(j, i)]);
    let u21t = Mat::<f64>::from_fn(n, n, |i, j| u[(n + j, i)]);
    let (xt, rcond) = lstsq_col_piv(u11t.as_ref(), u21t.as_ref());
    if rcond == 0.0 || !rcond.is_finite() {
        return SchurOutcome::Basis {
            x: Mat::from_fn(n, n, |_, _| f64::NAN),
            rcond: 0.0,
        };
    }
    SchurOutcome::Basis {
        x: xt.transpose().to_owned(),
        rcond,
    }
}

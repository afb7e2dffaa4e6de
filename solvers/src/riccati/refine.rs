//! Newton–Kleinman refinement of a stabilising CARE solution.
//!
//! With `R(X) = AᵀX + XA − XSX + Q` and `A_c = A − SX`,
//! `R(X + Δ) = R(X) + A_cᵀΔ + ΔA_c − ΔSΔ`; Newton's step solves the Lyapunov
//! equation `A_cᵀΔ + ΔA_c + R(X) = 0`. This is Newton's method on the
//! Riccati map itself, so it needs no sign condition on `S` (it works for the
//! indefinite H∞ case) — only that `A_c` is Hurwitz, which holds near the
//! stabilising solution.
//!
//! Stopping (each rule saves a Schur form + Lyapunov solve, the dominant cost
//! of a step): refinement stops
//! - at a relative residual ≤ [`STOP_RESIDUAL`] (a thousand times below the
//!   [`RESIDUAL_TOL`](super::RESIDUAL_TOL) bar; on the scipy fixtures the
//!   distance to scipy's X stays ≤ 1.4e-12 either way),
//! - when a step gains less than a factor 2 (rounding level reached: the
//!   quadratic convergence is over),
//! - when a step does not lower the residual (it is then rejected),
//! - after [`MAX_REFINEMENT_STEPS`].
//!
//! The real Schur form of `A − SX` computed for a step is kept, so the final
//! candidate's closed-loop eigenvalues come for free: the caller gets the
//! Schur form of `A − S X_final` without another QR iteration.

use super::residual::care_residual;
use crate::lyapunov::schur::{real_schur, RealSchur};
use crate::lyapunov::{lyapunov_with_schur, mul, symmetrise};
use faer::{Mat, MatRef};

/// Cap on Newton–Kleinman steps after the sign function (one or two are
/// normally enough: the iteration converges quadratically).
pub const MAX_REFINEMENT_STEPS: usize = 3;

/// Relative residual at which refinement stops (`10⁻¹³`, ~450ε). Measured
/// on the 38 scipy fixtures: stopping here instead of at `10⁻¹⁴` skips the
/// Newton step (a Schur form + Lyapunov solve, ~40 % of an n = 10 solve) on
/// most problems and leaves the worst distance to scipy's X at 1.4e-12.
pub const STOP_RESIDUAL: f64 = 1e-13;

/// What refinement produced.
pub(crate) struct Refined {
    /// Final relative residual.
    pub residual: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Real Schur form of `A − S X` for the returned `X` (`None` if the QR
    /// iteration failed).
    pub closed_loop: Option<RealSchur>,
}

/// Refines `x` in place.
pub(crate) fn newton_kleinman(
    a: MatRef<'_, f64>,
    s: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: &mut Mat<f64>,
) -> Refined {
    let (mut r, mut rel) = care_residual(a, s, q, x.as_ref());
    let mut steps = 0;
    let mut stagnated = false;
    loop {
        let ac = a - mul(s, x.as_ref());
        let schur = real_schur(ac.as_ref());
        let done =
            stagnated || steps >= MAX_REFINEMENT_STEPS || rel <= STOP_RESIDUAL || !rel.is_finite();
        let Some(sch) = schur.as_ref().filter(|_| !done) else {
            return Refined {
                residual: rel,
                steps,
                closed_loop: schur,
            };
        };
        let (delta, _) = lyapunov_with_schur(sch, r.as_ref());
        let mut xn = &*x + &delta;
        symmetrise(&mut xn);
        let (rn, reln) = care_residual(a, s, q, xn.as_ref());
        if reln.is_nan() || reln >= rel {
            // rejected: x and its Schur form stay
            return Refined {
                residual: rel,
                steps,
                closed_loop: schur,
            };
        }
        let gain = rel / reln;
        *x = xn;
        r = rn;
        rel = reln;
        steps += 1;
        if gain < 2.0 {
            // rounding level reached: keep this step, stop after its Schur form
            stagnated = true;
        }
    }
}

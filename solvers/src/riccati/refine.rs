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
//!   [`RESIDUAL_TOL`] bar; on the scipy fixtures the
//!   distance to scipy's X stays ≤ 1.4e-12 either way),
//! - when a step gains less than a factor 2 below the
//!   [`RESIDUAL_TOL`] bar (rounding level reached: the
//!   quadratic convergence is over),
//! - when a step does not lower the residual (it is then rejected),
//! - after [`MAX_REFINEMENT_STEPS`] ([`MAX_RESCUE_STEPS`] for a candidate
//!   that failed the symmetry or basis checks: refinement then has to do the
//!   work the subspace computation could not).
//!
//! The real Schur form of `A − SX` computed for a step is kept, so the final
//! candidate's closed-loop eigenvalues come for free: the caller gets the
//! eigenvalues of `A − S X_final` without another QR iteration. From
//! [`LARGE_ORDER`] on, steps solve their Lyapunov equation by the sign
//! function instead and the final eigenvalues come from faer.

use super::residual::care_residual;
use super::sign::MAX_SIGN_ITERATIONS;
use super::RESIDUAL_TOL;
use crate::lyapunov::schur::{block_eigenvalues, real_schur, RealSchur};
use crate::lyapunov::{fro, invert_blocked, lyapunov_with_schur, mul, symmetrise, BlockedInverse};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd;
use faer::{Auto, Mat, MatRef, Par};

/// Cap on Newton–Kleinman steps after a well-conditioned candidate (one or
/// two are normally enough: the iteration converges quadratically).
pub const MAX_REFINEMENT_STEPS: usize = 3;
/// Cap for a candidate that is visibly inaccurate (asymmetric beyond
/// [`SYMMETRY_TOL`](super::SYMMETRY_TOL) or from an ill-conditioned basis):
/// from a relative error `e` quadratic convergence needs ~log₂(log ε/log e)
/// steps once in its region, more before it.
pub const MAX_RESCUE_STEPS: usize = 12;

/// Relative residual at which refinement stops (`10⁻¹³`, ~450ε). Measured
/// on the 38 scipy fixtures: stopping here instead of at `10⁻¹⁴` skips the
/// Newton step (a Schur form + Lyapunov solve, ~40 % of an n = 10 solve) on
/// most problems and leaves the worst distance to scipy's X at 1.4e-12.
pub const STOP_RESIDUAL: f64 = 1e-13;

/// Order from which a Newton step solves its Lyapunov equation by the sign
/// function (`lyapunov_sign`) and the closed-loop eigenvalues come from
/// faer's eigenvalue routine (multishift QR with aggressive early deflation)
/// instead of this crate's unblocked Schur form: at n = 421 (CAREX example 20)
/// one unblocked Schur form took 4.6 s, a Lyapunov solve by the sign function
/// 3.4 s (30 iterations) and faer's eigenvalues 0.4 s, on a loaded 2-core
/// machine.
pub const LARGE_ORDER: usize = 96;

/// What refinement produced.
pub(crate) struct Refined {
    /// Final relative residual.
    pub residual: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Eigenvalues `(re, im)` of `A − S X` for the returned `X` (`None` if
    /// the QR iteration failed).
    pub eigenvalues: Option<Vec<(f64, f64)>>,
    /// `‖A − SX‖_F` (the matrix whose eigenvalues these are).
    pub closed_loop_norm: f64,
}

/// Refines `x` in place. For a balanced problem `d` is its scaling: the
/// iteration runs on the balanced matrices (Newton's method is invariant
/// under the scaling; QR and the Lyapunov solves are better conditioned
/// there) while every residual test uses the given problem's relative
/// residual.
pub(crate) fn newton_kleinman(
    a: MatRef<'_, f64>,
    s: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: &mut Mat<f64>,
    max_steps: usize,
    d: Option<&[f64]>,
) -> Refined {
    let large = a.nrows() >= LARGE_ORDER;
    let (mut r, mut rel) = care_residual(a, s, q, x.as_ref(), d);
    let mut steps = 0;
    let mut stagnated = false;
    loop {
        let ac = a - mul(s, x.as_ref());
        let done = stagnated || steps >= max_steps || rel <= STOP_RESIDUAL || !rel.is_finite();
        let finish = |schur: Option<&RealSchur>| Refined {
            residual: rel,
            steps,
            eigenvalues: match schur {
                Some(sch) => Some(block_eigenvalues(sch.t.as_ref())),
                None if large => eigenvalues(ac.as_ref()),
                None => None,
            },
            closed_loop_norm: fro(ac.as_ref()),
        };
        let (delta, schur) = if large {
            if done {
                return finish(None);
            }
            match lyapunov_sign(ac.as_ref(), r.as_ref()) {
                Some(delta) => (delta, None),
                // the sign iteration fails only if A − SX is not stable
                None => return finish(None),
            }
        } else {
            let schur = real_schur(ac.as_ref());
            match schur {
                Some(sch) if !done => (lyapunov_with_schur(&sch, r.as_ref()).0, Some(sch)),
                _ => return finish(schur.as_ref()),
            }
        };
        let mut xn = &*x + &delta;
        symmetrise(&mut xn);
        let (rn, reln) = care_residual(a, s, q, xn.as_ref(), d);
        if reln.is_nan() || reln >= rel {
            // rejected: x and its closed loop stay
            return finish(schur.as_ref());
        }
        let gain = rel / reln;
        *x = xn;
        r = rn;
        rel = reln;
        steps += 1;
        if gain < 2.0 && rel <= RESIDUAL_TOL {
            // rounding level reached: keep this step, stop after its Schur
            // form (above the bar a slow step is the pre-quadratic phase of
            // a rescue from a poor candidate: go on)
            stagnated = true;
        }
    }
}

/// Solves `A_cᵀΔ + ΔA_c + R = 0` for a stable `A_c` by the sign function of
/// `[[A_cᵀ, R], [0, −A_c]]` (Roberts' coupled iteration: with `F = A_cᵀ`,
/// `F ← (F/c + cF⁻¹)/2`, `G ← (G/c + cF⁻¹GF⁻ᵀ)/2` from `G = R`; `F → −I` and
/// `G → 2Δ`), determinant scaling `c = |det F|^{1/n}` until the relative
/// step drops below 10⁻², stopping as the Hamiltonian sign iteration does.
/// (Frobenius-norm scaling was tried on CAREX example 20: 44 iterations
/// instead of 30.)
/// Each step is one blocked LU inverse and two products (~6n³ flops, all in
/// faer's kernels). Returns `None` for a singular or non-converging
/// iteration (`A_c` not stable).
pub(crate) fn lyapunov_sign(ac: MatRef<'_, f64>, r: MatRef<'_, f64>) -> Option<Mat<f64>> {
    let n = ac.nrows();
    let mut f: Vec<f64> = (0..n * n).map(|k| ac[(k / n, k % n)]).collect();
    let mut g = r.to_owned();
    let mut finv = vec![0.0f64; n * n];
    let mut ws = BlockedInverse::new(n);
    let mut scaling = true;
    let mut prev = f64::INFINITY;
    for _ in 0..MAX_SIGN_ITERATIONS {
        finv.copy_from_slice(&f);
        let logdet = invert_blocked(&mut finv, &mut ws)?;
        let c = if scaling {
            (logdet / n as f64).exp()
        } else {
            1.0
        };
        let fi = MatRef::from_column_major_slice(&finv, n, n);
        let fig = mul(fi, g.as_ref());
        let figft = mul(fig.as_ref(), fi.transpose());
        g = Mat::from_fn(n, n, |i, j| 0.5 * (g[(i, j)] / c + c * figft[(i, j)]));
        let (mut step2, mut size2) = (0.0f64, 0.0f64);
        for (fv, &iv) in f.iter_mut().zip(finv.iter()) {
            let next = 0.5 * (*fv / c + c * iv);
            let dv = next - *fv;
            step2 += dv * dv;
            size2 += next * next;
            *fv = next;
        }
        let rel = (step2 / size2).sqrt();
        if !rel.is_finite() {
            return None;
        }
        if rel < 1e-2 {
            scaling = false;
        }
        if rel <= 1e-12 || (rel < 1e-6 && rel >= prev) {
            // F → −I exactly when A_c is stable
            let defect = (0..n).fold(0.0f64, |acc, i| acc.max((f[i + i * n] + 1.0).abs()));
            if defect > 1e-6 {
                return None;
            }
            let mut delta = Mat::from_fn(n, n, |i, j| 0.5 * g[(i, j)]);
            symmetrise(&mut delta);
            return Some(delta);
        }
        prev = if scaling { f64::INFINITY } else { rel };
    }
    None
}

/// Eigenvalues `(re, im)` of a square matrix from faer's real eigenvalue
/// routine (no eigenvectors, `Par::Seq`); `None` if QR does not converge.
fn eigenvalues(m: MatRef<'_, f64>) -> Option<Vec<(f64, f64)>> {
    let n = m.nrows();
    let mut re = Diag::<f64>::zeros(n);
    let mut im = Diag::<f64>::zeros(n);
    let params = <evd::EvdParams as Auto<f64>>::auto();
    let mut buf = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        evd::ComputeEigenvectors::No,
        evd::ComputeEigenvectors::No,
        Par::Seq,
        params.into(),
    ));
    evd::evd_real(
        m,
        re.as_mut(),
        im.as_mut(),
        None,
        None,
        Par::Seq,
        MemStack::new(&mut buf),
        params.into(),
    )
    .ok()?;
    let out: Vec<(f64, f64)> = (0..n).map(|i| (re[i], im[i])).collect();
    out.iter()
        .all(|(x, y)| x.is_finite() && y.is_finite())
        .then_some(out)
}

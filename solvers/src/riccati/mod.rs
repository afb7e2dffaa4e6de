//! Continuous algebraic Riccati equation `AᵀX + XA − XSX + Q = 0`.
//!
//! `S` and `Q` symmetric; `S` may be indefinite (H∞-type problems, where a
//! disturbance term enters `S` with a negative sign; `smc-dsl` states the
//! thesis' forms (3.25)/(4.15) this way). The solver returns the *stabilising*
//! solution (`A − SX` Hurwitz) when one exists, by
//!
//! 1. symplectic balancing of the Hamiltonian `[[A, −S], [−Q, −Aᵀ]]`
//!    ([`balance`]: an exact diagonal rescaling `X̃ = DXD`, powers of 2);
//! 2. a candidate from the matrix sign function of the Hamiltonian (scaled
//!    Newton iteration, [`sign`]), which yields the stable invariant subspace
//!    without computing eigenvalues;
//! 3. Newton–Kleinman refinement of the candidate ([`refine`]), i.e. Newton's
//!    method on the Riccati map, which restores full accuracy and is valid for
//!    indefinite `S`;
//! 4. checks of the refined candidate on the given problem: residual ≤
//!    [`RESIDUAL_TOL`] and closed-loop eigenvalues left of
//!    −[`STABILITY_MARGIN`]·n·ε·‖A − SX‖_F (a bound relative to the closed
//!    loop itself, so it does not depend on how the problem is scaled);
//! 5. if the sign iteration fails (eigenvalues near the imaginary axis stall
//!    it) or its candidate fails the checks, a second candidate from the
//!    ordered real Schur form of the Hamiltonian ([`ordered_schur`]: QR, then
//!    eigenvalue swapping as LAPACK's `dtrexc`), refined and checked the same
//!    way. [`CareSolution::method`] says which one was returned.
//!
//! A status other than [`CareStatus::Stabilising`] therefore means that no
//! candidate passed: imaginary-axis eigenvalues, a failed eigenvalue routine,
//! an ill-conditioned basis, an asymmetric candidate that refinement did not
//! repair, a closed loop that is not (clearly) stable, or a residual above
//! [`RESIDUAL_TOL`].
//!
//! Bad input (shapes, NaN, asymmetric `S`/`Q`) is a [`CareError`].

pub mod balance;
pub mod ordered_schur;
pub mod refine;
mod residual;
pub mod sign;

use crate::lyapunov::{fro, symmetrise, to_faer, to_nalgebra};
use faer::{Mat, MatRef};
use nalgebra::{Complex, DMatrix};

/// Relative residual above which a solution is reported as
/// [`CareStatus::Inaccurate`] (the SPEC §6 bar).
pub const RESIDUAL_TOL: f64 = 1e-10;
/// `|r_nn|/|r_11|` of the basis QR below which the stable subspace is
/// reported as not (numerically) a graph `[I; X]`.
pub const BASIS_RCOND_TOL: f64 = 1e-12;
/// Relative asymmetry `‖X − Xᵀ‖_F/‖X‖_F` of the unsymmetrised candidate above
/// which it is rejected (a symmetric `X` is implied by Hamiltonian structure).
pub const SYMMETRY_TOL: f64 = 1e-6;
/// Relative asymmetry of the input `S`, `Q` tolerated (and removed by
/// symmetrising); above it the input is an error.
pub const INPUT_SYMMETRY_TOL: f64 = 1e-10;

/// Bad input to the CARE solvers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CareError {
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
    /// Sizes disagree.
    #[error("matrix {name} has {got} rows, expected {expected}")]
    DimensionMismatch {
        /// Which argument.
        name: &'static str,
        /// Rows expected (the order of `A`).
        expected: usize,
        /// Rows given.
        got: usize,
    },
    /// The problem has order 0.
    #[error("empty problem (n = 0)")]
    Empty,
    /// An entry is NaN or infinite.
    #[error("matrix {name} has a non-finite entry")]
    NonFinite {
        /// Which argument.
        name: &'static str,
    },
    /// `S` or `Q` is not symmetric (relative asymmetry above
    /// [`INPUT_SYMMETRY_TOL`]).
    #[error("matrix {name} is not symmetric (relative asymmetry {asymmetry:e})")]
    NotSymmetric {
        /// Which argument.
        name: &'static str,
        /// `‖M − Mᵀ‖_F / ‖M‖_F`.
        asymmetry: f64,
    },
    /// A scalar parameter is out of range (e.g. `r ≤ 0`, `ρ ≤ 0`).
    #[error("parameter {name} = {value} is out of range ({why})")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The requirement.
        why: &'static str,
    },
}

/// Numerical outcome of a CARE solve.
///
/// Every status but [`CareStatus::Stabilising`] means that no candidate
/// passed the checks; when there was a candidate, the status names the first
/// check (in the order of the variants below) that the best one — the one
/// with the smallest residual — failed, and it is returned with its
/// diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CareStatus {
    /// `x` is the stabilising solution: residual ≤ [`RESIDUAL_TOL`] and every
    /// eigenvalue of `A − SX` has real part < −[`STABILITY_MARGIN`]·n·ε·‖A −
    /// SX‖_F (of the balanced closed loop, see [`balance`]).
    Stabilising,
    /// The Hamiltonian has eigenvalues on (or numerically on) the imaginary
    /// axis: the sign iteration hit a singular iterate or did not converge,
    /// and the ordered Schur form found an eigenvalue within `2n·ε·‖H‖_F` of
    /// the axis or not `n` eigenvalues on each side. No stabilising solution
    /// exists; `x` is all NaN.
    ImaginaryAxisEigenvalues {
        /// Sign iterations run.
        iterations: usize,
    },
    /// A QR iteration did not converge: for the Hamiltonian (Schur method;
    /// `x` is all NaN) or for the closed loop `A − SX` (its eigenvalues are
    /// then unknown and `closed_loop_eigenvalues` is empty).
    EigenvaluesFailed,
    /// Reordering the Hamiltonian's Schur form was rejected: a stable and an
    /// unstable eigenvalue are too close to be separated stably. `x` is all
    /// NaN.
    ReorderFailed,
    /// The stable invariant subspace is (nearly) not a graph `[I; X]`
    /// (`U₁₁` singular): no stabilising solution, or one of huge norm.
    IllConditionedBasis {
        /// Reciprocal condition estimate of the basis.
        rcond: f64,
    },
    /// The candidate before symmetrisation was far from symmetric and
    /// refinement did not repair it.
    NotSymmetric {
        /// `‖X − Xᵀ‖_F / ‖X‖_F` before symmetrisation.
        asymmetry: f64,
    },
    /// `A − SX` has an eigenvalue with real part ≥ −tol, tol =
    /// [`STABILITY_MARGIN`]·n·ε·‖A − SX‖_F: an eigenvalue on or numerically on
    /// the imaginary axis, or an unstable one.
    NotStabilising {
        /// Largest real part of the closed-loop eigenvalues.
        max_real: f64,
    },
    /// Everything else passed but the residual exceeds [`RESIDUAL_TOL`].
    Inaccurate {
        /// The relative residual.
        residual: f64,
    },
}

impl CareStatus {
    /// True only for [`CareStatus::Stabilising`].
    pub fn is_stabilising(&self) -> bool {
        matches!(self, CareStatus::Stabilising)
    }
}

/// Which computation produced the returned candidate (before Newton–Kleinman
/// refinement, which every candidate gets).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CareMethod {
    /// Matrix sign function of the Hamiltonian ([`sign`]), the default.
    SignFunction,
    /// Ordered real Schur form of the Hamiltonian ([`ordered_schur`]), tried
    /// when the sign iteration fails or its candidate fails a check.
    OrderedSchur,
}

/// Multiple of `n·ε·‖A − SX‖_F` that the largest real part of the closed-loop
/// eigenvalues must stay below zero: QR computes the eigenvalues of a matrix
/// `M` to within about `n·ε·‖M‖_F` (times their condition), so a smaller
/// margin would accept rounding noise around an eigenvalue on the axis. The
/// bound scales with `A − SX` itself, so it is invariant under scaling of
/// the problem (CAREX example 14 has a closed-loop pair at −5·10⁻¹³ ± i with
/// ‖A − SX‖_F = 4.5: 12× above this bound).
pub const STABILITY_MARGIN: f64 = 10.0;

/// Result of a CARE solve: the candidate, how good it is, and diagnostics.
#[derive(Debug, Clone)]
pub struct CareSolution {
    /// Judgement of the result; read it before using `x`.
    pub status: CareStatus,
    /// The (symmetrised, refined) solution candidate.
    pub x: DMatrix<f64>,
    /// `‖AᵀX+XA−XSX+Q‖_F / (‖AᵀX‖_F+‖XA‖_F+‖XSX‖_F+‖Q‖_F)` for the given
    /// (unbalanced) problem.
    pub residual: f64,
    /// Eigenvalues of `A − SX` (empty when no candidate exists or QR failed).
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
    /// Which method produced the candidate.
    pub method: CareMethod,
    /// Sign-function iterations used.
    pub sign_iterations: usize,
    /// Newton–Kleinman steps accepted.
    pub refinement_steps: usize,
    /// Reciprocal condition estimate of the invariant-subspace basis.
    pub basis_rcond: f64,
    /// Relative asymmetry of the candidate before symmetrisation.
    pub asymmetry: f64,
    /// Whether the problem was rescaled by symplectic balancing ([`balance`]).
    pub balanced: bool,
}

/// Solves `AᵀX + XA − XSX + Q = 0` for the stabilising `X`.
///
/// `A`, `S`, `Q` are n×n; `S`, `Q` symmetric (tiny asymmetry is removed).
/// Errors are for malformed input only; every numerical outcome, including
/// "no stabilising solution", comes back as [`CareSolution::status`].
///
/// The problem is balanced ([`balance`]); the sign function gives a first
/// candidate; if it fails, or its refined candidate does not pass the
/// checks, the ordered Schur method gives a second. Each candidate is
/// symmetrised, refined by Newton–Kleinman and then judged on the given
/// problem: residual, and stability of `A − SX` relative to its own norm.
pub fn solve_care(
    a: &DMatrix<f64>,
    s: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<CareSolution, CareError> {
    let n = a.nrows();
    check_square("A", a)?;
    if n == 0 {
        return Err(CareError::Empty);
    }
    let sf = checked_symmetric("S", s, n)?;
    let qf = checked_symmetric("Q", q, n)?;
    let af = to_faer(a);
    let bal = balance::balance(af.as_ref(), sf.as_ref(), qf.as_ref());
    let scaled = Problem {
        a: bal.a.as_ref(),
        s: bal.s.as_ref(),
        q: bal.q.as_ref(),
    };
    let d = bal.d.as_deref();
    let (first, sign_iterations) = match sign::stable_subspace(scaled.a, scaled.s, scaled.q) {
        sign::SignOutcome::Basis {
            x,
            rcond,
            iterations,
        } => (
            Some(judge(&scaled, d, x, rcond, CareMethod::SignFunction)),
            iterations,
        ),
        sign::SignOutcome::Failed { iterations } => (None, iterations),
    };
    let finish = |j: Judged| -> CareSolution {
        CareSolution {
            status: j.status,
            x: to_nalgebra(j.x.as_ref()),
            residual: j.residual,
            closed_loop_eigenvalues: j.eigenvalues,
            method: j.method,
            sign_iterations,
            refinement_steps: j.steps,
            basis_rcond: j.rcond,
            asymmetry: j.asymmetry,
            balanced: d.is_some(),
        }
    };
    let first = match first {
        Some(j) if j.status.is_stabilising() => return Ok(finish(j)),
        other => other,
    };
    let second = match ordered_schur::stable_subspace(scaled.a, scaled.s, scaled.q) {
        ordered_schur::SchurOutcome::Basis { x, rcond } => {
            Ok(judge(&scaled, d, x, rcond, CareMethod::OrderedSchur))
        }
        ordered_schur::SchurOutcome::ImaginaryAxis => Err(CareStatus::ImaginaryAxisEigenvalues {
            iterations: sign_iterations,
        }),
        ordered_schur::SchurOutcome::SchurFailed => Err(CareStatus::EigenvaluesFailed),
        ordered_schur::SchurOutcome::ReorderFailed => Err(CareStatus::ReorderFailed),
    };
    let best = match (first, second) {
        (_, Ok(j)) if j.status.is_stabilising() => j,
        (Some(f), Ok(s)) => {
            // neither passed: report the candidate closer to solving the equation
            if s.residual < f.residual || f.residual.is_nan() {
                s
            } else {
                f
            }
        }
        (Some(f), Err(_)) => f,
        (None, Ok(s)) => s,
        (None, Err(status)) => {
            return Ok(CareSolution {
                status,
                x: DMatrix::from_element(n, n, f64::NAN),
                residual: f64::NAN,
                closed_loop_eigenvalues: Vec::new(),
                method: CareMethod::OrderedSchur,
                sign_iterations,
                refinement_steps: 0,
                basis_rcond: f64::NAN,
                asymmetry: f64::NAN,
                balanced: d.is_some(),
            })
        }
    };
    Ok(finish(best))
}

/// `(A, S, Q)` as faer views.
struct Problem<'a> {
    a: MatRef<'a, f64>,
    s: MatRef<'a, f64>,
    q: MatRef<'a, f64>,
}

/// A candidate after refinement and checks.
struct Judged {
    status: CareStatus,
    /// In the coordinates of the given problem.
    x: Mat<f64>,
    residual: f64,
    eigenvalues: Vec<Complex<f64>>,
    method: CareMethod,
    steps: usize,
    rcond: f64,
    asymmetry: f64,
}

/// Symmetrises, refines and judges a candidate `x` of the balanced problem
/// (`d` its scaling). Newton–Kleinman runs on the balanced matrices and
/// measures the given problem's residual (the one reported); its last Schur
/// form of the balanced closed loop `D⁻¹(A − SX)D` gives the closed-loop
/// eigenvalues and the norm their accuracy refers to.
fn judge(
    scaled: &Problem<'_>,
    d: Option<&[f64]>,
    mut x: Mat<f64>,
    rcond: f64,
    method: CareMethod,
) -> Judged {
    let n = x.nrows();
    let unscaled = |x: &Mat<f64>| match d {
        Some(d) => balance::unscale(x.as_ref(), d),
        None => x.clone(),
    };
    let asymmetry = {
        let xu = unscaled(&x);
        let xnorm = fro(xu.as_ref());
        if xnorm > 0.0 {
            fro((&xu - xu.transpose()).as_ref()) / xnorm
        } else {
            0.0
        }
    };
    symmetrise(&mut x);
    if !x.is_all_finite() {
        return Judged {
            status: CareStatus::IllConditionedBasis { rcond },
            x: Mat::from_fn(n, n, |_, _| f64::NAN),
            residual: f64::NAN,
            eigenvalues: Vec::new(),
            method,
            steps: 0,
            rcond,
            asymmetry,
        };
    }
    let poor = !(asymmetry <= SYMMETRY_TOL && rcond >= BASIS_RCOND_TOL);
    let max_steps = if poor {
        refine::MAX_RESCUE_STEPS
    } else {
        refine::MAX_REFINEMENT_STEPS
    };
    let refined = refine::newton_kleinman(scaled.a, scaled.s, scaled.q, &mut x, max_steps, d);
    let residual = refined.residual;
    let ac_norm = refined.closed_loop_norm;
    let eigenvalues: Vec<Complex<f64>> = refined
        .eigenvalues
        .unwrap_or_default()
        .into_iter()
        .map(|(re, im)| Complex::new(re, im))
        .collect();
    let x = unscaled(&x);
    let max_real = eigenvalues
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let stab_tol = STABILITY_MARGIN * n as f64 * f64::EPSILON * ac_norm;
    let accurate = residual <= RESIDUAL_TOL;
    let status = if eigenvalues.is_empty() {
        CareStatus::EigenvaluesFailed
    } else if max_real < -stab_tol && accurate {
        CareStatus::Stabilising
    } else if rcond < BASIS_RCOND_TOL {
        CareStatus::IllConditionedBasis { rcond }
    } else if asymmetry > SYMMETRY_TOL {
        CareStatus::NotSymmetric { asymmetry }
    } else if max_real >= -stab_tol {
        CareStatus::NotStabilising { max_real }
    } else {
        CareStatus::Inaccurate { residual }
    };
    Judged {
        status,
        x,
        residual,
        eigenvalues,
        method,
        steps: refined.steps,
        rcond,
        asymmetry,
    }
}

fn check_square(name: &'static str, m: &DMatrix<f64>) -> Result<(), CareError> {
    if m.nrows() != m.ncols() {
        return Err(CareError::NotSquare {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(CareError::NonFinite { name });
    }
    Ok(())
}

/// Validates an n×n symmetric input and returns it symmetrised, in faer.
fn checked_symmetric(
    name: &'static str,
    m: &DMatrix<f64>,
    n: usize,
) -> Result<Mat<f64>, CareError> {
    check_square(name, m)?;
    if m.nrows() != n {
        return Err(CareError::DimensionMismatch {
            name,
            expected: n,
            got: m.nrows(),
        });
    }
    let norm = m.norm();
    let asymmetry = if norm > 0.0 {
        (m - m.transpose()).norm() / norm
    } else {
        0.0
    };
    if asymmetry > INPUT_SYMMETRY_TOL {
        return Err(CareError::NotSymmetric { name, asymmetry });
    }
    let mut f = to_faer(m);
    symmetrise(&mut f);
    Ok(f)
}

//! Continuous algebraic Riccati equation `AᵀX + XA − XSX + Q = 0`.
//!
//! `S` and `Q` symmetric; `S` may be indefinite (the H∞ forms of thesis
//! chapters 3 and 4, see [`thesis`]). The solver returns the *stabilising*
//! solution (`A − SX` Hurwitz) when one exists, by
//!
//! 1. the matrix sign function of the Hamiltonian `[[A, −S], [−Q, −Aᵀ]]`
//!    (scaled Newton iteration, [`sign`]), which yields the stable invariant
//!    subspace without computing eigenvalues or reordering a Schur form
//!    (faer 0.24 has no eigenvalue reordering), then
//! 2. Newton–Kleinman refinement ([`refine`]), i.e. Newton's method on the
//!    Riccati map, which restores full accuracy and is valid for indefinite
//!    `S`, then
//! 3. checks that turn numerical trouble into a [`CareStatus`]: imaginary-axis
//!    eigenvalues (sign iteration singular or not converging), an
//!    ill-conditioned basis, an asymmetric candidate, a closed loop that is not
//!    (clearly) stable, or a residual above [`RESIDUAL_TOL`].
//!
//! Bad input (shapes, NaN, asymmetric `S`/`Q`) is a [`CareError`].

pub mod refine;
mod residual;
pub mod sign;
pub mod thesis;

use crate::lyapunov::{fro, mul, schur, symmetrise, to_faer, to_nalgebra};
use faer::Mat;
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CareStatus {
    /// `x` is the stabilising solution, residual ≤ [`RESIDUAL_TOL`].
    Stabilising,
    /// The sign iteration hit a singular iterate or did not converge: the
    /// Hamiltonian has eigenvalues on (or numerically on) the imaginary axis,
    /// so no stabilising solution exists. `x` is all NaN.
    ImaginaryAxisEigenvalues {
        /// Sign iterations run.
        iterations: usize,
    },
    /// The stable invariant subspace is (nearly) not a graph `[I; X]`
    /// (`U₁₁` singular): no stabilising solution, or one of huge norm.
    IllConditionedBasis {
        /// Reciprocal condition estimate of the basis.
        rcond: f64,
    },
    /// The candidate before symmetrisation was far from symmetric.
    NotSymmetric {
        /// `‖X − Xᵀ‖_F / ‖X‖_F` before symmetrisation.
        asymmetry: f64,
    },
    /// `A − SX` has an eigenvalue with real part ≥ −tol (tol =
    /// 10³·ε·(‖A‖_F + ‖S‖_F‖X‖_F)): eigenvalues near the imaginary axis.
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

/// Result of a CARE solve: the candidate, how good it is, and diagnostics.
#[derive(Debug, Clone)]
pub struct CareSolution {
    /// Judgement of the result; read it before using `x`.
    pub status: CareStatus,
    /// The (symmetrised) solution candidate.
    pub x: DMatrix<f64>,
    /// `‖AᵀX+XA−XSX+Q‖_F / (‖AᵀX‖_F+‖XA‖_F+‖XSX‖_F+‖Q‖_F)`.
    pub residual: f64,
    /// Eigenvalues of `A − SX` (empty when no candidate exists).
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
    /// Sign-function iterations used.
    pub sign_iterations: usize,
    /// Newton–Kleinman steps accepted.
    pub refinement_steps: usize,
    /// Reciprocal condition estimate of the invariant-subspace basis.
    pub basis_rcond: f64,
    /// Relative asymmetry of the candidate before symmetrisation.
    pub asymmetry: f64,
}

/// Solves `AᵀX + XA − XSX + Q = 0` for the stabilising `X`.
///
/// `A`, `S`, `Q` are n×n; `S`, `Q` symmetric (tiny asymmetry is removed).
/// Errors are for malformed input only; every numerical outcome, including
/// "no stabilising solution", comes back as [`CareSolution::status`].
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
    let (x0, rcond, sign_iterations) =
        match sign::stable_subspace(af.as_ref(), sf.as_ref(), qf.as_ref()) {
            sign::SignOutcome::Basis {
                x,
                rcond,
                iterations,
            } => (x, rcond, iterations),
            sign::SignOutcome::Failed { iterations } => {
                return Ok(CareSolution {
                    status: CareStatus::ImaginaryAxisEigenvalues { iterations },
                    x: DMatrix::from_element(n, n, f64::NAN),
                    residual: f64::NAN,
                    closed_loop_eigenvalues: Vec::new(),
                    sign_iterations: iterations,
                    refinement_steps: 0,
                    basis_rcond: f64::NAN,
                    asymmetry: f64::NAN,
                })
            }
        };
    let xnorm = fro(x0.as_ref());
    let asymmetry = if xnorm > 0.0 {
        fro((&x0 - x0.transpose()).as_ref()) / xnorm
    } else {
        0.0
    };
    let mut x = x0;
    symmetrise(&mut x);
    let finite = x.is_all_finite();
    let (residual, refinement_steps, closed_loop_eigenvalues) =
        if finite && asymmetry <= SYMMETRY_TOL {
            let refined = refine::newton_kleinman(af.as_ref(), sf.as_ref(), qf.as_ref(), &mut x);
            // refinement ends with the Schur form of A − SX for the final X
            let eigs = refined
                .closed_loop
                .map(|sch| schur_eigenvalues(&sch))
                .unwrap_or_default();
            (refined.residual, refined.steps, eigs)
        } else if finite {
            (f64::NAN, 0, closed_loop_eigs(&af, &sf, &x))
        } else {
            (f64::NAN, 0, Vec::new())
        };
    let max_real = closed_loop_eigenvalues
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let stab_tol = 1e3 * f64::EPSILON * (fro(af.as_ref()) + fro(sf.as_ref()) * fro(x.as_ref()));
    let status = if !finite || rcond < BASIS_RCOND_TOL {
        CareStatus::IllConditionedBasis { rcond }
    } else if asymmetry > SYMMETRY_TOL {
        CareStatus::NotSymmetric { asymmetry }
    } else if closed_loop_eigenvalues.is_empty() || max_real >= -stab_tol {
        CareStatus::NotStabilising { max_real }
    } else if residual.is_nan() || residual > RESIDUAL_TOL {
        CareStatus::Inaccurate { residual }
    } else {
        CareStatus::Stabilising
    };
    Ok(CareSolution {
        status,
        x: to_nalgebra(x.as_ref()),
        residual,
        closed_loop_eigenvalues,
        sign_iterations,
        refinement_steps,
        basis_rcond: rcond,
        asymmetry,
    })
}

/// Eigenvalues of `A − SX` from its real Schur form (empty if QR fails).
fn closed_loop_eigs(a: &Mat<f64>, s: &Mat<f64>, x: &Mat<f64>) -> Vec<Complex<f64>> {
    let ac = a - mul(s.as_ref(), x.as_ref());
    match schur::real_schur(ac.as_ref()) {
        Some(sch) => schur_eigenvalues(&sch),
        None => Vec::new(),
    }
}

/// Eigenvalues read off a real Schur form.
fn schur_eigenvalues(sch: &schur::RealSchur) -> Vec<Complex<f64>> {
    schur::block_eigenvalues(sch.t.as_ref())
        .into_iter()
        .map(|(re, im)| Complex::new(re, im))
        .collect()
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

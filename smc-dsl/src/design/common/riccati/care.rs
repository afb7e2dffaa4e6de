//! The Riccati forms of thesis chapters 3 and 4 as CARE problems for the general solver
//! [`solvers::riccati::solve_care`] (the thesis' scaling lives here, in the design layer; the
//! solver knows nothing of it).
//!
//! Inequality (3.25) (chapter 3, with `Ṗ = 0`, `G = G₁`, `B = B₁`, `r = r₁`,
//! `ρ = ρ₁`, `C = C₁`) and (4.15) (chapter 4, with `G = F`, `C = N`) read
//!
//! ```text
//! ½(PG + GᵀP) − P [BBᵀ/r − CCᵀ/(4ρ²)] P + I ≤ 0 .
//! ```
//!
//! Multiplying by 2 gives the standard form `GᵀP + PG − PSP + Q ≤ 0` with
//!
//! ```text
//! A = G,   S = 2 (BBᵀ/r − CCᵀ/(4ρ²)),   Q = 2 I ,
//! ```
//!
//! and [`solve_thesis_riccati`] solves its boundary, the *equation*, for the
//! stabilising `P`. `S` is indefinite whenever the disturbance term
//! dominates in some direction (the H∞ case), so the general solver is used.
//!
//! `CCᵀ` is state dependent in the thesis (`C₁(x)`, `N(e)`); the printed
//! designs replace it by a constant bound `c̄·I` with `c̄ ≥ λ_max(CCᵀ)`
//! ([`scalar_bound`]). Which bound the thesis used was established by
//! reproducing its printed `P` (see the unit tests in `riccati/care_tests.rs`):
//!
//! * §3.5 Example 1: `C₁ = [[cos x₁₂, sin x₁₂], [sin x₁₁, cos x₁₁]]` has
//!   `C₁C₁ᵀ = [[1, sin(x₁₁+x₁₂)], [·, 1]]`, so `λ_max(C₁C₁ᵀ) ≤ 2`; the text's
//!   "singular value of C₁, which is 2" is this eigenvalue (σ_max² = 2), and
//!   `CCᵀ = 2I` with `r₁ = 0.1` reproduces both printed matrices (ρ₁ = 1.8:
//!   `[[5.4398, 0.65719], [·, 0.262]]`; ρ₁ = 3: `[[2.7095, 0.2889], [·,
//!   0.21183]]`) to every printed digit. Reading "2" as σ_max (`CCᵀ = 4I`)
//!   does not (it gives `P₁₁ ≈ 51.5` for ρ₁ = 1.8).
//! * §4.4: "the singular value of N, which is 1", i.e. `NNᵀ = I`, with
//!   `ρ = 1.2`, `r = 0.1`, reproduces `[[8.9774, 1.1376], [·, 0.32734]]`.
//!
//! In all three the factor 2 on `S` *and* on `Q` is needed: the unscaled
//! reading `S = BBᵀ/r − CCᵀ/(4ρ²)`, `Q = I` gives a different `P`.

use nalgebra::DMatrix;
use solvers::riccati::{solve_care, CareError, CareSolution};

/// `S = 2(BBᵀ/r − CCᵀ/(4ρ²))` and `Q = 2I` of (3.25)/(4.15).
///
/// `b` is n×m, `cct` the n×n symmetric `CCᵀ` (or an upper bound of it in
/// the Loewner order — a larger `CCᵀ` makes the inequality harder, so a bound
/// keeps the design valid for every admissible `C`).
pub fn thesis_terms(
    b: &DMatrix<f64>,
    r: f64,
    rho: f64,
    cct: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), CareError> {
    let n = b.nrows();
    if !(r > 0.0 && r.is_finite()) {
        return Err(CareError::InvalidParameter {
            name: "r",
            value: r,
            why: "r must be positive and finite",
        });
    }
    if !(rho > 0.0 && rho.is_finite()) {
        return Err(CareError::InvalidParameter {
            name: "rho",
            value: rho,
            why: "rho must be positive and finite",
        });
    }
    if b.iter().any(|v| !v.is_finite()) {
        return Err(CareError::NonFinite { name: "B" });
    }
    if cct.nrows() != cct.ncols() {
        return Err(CareError::NotSquare {
            name: "CCᵀ",
            rows: cct.nrows(),
            cols: cct.ncols(),
        });
    }
    if cct.nrows() != n {
        return Err(CareError::DimensionMismatch {
            name: "CCᵀ",
            expected: n,
            got: cct.nrows(),
        });
    }
    if cct.iter().any(|v| !v.is_finite()) {
        return Err(CareError::NonFinite { name: "CCᵀ" });
    }
    let s = (b * b.transpose() / r - cct / (4.0 * rho * rho)) * 2.0;
    let q = DMatrix::identity(n, n) * 2.0;
    Ok((s, q))
}

/// `c̄ I`: the constant bound `CCᵀ ⪯ c̄ I` used by the thesis examples.
pub fn scalar_bound(n: usize, cbar: f64) -> DMatrix<f64> {
    DMatrix::identity(n, n) * cbar
}

/// Solves the equation version of (3.25)/(4.15) for the stabilising `P`:
/// `GᵀP + PG − 2P(BBᵀ/r − CCᵀ/(4ρ²))P + 2I = 0`.
pub fn solve_thesis_riccati(
    g: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: f64,
    rho: f64,
    cct: &DMatrix<f64>,
) -> Result<CareSolution, CareError> {
    if g.nrows() != g.ncols() {
        return Err(CareError::NotSquare {
            name: "G",
            rows: g.nrows(),
            cols: g.ncols(),
        });
    }
    if b.nrows() != g.nrows() {
        return Err(CareError::DimensionMismatch {
            name: "B",
            expected: g.nrows(),
            got: b.nrows(),
        });
    }
    let (s, q) = thesis_terms(b, r, rho, cct)?;
    solve_care(g, &s, &q)
}

//! Independent check of a returned point: eigenvalues of every LMI.
//!
//! Each constraint matrix is re-evaluated from its expression (no packing, no
//! solver data) and decomposed with nalgebra's `SymmetricEigen`. The computed
//! eigenvalues of a symmetric `F` are exact for some `F + E` with
//! `‖E‖₂ ≲ c·n·ε·‖F‖` (backward stability; Weyl's inequality moves each
//! eigenvalue by at most `‖E‖₂`), so a constraint is reported strictly
//! positive definite only when `λ_min` exceeds the bound `8·n·ε·‖F‖_F`.
//! This is a floating-point argument, not interval arithmetic.

use super::LmiProblem;
use nalgebra::{DMatrix, SymmetricEigen};

/// The check of one LMI `F(x) ⪰ margin·I` at the returned point.
#[derive(Clone, Debug)]
pub struct ConstraintCheck {
    /// The constraint's name.
    pub name: String,
    /// The margin that was imposed.
    pub margin: f64,
    /// All eigenvalues of `F(x)`, ascending.
    pub eigenvalues: Vec<f64>,
    /// `λ_min(F(x))`.
    pub min_eig: f64,
    /// Floating-point error bound on the eigenvalues, `8·n·ε·‖F‖_F`.
    pub eig_error_bound: f64,
    /// `λ_min − bound > 0`: `F(x) ≻ 0` holds despite rounding.
    pub strictly_positive: bool,
    /// `λ_min ≥ margin − 1e-7·max(1, ‖F‖_F)`: the imposed margin is met to solver accuracy.
    pub meets_margin: bool,
}

/// Eigenvalue certificate of all LMIs at one point.
#[derive(Clone, Debug)]
pub struct Certificate {
    /// One check per constraint, in the order they were added.
    pub constraints: Vec<ConstraintCheck>,
    /// Smallest `λ_min − margin` over all constraints.
    pub min_slack: f64,
    /// Every constraint strictly positive definite and meeting its margin.
    pub holds: bool,
}

/// Eigenvalues of the symmetric part `(F + Fᵀ)/2` of `f`, ascending, with the
/// floating-point error bound `8·n·ε·‖F‖_F` on each of them (the bound of
/// [`ConstraintCheck::eig_error_bound`], see the module docs).
pub fn sym_eigs(f: &DMatrix<f64>) -> (Vec<f64>, f64) {
    let n = f.nrows();
    let sym = (f + f.transpose()) * 0.5;
    let mut ev: Vec<f64> = SymmetricEigen::new(sym.clone())
        .eigenvalues
        .iter()
        .copied()
        .collect();
    ev.sort_by(f64::total_cmp);
    (ev, 8.0 * n as f64 * f64::EPSILON * sym.norm())
}

/// Checks every constraint of `p` at `x`.
pub(crate) fn certify(p: &LmiProblem, x: &[f64]) -> Certificate {
    let constraints: Vec<ConstraintCheck> = p
        .constraints
        .iter()
        .map(|c| {
            let f = c.expr.eval(x);
            let (eigenvalues, bound) = sym_eigs(&f);
            let min_eig = eigenvalues.first().copied().unwrap_or(f64::INFINITY);
            let finite = min_eig.is_finite() || eigenvalues.is_empty();
            ConstraintCheck {
                name: c.name.clone(),
                margin: c.margin,
                min_eig,
                eig_error_bound: bound,
                strictly_positive: finite && min_eig - bound > 0.0,
                meets_margin: finite && min_eig >= c.margin - 1e-7 * f.norm().max(1.0),
                eigenvalues,
            }
        })
        .collect();
    let min_slack = constraints
        .iter()
        .map(|c| c.min_eig - c.margin)
        .fold(f64::INFINITY, f64::min);
    let holds = constraints
        .iter()
        .all(|c| c.strictly_positive && c.meets_margin);
    Certificate {
        constraints,
        min_slack,
        holds,
    }
}

//! A small LMI layer over clarabel's PSD cone.
//!
//! Build an [`LmiProblem`]: declare symmetric matrix variables ([`SymVar`]) and
//! scalar variables ([`ScalarVar`]), write affine matrix expressions in them
//! ([`MatExpr`]: constants, `L·X·R`, `AᵀX + XA`, `s·M`, sums, transposes, block
//! matrices), impose LMIs `F(x) ⪰ margin·I`, choose a linear objective
//! ([`LinExpr`]: traces, scalars) and [`LmiProblem::solve`].
//!
//! Every LMI becomes one clarabel `PSDTriangleConeT` through the single
//! packing helper [`svec`] (upper triangle, column-major, off-diagonals × √2).
//! The outcome is an [`LmiSolution`] whose [`LmiStatus`] is clarabel's status
//! (infeasibility is a status, never an error or a panic), with clarabel's
//! residuals and an independent [`Certificate`]: the eigenvalues of every
//! constraint matrix re-evaluated from the expressions at the returned point
//! (nalgebra's `SymmetricEigen`, no packing involved), with the margin each one
//! achieves ([`sym_eigs`] is that eigenvalue routine, for callers who check
//! their own matrices the same way).
//!
//! Problem-construction mistakes (shape mismatches, a non-symmetric LMI,
//! non-finite data) are [`LmiError`]s.

mod assemble;
mod certify;
mod expr;
mod solve;

pub use assemble::{smat, svec};
pub use certify::{sym_eigs, Certificate, ConstraintCheck};
pub use expr::{LinExpr, MatExpr, ScalarVar, SymVar};
pub use solve::{LmiSolution, LmiStatus, Residuals, SolveOptions};

/// Errors in building an LMI problem (bad input, not numerical outcomes).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LmiError {
    /// Two shapes that must agree do not.
    #[error("dimension mismatch in {what}: expected {expected:?}, got {got:?}")]
    Dimension {
        /// What was being combined.
        what: &'static str,
        /// The shape required.
        expected: (usize, usize),
        /// The shape supplied.
        got: (usize, usize),
    },
    /// An LMI expression is not symmetric (relative asymmetry given).
    #[error("LMI `{name}` is not symmetric (relative asymmetry {asymmetry:e})")]
    NotSymmetric {
        /// The constraint's name.
        name: String,
        /// `max|F − Fᵀ| / max|F|` over its coefficient matrices.
        asymmetry: f64,
    },
    /// Data contains NaN or infinity.
    #[error("non-finite data in {0}")]
    NonFinite(String),
    /// A scalar parameter is outside its domain (e.g. `r ≤ 0`, `ρ ≤ 0`).
    #[error("invalid parameter {name} = {value}: {why}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The requirement.
        why: &'static str,
    },
    /// Clarabel rejected the assembled data (should not happen for checked input).
    #[error("clarabel rejected the problem: {0}")]
    Solver(String),
}

/// One LMI `F(x) ⪰ margin·I`.
#[derive(Clone, Debug)]
pub(crate) struct Constraint {
    pub(crate) name: String,
    pub(crate) expr: MatExpr,
    pub(crate) margin: f64,
}

/// An LMI problem: variables, constraints `Fₖ(x) ⪰ marginₖ·I`, a linear objective.
#[derive(Clone, Debug, Default)]
pub struct LmiProblem {
    pub(crate) nvars: usize,
    pub(crate) constraints: Vec<Constraint>,
    /// Objective to *minimise* (maximisation is stored negated).
    pub(crate) objective: LinExpr,
    pub(crate) maximise: bool,
}

impl LmiProblem {
    /// An empty feasibility problem.
    pub fn new() -> Self {
        Self::default()
    }

    /// Declares a symmetric `n × n` variable (`n(n+1)/2` scalars).
    pub fn sym_var(&mut self, n: usize) -> SymVar {
        let v = SymVar {
            offset: self.nvars,
            n,
        };
        self.nvars += n * (n + 1) / 2;
        v
    }

    /// Declares a scalar variable.
    pub fn scalar_var(&mut self) -> ScalarVar {
        let v = ScalarVar { index: self.nvars };
        self.nvars += 1;
        v
    }

    /// Number of scalar decision variables.
    pub fn num_vars(&self) -> usize {
        self.nvars
    }

    /// Imposes `expr ⪰ margin·I` (`margin = 0`: non-strict; `margin > 0`: a
    /// quantified strict inequality). The expression must be square and
    /// symmetric up to rounding (relative asymmetry ≤ 1e-10); it is symmetrised.
    pub fn add_lmi(&mut self, name: &str, expr: MatExpr, margin: f64) -> Result<(), LmiError> {
        let (r, c) = expr.shape();
        if r != c {
            return Err(LmiError::Dimension {
                what: "LMI must be square",
                expected: (r, r),
                got: (r, c),
            });
        }
        if !margin.is_finite() {
            return Err(LmiError::NonFinite(format!("margin of `{name}`")));
        }
        let all_finite = std::iter::once(&expr.constant)
            .chain(expr.coeffs.values())
            .all(|m| m.iter().all(|v| v.is_finite()));
        if !all_finite {
            return Err(LmiError::NonFinite(format!("LMI `{name}`")));
        }
        if let Some(k) = expr.coeffs.keys().next_back() {
            if *k >= self.nvars {
                return Err(LmiError::Dimension {
                    what: "variable of another problem",
                    expected: (self.nvars, 0),
                    got: (*k + 1, 0),
                });
            }
        }
        let asymmetry = expr.relative_asymmetry();
        if asymmetry > 1e-10 {
            return Err(LmiError::NotSymmetric {
                name: name.to_string(),
                asymmetry,
            });
        }
        let sym = |m: &nalgebra::DMatrix<f64>| (m + m.transpose()) * 0.5;
        let expr = MatExpr {
            constant: sym(&expr.constant),
            coeffs: expr.coeffs.iter().map(|(k, m)| (*k, sym(m))).collect(),
        };
        self.constraints.push(Constraint {
            name: name.to_string(),
            expr,
            margin,
        });
        Ok(())
    }

    /// Minimise `obj`.
    pub fn minimize(&mut self, obj: LinExpr) {
        self.objective = obj;
        self.maximise = false;
    }

    /// Maximise `obj`.
    pub fn maximize(&mut self, obj: LinExpr) {
        self.objective = obj.scale(-1.0);
        self.maximise = true;
    }
}

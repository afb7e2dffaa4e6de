//! Running clarabel and reporting its outcome.

use super::assemble::{assemble, smat};
use super::certify::{certify, Certificate};
use super::{LmiError, LmiProblem, MatExpr, ScalarVar, SymVar};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus};
use nalgebra::DMatrix;

/// Clarabel's termination status, mirrored so callers need not depend on clarabel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LmiStatus {
    /// Solved to the requested accuracy.
    Solved,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// Certificate of primal infeasibility: no `x` satisfies the LMIs.
    PrimalInfeasible,
    /// Primal infeasible, reduced accuracy.
    AlmostPrimalInfeasible,
    /// Certificate of dual infeasibility: the objective is unbounded.
    DualInfeasible,
    /// Dual infeasible, reduced accuracy.
    AlmostDualInfeasible,
    /// Iteration limit reached.
    MaxIterations,
    /// Time limit reached.
    MaxTime,
    /// Numerical trouble inside the solver.
    NumericalError,
    /// The solver stopped making progress.
    InsufficientProgress,
    /// Not solved (solver did not run), or a status this crate does not know.
    Unsolved,
}

impl From<SolverStatus> for LmiStatus {
    fn from(s: SolverStatus) -> Self {
        match s {
            SolverStatus::Solved => Self::Solved,
            SolverStatus::AlmostSolved => Self::AlmostSolved,
            SolverStatus::PrimalInfeasible => Self::PrimalInfeasible,
            SolverStatus::AlmostPrimalInfeasible => Self::AlmostPrimalInfeasible,
            SolverStatus::DualInfeasible => Self::DualInfeasible,
            SolverStatus::AlmostDualInfeasible => Self::AlmostDualInfeasible,
            SolverStatus::MaxIterations => Self::MaxIterations,
            SolverStatus::MaxTime => Self::MaxTime,
            SolverStatus::NumericalError => Self::NumericalError,
            SolverStatus::InsufficientProgress => Self::InsufficientProgress,
            _ => Self::Unsolved,
        }
    }
}

impl LmiStatus {
    /// `Solved` or `AlmostSolved`: the returned point is meant to be feasible.
    pub fn is_solved(self) -> bool {
        matches!(self, Self::Solved | Self::AlmostSolved)
    }

    /// Any of the (almost) infeasibility certificates: the returned `x` is a
    /// certificate direction, not a candidate point.
    pub fn is_infeasible(self) -> bool {
        matches!(
            self,
            Self::PrimalInfeasible
                | Self::AlmostPrimalInfeasible
                | Self::DualInfeasible
                | Self::AlmostDualInfeasible
        )
    }
}

/// Clarabel's residuals at termination (see clarabel's `DefaultInfo`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residuals {
    /// Relative primal residual `‖Ax + s − b‖`.
    pub primal: f64,
    /// Relative dual residual `‖Aᵀz + q‖`.
    pub dual: f64,
    /// Primal infeasibility residual.
    pub primal_infeasibility: f64,
    /// Dual infeasibility residual.
    pub dual_infeasibility: f64,
    /// Absolute duality gap.
    pub gap_abs: f64,
    /// Relative duality gap.
    pub gap_rel: f64,
}

/// Solver settings exposed by the LMI layer (the rest are clarabel's defaults).
#[derive(Clone, Debug, PartialEq)]
pub struct SolveOptions {
    /// Print clarabel's iteration log.
    pub verbose: bool,
    /// Iteration limit.
    pub max_iter: u32,
    /// Clarabel's `tol_feas`, `tol_gap_abs`, `tol_gap_rel` (all set to this).
    pub tol: f64,
    /// Let clarabel split sparse PSD cones into cliques.
    pub chordal_decomposition: bool,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            verbose: false,
            max_iter: 200,
            tol: 1e-8,
            chordal_decomposition: true,
        }
    }
}

/// The outcome of [`LmiProblem::solve`].
#[derive(Clone, Debug)]
pub struct LmiSolution {
    /// Clarabel's termination status.
    pub status: LmiStatus,
    /// The decision vector (a certificate direction if `status.is_infeasible()`).
    pub x: Vec<f64>,
    /// The objective in the caller's sense (maximised value for `maximize`).
    pub objective: f64,
    /// Clarabel's residuals.
    pub residuals: Residuals,
    /// Dual matrices `Zₖ ⪰ 0`, one per LMI, unpacked from clarabel's `z`.
    pub duals: Vec<DMatrix<f64>>,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Clarabel's solve time in seconds.
    pub solve_time: f64,
    /// Independent eigenvalue check of every LMI at `x` (`None` for infeasibility certificates).
    pub certificate: Option<Certificate>,
}

impl LmiSolution {
    /// Value of a symmetric variable.
    pub fn sym_value(&self, v: SymVar) -> DMatrix<f64> {
        v.value(&self.x)
    }

    /// Value of a scalar variable.
    pub fn scalar_value(&self, v: ScalarVar) -> f64 {
        v.value(&self.x)
    }

    /// Value of an expression.
    pub fn eval(&self, e: &MatExpr) -> DMatrix<f64> {
        e.eval(&self.x)
    }

    /// Solved and every LMI certified strictly positive definite (see [`Certificate::holds`]).
    pub fn is_certified(&self) -> bool {
        self.status.is_solved() && self.certificate.as_ref().is_some_and(|c| c.holds)
    }
}

impl LmiProblem {
    /// Solves the problem with clarabel. Numerical outcomes, including
    /// infeasibility, are reported in [`LmiSolution::status`]; an `Err` means
    /// clarabel refused the data.
    pub fn solve(&self, opts: &SolveOptions) -> Result<LmiSolution, LmiError> {
        crate::lapack::ensure_linked();
        let data = assemble(self);
        let settings = DefaultSettingsBuilder::default()
            .verbose(opts.verbose)
            .max_iter(opts.max_iter)
            .tol_feas(opts.tol)
            .tol_gap_abs(opts.tol)
            .tol_gap_rel(opts.tol)
            .chordal_decomposition_enable(opts.chordal_decomposition)
            .build()
            .map_err(|e| LmiError::Solver(e.to_string()))?;
        let pmat = CscMatrix::<f64>::zeros((self.nvars, self.nvars));
        let mut solver =
            DefaultSolver::new(&pmat, &data.q, &data.a, &data.b, &data.cones, settings)
                .map_err(|e| LmiError::Solver(format!("{e:?}")))?;
        solver.solve();
        let sol = &solver.solution;
        let info = &solver.info;
        let status = LmiStatus::from(sol.status);
        let raw_obj = self.objective.eval(&sol.x);
        let objective = if self.maximise { -raw_obj } else { raw_obj };
        let duals = self
            .constraints
            .iter()
            .zip(&data.offsets)
            .map(|(c, &off)| {
                let n = c.expr.shape().0;
                smat(&sol.z[off..off + n * (n + 1) / 2], n)
            })
            .collect();
        let certificate = (!status.is_infeasible()).then(|| certify(self, &sol.x));
        Ok(LmiSolution {
            status,
            x: sol.x.clone(),
            objective,
            residuals: Residuals {
                primal: info.res_primal,
                dual: info.res_dual,
                primal_infeasibility: info.res_primal_inf,
                dual_infeasibility: info.res_dual_inf,
                gap_abs: info.gap_abs,
                gap_rel: info.gap_rel,
            },
            duals,
            iterations: sol.iterations,
            solve_time: sol.solve_time,
            certificate,
        })
    }
}

//! The thesis' Riccati inequalities (3.25) (chapter 3, `hinf`) and (4.15) (chapter 4,
//! `integral`), stated for the general numerics of `solvers`:
//!
//! * [`care`]: the boundary equation as a CARE problem `GᵀP + PG − PSP + Q = 0` for
//!   [`solvers::riccati::solve_care`], with the scaling that reproduces the printed `P`;
//! * [`lmi`]: the inequality as an LMI in `X = P⁻¹` (one block per point, common `P`) over
//!   [`solvers::lmi::LmiProblem`], and the bisection for the smallest attenuation level ρ.
//!
//! Why here and not in `solvers`: the forms, the factor 2, the `CCᵀ`/`NNᵀ` bounds read off the
//! thesis' examples and the names `r`, `ρ`, `W` are the thesis' design conditions, not numerics.
//! `solvers` keeps only the general algorithms (CARE solver, LMI assembly, solve and
//! eigenvalue certificate); the schemes that impose these conditions (`hinf`, `integral`) and the
//! chapter-3 example use this module.

pub mod care;
#[cfg(test)]
mod care_tests;
pub mod lmi;
#[cfg(test)]
mod lmi_tests;

//! `no_std`, allocation-free blocks that generated sliding-mode controllers call.
//!
//! Everything numeric is generic over [`Real`] (implemented for `f32` and `f64`), so the code
//! generator can emit one law and instantiate it in either precision. The `f32` implementation
//! never calls a double-precision routine: on a Cortex-M4F the FPU is single precision only, and
//! `libm`'s `sinf`/`expf`/`logf`/`fmaf` compute in `f64` internally, which would fall into
//! software floating point (see [`f32_math`]).
//!
//! Modules, one per concept:
//! - [`switching`]: sign, saturation (6.6), Zinober's fractional interpolation (6.3), the new
//!   fractional interpolation (6.7) with δ1 from (6.9), and their equivalent gains (6.5), (6.8).
//! - [`vector`]: the unit vector (3.17) and its smoothed form (3.34) over `[T; N]`.
//! - [`filter`]: first-order low-pass filters discretised exactly (ZOH) for a sample time.
//! - [`integrator`]: discrete integrators for integral sliding surfaces, and the RK4 step of a
//!   reference model inside the controller.
//! - [`table`]: uniform piecewise-linear tables (a design-time solution on a grid).
//! - [`sim`]: an allocation-free fixed-step closed-loop simulator (RK4 sub-steps, ZOH control,
//!   seeded noise, saturation) and online metrics.
//!
//! # For code generators: call the trait, not the inherent method
//!
//! In code over a concrete `f32`/`f64`, `x.signum()`, `x.min(y)`, `x.max(y)`, `x.abs()` resolve
//! to the *inherent* float methods, not to [`Real`]'s: `f32::signum(0.0)` is `1.0` (ours is 0),
//! and `f32::min`/`max` compile to `fminf`/`fmaxf` library calls on the Cortex-M4F. Emit
//! `::smc_runtime::Real::signum(x)` (or [`switching::sign`]) and `::smc_runtime::Real::min(x, y)`.
//! Likewise `x.sin()` on a concrete `f32` needs `std`; `::smc_runtime::Real::sin(x)` does not.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod error;
pub mod f32_math;
pub mod filter;
pub mod integrator;
mod real;
pub mod report;
pub mod sim;
pub mod switching;
pub mod table;
pub mod time;
pub mod vector;

pub use error::ParamError;
pub use real::Real;

//! Frequency-domain analysis: rational transfer functions with a pure delay, frequency response,
//! Nyquist data, phase crossovers, and the worst phase-crossover magnitude over a parameter box.
//!
//! Why: chapter 9 decides whether a smoothed sliding-mode controller can sustain a limit cycle with
//! unmodelled stator and sensor dynamics by comparing the start of −1/N(A) with γ, the largest
//! magnitude of G_d(jω) at its phase crossovers over every admissible parameter value (Theorem 9.1).
//! γ must be an upper bound to make that test a guarantee, so [`worst_crossover`] certifies one by
//! branch-and-bound with interval arithmetic.
//!
//! Conventions: polynomials are stored in ascending powers (`c[0] + c[1] s + …`); a transfer function
//! is a product of rational factors times `e^{−sT}` (the delay is kept apart and evaluated exactly on
//! the imaginary axis, it is never approximated by a Padé fraction). Phase is in degrees, unwrapped.
mod cell_bound;
mod complex;
mod delayed;
mod lower;
mod phase;
mod poly;
mod response;
mod scalar;
mod tf;
mod worst;

pub use complex::Complex;
pub use delayed::{worst_crossover_with_delay, WithDelay};
pub use poly::Poly;
pub use response::{
    frequency_response, log_grid, nyquist, phase_crossovers, worst_crossover_point, Crossover,
    FreqPoint,
};
pub use scalar::Scalar;
pub use tf::{Factor, Tf};
pub use worst::{
    worst_crossover, ParamFamily, WorstCase, WorstCaseOptions, WorstCaseStatus, WorstPoint,
};

/// Bad input to the frequency-domain routines (numerical outcomes are statuses, not errors).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FreqError {
    /// A polynomial with no coefficients or a zero denominator.
    #[error("denominator polynomial is zero")]
    ZeroDenominator,
    /// Feedback or parallel connection where a delay prevents a rational result.
    #[error("a time delay inside a feedback loop or between parallel branches with different delays is not a rational transfer function times a delay")]
    DelayNotRepresentable,
    /// Frequency range not `0 < lo < hi < ∞`, or grid too small.
    #[error("invalid frequency range [{0}, {1}]: need 0 < lo < hi < inf")]
    BadRange(f64, f64),
    /// A parameter box whose dimension differs from the family, or with a non-finite side.
    #[error("parameter box has {got} sides, family expects {want} (all finite)")]
    BadBox {
        /// Sides given.
        got: usize,
        /// Sides expected.
        want: usize,
    },
    /// A non-finite or negative tolerance / zero budget.
    #[error("invalid options: {0}")]
    BadOptions(&'static str),
}

//! Parameter errors of the checked constructors.
//!
//! Only the `try_new` constructors return these; the infallible constructors document what they do
//! with out-of-range parameters instead, so generated `step()` code never has an error path.

use core::fmt;

/// A block parameter outside the range where the block is defined.
///
/// The code generator validates parameters at design time; this type exists for hand-written users
/// of the runtime who construct blocks from run-time values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamError {
    /// The named parameter must be finite and strictly positive.
    NotPositive(&'static str),
    /// The named parameter must be finite (not NaN or ±∞).
    NotFinite(&'static str),
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::NotPositive(name) => {
                write!(f, "parameter `{name}` must be finite and > 0")
            }
            ParamError::NotFinite(name) => write!(f, "parameter `{name}` must be finite"),
        }
    }
}

impl core::error::Error for ParamError {}

/// Checks `x > 0` and finite, naming the parameter on failure.
pub(crate) fn positive<T: crate::Real>(x: T, name: &'static str) -> Result<T, ParamError> {
    if x.is_finite() && x > T::ZERO {
        Ok(x)
    } else {
        Err(ParamError::NotPositive(name))
    }
}

/// Checks that `x` is finite, naming the parameter on failure.
pub(crate) fn finite<T: crate::Real>(x: T, name: &'static str) -> Result<T, ParamError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ParamError::NotFinite(name))
    }
}

//! The number type transfer functions are built from: `f64` for point evaluation, [`Interval`] for
//! sound enclosures over a parameter box. One generic definition of a plant family serves both.
use crate::interval::Interval;
use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// Field operations plus the few functions frequency evaluation needs.
pub trait Scalar:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Embed a constant (for intervals: the point interval, so literal constants are exact).
    fn cst(x: f64) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Square (tighter than `x * x` for intervals).
    fn sqr(self) -> Self;
    /// Integer power (tighter than repeated products for intervals).
    fn powi(self, n: i32) -> Self;
}

impl Scalar for f64 {
    fn cst(x: f64) -> Self {
        x
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn sqr(self) -> Self {
        self * self
    }
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
}

impl Scalar for Interval {
    fn cst(x: f64) -> Self {
        Interval::point(x)
    }
    fn cos(self) -> Self {
        Interval::cos(self)
    }
    fn sin(self) -> Self {
        Interval::sin(self)
    }
    fn sqr(self) -> Self {
        Interval::sqr(self)
    }
    fn powi(self, n: i32) -> Self {
        Interval::powi(self, n)
    }
}

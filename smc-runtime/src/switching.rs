//! Switching functions of a sliding-mode law and their equivalent gains (thesis chapter 6).
//!
//! Sign convention: every switching function here is **odd and has the sign of σ**, like
//! `sign(σ)`; the switching control is `u_s = −k · (switching function)` (6.2), (6.4), (6.6),
//! (6.7). The one exception to "no gain inside" is [`new_fractional`], which takes `k` because the
//! code generator emits the (6.7) term in one call; it returns `+k·(…)`, so `u_s = −new_fractional(…)`.
//!
//! Every function is defined at σ = 0 (value 0) and never returns NaN for finite σ and valid
//! parameters (δ > 0, α > 0): the fractional forms are evaluated as products of bounded factors
//! (`σ/(|σ|+δ) ∈ (−1, 1)` and `(|σ|+δ1)/(|σ|+δ) ∈ [1, δ1/δ]`), never as `σ·σ/(…)²`, which would
//! overflow to ∞/∞ for |σ| ≳ 1e19 (f32) or 1e154 (f64). With invalid parameters (δ = 0 at σ = 0,
//! α ≤ 0) the functions still return a finite value, documented per function. A NaN σ gives NaN
//! (except [`sign`], which gives 0): the generated controller's fault logic, not a switching
//! function, decides what a non-finite measurement means.
//!
//! | function | law | equivalent gain (u_s = −k·gain·sign σ) |
//! |---|---|---|
//! | [`sign`] | (6.2) | 1 |
//! | [`sat`] | (6.6) | [`sat_gain`] = min(\|σ\|/α, 1) |
//! | [`zinober`] | (6.3) | [`zinober_gain`] = f(σ, δ) (6.5) |
//! | [`new_fractional_unit`] | (6.7) | [`new_fractional_gain`] = g(σ, δ, δ1) (6.8) |

use crate::Real;

/// `sign(σ)` with `sign(0) = 0` (and 0 for NaN, a safe output for a non-finite measurement).
#[inline]
pub fn sign<T: Real>(s: T) -> T {
    s.signum()
}

/// Saturation with boundary layer α (6.6): `σ/α` for |σ| < α, `sign(σ)` outside.
///
/// For α ≤ 0 (no boundary layer) this is [`sign`], the α → 0 limit. `σ/α` may overflow to ±∞ for
/// tiny α; the clamp to [−1, 1] makes the result finite regardless. NaN propagates.
#[inline]
pub fn sat<T: Real>(s: T, alpha: T) -> T {
    if alpha > T::ZERO {
        let r = s / alpha;
        if r >= T::ONE {
            T::ONE
        } else if r <= -T::ONE {
            -T::ONE
        } else {
            r
        }
    } else {
        sign(s)
    }
}

/// Zinober's fractional interpolation σ/(|σ| + δ) (6.3).
///
/// Continuous, |value| < 1; its equivalent gain f < 1 everywhere, so the precision bound is not
/// guaranteed (thesis §6.2.3, case 1 bound βδ/ε). Returns 0 at σ = 0 even for δ = 0.
#[inline]
pub fn zinober<T: Real>(s: T, delta: T) -> T {
    let d = s.abs() + delta;
    if d > T::ZERO {
        s / d
    } else {
        T::ZERO
    }
}

/// The new fractional interpolation without the gain: (|σ| + δ1)σ/(|σ| + δ)² (6.7).
///
/// Evaluated as `σ/(|σ|+δ) · (1 + (δ1−δ)/(|σ|+δ))`: both factors are bounded, so the result is
/// finite for every finite σ. Slope at 0 is δ1/δ² (Proposition 6.1 P2, with the gain −k).
/// Returns 0 at σ = 0 even for δ = 0.
#[inline]
pub fn new_fractional_unit<T: Real>(s: T, delta: T, delta1: T) -> T {
    let d = s.abs() + delta;
    if d > T::ZERO {
        (s / d) * (T::ONE + (delta1 - delta) / d)
    } else {
        T::ZERO
    }
}

/// The (6.7) switching term with its gain: `k·(|σ| + δ1)σ/(|σ| + δ)²`, so `u_s = −new_fractional(σ, k, δ, δ1)`.
///
/// With δ1 from [`delta1`] the equivalent gain is ≥ k for |σ| ≥ α (P1), the law is C¹ with slope
/// −kδ1/δ² at 0 (P2), and the gain tends to k as |σ| → ∞ (P3).
#[inline]
pub fn new_fractional<T: Real>(s: T, k: T, delta: T, delta1: T) -> T {
    k * new_fractional_unit(s, delta, delta1)
}

/// δ1 = 2δ + δ²/α (6.9): the choice that makes the equivalent gain of (6.7) exactly k at |σ| = α.
///
/// Written `δ·(2 + δ/α)` so that it does not overflow before the result does.
#[inline]
pub fn delta1<T: Real>(delta: T, alpha: T) -> T {
    delta * (T::TWO + delta / alpha)
}

/// Equivalent gain of the saturation (6.6), `min(|σ|/α, 1)`; 1 for α ≤ 0 and σ ≠ 0.
#[inline]
pub fn sat_gain<T: Real>(s: T, alpha: T) -> T {
    sat(s, alpha).abs()
}

/// Equivalent gain f(σ, δ) = |σ|/(|σ| + δ) of Zinober's interpolation (6.5).
#[inline]
pub fn zinober_gain<T: Real>(s: T, delta: T) -> T {
    zinober(s, delta).abs()
}

/// Equivalent gain g(σ, δ, δ1) = (|σ| + δ1)|σ|/(|σ| + δ)² of the new interpolation (6.8).
#[inline]
pub fn new_fractional_gain<T: Real>(s: T, delta: T, delta1: T) -> T {
    new_fractional_unit(s, delta, delta1).abs()
}

/// A switching function chosen at run time or stored in a generated controller.
///
/// `eval` returns the unit switching function (sign of σ); the law is `u_s = −k·eval(σ)`, which
/// [`Switching::control`] computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Switching<T> {
    /// `sign(σ)` (6.2).
    Sign,
    /// `sat(σ, α)` (6.6).
    Sat {
        /// Boundary-layer width α > 0.
        alpha: T,
    },
    /// Zinober's σ/(|σ| + δ) (6.3).
    Zinober {
        /// Offset δ > 0.
        delta: T,
    },
    /// The new (|σ| + δ1)σ/(|σ| + δ)² (6.7).
    NewFractional {
        /// Offset δ > 0.
        delta: T,
        /// Second offset δ1; (6.9) gives the value that guarantees the precision bound.
        delta1: T,
    },
}

impl<T: Real> Switching<T> {
    /// The signum function.
    pub const fn sign() -> Self {
        Switching::Sign
    }
    /// Saturation with boundary layer α.
    pub const fn sat(alpha: T) -> Self {
        Switching::Sat { alpha }
    }
    /// Zinober's interpolation with offset δ.
    pub const fn zinober(delta: T) -> Self {
        Switching::Zinober { delta }
    }
    /// The new interpolation with explicit δ and δ1.
    pub const fn new_fractional(delta: T, delta1: T) -> Self {
        Switching::NewFractional { delta, delta1 }
    }
    /// The new interpolation for precision bound α, δ1 from (6.9).
    pub fn new_fractional_for_bound(delta: T, alpha: T) -> Self {
        Switching::NewFractional {
            delta,
            delta1: delta1(delta, alpha),
        }
    }

    /// The switching function at σ (odd, sign of σ, 0 at 0).
    #[inline]
    pub fn eval(&self, s: T) -> T {
        match *self {
            Switching::Sign => sign(s),
            Switching::Sat { alpha } => sat(s, alpha),
            Switching::Zinober { delta } => zinober(s, delta),
            Switching::NewFractional { delta, delta1 } => new_fractional_unit(s, delta, delta1),
        }
    }

    /// The equivalent gain (6.5)/(6.8): `|eval(σ)|`, the factor that multiplies k in `k·gain·sign σ`.
    #[inline]
    pub fn equivalent_gain(&self, s: T) -> T {
        self.eval(s).abs()
    }

    /// The switching control `u_s = −k·eval(σ)`.
    #[inline]
    pub fn control(&self, k: T, s: T) -> T {
        -(k * self.eval(s))
    }
}

#[cfg(test)]
mod tests;

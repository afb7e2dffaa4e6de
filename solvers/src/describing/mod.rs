//! Describing functions of odd static nonlinearities and the limit-cycle prediction of chapter 9.
//!
//! Why: a sliding-mode law with a switching function `f(σ)` in a loop with unmodelled dynamics
//! `G_d(s)` oscillates (approximately) at amplitude `A` and frequency `ω` where
//! `G_d(jω) = −1/N(A)`. For an odd single-valued `f`, `N(A)` is real:
//!
//! `N(A) = (1/(πA)) ∫₀^{2π} f(A sin θ) sin θ dθ = (4/(πA)) ∫₀^{π/2} f(A sin θ) sin θ dθ`
//!
//! (quarter-wave symmetry). It is computed by adaptive Gauss–Kronrod quadrature on panels cut at
//! the kinks `θ = asin(x_k/A)` of `f`, so saturation corners do not spoil convergence.
//! The thesis nonlinearities are provided: sign (closed form `4k/(πA)`), saturation, Zinober's
//! `σ/(|σ|+δ)` and the fractional interpolation (6.7)/(9.10) with `δ₁ = 2δ + δ²/α` (6.9).
mod limit;
mod quad;

pub use limit::{
    design_alpha, predict_limit_cycles, theorem_9_1, LimitCycle, LimitCycleOptions, Theorem91,
};

use core::f64::consts::{FRAC_PI_2, PI};

/// Bad parameters (a numerical outcome, e.g. no intersection, is an empty result, not an error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DescribingError {
    /// A gain, width or amplitude that must be positive and finite is not.
    #[error("{0} must be positive and finite, got {1}")]
    NotPositive(&'static str, f64),
    /// The requested margin cannot be met (e.g. δ ≤ 2kγ(1+margin) in [`design_alpha`]).
    #[error("infeasible: {0}")]
    Infeasible(&'static str),
    /// An error from the frequency-domain layer.
    #[error(transparent)]
    Freq(#[from] crate::freq::FreqError),
}

fn positive(name: &'static str, x: f64) -> Result<f64, DescribingError> {
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(DescribingError::NotPositive(name, x))
    }
}

/// An odd (`f(−x) = −f(x)`), single-valued static nonlinearity.
pub trait OddNonlinearity {
    /// `f(x)`.
    fn eval(&self, x: f64) -> f64;
    /// Positive inputs where `f` or its first derivatives jump (quadrature breakpoints).
    fn kinks(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// `k·sign(x)` (with sign 0 = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sign {
    /// Gain k.
    pub k: f64,
}

/// `k·sat(x/δ)`: linear with slope k/δ inside `|x| ≤ δ`, ±k outside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturation {
    /// Gain k.
    pub k: f64,
    /// Boundary-layer width δ.
    pub delta: f64,
}

/// Zinober's fractional smoothing `k·x/(|x| + δ)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Zinober {
    /// Gain k.
    pub k: f64,
    /// Smoothing constant δ.
    pub delta: f64,
}

/// The new fractional interpolation (6.7)/(9.10): `k(|x| + δ₁)x/(|x| + δ)²`, `δ₁ = 2δ + δ²/α`, so the
/// equivalent gain equals k exactly at `|x| = α` (the precision bound) and tends to k at infinity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fractional {
    /// Gain k.
    pub k: f64,
    /// δ.
    pub delta: f64,
    /// Precision bound α.
    pub alpha: f64,
}

impl Sign {
    /// Validated constructor.
    pub fn new(k: f64) -> Result<Self, DescribingError> {
        Ok(Sign {
            k: positive("k", k)?,
        })
    }
    /// Closed form `N(A) = 4k/(πA)`.
    pub fn closed_form(&self, a: f64) -> f64 {
        4.0 * self.k / (PI * a)
    }
}

impl Saturation {
    /// Validated constructor.
    pub fn new(k: f64, delta: f64) -> Result<Self, DescribingError> {
        Ok(Saturation {
            k: positive("k", k)?,
            delta: positive("delta", delta)?,
        })
    }
    /// Closed form: `k/δ` for `A ≤ δ`, else `(2k/(πδ))[asin r + r√(1−r²)]`, `r = δ/A`.
    pub fn closed_form(&self, a: f64) -> f64 {
        let s = self.k / self.delta;
        if a <= self.delta {
            return s;
        }
        let r = self.delta / a;
        2.0 * s / PI * (r.asin() + r * (1.0 - r * r).sqrt())
    }
}

impl Zinober {
    /// Validated constructor.
    pub fn new(k: f64, delta: f64) -> Result<Self, DescribingError> {
        Ok(Zinober {
            k: positive("k", k)?,
            delta: positive("delta", delta)?,
        })
    }
}

impl Fractional {
    /// Validated constructor.
    pub fn new(k: f64, delta: f64, alpha: f64) -> Result<Self, DescribingError> {
        Ok(Fractional {
            k: positive("k", k)?,
            delta: positive("delta", delta)?,
            alpha: positive("alpha", alpha)?,
        })
    }
    /// `δ₁ = 2δ + δ²/α` (6.9).
    pub fn delta1(&self) -> f64 {
        2.0 * self.delta + self.delta * self.delta / self.alpha
    }
    /// `N(0⁺) = kδ₁/δ²`, the slope at the origin.
    pub fn n0(&self) -> f64 {
        self.k * self.delta1() / (self.delta * self.delta)
    }
    /// Start of `−1/N(A)`: `−δα/(k(2α + δ))` (Theorem 9.1).
    pub fn h0(&self) -> f64 {
        -self.delta * self.alpha / (self.k * (2.0 * self.alpha + self.delta))
    }
    /// Three-term small-amplitude expansion of `N(A)` for `A ≤ δ`, error `O(A³)`:
    /// `kδ₁/δ² − 8Ak(2δ₁−δ)/(3πδ³) + 3A²k(3δ₁−2δ)/(4δ⁴)`.
    ///
    /// Note: the thesis' (9.15) prints the second and third coefficients as `2/π` and `1/4`; the
    /// Fourier integrals of the series (9.13), `(1/π)∫|sin θ|³ dθ = 8/(3π)` and
    /// `(1/π)∫sin⁴θ dθ = 3/4` over a period, give `8/(3π)` and `3/4` (the quadrature agrees; see
    /// the tests; the design report shows the printed series beside it,
    /// `smc_dsl::limit_cycle::series_as_printed`). Only the constant term enters Theorem 9.1, so
    /// its conclusion is unaffected.
    pub fn series3(&self, a: f64) -> f64 {
        let (k, d, d1) = (self.k, self.delta, self.delta1());
        k * d1 / (d * d) - 8.0 * a * k * (2.0 * d1 - d) / (3.0 * PI * d.powi(3))
            + 3.0 * a * a * k * (3.0 * d1 - 2.0 * d) / (4.0 * d.powi(4))
    }
}

impl OddNonlinearity for Sign {
    fn eval(&self, x: f64) -> f64 {
        if x > 0.0 {
            self.k
        } else if x < 0.0 {
            -self.k
        } else {
            0.0
        }
    }
}

impl OddNonlinearity for Saturation {
    fn eval(&self, x: f64) -> f64 {
        self.k * (x / self.delta).clamp(-1.0, 1.0)
    }
    fn kinks(&self) -> Vec<f64> {
        vec![self.delta]
    }
}

impl OddNonlinearity for Zinober {
    fn eval(&self, x: f64) -> f64 {
        self.k * x / (x.abs() + self.delta)
    }
}

impl OddNonlinearity for Fractional {
    fn eval(&self, x: f64) -> f64 {
        let d = x.abs() + self.delta;
        self.k * (x.abs() + self.delta1()) * x / (d * d)
    }
}

/// A describing-function value with its quadrature error estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DfValue {
    /// `N(A)`.
    pub n: f64,
    /// Estimated absolute error of `n` (from the Gauss–Kronrod differences).
    pub err: f64,
}

/// `N(A)` of an odd nonlinearity by adaptive quadrature over `[0, π/2]`, cut at the kinks.
/// Relative tolerance about 1e-13 of the integrand scale.
pub fn describing_function<F: OddNonlinearity + ?Sized>(
    f: &F,
    a: f64,
) -> Result<DfValue, DescribingError> {
    let a = positive("amplitude A", a)?;
    let mut cuts = vec![0.0];
    let mut ks: Vec<f64> = f
        .kinks()
        .into_iter()
        .filter(|x| *x > 0.0 && *x < a)
        .collect();
    ks.sort_by(f64::total_cmp);
    cuts.extend(ks.into_iter().map(|x| (x / a).asin()));
    cuts.push(FRAC_PI_2);
    let scale = f.eval(a).abs().max(f64::MIN_POSITIVE);
    let tol = 1e-14 * scale;
    let mut g = |t: f64| f.eval(a * t.sin()) * t.sin();
    let (mut v, mut e) = (0.0, 0.0);
    for w in cuts.windows(2) {
        let (vi, ei) = quad::integrate(&mut g, w[0], w[1], tol);
        v += vi;
        e += ei;
    }
    let c = 4.0 / (PI * a);
    Ok(DfValue {
        n: c * v,
        err: c * e,
    })
}

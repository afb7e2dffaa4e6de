//! Transfer functions `G(s) = Π Nᵢ(s)/Dᵢ(s) · e^{−sT}`.
//!
//! Why factored: a series connection is then exact and free (factors are concatenated, nothing is
//! multiplied out), and interval enclosures over a parameter box stay tight because each factor
//! carries only its own parameters. Feedback and parallel connections multiply out into one factor.
use super::complex::Complex;
use super::poly::Poly;
use super::scalar::Scalar;
use super::FreqError;

/// One rational factor `num(s)/den(s)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Factor<T> {
    /// Numerator.
    pub num: Poly<T>,
    /// Denominator.
    pub den: Poly<T>,
}

/// A product of rational factors times a pure delay `e^{−s·delay}`.
#[derive(Clone, Debug, PartialEq)]
pub struct Tf<T> {
    /// The rational factors (their product is the rational part).
    pub factors: Vec<Factor<T>>,
    /// Pure time delay `T ≥ 0` (seconds); 0 for none.
    pub delay: T,
}

impl<T: Scalar> Tf<T> {
    /// `num/den` (ascending coefficients), no delay. Generic code cannot test an interval for zero,
    /// so the zero-denominator check lives in [`Tf::checked`].
    pub fn new(num: Poly<T>, den: Poly<T>) -> Self {
        Tf {
            factors: vec![Factor { num, den }],
            delay: T::cst(0.0),
        }
    }
    /// From descending coefficient slices, `Tf::from_descending(&[1.0], &[1.0, 1.0])` = 1/(s+1).
    pub fn from_descending(num: &[T], den: &[T]) -> Self {
        Tf::new(Poly::from_descending(num), Poly::from_descending(den))
    }
    /// A constant gain.
    pub fn gain(k: T) -> Self {
        Tf::new(Poly::constant(k), Poly::constant(T::cst(1.0)))
    }
    /// Multiply by `e^{−sT}` (delays add).
    pub fn with_delay(mut self, t: T) -> Self {
        self.delay = self.delay + t;
        self
    }
    /// Series connection `self · o` (exact: factors are concatenated, delays add).
    pub fn series(&self, o: &Tf<T>) -> Self {
        let mut factors = self.factors.clone();
        factors.extend(o.factors.iter().cloned());
        Tf {
            factors,
            delay: self.delay + o.delay,
        }
    }
    /// Numerator of the rational part, multiplied out.
    pub fn num(&self) -> Poly<T> {
        self.factors
            .iter()
            .fold(Poly::constant(T::cst(1.0)), |a, f| a.mul(&f.num))
    }
    /// Denominator of the rational part, multiplied out.
    pub fn den(&self) -> Poly<T> {
        self.factors
            .iter()
            .fold(Poly::constant(T::cst(1.0)), |a, f| a.mul(&f.den))
    }
    /// `G(jω)`: product of the factor values times `cos ωT − j sin ωT` (exact delay).
    pub fn eval_jw(&self, w: T) -> Complex<T> {
        let one = Complex::new(T::cst(1.0), T::cst(0.0));
        let g = self
            .factors
            .iter()
            .fold(one, |acc, f| acc * f.num.eval_jw(w) / f.den.eval_jw(w));
        let wt = w * self.delay;
        g * Complex::new(wt.cos(), -wt.sin())
    }
}

impl Tf<f64> {
    /// Validate: every denominator is nonzero and the delay is finite and non-negative.
    pub fn checked(self) -> Result<Self, FreqError> {
        if self.factors.iter().any(|f| f.den.is_zero()) {
            return Err(FreqError::ZeroDenominator);
        }
        if !(self.delay.is_finite() && self.delay >= 0.0) {
            return Err(FreqError::BadOptions("delay must be finite and >= 0"));
        }
        Ok(self)
    }
    /// Parallel connection `self + o`; both must have the same delay (else the sum is not a
    /// rational function times one delay).
    pub fn parallel(&self, o: &Tf<f64>) -> Result<Self, FreqError> {
        if self.delay != o.delay {
            return Err(FreqError::DelayNotRepresentable);
        }
        let (n1, d1, n2, d2) = (self.num(), self.den(), o.num(), o.den());
        let num = n1.mul(&d2).add(&n2.mul(&d1));
        Ok(Tf::new(num, d1.mul(&d2)).with_delay(self.delay))
    }
    /// Negative feedback `self/(1 + self·h)` (use `h.scale(-1)` style gains for positive feedback).
    /// A delay anywhere in the loop makes the closed loop irrational: error.
    pub fn feedback(&self, h: &Tf<f64>) -> Result<Self, FreqError> {
        if self.delay != 0.0 || h.delay != 0.0 {
            return Err(FreqError::DelayNotRepresentable);
        }
        let (ng, dg, nh, dh) = (self.num(), self.den(), h.num(), h.den());
        let num = ng.mul(&dh);
        let den = dg.mul(&dh).add(&ng.mul(&nh));
        if den.is_zero() {
            return Err(FreqError::ZeroDenominator);
        }
        Ok(Tf::new(num, den))
    }
    /// Multiply by a constant gain.
    pub fn scale(&self, k: f64) -> Self {
        self.series(&Tf::gain(k))
    }
    /// A frequency range `(lo, hi)` that brackets every pole and zero (Cauchy root bounds of each
    /// factor, two decades beyond); `(1e-2, 1e2)` for a constant.
    pub fn default_range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi: f64 = 0.0;
        for f in &self.factors {
            for p in [&f.num, &f.den] {
                if let Some((a, b)) = p.root_bounds() {
                    lo = lo.min(a);
                    hi = hi.max(b);
                }
            }
        }
        if !(lo.is_finite() && hi > 0.0) {
            return (1e-2, 1e2);
        }
        (lo / 100.0, hi * 100.0)
    }
}

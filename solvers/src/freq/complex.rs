//! A minimal complex number over any [`Scalar`], so the same code evaluates G(jω) at a point and
//! encloses it over a box (rectangular complex intervals).
use super::scalar::Scalar;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// `re + j·im`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Complex<T> {
    /// Real part.
    pub re: T,
    /// Imaginary part.
    pub im: T,
}

impl<T: Scalar> Complex<T> {
    /// From parts.
    pub fn new(re: T, im: T) -> Self {
        Complex { re, im }
    }
    /// Complex conjugate.
    pub fn conj(self) -> Self {
        Complex::new(self.re, -self.im)
    }
    /// `|z|²` (uses `sqr` so interval enclosures stay non-negative and tight).
    pub fn norm_sqr(self) -> T {
        self.re.sqr() + self.im.sqr()
    }
    /// Multiply by a real scalar.
    pub fn scale(self, k: T) -> Self {
        Complex::new(self.re * k, self.im * k)
    }
}

impl Complex<f64> {
    /// Modulus `|z|` (overflow-safe `hypot`).
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    /// Argument in radians, in (−π, π].
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }
}

impl<T: Scalar> Add for Complex<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}
impl<T: Scalar> Sub for Complex<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}
impl<T: Scalar> Mul for Complex<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl<T: Scalar> Neg for Complex<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Complex::new(-self.re, -self.im)
    }
}

impl<T: Scalar> Div for Complex<T> {
    type Output = Self;
    /// Quotient `a·conj(b)/|b|²` (for intervals: unbounded parts when `|b|²` may vanish).
    fn div(self, b: Self) -> Self {
        let n = self * b.conj();
        let d = b.norm_sqr();
        Complex::new(n.re / d, n.im / d)
    }
}

//! Real polynomials in ascending powers, generic over [`Scalar`].
use super::complex::Complex;
use super::scalar::Scalar;

/// `c[0] + c[1]·s + … + c[n]·sⁿ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly<T> {
    /// Coefficients, lowest power first.
    pub c: Vec<T>,
}

impl<T: Scalar> Poly<T> {
    /// From ascending coefficients (an empty vector is the zero polynomial).
    pub fn new(c: Vec<T>) -> Self {
        Poly { c }
    }
    /// From descending coefficients, the usual way of writing `s² + 2s + 1` as `[1, 2, 1]`.
    pub fn from_descending(c: &[T]) -> Self {
        Poly {
            c: c.iter().rev().copied().collect(),
        }
    }
    /// The constant polynomial.
    pub fn constant(k: T) -> Self {
        Poly { c: vec![k] }
    }
    /// Degree by storage (`len − 1`; 0 for the empty polynomial). [`Poly::trim`] first if the leading
    /// coefficient may be zero.
    pub fn degree(&self) -> usize {
        self.c.len().saturating_sub(1)
    }
    /// Sum.
    pub fn add(&self, o: &Self) -> Self {
        let n = self.c.len().max(o.c.len());
        let z = T::cst(0.0);
        let c = (0..n)
            .map(|i| *self.c.get(i).unwrap_or(&z) + *o.c.get(i).unwrap_or(&z))
            .collect();
        Poly { c }
    }
    /// Difference.
    pub fn sub(&self, o: &Self) -> Self {
        self.add(&o.scale(T::cst(-1.0)))
    }
    /// Product (convolution of coefficients).
    pub fn mul(&self, o: &Self) -> Self {
        if self.c.is_empty() || o.c.is_empty() {
            return Poly { c: vec![] };
        }
        let mut c = vec![T::cst(0.0); self.c.len() + o.c.len() - 1];
        for (i, a) in self.c.iter().enumerate() {
            for (j, b) in o.c.iter().enumerate() {
                c[i + j] = c[i + j] + *a * *b;
            }
        }
        Poly { c }
    }
    /// Multiply every coefficient by `k`.
    pub fn scale(&self, k: T) -> Self {
        Poly {
            c: self.c.iter().map(|a| *a * k).collect(),
        }
    }
    /// Value at a real argument (Horner).
    pub fn eval(&self, x: T) -> T {
        self.c.iter().rev().fold(T::cst(0.0), |acc, a| acc * x + *a)
    }
    /// Value at `s = jω`, split into even and odd parts:
    /// `Re = Σ c_{2k} (−1)ᵏ ω^{2k}`, `Im = Σ c_{2k+1} (−1)ᵏ ω^{2k+1}`. For an interval `ω ≥ 0`
    /// each power is enclosed tightly (no Horner dependency on ω).
    pub fn eval_jw(&self, w: T) -> Complex<T> {
        let mut re = T::cst(0.0);
        let mut im = T::cst(0.0);
        for (i, a) in self.c.iter().enumerate() {
            let t = *a * w.powi(i as i32);
            match i % 4 {
                0 => re = re + t,
                1 => im = im + t,
                2 => re = re - t,
                _ => im = im - t,
            }
        }
        Complex::new(re, im)
    }
    /// The coefficient-reversed polynomial `sⁿ p(1/s)` (for the high-frequency tail).
    pub fn reversed(&self) -> Self {
        Poly {
            c: self.c.iter().rev().copied().collect(),
        }
    }
}

impl Poly<f64> {
    /// Drop zero leading coefficients so the degree is the true degree.
    pub fn trim(mut self) -> Self {
        while self.c.last() == Some(&0.0) {
            self.c.pop();
        }
        self
    }
    /// Whether every coefficient is zero.
    pub fn is_zero(&self) -> bool {
        self.c.iter().all(|a| *a == 0.0)
    }
    /// Cauchy bounds `(r_min, r_max)` on the moduli of the nonzero roots: every root z ≠ 0 has
    /// `r_min ≤ |z| ≤ r_max`; `None` for a constant polynomial.
    pub fn root_bounds(&self) -> Option<(f64, f64)> {
        let p = self.clone().trim();
        let lead = *p.c.last()?;
        if p.c.len() < 2 {
            return None;
        }
        let r_max = 1.0
            + p.c[..p.c.len() - 1]
                .iter()
                .map(|a| (a / lead).abs())
                .fold(0.0, f64::max);
        let k = p.c.iter().position(|a| *a != 0.0)?;
        let q = &p.c[k..];
        let low = q[0];
        let r_min = if q.len() < 2 {
            r_max
        } else {
            1.0 / (1.0 + q[1..].iter().map(|a| (a / low).abs()).fold(0.0, f64::max))
        };
        Some((r_min, r_max))
    }
}

//! A small seeded random generator for sensor noise: xorshift64* and Box–Muller Gaussians.
//!
//! Not cryptographic; chosen because it is 3 lines, allocation-free, reproducible from a `u64`
//! seed on every platform, and passes the statistical tests that matter for noise injection
//! (xorshift64* fails only the low-bit tests of BigCrush, and we use the high 53 bits).

/// xorshift64* (Vigna 2016) with a cached second Box–Muller deviate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator from `seed`; seed 0 (the one fixed point of xorshift) is replaced by a constant.
    pub const fn new(seed: u64) -> Self {
        Rng {
            state: if seed == 0 {
                0x9E37_79B9_7F4A_7C15
            } else {
                seed
            },
            spare: None,
        }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.state;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.state = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in the half-open interval (0, 1] (never 0, so `ln` is finite).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal deviate (mean 0, variance 1) by the Box–Muller transform.
    #[inline]
    pub fn gaussian(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = libm::sqrt(-2.0 * libm::log(self.uniform()));
        let theta = 2.0 * core::f64::consts::PI * self.uniform();
        self.spare = Some(r * libm::sin(theta));
        r * libm::cos(theta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_moments_and_determinism() {
        let mut g = Rng::new(42);
        let n = 200_000;
        let (mut s1, mut s2, mut s4, mut beyond3) = (0.0, 0.0, 0.0, 0u32);
        for _ in 0..n {
            let z = g.gaussian();
            assert!(z.is_finite());
            s1 += z;
            s2 += z * z;
            s4 += z * z * z * z;
            if z.abs() > 3.0 {
                beyond3 += 1;
            }
        }
        let nf = n as f64;
        let mean = s1 / nf;
        let var = s2 / nf - mean * mean;
        // Standard errors: mean 1/√n ≈ 0.0022, variance √(2/n) ≈ 0.0032, kurtosis ≈ 0.011·3.
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
        assert!((s4 / nf - 3.0).abs() < 0.1, "kurtosis {}", s4 / nf);
        // P(|z| > 3) = 0.0027.
        let p = beyond3 as f64 / nf;
        assert!((p - 0.0027).abs() < 0.0006, "{p}");
        let (mut a, mut b) = (Rng::new(7), Rng::new(7));
        for _ in 0..10 {
            assert_eq!(a.gaussian(), b.gaussian());
        }
        assert_ne!(Rng::new(7).next_u64(), Rng::new(8).next_u64());
        assert_ne!(Rng::new(0).next_u64(), 0);
    }

    #[test]
    fn uniform_range() {
        let mut g = Rng::new(1);
        let mut sum = 0.0;
        for _ in 0..100_000 {
            let u = g.uniform();
            assert!(u > 0.0 && u <= 1.0);
            sum += u;
        }
        assert!((sum / 100_000.0 - 0.5).abs() < 0.005);
    }
}

//! First-order low-pass filters, discretised exactly for a sample time.
//!
//! Continuous model: `τ·ẏ + y = γ·u` (DC gain γ, time constant τ, positive sign convention: a
//! positive step in u drives y towards +γ·u).
//!
//! Discretisation: exact under a zero-order hold on the input (u constant between samples), i.e.
//! the filter's samples equal the continuous filter's response at `t = k·Ts` exactly, up to
//! rounding:
//!
//! `y[k+1] = a·y[k] + (1 − a)·γ·u[k]`, with `a = e^{−Ts/τ}`.
//!
//! `a` and `b = (1 − a)·γ` are computed once at construction (`1 − a` as `−expm1(−Ts/τ)`, so that
//! `b` keeps full relative precision when Ts ≪ τ). Coefficients are kept apart from the state
//! (idsp's `SplitProcess` style): one [`LowPass`] can drive many states, the state is a plain `T`
//! the generated controller stores, and `step(&self, &mut state, u)` has no hidden mutation.

use crate::error::{finite, positive};
use crate::{ParamError, Real};

/// Coefficients of `y[k+1] = a·y[k] + b·u[k]` for `τ·ẏ + y = γ·u` under ZOH.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass<T> {
    a: T,
    b: T,
}

impl<T: Real> LowPass<T> {
    /// Exact ZOH discretisation of `τ·ẏ + y = γ·u` for sample time `ts`.
    ///
    /// Degenerate parameters are given a defined meaning instead of an error, so generated code has
    /// no error path: `τ ≤ 0` or non-finite (no lag) gives `a = 0`, `b = γ` (the output is the
    /// previous input times γ); `ts ≤ 0` gives `a = 1`, `b = 0` (time does not advance: hold).
    /// Use [`LowPass::try_new`] to reject them instead.
    pub fn new(tau: T, gain: T, ts: T) -> Self {
        if ts.is_nan() || ts <= T::ZERO {
            return LowPass {
                a: T::ONE,
                b: T::ZERO,
            };
        }
        if !tau.is_finite() || tau <= T::ZERO {
            return LowPass {
                a: T::ZERO,
                b: gain,
            };
        }
        let x = -(ts / tau);
        LowPass {
            a: x.exp(),
            b: -(x.exp_m1()) * gain,
        }
    }

    /// [`LowPass::new`] that rejects `τ`, `ts` not finite and positive, and non-finite `γ`.
    pub fn try_new(tau: T, gain: T, ts: T) -> Result<Self, ParamError> {
        positive(tau, "tau")?;
        positive(ts, "ts")?;
        finite(gain, "gain")?;
        Ok(Self::new(tau, gain, ts))
    }

    /// A filter from already computed coefficients (for code generators that fold them at
    /// design time): `y[k+1] = a·y[k] + b·u[k]`. Stable for |a| < 1.
    pub const fn from_coefficients(a: T, b: T) -> Self {
        LowPass { a, b }
    }

    /// The pole `a = e^{−Ts/τ}`.
    pub fn a(&self) -> T {
        self.a
    }

    /// The input coefficient `b = (1 − a)·γ`.
    pub fn b(&self) -> T {
        self.b
    }

    /// The next state `a·y + b·u`, without storing it (for a state a caller keeps elsewhere).
    #[inline]
    pub fn next(&self, y: T, u: T) -> T {
        self.a * y + self.b * u
    }

    /// One sample: `state ← a·state + b·u`, returns the new state `y[k+1]`.
    ///
    /// The output therefore depends on inputs up to `u[k]` only (one-sample delay, as the exact ZOH
    /// solution has). Start `state` at the initial output `y[0]` (0, or `γ·u[0]` to start in
    /// steady state).
    #[inline]
    pub fn step(&self, state: &mut T, u: T) -> T {
        *state = self.next(*state, u);
        *state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Step response equals γ(1 − e^{−t/τ}) at the samples, to rounding, over many time constants.
    #[test]
    fn step_response_is_exact_at_samples() {
        let (tau, gain, ts) = (0.05f64, 2.5, 0.02);
        let f = LowPass::new(tau, gain, ts);
        let mut y = 0.0;
        for k in 1..=2000 {
            let out = f.step(&mut y, 1.0);
            let t = k as f64 * ts;
            let exact = gain * (1.0 - libm::exp(-t / tau));
            assert!((out - exact).abs() <= 1e-13, "k={k}: {out} vs {exact}");
        }
        assert!((y - gain).abs() < 1e-13);
    }

    /// The same in f32, to f32 rounding, including Ts ≪ τ where 1 − a must not cancel.
    #[test]
    fn f32_coefficients_keep_precision() {
        let f = LowPass::new(10.0f32, 1.0, 1e-4);
        let b_exact = -libm::expm1(-1e-5f64);
        assert!(
            ((f.b() as f64) - b_exact).abs() <= 2e-7 * b_exact,
            "{}",
            f.b()
        );
        let f = LowPass::new(0.1f32, 1.0, 0.01);
        let mut y = 0.0f32;
        for k in 1..=300 {
            let out = f.step(&mut y, 1.0) as f64;
            let exact = 1.0 - libm::exp(-(k as f64) * 0.01 / 0.1);
            assert!((out - exact).abs() <= 2e-6, "k={k}: {out} vs {exact}");
        }
    }

    /// Sign convention: a negative input drives the output negative, and the filter is linear.
    #[test]
    fn sign_convention_and_linearity() {
        let f = LowPass::new(0.3f64, -2.0, 0.01);
        let (mut y1, mut y2) = (0.0, 0.0);
        for _ in 0..10 {
            f.step(&mut y1, 1.0);
            f.step(&mut y2, 3.0);
        }
        assert!(y1 < 0.0, "γ = −2 inverts");
        assert!((y2 - 3.0 * y1).abs() < 1e-14);
    }

    #[test]
    fn degenerate_parameters() {
        let f = LowPass::new(0.0f64, 2.0, 0.01);
        let mut y = 0.0;
        assert_eq!(f.step(&mut y, 1.5), 3.0);
        let hold = LowPass::new(0.1f64, 2.0, 0.0);
        let mut y = 4.0;
        assert_eq!(hold.step(&mut y, 1.0), 4.0);
        assert_eq!(
            LowPass::try_new(-1.0f64, 1.0, 0.01),
            Err(ParamError::NotPositive("tau"))
        );
        assert_eq!(
            LowPass::try_new(1.0f64, f64::NAN, 0.01),
            Err(ParamError::NotFinite("gain"))
        );
        assert!(LowPass::try_new(1.0f32, 1.0, 0.01).is_ok());
        let c = LowPass::from_coefficients(0.5f64, 0.25);
        assert_eq!((c.a(), c.b()), (0.5, 0.25));
    }
}

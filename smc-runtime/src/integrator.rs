//! Discrete integrators for integral sliding surfaces (σ = … + c₀∫e dt).
//!
//! Sign convention: `ẋ = u` (a positive input increases the state).
//!
//! Discretisations, for sample time Ts:
//! - [`Method::ZohExact`] (`x[k+1] = x[k] + Ts·u[k]`): the exact solution when u is held constant
//!   between samples (ZOH). For a pure integrator this *is* forward Euler; the two names are one
//!   method, and forward Euler is what it is usually called.
//! - [`Method::Trapezoidal`] (`x[k] = x[k−1] + Ts·(u[k] + u[k−1])/2`): exact when u is linear
//!   between samples (Tustin); better for integrating a sampled smooth error signal, O(Ts²). Note
//!   the index: after feeding `u[k]` the state is the integral up to `t_k` (it uses the current
//!   sample), whereas the ZOH rule's state is the integral up to `t_{k+1}`. Start it with
//!   `u_prev = u[0]` and feed from `u[1]`, or accept a first-step error of `Ts·(u[0] − u_prev)/2`.
//!
//! [`LeakyIntegrator`] is `ẋ = −λx + u`, exact under ZOH. Both can clamp the state (anti-windup);
//! the clamp is applied after each update, so the state never leaves `[lo, hi]`.
//!
//! Coefficients live in the integrator, state in [`IntegratorState`] (idsp `SplitProcess` style).

use crate::Real;

/// How the integral is discretised (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// `x += Ts·u[k]` — forward Euler, exact for a ZOH input.
    ZohExact,
    /// `x += Ts·(u[k] + u[k−1])/2` — trapezoidal (Tustin); see the module docs for its indexing.
    Trapezoidal,
}

/// State of an integrator: the integral and the previous input (used by the trapezoidal rule).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IntegratorState<T> {
    /// The integral `x[k]`.
    pub x: T,
    /// The input of the previous sample `u[k−1]` (0 before the first sample).
    pub u_prev: T,
}

impl<T: Real> IntegratorState<T> {
    /// State starting at `x0` with no previous input.
    pub const fn new(x0: T) -> Self {
        IntegratorState {
            x: x0,
            u_prev: T::ZERO,
        }
    }
}

/// A clamped integrator `ẋ = u` sampled at Ts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrator<T> {
    ts: T,
    lo: T,
    hi: T,
    method: Method,
}

impl<T: Real> Integrator<T> {
    /// An unclamped integrator with sample time `ts`.
    pub fn new(ts: T, method: Method) -> Self {
        Integrator {
            ts,
            lo: -T::INFINITY,
            hi: T::INFINITY,
            method,
        }
    }

    /// The same integrator with its state clamped to `[lo, hi]` (anti-windup). If `lo > hi` the
    /// bounds are swapped.
    pub fn with_limits(self, lo: T, hi: T) -> Self {
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        Integrator { lo, hi, ..self }
    }

    /// The sample time.
    pub fn ts(&self) -> T {
        self.ts
    }

    /// One sample: updates `state` with input `u[k]` and returns the new integral `x[k+1]`.
    #[inline]
    pub fn step(&self, state: &mut IntegratorState<T>, u: T) -> T {
        let inc = match self.method {
            Method::ZohExact => self.ts * u,
            Method::Trapezoidal => self.ts * T::HALF * (u + state.u_prev),
        };
        state.u_prev = u;
        state.x = clamp(state.x + inc, self.lo, self.hi);
        state.x
    }
}

/// The leaky integrator `ẋ = −λx + u`, exact under ZOH:
/// `x[k+1] = e^{−λTs}·x[k] + (1 − e^{−λTs})/λ · u[k]` (for λ → 0 the coefficient tends to Ts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeakyIntegrator<T> {
    a: T,
    b: T,
    lo: T,
    hi: T,
}

impl<T: Real> LeakyIntegrator<T> {
    /// Leak rate `lambda` ≥ 0 (λ = 0 is the pure integrator), sample time `ts`.
    /// A negative λ is treated as 0.
    pub fn new(lambda: T, ts: T) -> Self {
        let lambda = lambda.max(T::ZERO);
        let x = -(lambda * ts);
        let (a, b) = if lambda > T::ZERO {
            (x.exp(), -(x.exp_m1()) / lambda)
        } else {
            (T::ONE, ts)
        };
        LeakyIntegrator {
            a,
            b,
            lo: -T::INFINITY,
            hi: T::INFINITY,
        }
    }

    /// The same integrator with its state clamped to `[lo, hi]`.
    pub fn with_limits(self, lo: T, hi: T) -> Self {
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        LeakyIntegrator { lo, hi, ..self }
    }

    /// One sample: `x ← clamp(a·x + b·u)`, returns the new state.
    #[inline]
    pub fn step(&self, x: &mut T, u: T) -> T {
        *x = clamp(self.a * *x + self.b * u, self.lo, self.hi);
        *x
    }
}

#[inline]
fn clamp<T: Real>(x: T, lo: T, hi: T) -> T {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zoh_exact_integrates_a_held_input_exactly() {
        let i = Integrator::new(0.02f64, Method::ZohExact);
        let mut s = IntegratorState::default();
        for _ in 0..50 {
            i.step(&mut s, 3.0);
        }
        assert!((s.x - 3.0).abs() < 1e-13);
    }

    /// Trapezoidal is second order on a smooth signal, forward Euler first order.
    #[test]
    fn orders_on_cosine() {
        let err = |method: Method, ts: f64| {
            let i = Integrator::new(ts, method);
            let n = libm::round(1.0 / ts) as usize;
            let mut s = IntegratorState::default();
            let range = match method {
                // ZOH: feeding u[0..n) integrates over [0, n·Ts].
                Method::ZohExact => 0..n,
                // Trapezoid: start from u[0], feeding u[1..=n] integrates over [0, n·Ts].
                Method::Trapezoidal => {
                    s.u_prev = 1.0;
                    1..n + 1
                }
            };
            for k in range {
                i.step(&mut s, libm::cos(k as f64 * ts));
            }
            (s.x - libm::sin(1.0)).abs()
        };
        let e1 = err(Method::ZohExact, 0.01) / err(Method::ZohExact, 0.005);
        let e2 = err(Method::Trapezoidal, 0.01) / err(Method::Trapezoidal, 0.005);
        assert!((e1 - 2.0).abs() < 0.1, "Euler ratio {e1}");
        assert!((e2 - 4.0).abs() < 0.2, "trapezoid ratio {e2}");
    }

    #[test]
    fn clamping_and_sign() {
        let i = Integrator::new(0.1f32, Method::ZohExact).with_limits(1.0, -1.0);
        let mut s = IntegratorState::new(0.0);
        for _ in 0..100 {
            i.step(&mut s, -5.0);
        }
        assert_eq!(
            s.x, -1.0,
            "clamped, and a negative input decreases the state"
        );
        assert_eq!(
            i.step(&mut s, 5.0),
            -0.5,
            "recovers immediately (no windup)"
        );
    }

    #[test]
    fn leaky_matches_exact_solution() {
        let (lambda, ts) = (2.0f64, 0.05);
        let li = LeakyIntegrator::new(lambda, ts);
        let mut x = 1.0;
        for k in 1..=100 {
            li.step(&mut x, 4.0);
            let t = k as f64 * ts;
            // x(t) = e^{−λt} x0 + (1 − e^{−λt}) u/λ.
            let exact = libm::exp(-lambda * t) + (1.0 - libm::exp(-lambda * t)) * 2.0;
            assert!((x - exact).abs() < 1e-13, "{k}: {x} vs {exact}");
        }
        let pure = LeakyIntegrator::new(0.0f64, 0.1);
        let mut x = 0.0;
        pure.step(&mut x, 2.0);
        assert!((x - 0.2).abs() < 1e-16);
    }
}

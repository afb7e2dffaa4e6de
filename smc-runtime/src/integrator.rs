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

/// One classical Runge–Kutta (RK4) step of length `h` for ẋ = f(t, x): a reference model (thesis
/// (2.2), (2.40)) integrated inside the controller, exact to O(h⁴) and needing no measurement.
///
/// `x ← x + h/6·(k1 + 2k2 + 2k3 + k4)` with `k1 = f(t, x)`, `k2 = f(t + h/2, x + h/2·k1)`,
/// `k3 = f(t + h/2, x + h/2·k2)`, `k4 = f(t + h, x + h·k3)`. The coefficients `h`, `h/2` and
/// `h/6` are stored, so a code generator folds them at design time (in f64, then rounded once to
/// the controller's scalar) and the step is the same arithmetic in generated code and in an
/// interpreter that uses [`Rk4::step_slices`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4<T> {
    h: T,
    half: T,
    sixth: T,
}

impl<T: Real> Rk4<T> {
    /// A step of length `h`.
    pub fn new(h: T) -> Self {
        Rk4 {
            h,
            half: h * T::HALF,
            sixth: h / T::from_f64(6.0),
        }
    }

    /// A step from already computed coefficients `h`, `h/2`, `h/6`.
    pub const fn from_coefficients(h: T, half: T, sixth: T) -> Self {
        Rk4 { h, half, sixth }
    }

    /// One step from `x` at `t`; returns x(t + h).
    #[inline]
    pub fn step<const N: usize>(
        &self,
        x: &[T; N],
        t: T,
        mut f: impl FnMut(T, &[T; N]) -> [T; N],
    ) -> [T; N] {
        let axpy = |c: T, k: &[T; N]| -> [T; N] {
            let mut out = *x;
            for (o, ki) in out.iter_mut().zip(k.iter()) {
                *o += c * *ki;
            }
            out
        };
        let k1 = f(t, x);
        let k2 = f(t + self.half, &axpy(self.half, &k1));
        let k3 = f(t + self.half, &axpy(self.half, &k2));
        let k4 = f(t + self.h, &axpy(self.h, &k3));
        let mut next = *x;
        for (((xn, a), (b, c)), d) in next
            .iter_mut()
            .zip(k1.iter())
            .zip(k2.iter().zip(k3.iter()))
            .zip(k4.iter())
        {
            *xn += self.sixth * (*a + T::TWO * *b + T::TWO * *c + *d);
        }
        next
    }

    /// [`step`](Self::step) over slices, for callers whose dimension is only known at run time
    /// (an interpreter): `x` is advanced in place; `work` holds five scratch vectors of `x`'s
    /// length (`k1…k4` and the stage point). The arithmetic is the same as `step`'s, operation
    /// for operation. Returns `false` (and leaves `x` alone) when `work` is too short.
    pub fn step_slices(
        &self,
        x: &mut [T],
        t: T,
        work: [&mut [T]; 5],
        mut f: impl FnMut(T, &[T], &mut [T]),
    ) -> bool {
        let n = x.len();
        let [k1, k2, k3, k4, y] = work;
        let (Some(k1), Some(k2), Some(k3), Some(k4), Some(y)) = (
            k1.get_mut(..n),
            k2.get_mut(..n),
            k3.get_mut(..n),
            k4.get_mut(..n),
            y.get_mut(..n),
        ) else {
            return false;
        };
        let axpy = |y: &mut [T], x: &[T], c: T, k: &[T]| {
            for ((o, xi), ki) in y.iter_mut().zip(x.iter()).zip(k.iter()) {
                *o = *xi;
                *o += c * *ki;
            }
        };
        f(t, x, k1);
        axpy(y, x, self.half, k1);
        f(t + self.half, y, k2);
        axpy(y, x, self.half, k2);
        f(t + self.half, y, k3);
        axpy(y, x, self.h, k3);
        f(t + self.h, y, k4);
        for (((xn, a), (b, c)), d) in x
            .iter_mut()
            .zip(k1.iter())
            .zip(k2.iter().zip(k3.iter()))
            .zip(k4.iter())
        {
            *xn += self.sixth * (*a + T::TWO * *b + T::TWO * *c + *d);
        }
        true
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

    /// RK4 is fourth order, and the slice form is the array form operation for operation.
    #[test]
    fn rk4_order_and_slice_form() {
        let f = |_t: f64, x: &[f64; 2]| [x[1], -x[0] + 0.3 * (1.0 - x[0] * x[0]) * x[1]];
        let run = |h: f64| {
            let r = Rk4::new(h);
            let mut x = [1.0, 0.0];
            let n = libm::round(1.0 / h) as usize;
            for k in 0..n {
                x = r.step(&x, k as f64 * h, f);
            }
            x
        };
        let fine = run(1e-4);
        let e = |h: f64| {
            let x = run(h);
            (x[0] - fine[0]).abs() + (x[1] - fine[1]).abs()
        };
        let ratio = e(0.02) / e(0.01);
        assert!((ratio - 16.0).abs() < 2.0, "RK4 error ratio {ratio}");
        let r = Rk4::<f32>::from_coefficients(0.05, 0.025, 0.05 / 6.0);
        let g = |t: f32, x: &[f32; 3]| [x[1] * t, -x[2] + x[0], 0.5 * x[0] * x[1]];
        let mut a = [0.3f32, -1.2, 2.0];
        let mut b = a;
        let (mut w0, mut w1, mut w2, mut w3, mut w4) =
            ([0f32; 3], [0f32; 3], [0f32; 3], [0f32; 3], [0f32; 3]);
        for k in 0..200 {
            let t = k as f32 * 0.05;
            a = r.step(&a, t, g);
            let ok = r.step_slices(
                &mut b,
                t,
                [&mut w0, &mut w1, &mut w2, &mut w3, &mut w4],
                |t, x, out| {
                    let y = g(t, &[x[0], x[1], x[2]]);
                    out.copy_from_slice(&y);
                },
            );
            assert!(ok);
            assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "sample {k}");
        }
        let mut short = [0f32; 2];
        assert!(!r.step_slices(
            &mut b,
            0.0,
            [&mut short, &mut w1, &mut w2, &mut w3, &mut w4],
            |_, _, _| {}
        ));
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

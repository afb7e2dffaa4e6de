//! The unit-vector control direction (3.17) and its smoothed form (3.34), over `[T; N]`.
//!
//! In the thesis the argument is `Γᵀσ` (3.17): pass that product as `v` ([`transpose_mul`]
//! computes it for a row-major `Γ`). Both functions are defined at `v = 0` (they return 0 there)
//! and never return NaN or ∞ for finite `v`: the norm is computed with a rescaling fallback when
//! the plain sum of squares over- or underflows, so even `[f32::MAX; N]` gives a unit vector.

use crate::Real;

/// Euclidean norm ‖v‖, without spurious overflow or underflow.
///
/// Fast path: `sqrt(Σ vᵢ²)`. If that sum is not a finite normal number although `v ≠ 0`, it is
/// recomputed as `m·sqrt(Σ (vᵢ/m)²)` with `m = maxᵢ |vᵢ|` (LAPACK `nrm2` style).
#[inline]
pub fn norm<T: Real, const N: usize>(v: &[T; N]) -> T {
    let mut ss = T::ZERO;
    for &x in v {
        ss += x * x;
    }
    if ss.is_finite() && ss >= T::MIN_POSITIVE {
        return ss.sqrt();
    }
    let m = max_abs(v);
    if m == T::ZERO || !m.is_finite() {
        return m;
    }
    let mut ss = T::ZERO;
    for &x in v {
        let y = x / m;
        ss += y * y;
    }
    m * ss.sqrt()
}

/// maxᵢ |vᵢ| (0 for N = 0).
#[inline]
fn max_abs<T: Real, const N: usize>(v: &[T; N]) -> T {
    let mut m = T::ZERO;
    for &x in v {
        m = m.max(x.abs());
    }
    m
}

/// The unit vector v/‖v‖ (3.17), and 0 at v = 0 (where the thesis' law is undefined; 0 is the
/// value that keeps the control continuous in the reaching direction and is what a safe output
/// means there).
///
/// For huge or tiny entries the division is done on the rescaled vector v/maxᵢ|vᵢ|, so the result
/// always has norm 1 up to rounding.
#[inline]
pub fn unit<T: Real, const N: usize>(v: &[T; N]) -> [T; N] {
    let m = max_abs(v);
    let mut out = [T::ZERO; N];
    if !m.is_finite() || m <= T::ZERO {
        return out;
    }
    // Rescale only when needed, so the common case costs one norm and N divisions.
    let n = norm(v);
    if n.is_finite() && n >= T::MIN_POSITIVE {
        let inv = T::ONE / n;
        for (o, &x) in out.iter_mut().zip(v) {
            *o = x * inv;
        }
    } else {
        let mut ss = T::ZERO;
        for (o, &x) in out.iter_mut().zip(v) {
            *o = x / m;
            ss += *o * *o;
        }
        let inv = T::ONE / ss.sqrt();
        for o in out.iter_mut() {
            *o *= inv;
        }
    }
    out
}

/// The smoothed unit vector v/(‖v‖ + ε) (3.34).
///
/// ε > 0 is the boundary-layer offset; the thesis uses a decaying `ε·e^{−νt}`, which
/// [`unit_smooth_decaying`] computes. Continuous everywhere, ‖result‖ < 1, and ≈ v/ε near 0 (a
/// linear law of gain 1/ε inside the layer). With ε ≤ 0 it is [`unit()`].
#[inline]
pub fn unit_smooth<T: Real, const N: usize>(v: &[T; N], eps: T) -> [T; N] {
    if eps.is_nan() || eps <= T::ZERO {
        return unit(v);
    }
    let n = norm(v);
    let mut out = [T::ZERO; N];
    let d = n + eps;
    if !d.is_finite() {
        // ‖v‖ = MAX-scale: the offset is negligible, the unit vector is the answer.
        return unit(v);
    }
    for (o, &x) in out.iter_mut().zip(v) {
        *o = x / d;
    }
    out
}

/// (3.34) with the thesis' time-varying offset: v/(‖v‖ + ε·e^{−νt}).
///
/// As t grows the offset decays and the law tends to the unit vector (3.17). Once `ε·e^{−νt}`
/// underflows to 0 the result is exactly [`unit()`], so it stays defined at v = 0.
#[inline]
pub fn unit_smooth_decaying<T: Real, const N: usize>(v: &[T; N], eps: T, nu: T, t: T) -> [T; N] {
    unit_smooth(v, eps * (-(nu * t)).exp())
}

/// `Γᵀσ` for a row-major `Γ ∈ ℝ^{M×N}` (rows `gamma[i]`) and `σ ∈ ℝ^M`: the argument of (3.17).
#[inline]
pub fn transpose_mul<T: Real, const M: usize, const N: usize>(
    gamma: &[[T; N]; M],
    sigma: &[T; M],
) -> [T; N] {
    let mut out = [T::ZERO; N];
    for (row, &s) in gamma.iter().zip(sigma) {
        for (o, &g) in out.iter_mut().zip(row) {
            *o += g * s;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_basic() {
        let u = unit(&[3.0f64, 4.0]);
        assert!((u[0] - 0.6).abs() < 1e-15 && (u[1] - 0.8).abs() < 1e-15);
        assert_eq!(unit(&[0.0f64; 3]), [0.0; 3]);
        assert_eq!(unit::<f64, 0>(&[]), []);
        assert_eq!(norm(&[3.0f32, 4.0]), 5.0);
    }

    #[test]
    fn unit_extremes_have_norm_one() {
        for v in [
            [f64::MAX, f64::MAX, -f64::MAX],
            [1e-310, -1e-310, 5e-324],
            [1e200, 1e-200, 0.0],
        ] {
            let u = unit(&v);
            assert!(u.iter().all(|x| x.is_finite()), "{v:?}");
            assert!((norm(&u) - 1.0).abs() < 1e-15, "{v:?} -> {u:?}");
        }
        let u = unit(&[f32::MAX, f32::MAX]);
        assert!((u[0] - core::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6);
        assert!(
            norm(&[f64::MAX, f64::MAX]).is_infinite(),
            "the true norm overflows"
        );
        assert!((norm(&[1e-300f64, 1e-300]) - 1.414_213_562_373_095e-300).abs() < 1e-314);
    }

    #[test]
    fn smooth_form() {
        let v = [3.0f64, 4.0];
        let u = unit_smooth(&v, 1.0);
        assert!((u[0] - 0.5).abs() < 1e-15 && (u[1] - 4.0 / 6.0).abs() < 1e-15);
        assert_eq!(unit_smooth(&[0.0f64; 2], 0.1), [0.0; 2]);
        // Near 0 it is linear with gain 1/ε.
        let w = unit_smooth(&[1e-9f64, 0.0], 0.1);
        assert!((w[0] - 1e-8).abs() < 1e-15);
        // Huge entries: finite and ≈ unit.
        let h = unit_smooth(&[f64::MAX, f64::MAX], 0.1);
        assert!(h.iter().all(|x| x.is_finite()) && (norm(&h) - 1.0).abs() < 1e-15);
        // ε ≤ 0 is the unit vector.
        assert_eq!(unit_smooth(&v, 0.0), unit(&v));
    }

    #[test]
    fn decaying_offset_tends_to_unit() {
        let v = [0.3f64, -0.4];
        let early = unit_smooth_decaying(&v, 1.0, 2.0, 0.0);
        assert_eq!(early, unit_smooth(&v, 1.0));
        let late = unit_smooth_decaying(&v, 1.0, 2.0, 1e4);
        assert_eq!(late, unit(&v));
        let mid = unit_smooth_decaying(&v, 1.0, 2.0, 1.0);
        assert!(norm(&mid) > norm(&early) && norm(&mid) < 1.0);
    }

    #[test]
    fn gamma_transpose_sigma() {
        let g = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0]];
        assert_eq!(transpose_mul(&g, &[1.0, -1.0]), [-3.0, -3.0, -3.0]);
    }
}

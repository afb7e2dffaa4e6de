//! The classical fourth-order Runge–Kutta step, in place, with no allocation.

/// One RK4 step of `ẋ = f(t, x)` from `t` to `t + h`, updating `x` in place.
///
/// `f(t, x, out)` writes the derivative into `out`. Local error O(h⁵), global O(h⁴) for smooth f;
/// exact for right-hand sides that are polynomial in t of degree ≤ 3 and independent of x
/// (in particular a held input).
#[inline]
pub fn rk4_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N], &mut [f64; N]),
    t: f64,
    x: &mut [f64; N],
    h: f64,
) {
    let mut k1 = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut tmp = [0.0; N];
    f(t, x, &mut k1);
    for i in 0..N {
        tmp[i] = x[i] + 0.5 * h * k1[i];
    }
    f(t + 0.5 * h, &tmp, &mut k2);
    for i in 0..N {
        tmp[i] = x[i] + 0.5 * h * k2[i];
    }
    f(t + 0.5 * h, &tmp, &mut k3);
    for i in 0..N {
        tmp[i] = x[i] + h * k3[i];
    }
    f(t + h, &tmp, &mut k4);
    for i in 0..N {
        x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decay_error(h: f64) -> f64 {
        let mut x = [1.0];
        let n = libm::round(1.0 / h) as usize;
        let mut f = |_t: f64, x: &[f64; 1], out: &mut [f64; 1]| out[0] = -x[0];
        for k in 0..n {
            rk4_step(&mut f, k as f64 * h, &mut x, h);
        }
        (x[0] - libm::exp(-1.0)).abs()
    }

    /// Global error ∝ h⁴ on ẋ = −x: halving h divides the error by ≈ 16.
    #[test]
    fn fourth_order_on_decay() {
        let (e1, e2, e3) = (decay_error(0.1), decay_error(0.05), decay_error(0.025));
        let (r1, r2) = (e1 / e2, e2 / e3);
        assert!(
            (r1 - 16.0).abs() < 0.8 && (r2 - 16.0).abs() < 0.5,
            "ratios {r1} {r2}"
        );
        // Known leading coefficient: the error at t = 1 is ≈ e⁻¹·h⁴/120.
        assert!(
            (e1 / (libm::exp(-1.0) * 1e-4 / 120.0) - 1.0).abs() < 0.1,
            "{e1}"
        );
    }

    /// A cubic in t is integrated exactly.
    #[test]
    fn exact_for_cubic_time_input() {
        let mut x = [0.0];
        let mut f = |t: f64, _x: &[f64; 1], out: &mut [f64; 1]| out[0] = 4.0 * t * t * t;
        rk4_step(&mut f, 0.0, &mut x, 1.5);
        assert!((x[0] - 1.5f64 * 1.5 * 1.5 * 1.5).abs() < 1e-14);
    }
}

//! Adaptive Gauss–Kronrod (7/15) quadrature: the error estimate |K15 − G7| drives bisection.
//!
//! Why this rule: describing-function integrands are smooth between known kinks (panels are cut
//! there by the caller), where GK15 converges fast and gives an honest error estimate.

/// Kronrod nodes (non-negative half; symmetric), QUADPACK `qk15`.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights for `XGK`.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss 7-point weights for the nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One GK15 panel: (Kronrod value, |Kronrod − Gauss|).
fn gk15(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for i in 0..7 {
        let x = h * XGK[i];
        let s = f(c - x) + f(c + x);
        k += WGK[i] * s;
        if i % 2 == 1 {
            g += WG[i / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// ∫ₐᵇ f with absolute tolerance `tol`, by adaptive bisection (depth ≤ 50). Returns the value and
/// the summed error estimate (which may exceed `tol` if the depth limit was hit).
pub fn integrate(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64) {
    fn rec(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> (f64, f64) {
        let (v, e) = gk15(f, a, b);
        if e <= tol || depth >= 50 || !(e.is_finite()) {
            return (v, e);
        }
        let m = 0.5 * (a + b);
        let (v1, e1) = rec(f, a, m, 0.5 * tol, depth + 1);
        let (v2, e2) = rec(f, m, b, 0.5 * tol, depth + 1);
        (v1 + v2, e1 + e2)
    }
    if b <= a {
        return (0.0, 0.0);
    }
    rec(f, a, b, tol, 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_integrates_polynomials_exactly() {
        // K15 is exact to degree 22, G7 to degree 13: moments on [-1, 1].
        for d in 0..=22u32 {
            let exact = if d % 2 == 1 {
                0.0
            } else {
                2.0 / (d + 1) as f64
            };
            let (v, _) = gk15(&mut |x| x.powi(d as i32), -1.0, 1.0);
            assert!((v - exact).abs() < 1e-15, "degree {d}: {v} vs {exact}");
        }
        let (_, e) = gk15(&mut |x| x.powi(12), -1.0, 1.0);
        assert!(e < 1e-15);
    }

    #[test]
    fn adaptive_handles_sqrt_singularity() {
        let (v, e) = integrate(&mut |x: f64| x.sqrt(), 0.0, 1.0, 1e-13);
        assert!((v - 2.0 / 3.0).abs() < 1e-12 && e < 1e-12, "{v} {e}");
    }
}

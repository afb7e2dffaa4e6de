//! Careful hand-written implementations of the §6.4 laws: the baseline the generated
//! controllers are measured against (criterion bench `ch6_step`, example `callgrind_ch6`).
//! Same law, same `Real::sin/cos`, same fault contract as the generated code.

use smc_runtime::Real;

/// Output of one hand-written sample: (u, σ, fault).
pub type Hand<T> = (T, T, bool);

macro_rules! hand {
    ($name:ident, $T:ty, |$s:ident| $switch:expr) => {
        #[doc = concat!("Hand-written `", stringify!($name), "`.")]
        #[inline]
        pub fn $name(t: $T, x: &[$T; 2]) -> Hand<$T> {
            if !(t.is_finite() && x[0].is_finite() && x[1].is_finite()) {
                return (0.0, 0.0, true);
            }
            let (st, ct) = (<$T as Real>::sin(t), <$T as Real>::cos(t));
            let e1 = x[0] - (1.0 - st);
            let e2 = x[1] + ct;
            let $s = e2 + 5.0 * e1;
            let u = (st - 5.0 * e2) - 10.1 * $switch;
            if !u.is_finite() {
                return (0.0, 0.0, true);
            }
            (u, $s, false)
        }
    };
}

hand!(hand_new_f64, f64, |s| {
    // (6.7) with δ = 0.2, δ1 = 0.8
    let d = s.abs() + 0.2;
    (s / d) * (1.0 + 0.6 / d)
});
hand!(hand_sat_f64, f64, |s| (s * 10.0).clamp(-1.0, 1.0));
hand!(hand_zinober_f64, f64, |s| s / (s.abs() + 0.2));
hand!(hand_sign_f64, f64, |s| if s > 0.0 {
    1.0
} else if s < 0.0 {
    -1.0
} else {
    0.0
});
hand!(hand_new_f32, f32, |s| {
    let d = s.abs() + 0.2;
    (s / d) * (1.0 + 0.6 / d)
});
hand!(hand_sat_f32, f32, |s| (s * 10.0).clamp(-1.0, 1.0));

//! Sound enclosures of the argument of a complex interval box, and the test "may this phase be an
//! odd multiple of π".
//!
//! Why: a negative-real-axis crossing is exactly `arg G = π (mod 2π)`. Enclosing the phase of
//! each factor separately and adding the phases avoids the dependency effect that makes the
//! rectangular enclosure of the product `Π Nᵢ/Dᵢ` useless for the `Im G = 0` test; a phase sum has
//! no such cancellation problem (it is a sum of independent-looking terms, each enclosed tightly).
use super::complex::Complex;
use crate::interval::Interval;
use core::f64::consts::PI;

/// Absolute widening of every computed angle. libm's `atan2` is accurate to a few ulps and the
/// angles used are below 2π in modulus (one ulp ≈ 9e-16), and the `+ 2π` shift of the left
/// half-plane adds one more rounding: 1e-13 rad covers all of that with a wide margin, and is
/// negligible next to the phase widths of any cell.
const ANGLE_SLACK: f64 = 1e-13;

/// An interval enclosing `arg z` for every `z` in the box, in a branch chosen per box (the values
/// are not reduced modulo 2π; they lie in `(−π, 3π/2)`), or `None` when the box may contain 0 (or is
/// unbounded), where the argument is not bounded.
///
/// Why corners suffice: a box that excludes 0 lies in an open half-plane through the origin (one of
/// its coordinate intervals excludes 0); there, in a branch without a cut in that half-plane, `arg`
/// is continuous and the angular range of a convex polygon is spanned by two supporting rays that
/// touch it at vertices.
pub fn arg_enclosure(z: Complex<Interval>) -> Option<Interval> {
    let (x, y) = (z.re, z.im);
    if !(x.is_finite() && y.is_finite()) {
        return None;
    }
    // Left half-plane with `y` straddling 0: the (−π, π] cut lies inside, use (π/2, 3π/2).
    let left = x.hi < 0.0 && y.lo <= 0.0 && y.hi >= 0.0;
    if !(x.lo > 0.0 || x.hi < 0.0 || y.lo > 0.0 || y.hi < 0.0) {
        return None;
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (a, b) in [(x.lo, y.lo), (x.lo, y.hi), (x.hi, y.lo), (x.hi, y.hi)] {
        let mut t = b.atan2(a);
        if left && t < 0.0 {
            t += 2.0 * PI;
        }
        lo = lo.min(t);
        hi = hi.max(t);
    }
    Some(Interval::new(lo - ANGLE_SLACK, hi + ANGLE_SLACK))
}

/// Whether some odd multiple of π, `(2k + 1)π`, may lie in `phi` (true when unsure: the period
/// coordinates carry a relative margin for the rounding of the division and of π itself).
pub fn may_be_odd_pi(phi: Interval) -> bool {
    if !phi.is_finite() {
        return true;
    }
    // (2k+1)π ∈ [lo, hi]  ⇔  k ∈ [(lo/π − 1)/2, (hi/π − 1)/2].
    let a = 0.5 * (phi.lo / PI - 1.0);
    let b = 0.5 * (phi.hi / PI - 1.0);
    let a = a - (a.abs() + 1.0) * 8.0 * f64::EPSILON;
    let b = b + (b.abs() + 1.0) * 8.0 * f64::EPSILON;
    b - a >= 1.0 || a.ceil() <= b.floor()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bx(x: (f64, f64), y: (f64, f64)) -> Complex<Interval> {
        Complex::new(Interval::new(x.0, x.1), Interval::new(y.0, y.1))
    }

    #[test]
    fn arg_of_boxes_in_each_half_plane_contains_samples() {
        let boxes = [
            bx((1.0, 2.0), (-1.0, 1.0)),
            bx((-2.0, -1.0), (-1.0, 1.0)),
            bx((-1.0, 1.0), (0.5, 2.0)),
            bx((-1.0, 1.0), (-2.0, -0.5)),
            bx((-3.0, -1.0), (0.0, 0.0)),
            bx((-3.0, -1.0), (-0.0, 2.0)),
        ];
        for b in boxes {
            let a = arg_enclosure(b).unwrap();
            for i in 0..=10 {
                for j in 0..=10 {
                    let x = b.re.lo + (b.re.hi - b.re.lo) * i as f64 / 10.0;
                    let y = b.im.lo + (b.im.hi - b.im.lo) * j as f64 / 10.0;
                    let t = y.atan2(x);
                    let hit = (-2..=2).any(|k| a.contains(t + 2.0 * PI * k as f64));
                    assert!(hit, "{b:?} {a:?} ({x}, {y})");
                }
            }
            assert!(a.hi - a.lo < PI);
        }
        assert!(arg_enclosure(bx((-1.0, 1.0), (-1.0, 1.0))).is_none());
        assert!(arg_enclosure(bx((0.0, 1.0), (0.0, 1.0))).is_none());
    }

    #[test]
    fn odd_multiples_of_pi() {
        assert!(may_be_odd_pi(Interval::new(3.0, 3.2)));
        assert!(may_be_odd_pi(Interval::new(-3.2, -3.1)));
        assert!(may_be_odd_pi(Interval::new(9.4, 9.5)));
        assert!(!may_be_odd_pi(Interval::new(-3.1, 3.1)));
        assert!(!may_be_odd_pi(Interval::new(3.2, 9.3)));
        assert!(may_be_odd_pi(Interval::point(PI)));
        assert!(may_be_odd_pi(Interval::new(0.0, 100.0)));
        assert!(may_be_odd_pi(Interval::ENTIRE));
    }
}

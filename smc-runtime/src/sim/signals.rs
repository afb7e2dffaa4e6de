//! Time signals for disturbance surges and parameter steps in a plant or disturbance closure.
//!
//! The simulator passes `t` to the plant and to the disturbance, so a surge or a parameter change
//! "at a given time" is just a function of `t` written with these helpers, e.g.
//! `let m = step_at(t, 5.0, 1.0, 1.5);` (mass grows 50 % at 5 s) or
//! `d + pulse(t, 8.0, 8.5, 20.0)` (a 20-unit surge for half a second).

/// `before` for `t < at`, `after` for `t ≥ at`.
#[inline]
pub fn step_at(t: f64, at: f64, before: f64, after: f64) -> f64 {
    if t < at {
        before
    } else {
        after
    }
}

/// `magnitude` on `start ≤ t < end`, 0 elsewhere.
#[inline]
pub fn pulse(t: f64, start: f64, end: f64, magnitude: f64) -> f64 {
    if t >= start && t < end {
        magnitude
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges() {
        assert_eq!(step_at(4.999, 5.0, 1.0, 2.0), 1.0);
        assert_eq!(step_at(5.0, 5.0, 1.0, 2.0), 2.0);
        assert_eq!(pulse(1.0, 1.0, 2.0, 3.0), 3.0);
        assert_eq!(pulse(2.0, 1.0, 2.0, 3.0), 0.0);
        assert_eq!(pulse(0.5, 1.0, 2.0, 3.0), 0.0);
    }
}

//! When a sampled clock reaches a time threshold: one rule for every threshold the toolkit
//! generates — the reaching time t_r at which a phase switch starts the filters (chapter 2),
//! a disturbance surge of a simulation, a module switched on at a given time.
//!
//! Why a rule at all: a threshold computed at run time is rounded. The chapter-2 bound
//! t_r = |σ(0)|/(βk|ρ|min) = 1.5 · 0.05 evaluates to 0.07500000000000001, and `t >= t_r` then
//! fires at the sample t = 0.076 instead of t = 0.075 — one sample late for a reason that has
//! nothing to do with the design. So a threshold τ counts as reached at the first sample
//! `t >= onset(τ, T_s)`, where
//!
//! ```text
//! onset(τ, T_s) = τ − max(10⁻⁶·T_s, 8·ε·|τ|)
//! ```
//!
//! a millionth of a sample (far below anything a plant can tell apart) or eight ulps of τ in
//! the controller's own precision (`f32` rounds t_r and t coarser than a millionth of a sample
//! after a few seconds), whichever is larger. A threshold further than that from a sample
//! instant fires at the next sample, never earlier: the theorems assume σ has reached the
//! layer at t_r, so an early start would not be covered by them.

use crate::Real;

/// The fraction of a sample within which a threshold counts as falling on the sample.
pub const SAMPLE_FRACTION: f64 = 1e-6;

/// The number of ulps of the threshold within which it counts as falling on the sample.
pub const ULPS: f64 = 8.0;

/// The earliest sampled time that counts as having reached `threshold` (see the module
/// documentation); compare `t >= onset(τ, T_s)`. Non-finite thresholds are returned unchanged
/// (an infinite threshold is never reached, a NaN one never compares true).
#[inline]
pub fn onset<R: Real>(threshold: R, ts: R) -> R {
    let by_sample = ts.abs() * R::from_f64(SAMPLE_FRACTION);
    let by_ulps = threshold.abs() * R::EPSILON * R::from_f64(ULPS);
    let tol = by_sample.max(by_ulps);
    if threshold.is_finite() && tol.is_finite() {
        threshold - tol
    } else {
        threshold
    }
}

/// Whether the sampled time `t` has reached `threshold`: `t >= onset(threshold, ts)`.
#[inline]
pub fn reached<R: Real>(t: R, threshold: R, ts: R) -> bool {
    t >= onset(threshold, ts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rounded_threshold_fires_at_its_sample() {
        // the chapter-2 case: 1.5 · 0.05 rounds above 0.075
        let tr = 1.5f64 * 0.05;
        assert!(tr > 0.075);
        let ts = 1e-3;
        let first = (0..200).find(|&k| reached(k as f64 * ts, tr, ts));
        assert_eq!(first, Some(75));
        // the same in f32, where both t and τ are rounded coarser
        let tr32 = 1.5f32 * 0.05;
        let first32 = (0..200).find(|&k| reached(k as f32 * 1e-3f32, tr32, 1e-3f32));
        assert_eq!(first32, Some(75));
    }

    #[test]
    fn a_threshold_between_samples_fires_at_the_next_one_never_earlier() {
        let ts = 1e-3;
        for tau in [0.0751, 0.07501, 0.0750001, 0.0749999] {
            let first = (0..200).find(|&k| reached(k as f64 * ts, tau, ts)).unwrap();
            assert!(
                first as f64 * ts >= tau - 1e-6 * ts,
                "{tau}: fired at {first}"
            );
            assert!(
                (first as f64 - 1.0) * ts < tau,
                "{tau}: fired late at {first}"
            );
        }
    }

    #[test]
    fn large_times_and_non_finite_thresholds() {
        // at t = 1e4 s in f32 the sample grid is coarser than a millionth of a sample: the
        // ulp term keeps t = τ reached
        let tau = 1e4f32 + 0.5;
        assert!(reached(tau, tau, 1e-3f32));
        assert!(!reached(1e300, f64::INFINITY, 1e-3));
        assert!(!reached(0.0, f64::NAN, 1e-3));
        assert_eq!(onset(f64::NEG_INFINITY, 1e-3), f64::NEG_INFINITY);
    }
}

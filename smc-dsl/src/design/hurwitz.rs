//! Hurwitz test of a real polynomial by the Routh array.

/// Result of the Routh test of `λ^m + a_{m-1}λ^{m-1} + … + a_0`.
#[derive(Clone, Debug)]
pub struct RouthResult {
    /// The smallest entry of the first column: positive iff every root has negative real part
    /// (1 for the empty polynomial, ≤ 0 for a zero or non-finite entry).
    pub min_first_column: f64,
}

/// Routh test. `coeffs` are `[a_0, a_1, …, a_{m-1}]` of the monic polynomial
/// `λ^m + a_{m-1}λ^{m-1} + … + a_0` (ascending order, leading 1 implied).
///
/// A zero in the first column means a root on or to the right of the imaginary axis (or a
/// degenerate case); it is reported as not Hurwitz, which is the safe verdict.
pub fn routh(coeffs: &[f64]) -> RouthResult {
    let m = coeffs.len();
    if m == 0 {
        // σ = e_1 alone: the sliding dynamics has order zero, trivially stable; the Routh
        // array of the polynomial 1 is the one entry 1 (a finite margin, which a check's
        // verdict requires: `Relation::holds`)
        return RouthResult {
            min_first_column: 1.0,
        };
    }
    // descending coefficients p[0] = 1, p[1] = a_{m-1}, …, p[m] = a_0
    let mut p = vec![1.0];
    p.extend(coeffs.iter().rev().copied());
    let row0: Vec<f64> = p.iter().step_by(2).copied().collect();
    let row1: Vec<f64> = p.iter().skip(1).step_by(2).copied().collect();
    let mut rows = vec![row0, row1];
    let mut first = vec![1.0, rows[1][0]];
    for _ in 2..=m {
        let (a, b) = (&rows[rows.len() - 2], &rows[rows.len() - 1]);
        if b[0] == 0.0 || !b[0].is_finite() {
            return RouthResult {
                min_first_column: 0.0f64.min(b[0]),
            };
        }
        let mut next = Vec::new();
        for j in 0..a.len().saturating_sub(1) {
            let a1 = a.get(j + 1).copied().unwrap_or(0.0);
            let b1 = b.get(j + 1).copied().unwrap_or(0.0);
            next.push((b[0] * a1 - a[0] * b1) / b[0]);
        }
        if next.is_empty() {
            next.push(0.0);
        }
        first.push(next[0]);
        rows.push(next);
    }
    // `f64::min` skips NaN: a non-finite entry (a NaN coefficient) is a failed test, not a pass
    let min = if first.iter().all(|v| v.is_finite()) {
        first.iter().copied().fold(f64::INFINITY, f64::min)
    } else {
        0.0
    };
    RouthResult {
        min_first_column: min,
    }
}

#[cfg(test)]
mod tests {
    use super::routh;

    fn hurwitz(c: &[f64]) -> bool {
        routh(c).min_first_column > 0.0
    }

    #[test]
    fn first_order() {
        assert_eq!(routh(&[]).min_first_column, 1.0);
        assert!(hurwitz(&[5.0]));
        assert!(!hurwitz(&[-5.0]));
        assert!(!hurwitz(&[0.0]));
        // a NaN coefficient is no pass (f64::min would skip it)
        assert!(!hurwitz(&[f64::NAN, 1.0]));
        assert!(!hurwitz(&[f64::NAN]));
    }

    #[test]
    fn second_and_third_order() {
        // (λ+1)(λ+2) = λ² + 3λ + 2
        assert!(hurwitz(&[2.0, 3.0]));
        // λ² − λ + 2 has roots with positive real part
        assert!(!hurwitz(&[2.0, -1.0]));
        // (λ+1)³ = λ³ + 3λ² + 3λ + 1
        assert!(hurwitz(&[1.0, 3.0, 3.0]));
        // λ³ + λ² + λ + 2: a1 a2 = 1 < a0 = 2 → unstable
        assert!(!hurwitz(&[2.0, 1.0, 1.0]));
        // λ³ + λ² + 4λ + 4 has roots ±2j: on the axis → not Hurwitz
        assert!(!hurwitz(&[4.0, 4.0, 1.0]));
    }
}

//! Stability of an unmodelled block over the parameter box: Kharitonov's theorem.
//!
//! The describing-function argument needs a stable linear part, and a block the user declares
//! "stable" with uncertain coefficients must be stable for every parameter value. Each
//! denominator coefficient is enclosed over the box (interval arithmetic; a coefficient shared by
//! several parameters is over-approximated, which only makes the test conservative), and the
//! interval polynomial is Hurwitz iff its four Kharitonov polynomials are (Kharitonov, 1978) —
//! each tested by the Routh array. Sound for the enclosure, hence for the declared box.

use solvers::interval::Interval;

/// The Routh array's first column of a real polynomial (ascending coefficients), normalised by
/// the leading coefficient: all entries > 0 iff the polynomial is Hurwitz.
pub fn routh_first_column(asc: &[f64]) -> Vec<f64> {
    let desc: Vec<f64> = asc.iter().rev().copied().collect();
    let n = desc.len();
    if n == 0 {
        return vec![f64::NAN];
    }
    let lead = desc[0];
    let mut r0: Vec<f64> = desc.iter().step_by(2).map(|c| c / lead).collect();
    let mut r1: Vec<f64> = desc.iter().skip(1).step_by(2).map(|c| c / lead).collect();
    let mut col = vec![1.0];
    for _ in 1..n {
        let p = r1.first().copied().unwrap_or(0.0);
        col.push(p);
        if p <= 0.0 || !p.is_finite() {
            break;
        }
        let next: Vec<f64> = (0..r0.len().saturating_sub(1))
            .map(|j| {
                r0.get(j + 1).copied().unwrap_or(0.0)
                    - r0[0] / p * r1.get(j + 1).copied().unwrap_or(0.0)
            })
            .collect();
        r0 = std::mem::take(&mut r1);
        r1 = next;
    }
    col
}

/// The verdict on one interval polynomial: the smallest Routh entry over the four Kharitonov
/// polynomials (> 0: Hurwitz for every coefficient in the boxes), and the polynomial reaching it.
pub fn kharitonov(asc: &[Interval]) -> (f64, Vec<f64>) {
    let Some(lead) = asc.last() else {
        return (f64::NAN, Vec::new());
    };
    // a leading coefficient that may vanish changes the degree: not certified
    if lead.lo <= 0.0 && lead.hi >= 0.0 {
        return (0.0, asc.iter().map(|c| c.mid()).collect());
    }
    let sign = if lead.lo > 0.0 { 1.0 } else { -1.0 };
    let c: Vec<Interval> = asc
        .iter()
        .map(|x| {
            if sign > 0.0 {
                *x
            } else {
                Interval::new(-x.hi, -x.lo)
            }
        })
        .collect();
    // the four sign patterns of Kharitonov's polynomials, period 4 in the power of s
    const PATTERNS: [[bool; 4]; 4] = [
        [false, false, true, true],
        [true, true, false, false],
        [false, true, true, false],
        [true, false, false, true],
    ];
    let mut worst = (f64::INFINITY, Vec::new());
    for pat in PATTERNS {
        let poly: Vec<f64> = c
            .iter()
            .enumerate()
            .map(|(i, x)| if pat[i % 4] { x.hi } else { x.lo })
            .collect();
        let m = routh_first_column(&poly)
            .into_iter()
            .fold(
                f64::INFINITY,
                |m, v| if v.is_nan() { f64::NAN } else { m.min(v) },
            );
        if m.is_nan() || m < worst.0 {
            worst = (m, poly);
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn routh_decides_hurwitz_polynomials() {
        // (s+1)^3 = s^3 + 3s^2 + 3s + 1: Hurwitz
        assert!(routh_first_column(&[1.0, 3.0, 3.0, 1.0])
            .iter()
            .all(|&v| v > 0.0));
        // s^3 + s^2 + s + 2: 1·1 − 2 < 0, unstable
        assert!(routh_first_column(&[2.0, 1.0, 1.0, 1.0])
            .iter()
            .any(|&v| v <= 0.0));
        // s − 1
        assert!(routh_first_column(&[-1.0, 1.0]).iter().any(|&v| v <= 0.0));
    }

    #[test]
    fn kharitonov_on_a_box_and_its_failing_corner() {
        let iv = |a, b| Interval::new(a, b);
        // s^3 + [2,4]s^2 + [2,4]s + [1,2]: worst corner 2·2 − 2 = 2 > 0, Hurwitz
        let (m, _) = kharitonov(&[iv(1.0, 2.0), iv(2.0, 4.0), iv(2.0, 4.0), iv(1.0, 1.0)]);
        assert!(m > 0.0, "{m}");
        // s^3 + [1,4]s^2 + [1,4]s + [1,3]: the corner 1·1 − 3 < 0 is unstable
        let (m, p) = kharitonov(&[iv(1.0, 3.0), iv(1.0, 4.0), iv(1.0, 4.0), iv(1.0, 1.0)]);
        assert!(m <= 0.0, "{m} {p:?}");
        // a negative leading coefficient is normalised; a vanishing one is not certified
        assert!(kharitonov(&[iv(-2.0, -1.0), iv(-1.0, -0.5)]).0 > 0.0);
        assert!(kharitonov(&[iv(1.0, 2.0), iv(-1.0, 1.0)]).0 <= 0.0);
    }
}

//! The traces as CSV (`data/<design id>.csv`): the plots are SVG drawn from thinned series, the
//! CSV is every sample, for checking a figure or a metric with one's own tools.

use crate::run::Trace;
use std::fmt::Write;

/// The header: one column per trace series; t in seconds, the others in the plant's units.
pub const HEADER: &str = "t_s,sigma,u,e1,x1,x2";

/// A trace as CSV, one row per sample, 7 significant digits.
pub fn trace_csv(t: &Trace) -> String {
    let mut s = String::with_capacity(80 * t.t.len() + HEADER.len() + 1);
    s.push_str(HEADER);
    s.push('\n');
    for (i, ti) in t.t.iter().enumerate() {
        let _ = write!(s, "{ti:.6e}");
        for col in [&t.sigma, &t.u, &t.e1, &t.x1, &t.x2] {
            let _ = write!(s, ",{:.6e}", col.get(i).copied().unwrap_or(f64::NAN));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_row_per_sample_under_the_header() {
        let t = Trace {
            t: vec![0.0, 0.001],
            sigma: vec![1.0, 0.5],
            u: vec![-2.0, -1.0],
            e1: vec![0.1, 0.05],
            x1: vec![1.0, 1.0],
            x2: vec![0.0, -0.1],
        };
        let csv = trace_csv(&t);
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows[0], HEADER);
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[2].split(',').count(), 6);
        assert!(rows[2].starts_with("1.000000e-3,5.000000e-1"));
    }
}

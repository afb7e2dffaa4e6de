//! The measured steady-state oscillation of σ: amplitude and frequency of the dominant
//! harmonic over the last seconds of a run, by a discrete Fourier transform scanned over
//! frequency (a peak search, refined by golden-section), beside the describing function's
//! prediction.

use std::f64::consts::PI;

/// A measured oscillation `σ ≈ mean + A sin(ωt + φ)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillation {
    /// Amplitude of the dominant harmonic (0 when there is none).
    pub amplitude: f64,
    /// Its angular frequency (rad/s).
    pub omega: f64,
    /// Mean of σ over the window (the steady offset).
    pub mean: f64,
    /// Half the peak-to-peak excursion over the window (a second amplitude measure).
    pub half_peak_to_peak: f64,
}

/// |X(ω)|·2/N of the mean-removed samples `y` at times `t`.
fn harmonic(t: &[f64], y: &[f64], w: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for (&ti, &yi) in t.iter().zip(y) {
        re += yi * (w * ti).cos();
        im += yi * (w * ti).sin();
    }
    2.0 * (re * re + im * im).sqrt() / y.len().max(1) as f64
}

/// The oscillation of `sigma` over `t >= from` (samples `t`, `sigma`), searched in
/// `[w_lo, w_hi]` rad/s.
pub fn oscillation(t: &[f64], sigma: &[f64], from: f64, w_lo: f64, w_hi: f64) -> Oscillation {
    let idx: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= from).collect();
    let ts: Vec<f64> = idx.iter().map(|&i| t[i]).collect();
    let ys: Vec<f64> = idx.iter().map(|&i| sigma[i]).collect();
    let n = ys.len().max(1) as f64;
    let mean = ys.iter().sum::<f64>() / n;
    let y: Vec<f64> = ys.iter().map(|v| v - mean).collect();
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let span = ts.last().copied().unwrap_or(0.0) - ts.first().copied().unwrap_or(0.0);
    // grid finer than the DFT resolution 2π/span, then a golden-section refinement
    let step = if span > 0.0 { PI / span / 4.0 } else { 1.0 };
    let mut best = (0.0, w_lo);
    let mut w = w_lo;
    while w <= w_hi {
        let a = harmonic(&ts, &y, w);
        if a > best.0 {
            best = (a, w);
        }
        w += step;
    }
    let (mut a, mut b) = (best.1 - step, best.1 + step);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..40 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if harmonic(&ts, &y, c) > harmonic(&ts, &y, d) {
            b = d;
        } else {
            a = c;
        }
    }
    let wm = 0.5 * (a + b);
    Oscillation {
        amplitude: harmonic(&ts, &y, wm),
        omega: wm,
        mean,
        half_peak_to_peak: if lo.is_finite() { 0.5 * (hi - lo) } else { 0.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sinusoid_is_measured_exactly_and_a_constant_has_none() {
        let t: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 0.2 + 0.7 * (123.0 * t + 0.3).sin())
            .collect();
        let o = oscillation(&t, &y, 7.0, 5.0, 1000.0);
        assert!((o.omega - 123.0).abs() < 0.05, "{o:?}");
        assert!((o.amplitude - 0.7).abs() < 0.01, "{o:?}");
        // a window of 3 s is not a whole number of periods: the mean is off by up to 2A/(ω·3 s)
        assert!(
            (o.mean - 0.2).abs() < 5e-3 && (o.half_peak_to_peak - 0.7).abs() < 1e-3,
            "{o:?}"
        );
        let c = oscillation(&t, &vec![0.05; t.len()], 7.0, 5.0, 1000.0);
        assert!(c.amplitude < 1e-12 && c.half_peak_to_peak == 0.0, "{c:?}");
    }
}

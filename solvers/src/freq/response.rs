//! Point frequency response: grids, Bode/Nyquist data and phase crossovers of one transfer function.
use super::complex::Complex;
use super::tf::Tf;
use super::FreqError;
use core::f64::consts::PI;

/// Logarithmically spaced frequencies `lo … hi` (both included), `n ≥ 2` points.
pub fn log_grid(lo: f64, hi: f64, n: usize) -> Result<Vec<f64>, FreqError> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) || n < 2 {
        return Err(FreqError::BadRange(lo, hi));
    }
    let (a, b) = (lo.ln(), hi.ln());
    Ok((0..n)
        .map(|i| {
            if i + 1 == n {
                hi
            } else {
                (a + (b - a) * i as f64 / (n - 1) as f64).exp()
            }
        })
        .collect())
}

/// One point of a frequency response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreqPoint {
    /// Frequency ω (rad/s).
    pub w: f64,
    /// `G(jω)`.
    pub g: Complex<f64>,
    /// `|G(jω)|`.
    pub mag: f64,
    /// Unwrapped phase in degrees: the rational part unwrapped along the grid (steps taken as the
    /// smallest jump), plus the exact delay phase `−ωT`.
    pub phase_deg: f64,
}

/// `G(jω)` with magnitude and unwrapped phase on the given (increasing) grid.
pub fn frequency_response(tf: &Tf<f64>, grid: &[f64]) -> Vec<FreqPoint> {
    let rational = Tf {
        factors: tf.factors.clone(),
        delay: 0.0,
    };
    let mut out = Vec::with_capacity(grid.len());
    let mut prev: Option<f64> = None;
    for &w in grid {
        let r = rational.eval_jw(w);
        let mut ph = r.arg();
        if let Some(p) = prev {
            ph += (2.0 * PI) * ((p - ph) / (2.0 * PI)).round();
        }
        prev = Some(ph);
        let g = tf.eval_jw(w);
        out.push(FreqPoint {
            w,
            g,
            mag: g.abs(),
            phase_deg: (ph - w * tf.delay).to_degrees(),
        });
    }
    out
}

/// Nyquist data `(Re, Im)` of `G(jω)` on the grid (ω > 0; the ω < 0 branch is the mirror image
/// `conj`).
pub fn nyquist(tf: &Tf<f64>, grid: &[f64]) -> Vec<(f64, f64)> {
    grid.iter()
        .map(|&w| {
            let g = tf.eval_jw(w);
            (g.re, g.im)
        })
        .collect()
}

/// A phase crossover: `arg G(jω) = −180° (mod 360°)`, i.e. a crossing of the negative real axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossover {
    /// Frequency (rad/s), refined to ≈ machine precision.
    pub w: f64,
    /// `Re G(jω) < 0` at the crossing.
    pub re: f64,
    /// `|G(jω)|` (= `−re` up to the residual imaginary part).
    pub mag: f64,
    /// `|Im G(jω)|` left after refinement (should be ~1e-16·|G|).
    pub im_residual: f64,
}

/// Frequencies to scan: `per_decade` log steps, and never more than 0.25 rad of delay phase per
/// step (`Δω ≤ 0.25/T`), so the spiral of a delayed response is sampled densely enough.
fn scan_grid(lo: f64, hi: f64, per_decade: usize, delay: f64) -> Vec<f64> {
    let r = 10f64.powf(1.0 / per_decade.max(4) as f64);
    let max_step = if delay > 0.0 {
        0.25 / delay
    } else {
        f64::INFINITY
    };
    let mut v = vec![lo];
    let mut w = lo;
    while w < hi && v.len() < 4_000_000 {
        w = (w * r).min(w + max_step).min(hi);
        v.push(w);
    }
    v
}

/// Refine a sign change of `Im G` on `[a, b]` by bisection to adjacent floats (robust; ≤ 64
/// halvings since the bracket shrinks to one ulp).
fn refine(tf: &Tf<f64>, mut a: f64, mut b: f64) -> f64 {
    let mut fa = tf.eval_jw(a).im;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let fm = tf.eval_jw(m).im;
        if fm == 0.0 {
            return m;
        }
        if (fm > 0.0) == (fa > 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    let (ga, gb) = (tf.eval_jw(a).im.abs(), tf.eval_jw(b).im.abs());
    if ga <= gb {
        a
    } else {
        b
    }
}

/// All phase crossovers in `[lo, hi]`, found as sign changes of `Im G(jω)` on a scan grid
/// (`per_decade` log steps, and at most 0.25 rad of delay phase per step), refined by bisection,
/// kept where `Re G < 0`.
/// A tangential touch of the real axis without a sign change, or two crossings within one grid
/// step, can be missed: raise `per_decade` for lightly damped resonances (ζ ≲ 1/per_decade).
pub fn phase_crossovers(
    tf: &Tf<f64>,
    lo: f64,
    hi: f64,
    per_decade: usize,
) -> Result<Vec<Crossover>, FreqError> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(FreqError::BadRange(lo, hi));
    }
    let grid = scan_grid(lo, hi, per_decade, tf.delay);
    let mut out = Vec::new();
    let mut prev = (grid[0], tf.eval_jw(grid[0]).im);
    for &w in &grid[1..] {
        let im = tf.eval_jw(w).im;
        let (w0, im0) = prev;
        let change = (im0 < 0.0 && im >= 0.0) || (im0 > 0.0 && im <= 0.0);
        if change && im0.is_finite() && im.is_finite() {
            let wc = if im == 0.0 { w } else { refine(tf, w0, w) };
            let g = tf.eval_jw(wc);
            if g.re < 0.0 {
                out.push(Crossover {
                    w: wc,
                    re: g.re,
                    mag: g.abs(),
                    im_residual: g.im.abs(),
                });
            }
        }
        prev = (w, im);
    }
    Ok(out)
}

/// The crossover with the largest magnitude (the leftmost real-axis crossing), if any.
pub fn worst_crossover_point(
    tf: &Tf<f64>,
    lo: f64,
    hi: f64,
    per_decade: usize,
) -> Result<Option<Crossover>, FreqError> {
    Ok(phase_crossovers(tf, lo, hi, per_decade)?
        .into_iter()
        .max_by(|a, b| a.mag.total_cmp(&b.mag)))
}

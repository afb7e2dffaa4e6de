//! Limit-cycle prediction `G(jω) = −1/N(A)` and the chapter 9 design test.
use super::{describing_function, positive, DescribingError, Fractional, OddNonlinearity};
use crate::freq::{log_grid, phase_crossovers, Complex, Tf};

/// Where to look for intersections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitCycleOptions {
    /// Frequency range scanned for phase crossovers.
    pub omega_range: (f64, f64),
    /// Crossover scan density (points per decade).
    pub per_decade: usize,
    /// Amplitude range scanned for `N(A) = 1/|G(jω_pc)|`.
    pub amp_range: (f64, f64),
    /// Amplitude scan density (points per decade).
    pub amp_per_decade: usize,
}

impl Default for LimitCycleOptions {
    fn default() -> Self {
        LimitCycleOptions {
            omega_range: (1e-2, 1e5),
            per_decade: 200,
            amp_range: (1e-6, 1e3),
            amp_per_decade: 40,
        }
    }
}

/// A predicted oscillation `σ ≈ A sin ωt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitCycle {
    /// Amplitude A of σ.
    pub amplitude: f64,
    /// Frequency ω (rad/s), a phase crossover of G.
    pub omega: f64,
    /// `G(jω)` (on the negative real axis).
    pub g: Complex<f64>,
    /// `N(A)`.
    pub n: f64,
    /// `|1 + N(A)·G(jω)|`, zero for an exact intersection.
    pub residual: f64,
    /// `dN/dA` at the intersection (finite difference). For a stable G crossing the negative real
    /// axis once, a negative slope means −1/N moves left out of the Nyquist curve as A grows: the
    /// oscillation is self-sustained (Loeb's criterion); a positive slope marks an unstable one.
    pub dn_da: f64,
}

/// All intersections of `G(jω)` with `−1/N(A)` within the ranges of `opts`: for every phase
/// crossover ω_pc (with `G(jω_pc) < 0`) every amplitude with `N(A) = 1/|G(jω_pc)|`, found as sign
/// changes on a log amplitude grid refined by bisection. Empty when the curves do not meet.
pub fn predict_limit_cycles<F: OddNonlinearity + ?Sized>(
    tf: &Tf<f64>,
    f: &F,
    opts: &LimitCycleOptions,
) -> Result<Vec<LimitCycle>, DescribingError> {
    let (wlo, whi) = opts.omega_range;
    let cross = phase_crossovers(tf, wlo, whi, opts.per_decade)?;
    let (alo, ahi) = opts.amp_range;
    positive("amplitude range start", alo)?;
    let decades = (ahi / alo).log10().max(0.0);
    let n_amp = ((decades * opts.amp_per_decade as f64).ceil() as usize).max(2);
    let amps = log_grid(alo, ahi, n_amp)?;
    let mut ns = Vec::with_capacity(amps.len());
    for &a in &amps {
        ns.push(describing_function(f, a)?.n);
    }
    let mut out = Vec::new();
    for c in cross {
        let target = 1.0 / c.mag;
        for i in 1..amps.len() {
            let (h0, h1) = (ns[i - 1] - target, ns[i] - target);
            let root_here = h1 == 0.0 || (h0 != 0.0 && (h0 < 0.0) != (h1 < 0.0));
            if !root_here {
                continue;
            }
            let (mut a, mut b, mut ha) = if h1 == 0.0 {
                (amps[i], amps[i], h1)
            } else {
                (amps[i - 1], amps[i], h0)
            };
            for _ in 0..60 {
                let m = (a * b).sqrt();
                if m <= a || m >= b {
                    break;
                }
                let hm = describing_function(f, m)?.n - target;
                if (hm < 0.0) == (ha < 0.0) {
                    a = m;
                    ha = hm;
                } else {
                    b = m;
                }
            }
            let amp = 0.5 * (a + b);
            let n = describing_function(f, amp)?.n;
            let g = tf.eval_jw(c.w);
            let one_plus = Complex::new(1.0 + n * g.re, n * g.im);
            let da = amp * 1e-5;
            let dn = (describing_function(f, amp + da)?.n - describing_function(f, amp - da)?.n)
                / (2.0 * da);
            out.push(LimitCycle {
                amplitude: amp,
                omega: c.w,
                g,
                n,
                residual: one_plus.abs(),
                dn_da: dn,
            });
        }
    }
    Ok(out)
}

/// Theorem 9.1: with the fractional interpolation, `−1/N(A)` is the negative real axis left of
/// `−δα/(k(2α+δ))`, so no limit cycle exists when `δα/(k(2α+δ)) > γ`, γ the worst phase-crossover
/// magnitude of `G_d` (from [`crate::freq::worst_crossover`]'s certified `upper`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Theorem91 {
    /// `δα/(k(2α+δ))`, the distance of the start of −1/N from the origin.
    pub h0: f64,
    /// The γ tested against.
    pub gamma: f64,
    /// `h0/γ − 1` (positive: the test holds with this relative margin).
    pub margin: f64,
    /// `h0 > γ`.
    pub holds: bool,
}

/// Evaluate the Theorem 9.1 test for the fractional interpolation `f` and a bound γ.
pub fn theorem_9_1(f: &Fractional, gamma: f64) -> Result<Theorem91, DescribingError> {
    let gamma = positive("gamma", gamma)?;
    let h0 = -f.h0();
    Ok(Theorem91 {
        h0,
        gamma,
        margin: h0 / gamma - 1.0,
        holds: h0 > gamma,
    })
}

/// The smallest precision bound α (the most precise controller) for which Theorem 9.1 holds with
/// relative margin `margin`: solves `δα/(k(2α+δ)) = (1+margin)γ`, i.e.
/// `α = kgδ/(δ − 2kg)`, `g = (1+margin)γ`. Needs `δ > 2kg` (as α → ∞ the start tends to δ/(2k)).
pub fn design_alpha(k: f64, delta: f64, gamma: f64, margin: f64) -> Result<f64, DescribingError> {
    let (k, delta, gamma) = (
        positive("k", k)?,
        positive("delta", delta)?,
        positive("gamma", gamma)?,
    );
    if !(margin >= 0.0 && margin.is_finite()) {
        return Err(DescribingError::NotPositive("margin (>= 0)", margin));
    }
    let g = (1.0 + margin) * gamma;
    if delta <= 2.0 * k * g {
        return Err(DescribingError::Infeasible(
            "delta <= 2 k gamma (1 + margin): no alpha reaches the margin; increase delta",
        ));
    }
    Ok(k * g * delta / (delta - 2.0 * k * g))
}

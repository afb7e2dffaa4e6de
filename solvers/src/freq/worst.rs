//! Worst phase-crossover magnitude over a parameter box, all parameters varying jointly.
//!
//! Problem: γ = sup { |G(jω; p)| : p ∈ P, ω > 0, Im G(jω; p) = 0, Re G(jω; p) < 0 }, the leftmost
//! crossing of the negative real axis over the box (Theorem 9.1's γ). Vertices are not enough: the
//! crossing frequency itself moves with p, and magnitudes need not be monotone in p.
//!
//! Guarantee: branch-and-bound over cells `P' × Ω'` (parameter sub-box × frequency band), best
//! first. Each cell is bounded with interval arithmetic ([`crate::interval`], outward rounding),
//! factor by factor (see `cell_bound`):
//! - a band `Ω' ⊂ [0, ω_hi]`: every numerator and denominator of every factor is enclosed at
//!   `jΩ'` over `P'` as a complex box; the sum of their arguments minus `Ω'T` must contain an odd
//!   multiple of π, else the cell holds no crossing (a box that may contain 0 leaves the phase
//!   unbounded and the cell is kept). The crossing magnitude is bounded by `Π sup|Nᵢ| / inf|Dᵢ|`
//!   and by `−inf Re G` (the product's rectangular enclosure, whose `Im ∌ 0` or `Re ≥ 0` is a
//!   second discard rule);
//! - the tail `ω ≥ ω_hi`, with `z = 1/ω ∈ [0, 1/ω_hi]`: every factor is `z^{dD−dN} |Ñ(jz)|/|D̃(jz)|`
//!   with reversed polynomials, bounding `|G|` (and so any crossing) up to ω = ∞; the phase
//!   `Σ (dN − dD)π/2 − arg Ñ(jz) + arg D̃(jz) − T/z` discards tail cells that cannot cross (not
//!   the one reaching z = 0 of a delayed family, where `T/z` is unbounded).
//!
//! Splitting: every processed cell tries bisecting each dimension and keeps the split whose children
//! have the smallest total bound excess. The enclosures are first order, so the gap closes like
//! the cell width, but the phase rule confines the surviving cells to a thin layer around the
//! crossing surface: the chapter 9 servo (five parameters) closes to 2% in ≈145 000 bounds
//! (≈0.5 s) and to 0.1% in ≈560 000 (≈2 s); the product's Re/Im test alone left 0.054…0.10 after
//! 40 000 bounds. Not done, measured: contracting `Ω'` inside a bound (sub-bands, or an interval
//! Newton step on the phase with `d arg P(jω)/dω = Re(P'/P)`) halves the bounds but doubles their
//! cost; a mean-value form would gain little, since in the servo each parameter occurs once per
//! factor and the remaining excess is the true variation of `|G|` over the cell, not dependency.
//!
//! The union of cells covers all ω ≥ 0 and all of P, so `upper` (the largest bound of any cell not
//! discarded, or the best value found) is a certified upper bound on γ; `lower` is the magnitude of
//! an actual crossing at the returned parameters (refined by bisection in ω), found at the box
//! vertices, at cell midpoints and by a local compass ascent from the best of them, so
//! `lower ≤ γ ≤ upper`. This is sound as long as `ParamFamily::build` is monotone under inclusion
//! for intervals (true for any expression made of [`Scalar`] operations).
use super::cell_bound::{band_bound, tail_bound};
use super::lower::{ascend, better, point_crossing};
use super::scalar::Scalar;
use super::tf::Tf;
use super::FreqError;
use crate::interval::Interval;
use std::collections::BinaryHeap;

/// A transfer function depending on parameters, written once for any [`Scalar`] so it can be
/// evaluated at a point (`f64`) and enclosed over a box ([`Interval`]).
pub trait ParamFamily {
    /// Number of parameters.
    fn dim(&self) -> usize;
    /// The transfer function at parameters `p` (`p.len() == dim()`).
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T>;
}

/// Knobs of [`worst_crossover`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorstCaseOptions {
    /// Frequency band scanned in detail `(ω_lo, ω_hi)`; below and above are covered by one low band
    /// `[0, ω_lo]` and the tail, so this affects speed, never soundness.
    pub omega_range: (f64, f64),
    /// Stop when `upper − lower ≤ max(abs_tol, rel_tol·lower)`.
    pub rel_tol: f64,
    /// Absolute gap tolerance.
    pub abs_tol: f64,
    /// Maximal number of cell bounds evaluated (work budget; each processed cell tries a split
    /// in every dimension, 2(d+1) bounds).
    pub max_cells: usize,
    /// Scan density (points per decade) for the point crossover searches.
    pub per_decade: usize,
}

impl Default for WorstCaseOptions {
    fn default() -> Self {
        WorstCaseOptions {
            omega_range: (1e-2, 1e4),
            rel_tol: 1e-3,
            abs_tol: 1e-12,
            max_cells: 200_000,
            per_decade: 200,
        }
    }
}

/// How the search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WorstCaseStatus {
    /// The gap met the tolerance.
    Converged,
    /// The cell budget ran out; `upper` is still a valid (looser) bound.
    CellBudget,
}

/// A parameter point with its worst crossing.
#[derive(Clone, Debug, PartialEq)]
pub struct WorstPoint {
    /// Parameters.
    pub params: Vec<f64>,
    /// Crossing frequency.
    pub w: f64,
    /// Crossing magnitude `|G(jω; p)|` with `Re G < 0`.
    pub mag: f64,
}

/// Result of [`worst_crossover`]: `lower ≤ γ ≤ upper`.
#[derive(Clone, Debug, PartialEq)]
pub struct WorstCase {
    /// Best crossing found (None: no negative-axis crossing seen at any evaluated point).
    pub best: Option<WorstPoint>,
    /// Magnitude of `best` (0 when none): a lower bound on γ.
    pub lower: f64,
    /// Certified upper bound on γ (0 proves there is no negative-axis crossing anywhere).
    pub upper: f64,
    /// Largest crossing magnitude over the box vertices alone (what a vertex test would report).
    pub vertex_value: f64,
    /// Cells bounded.
    pub cells: usize,
    /// Termination reason.
    pub status: WorstCaseStatus,
}

#[derive(Clone, Debug)]
enum Band {
    /// `ω ∈ w`.
    Omega(Interval),
    /// `ω = 1/z`, `z ∈ z` (z = 0 is ω = ∞).
    Tail(Interval),
}

#[derive(Clone, Debug)]
struct Cell {
    p: Vec<Interval>,
    band: Band,
    ub: f64,
}

impl PartialEq for Cell {
    fn eq(&self, o: &Self) -> bool {
        self.ub.total_cmp(&o.ub).is_eq()
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.ub.total_cmp(&o.ub)
    }
}

/// Bisect a band: geometric midpoint for `ω ⊂ (0, ∞)`, arithmetic when it starts at 0, and the
/// tail in `z = 1/ω`.
fn split_band(band: &Band) -> (Band, Band) {
    match band {
        Band::Omega(w) if w.lo > 0.0 => {
            let m = (w.lo * w.hi).sqrt().clamp(w.lo, w.hi);
            (
                Band::Omega(Interval::new(w.lo, m)),
                Band::Omega(Interval::new(m, w.hi)),
            )
        }
        Band::Omega(w) => {
            let (a, b) = w.split();
            (Band::Omega(a), Band::Omega(b))
        }
        Band::Tail(z) => {
            let (a, b) = z.split();
            (Band::Tail(a), Band::Tail(b))
        }
    }
}

/// Bound a cell: `None` when it provably holds no negative-axis crossing.
fn bound<F: ParamFamily>(fam: &F, p: &[Interval], band: &Band) -> Option<f64> {
    let tf = fam.build::<Interval>(p);
    match band {
        Band::Omega(w) => band_bound(&tf, *w),
        Band::Tail(z) => tail_bound(&tf, *z),
    }
}

/// Point scans per local ascent of the lower bound (each a short scan around one crossing).
const ASCENT_EVALS: usize = 200;
/// Ascents started from improved cell centres during the search (the first, from the vertices,
/// is extra): enough to follow the best point into the right basin, bounded so a family with
/// many local maxima cannot turn the search into a sampling loop.
const MAX_ASCENTS: usize = 20;

/// Certified worst (largest) phase-crossover magnitude over the box `pbox`, all parameters
/// varying jointly; see the module documentation for the guarantee.
pub fn worst_crossover<F: ParamFamily>(
    fam: &F,
    pbox: &[Interval],
    opts: &WorstCaseOptions,
) -> Result<WorstCase, FreqError> {
    let d = fam.dim();
    if pbox.len() != d || pbox.iter().any(|i| !i.is_finite()) {
        return Err(FreqError::BadBox {
            got: pbox.len(),
            want: d,
        });
    }
    let (wlo, whi) = opts.omega_range;
    if !(wlo > 0.0 && whi > wlo && whi.is_finite()) {
        return Err(FreqError::BadRange(wlo, whi));
    }
    if !(opts.rel_tol >= 0.0 && opts.abs_tol >= 0.0) || opts.max_cells == 0 {
        return Err(FreqError::BadOptions(
            "tolerances must be >= 0 and max_cells > 0",
        ));
    }
    // Initial lower bound: centre and vertices (all 2^d when d ≤ 10).
    let mut best: Option<WorstPoint> = None;
    let centre: Vec<f64> = pbox.iter().map(|i| i.mid()).collect();
    better(
        &mut best,
        point_crossing(fam, &centre, wlo, whi, opts.per_decade),
    );
    let mut vertex_value: f64 = 0.0;
    if d <= 10 {
        for m in 0..(1usize << d) {
            let v: Vec<f64> = (0..d)
                .map(|i| {
                    if m >> i & 1 == 1 {
                        pbox[i].hi
                    } else {
                        pbox[i].lo
                    }
                })
                .collect();
            let c = point_crossing(fam, &v, wlo, whi, opts.per_decade);
            if let Some(c) = &c {
                vertex_value = vertex_value.max(c.mag);
            }
            better(&mut best, c);
        }
    }
    best = best.map(|b| ascend(fam, pbox, b, ASCENT_EVALS));
    let mut ascents_left = MAX_ASCENTS;
    let lower = |b: &Option<WorstPoint>| b.as_ref().map_or(0.0, |b| b.mag);
    let z_hi = (Interval::point(1.0) / Interval::point(whi)).hi;
    let init = [
        Band::Omega(Interval::new(0.0, wlo)),
        Band::Omega(Interval::new(wlo, whi)),
        Band::Tail(Interval::new(0.0, z_hi)),
    ];
    let mut heap = BinaryHeap::new();
    let mut cells = 0usize;
    for band in init {
        cells += 1;
        if let Some(ub) = bound(fam, pbox, &band) {
            heap.push(Cell {
                p: pbox.to_vec(),
                band,
                ub,
            });
        }
    }
    let widths: Vec<f64> = pbox.iter().map(|i| i.hi - i.lo).collect();
    let mut status = WorstCaseStatus::Converged;
    while let Some(cell) = heap.pop() {
        let lb = lower(&best);
        if cell.ub <= lb + opts.abs_tol.max(opts.rel_tol * lb) {
            heap.push(cell);
            break;
        }
        if cells >= opts.max_cells {
            heap.push(cell);
            status = WorstCaseStatus::CellBudget;
            break;
        }
        // Lower bound from the cell's centre parameters, inside its band; an improvement is
        // followed by a local ascent (while the ascent budget lasts).
        let pm: Vec<f64> = cell.p.iter().map(|i| i.mid()).collect();
        if let Band::Omega(w) = &cell.band {
            let found = w.lo > 0.0 && better(&mut best, point_crossing(fam, &pm, w.lo, w.hi, 8));
            if found && ascents_left > 0 {
                ascents_left -= 1;
                best = best.map(|b| ascend(fam, pbox, b, ASCENT_EVALS));
            }
        }
        // Trial splits: bisect the frequency band and every parameter side that is not already
        // tiny, bound both children, and keep the split with the smallest total excess of the
        // child bounds over the best value found (the plain "widest side" rule wastes splits on
        // parameters that a resonant factor does not depend on).
        let mut trials: Vec<[(Vec<Interval>, Band); 2]> = Vec::with_capacity(d + 1);
        let (a, b) = split_band(&cell.band);
        trials.push([(cell.p.clone(), a), (cell.p.clone(), b)]);
        for k in 0..d {
            if widths[k] > 0.0 && cell.p[k].hi - cell.p[k].lo > 1e-9 * widths[k] {
                let (a, b) = cell.p[k].split();
                let mut pa = cell.p.clone();
                let mut pb = cell.p.clone();
                pa[k] = a;
                pb[k] = b;
                trials.push([(pa, cell.band.clone()), (pb, cell.band.clone())]);
            }
        }
        let mut chosen: Option<(f64, Vec<Cell>)> = None;
        for t in trials {
            let mut kids = Vec::with_capacity(2);
            let mut worst = 0.0;
            let lb = lower(&best);
            for (p, band) in t {
                cells += 1;
                if let Some(ub) = bound(fam, &p, &band) {
                    worst += (ub - lb).max(0.0);
                    kids.push(Cell { p, band, ub });
                }
            }
            if chosen.as_ref().is_none_or(|c| worst < c.0) {
                chosen = Some((worst, kids));
            }
        }
        for c in chosen.map(|c| c.1).unwrap_or_default() {
            if c.ub > lower(&best) {
                heap.push(c);
            }
        }
    }
    let lb = lower(&best);
    let upper = heap.iter().map(|c| c.ub).fold(lb, f64::max);
    Ok(WorstCase {
        lower: lb,
        best,
        upper,
        vertex_value,
        cells,
        status,
    })
}

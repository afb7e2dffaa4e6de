//! Lower bounds on γ: actual crossings at chosen parameter points, improved by a local ascent.
//!
//! Why an ascent: the branch-and-bound stops when the best cell bound is within the tolerance of
//! the best crossing found, so a lower bound that lags behind γ costs cells. Cell centres alone
//! approach an interior or boundary maximum only as fast as the cells shrink; a compass search from
//! the best point (each step a cheap point scan in a narrow band around the current crossing)
//! reaches it to many digits at once. Any crossing found is a valid lower bound, so the ascent
//! needs no guarantee of its own.
use super::response::phase_crossovers;
use super::tf::Tf;
use super::worst::{ParamFamily, WorstPoint};
use crate::interval::Interval;

/// Best crossing of the point family at `p` within `[a, b]` (`0 < a < b`).
pub fn point_crossing<F: ParamFamily>(
    fam: &F,
    p: &[f64],
    a: f64,
    b: f64,
    per_decade: usize,
) -> Option<WorstPoint> {
    let tf: Tf<f64> = fam.build::<f64>(p);
    let c = phase_crossovers(&tf, a, b, per_decade).ok()?;
    c.into_iter()
        .filter(|c| c.mag.is_finite())
        .max_by(|x, y| x.mag.total_cmp(&y.mag))
        .map(|c| WorstPoint {
            params: p.to_vec(),
            w: c.w,
            mag: c.mag,
        })
}

/// Replace `best` by `cand` when larger; whether it was.
pub fn better(best: &mut Option<WorstPoint>, cand: Option<WorstPoint>) -> bool {
    match cand {
        Some(c) if best.as_ref().is_none_or(|b| c.mag > b.mag) => {
            *best = Some(c);
            true
        }
        _ => false,
    }
}

/// Compass search for a larger crossing from `start`, within `pbox`, using at most `evals` point
/// scans: try `±step` along each parameter (clamped to the box), move on the first improvement,
/// halve all steps when none improves. Each scan covers `[w/2, 2w]` around the current crossing.
pub fn ascend<F: ParamFamily>(
    fam: &F,
    pbox: &[Interval],
    start: WorstPoint,
    evals: usize,
) -> WorstPoint {
    let widths: Vec<f64> = pbox.iter().map(|i| i.hi - i.lo).collect();
    let mut step: Vec<f64> = widths.iter().map(|w| 0.25 * w).collect();
    let mut cur = start;
    let mut used = 0;
    let live = |s: &[f64]| s.iter().zip(&widths).any(|(s, w)| *s > 1e-9 * w);
    while used < evals && live(&step) {
        let mut improved = false;
        'dims: for k in 0..pbox.len() {
            for sign in [1.0, -1.0] {
                let mut p = cur.params.clone();
                p[k] = (p[k] + sign * step[k]).clamp(pbox[k].lo, pbox[k].hi);
                if p[k] == cur.params[k] || used >= evals {
                    continue;
                }
                used += 1;
                let cand = point_crossing(fam, &p, 0.5 * cur.w, 2.0 * cur.w, 50);
                if let Some(c) = cand.filter(|c| c.mag > cur.mag) {
                    cur = c;
                    improved = true;
                    break 'dims;
                }
            }
        }
        if !improved {
            step.iter_mut().for_each(|s| *s *= 0.5);
        }
    }
    cur
}

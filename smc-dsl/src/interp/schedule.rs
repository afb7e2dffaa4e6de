//! The scheduled P̂(x_s) of a chapter-3 `hinf` design (Example 2), looked up exactly as the
//! generated `p_schedule` does: cell u = x_s·(1/h) + (−lo/h), clamped to the table (∂P̂ = 0
//! outside), P̂ = a + f·(b − a), ∂P̂ = (b − a)·(1/h). The same arithmetic in the same order, so the
//! interpreter and the generated controller agree to rounding, not only to the interpolation.

use crate::design::hinf::Scheduled;
use crate::sym::Id;

/// The table and the symbols the laws use for P̂ᵢⱼ and ∂P̂ᵢⱼ/∂x_s.
#[derive(Debug, Clone)]
pub(super) struct Lookup {
    /// Index of x_s among the states.
    state: usize,
    inv_h: f64,
    off: f64,
    /// Per cell: the upper triangles of P at its two ends, `[a…, b…]`.
    cells: Vec<Vec<f64>>,
    p: Vec<Id>,
    dp: Vec<Id>,
}

impl Lookup {
    /// `None` when the scheduling variable is not a state (the design rejects that already).
    pub(super) fn new(sch: &Scheduled, states: &[Id]) -> Option<Self> {
        let t = &sch.table;
        let state = states.iter().position(|s| *s == t.var)?;
        let cells = t
            .nodes
            .windows(2)
            .map(|w| {
                sch.p
                    .iter()
                    .map(|&(i, j, _)| w[0][(i, j)])
                    .chain(sch.p.iter().map(|&(i, j, _)| w[1][(i, j)]))
                    .collect()
            })
            .collect();
        Some(Lookup {
            state,
            inv_h: 1.0 / t.h(),
            off: -t.lo / t.h(),
            cells,
            p: sch.p.iter().map(|p| p.2).collect(),
            dp: sch.dp.iter().map(|p| p.2).collect(),
        })
    }

    /// The leaves (P̂ᵢⱼ and ∂P̂ᵢⱼ values) at the measured state; `None` for a non-finite x_s
    /// (the generated controller then outputs a fault sample).
    pub(super) fn leaves(&self, x: &[f64]) -> Option<Vec<(Id, f64)>> {
        let u = x.get(self.state)? * self.inv_h + self.off;
        if !u.is_finite() {
            return None;
        }
        let n = self.cells.len();
        let (cell, f, slope) = if u <= 0.0 {
            (0, 0.0, 0.0)
        } else if u >= n as f64 {
            (n.checked_sub(1)?, 1.0, 0.0)
        } else {
            let c = u as usize;
            (c, u - c as f64, self.inv_h)
        };
        let row = self.cells.get(cell)?;
        let k = self.p.len();
        let (a, b) = row.split_at(k);
        let mut out = Vec::with_capacity(2 * k);
        for ((id, a), b) in self.p.iter().zip(a).zip(b) {
            out.push((*id, a + f * (b - a)));
        }
        for ((id, a), b) in self.dp.iter().zip(a).zip(b) {
            out.push((*id, (b - a) * slope));
        }
        Some(out)
    }
}

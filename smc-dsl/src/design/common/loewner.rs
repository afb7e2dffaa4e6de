//! A sound constant Loewner upper bound W̄ ⪰ W(x) of a symmetric matrix of expressions over the
//! declared domain, for the Riccati inequalities (3.25) (W = C1C1ᵀ) and (4.15) (W = NNᵀ).
//!
//! Both inequalities are monotone in W (the −PWP/(4ρ²) term), so a P certified at one constant
//! W̄ ⪰ W(x) is certified for every x. A matrix bound keeps W's shape: a constant W is used as it
//! is (the exact case), and a W that varies in a few entries is not inflated to λmax·I in every
//! direction, which is what Remark 3.1's scalar bound σ̄²I does.

use super::bounds::DesignBox;
use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;
use solvers::interval::Interval;

/// A constant upper bound of W(x) over the domain.
#[derive(Clone, Debug)]
pub struct LoewnerBound {
    /// W̄ ⪰ W(x) for every x in the domain (W itself when W is constant).
    pub matrix: DMatrix<f64>,
    /// The largest λmax(W) found at the subdivision's box centres: a lower estimate of
    /// sup λmax(W(x)), to say how tight the bound is.
    pub sampled_lambda_max: f64,
    /// Whether W is constant (W̄ = W, nothing is bounded).
    pub exact: bool,
    /// A second bound W_c + D with a diagonal D of per-row deviations (Gershgorin): tighter
    /// than `matrix` where W varies in a few rows only, looser where off-diagonal entries vary
    /// much; `None` for a constant W. Neither is ⪯ the other in general.
    pub diagonal: Option<DMatrix<f64>>,
}

impl LoewnerBound {
    /// `diagonal` where it is ⪯ `matrix` (then it is the tighter bound in every direction), else
    /// `matrix`: one bound for a design that solves one LMI.
    pub fn tightest(&self) -> DMatrix<f64> {
        match &self.diagonal {
            Some(d) if (&self.matrix - d).symmetric_eigenvalues().min() >= 0.0 => d.clone(),
            _ => self.matrix.clone(),
        }
    }
}

/// A sound constant bound W̄ ⪰ W(x) for every x in the domain. `what` names W in errors
/// ("C1·C1ᵀ", "N(e)N(e)ᵀ").
///
/// Each entry of W is enclosed by interval arithmetic on every box of a subdivision of the
/// domain along the symbols W depends on (≤ 4096 boxes). On a box, W − W_mid has entries bounded
/// by the radii, so W ⪯ W_mid + diag(Σ_j rad_ij) (a diagonally dominant difference is ⪰ 0). With
/// the centre W_c of all boxes' midpoints, W ⪯ W_c + λI with λ = max_k λmax(W_k − W_c): one
/// constant matrix instead of thousands. The same deviations bounded row by row,
/// |W − W_c|_ij ≤ |W_k − W_c|_ij + rad_ij, give the diagonal alternative W_c + diag(max_k Σ_j ·).
pub fn upper_bound(m: &Model, w: &[Vec<Id>], what: &str) -> Result<LoewnerBound, String> {
    let n = w.len();
    let consts: Option<Vec<f64>> = w.iter().flatten().map(|&e| m.arena.as_const(e)).collect();
    if let Some(c) = consts {
        let wm = DMatrix::from_row_slice(n, n, &c);
        let wm = (&wm + wm.transpose()) * 0.5;
        let l = wm.clone().symmetric_eigen().eigenvalues.max();
        return Ok(LoewnerBound {
            matrix: wm,
            sampled_lambda_max: l,
            exact: true,
            diagonal: None,
        });
    }
    let mut vars: Vec<Id> = Vec::new();
    for &e in w.iter().flatten() {
        for s in m.arena.free_syms(e) {
            if !vars.contains(&s) {
                vars.push(s);
            }
        }
    }
    let design_box = DesignBox::of(m);
    let ranges: Vec<Interval> = vars
        .iter()
        .map(|v| {
            let name = m.arena.sym_name(*v).unwrap_or("?");
            design_box
                .get(*v)
                .filter(|iv| iv.is_finite())
                .ok_or_else(|| {
                    format!(
                        "{what} depends on `{name}`, which has no finite range in the domain or the parameter box; declare `domain: {{ {name} in [lo, hi], … }}`"
                    )
                })
        })
        .collect::<Result<_, _>>()?;
    let k = match vars.len() {
        1 => 4096,
        2 => 64,
        3 => 16,
        4 => 8,
        _ => 2,
    };
    let total = (k as u64).pow(vars.len() as u32).min(1 << 16);
    let mut boxes: Vec<(DMatrix<f64>, DMatrix<f64>)> = Vec::new();
    for idx in 0..total {
        let mut rem = idx;
        let sub: Vec<Interval> = ranges
            .iter()
            .map(|r| {
                let i = (rem % k as u64) as f64;
                rem /= k as u64;
                let h = (r.hi - r.lo) / k as f64;
                Interval::new(r.lo + i * h, (r.lo + (i + 1.0) * h).min(r.hi))
            })
            .collect();
        let env = |s: Id| -> Option<Interval> { vars.iter().position(|v| *v == s).map(|i| sub[i]) };
        let mut mid = DMatrix::zeros(n, n);
        let mut rad = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let iv = m
                    .arena
                    .eval_interval(w[i][j], &env)
                    .map_err(|e| e.to_string())?;
                if !iv.is_finite() {
                    return Err(format!("{what} is unbounded over the domain"));
                }
                mid[(i, j)] = 0.5 * (iv.lo + iv.hi);
                // rounding of the midpoint is covered by widening the radius
                rad[(i, j)] = 0.5 * (iv.hi - iv.lo) * (1.0 + 1e-12) + 1e-15 * mid[(i, j)].abs();
            }
        }
        let mid = (&mid + mid.transpose()) * 0.5;
        boxes.push((mid, rad));
    }
    let count = boxes.len() as f64;
    let centre = boxes
        .iter()
        .fold(DMatrix::zeros(n, n), |acc, (mid, _)| acc + mid)
        / count;
    let mut lambda = f64::NEG_INFINITY;
    let mut sampled: f64 = f64::NEG_INFINITY;
    let mut rows = vec![0.0f64; n];
    for (mid, rad) in &boxes {
        for (i, row) in rows.iter_mut().enumerate() {
            let dev = (0..n)
                .map(|j| {
                    let a = (mid[(i, j)] - centre[(i, j)]).abs() + rad[(i, j)];
                    let b = (mid[(j, i)] - centre[(j, i)]).abs() + rad[(j, i)];
                    a.max(b)
                })
                .sum::<f64>();
            *row = row.max(dev);
        }
        let mut d = mid - &centre;
        for i in 0..n {
            d[(i, i)] += (0..n).map(|j| rad[(i, j)]).sum::<f64>();
        }
        let d = (&d + d.transpose()) * 0.5;
        lambda = lambda.max(d.symmetric_eigen().eigenvalues.max());
        sampled = sampled.max(mid.clone().symmetric_eigen().eigenvalues.max());
    }
    // a tiny relative pad covers the rounding of the eigenvalue computation
    let lambda = lambda.max(0.0) * (1.0 + 1e-9) + 1e-12;
    let pad = |v: f64| v * (1.0 + 1e-12) + 1e-12 + 1e-15 * v.abs();
    let diagonal = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        n,
        rows.iter().map(|&r| pad(r)),
    ));
    Ok(LoewnerBound {
        matrix: &centre + DMatrix::identity(n, n) * lambda,
        sampled_lambda_max: sampled,
        exact: false,
        diagonal: Some(centre + diagonal),
    })
}

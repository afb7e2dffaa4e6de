//! A sound upper bound of λmax(W(x)) for a symmetric matrix of expressions over a box, by
//! branch and bound: each cell's entries are enclosed by the natural interval extension
//! intersected with the mean-value form (width O(h²)); λmax over a cell is bounded by the
//! monotone closed form for 2×2 (λmax increases with W11, W22 and |W12|) or by Gershgorin.
//! Cells whose bound cannot exceed the best value found at a cell centre (plus the tolerance)
//! are dropped; the rest are bisected until the gap closes or the cell budget runs out.

use crate::sym::{Arena, Id};
use solvers::interval::Interval;

/// The bound and how it was reached.
#[derive(Clone, Copy, Debug)]
pub struct EigBound {
    /// Sound upper bound of λmax(W(x)) over the box.
    pub upper: f64,
    /// The largest λmax found at a cell centre (a lower bound of the supremum).
    pub sampled: f64,
    /// Cells evaluated.
    pub cells: usize,
}

struct Entry {
    f: Id,
    grads: Vec<Id>,
}

fn enclose(a: &Arena, e: &Entry, vars: &[Id], cell: &[Interval]) -> Result<Interval, String> {
    let env = |s: Id| vars.iter().position(|&v| v == s).map(|k| cell[k]);
    let nat = a.eval_interval(e.f, &env).map_err(|x| x.to_string())?;
    let centre: Vec<Interval> = cell.iter().map(|c| Interval::point(c.mid())).collect();
    let cenv = |s: Id| vars.iter().position(|&v| v == s).map(|k| centre[k]);
    let mut mv = a.eval_interval(e.f, &cenv).map_err(|x| x.to_string())?;
    for (k, &g) in e.grads.iter().enumerate() {
        let gi = a.eval_interval(g, &env).map_err(|x| x.to_string())?;
        mv = mv + gi * (cell[k] - Interval::point(cell[k].mid()));
    }
    Ok(nat.intersect(mv).unwrap_or(nat))
}

pub(crate) fn eig_upper(w: &[Vec<Interval>]) -> f64 {
    let n = w.len();
    let up = |v: f64| v + v.abs() * 1e-12 + 1e-15;
    match n {
        1 => up(w[0][0].hi),
        2 => {
            let (p, q, s) = (w[0][0].hi, w[1][1].hi, w[0][1].mag().max(w[1][0].mag()));
            up(0.5 * (p + q) + (0.25 * (p - q) * (p - q) + s * s).sqrt())
        }
        _ => (0..n)
            .map(|i| {
                up(w[i][i].hi
                    + (0..n)
                        .filter(|&j| j != i)
                        .map(|j| w[i][j].mag())
                        .sum::<f64>())
            })
            .fold(f64::NEG_INFINITY, f64::max),
    }
}

fn eig_at(a: &Arena, w: &[Vec<Id>], vars: &[Id], pt: &[f64]) -> Result<f64, String> {
    let n = w.len();
    let env = |s: Id| vars.iter().position(|&v| v == s).map(|k| pt[k]);
    let mut m = nalgebra::DMatrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = a.eval(w[i][j], &env).map_err(|x| x.to_string())?;
        }
    }
    let m = (&m + m.transpose()) * 0.5;
    Ok(m.symmetric_eigenvalues().max())
}

/// Bound λmax(W) over `vars ∈ boxes`. `rel_tol` is the gap at which refinement stops.
pub fn lambda_max_bound(
    a: &mut Arena,
    w: &[Vec<Id>],
    vars: &[Id],
    boxes: &[Interval],
    rel_tol: f64,
    budget: usize,
) -> Result<EigBound, String> {
    let n = w.len();
    let mut entries: Vec<Vec<Entry>> = Vec::with_capacity(n);
    for row in w {
        let mut r = Vec::with_capacity(n);
        for &f in row {
            let mut grads = Vec::with_capacity(vars.len());
            for &v in vars {
                let g = a.diff(f, v).map_err(|e| e.to_string())?;
                grads.push(a.simplify(g).map(|x| x.0).unwrap_or(g));
            }
            r.push(Entry { f, grads });
        }
        entries.push(r);
    }
    let a: &Arena = a;
    let d = vars.len();
    let per_dim = if d == 0 {
        1
    } else {
        ((64f64).powf(2.0 / d as f64).round() as usize).clamp(2, 64)
    };
    // initial uniform grid
    let mut cells: Vec<Vec<Interval>> = vec![Vec::new()];
    for b in boxes {
        let mut next = Vec::new();
        for c in &cells {
            for k in 0..per_dim {
                let lo = b.lo + (b.hi - b.lo) * k as f64 / per_dim as f64;
                let hi = if k + 1 == per_dim {
                    b.hi
                } else {
                    b.lo + (b.hi - b.lo) * (k + 1) as f64 / per_dim as f64
                };
                let mut c2 = c.clone();
                c2.push(Interval::new(lo, hi));
                next.push(c2);
            }
        }
        cells = next;
    }
    let (mut sampled, mut dropped, mut evaluated) = (f64::NEG_INFINITY, f64::NEG_INFINITY, 0usize);
    loop {
        let mut scored = Vec::with_capacity(cells.len());
        for c in &cells {
            let mut wi = vec![vec![Interval::point(0.0); n]; n];
            for i in 0..n {
                for j in 0..n {
                    wi[i][j] = enclose(a, &entries[i][j], vars, c)?;
                }
            }
            let ub = eig_upper(&wi);
            let centre: Vec<f64> = c.iter().map(|x| x.mid()).collect();
            sampled = sampled.max(eig_at(a, w, vars, &centre)?);
            scored.push((ub, c.clone()));
            evaluated += 1;
        }
        let tol = rel_tol * sampled.abs().max(1.0);
        let mut keep = Vec::new();
        let mut top = dropped;
        for (ub, c) in scored {
            if !ub.is_finite() {
                return Err("λmax(C1·C1ᵀ) is unbounded on a cell of the domain".into());
            }
            if ub <= sampled + tol {
                dropped = dropped.max(ub);
            } else {
                top = top.max(ub);
                keep.push(c);
            }
        }
        top = top.max(dropped);
        if keep.is_empty() || d == 0 || evaluated + keep.len() * 2 > budget {
            return Ok(EigBound {
                upper: top.max(sampled),
                sampled,
                cells: evaluated,
            });
        }
        // bisect every kept cell along its widest side
        cells = Vec::with_capacity(keep.len() * 2);
        for c in keep {
            let (k, _) = c.iter().enumerate().fold((0, -1.0), |acc, (k, x)| {
                if x.width() > acc.1 {
                    (k, x.width())
                } else {
                    acc
                }
            });
            let (l, r) = c[k].split();
            let mut c1 = c.clone();
            c1[k] = l;
            let mut c2 = c;
            c2[k] = r;
            cells.push(c1);
            cells.push(c2);
        }
    }
}

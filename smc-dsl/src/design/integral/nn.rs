//! The sound constant Loewner bound W̄ ⪰ N(e)N(e)ᵀ over the domain that the Riccati LMI (4.15)
//! of the integral design is solved with.

use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;
use solvers::interval::Interval;

/// A sound constant bound W̄ ⪰ W(e) = N(e)N(e)ᵀ for every e in the domain, and a lower estimate
/// of max σ_max(N)² (at the box centres), and whether W is constant.
///
/// Each entry of W is enclosed by interval arithmetic on every box of a subdivision of the
/// domain along the states W depends on (≤ 4096 boxes). On a box, W − W_mid has entries bounded
/// by the radii, so W ⪯ W_mid + diag(Σ_j rad_ij) (Gershgorin). With the centre W_c of all boxes'
/// midpoints, W ⪯ W_c + λ I with λ = max_k λ_max(W_k − W_c), one LMI point instead of thousands.
/// The LMI is monotone in W (the −W/(2ρ²) term), so a P certified at W̄ is certified for all e.
pub fn nn_bound(m: &Model, w: &[Vec<Id>]) -> Result<(DMatrix<f64>, f64, bool), String> {
    let n = w.len();
    let consts: Option<Vec<f64>> = w.iter().flatten().map(|&e| m.arena.as_const(e)).collect();
    if let Some(c) = consts {
        let wm = DMatrix::from_row_slice(n, n, &c);
        let l = wm.clone().symmetric_eigen().eigenvalues.max();
        return Ok((wm, l, true));
    }
    let mut vars: Vec<Id> = Vec::new();
    for &e in w.iter().flatten() {
        for s in m.arena.free_syms(e) {
            if !vars.contains(&s) {
                vars.push(s);
            }
        }
    }
    let ranges: Vec<Interval> = vars
        .iter()
        .map(|v| {
            m.domain
                .iter()
                .find(|(d, _)| d == v)
                .map(|d| d.1)
                .ok_or_else(|| {
                    format!(
                        "N(e)N(e)ᵀ depends on `{}`, which has no `domain` bound; declare `domain: {{ {} in [lo, hi], … }}`",
                        m.arena.sym_name(*v).unwrap_or("?"),
                        m.arena.sym_name(*v).unwrap_or("x1")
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
                    return Err("N(e)N(e)ᵀ is unbounded over the domain".into());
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
    let mut smax2: f64 = 0.0;
    for (mid, rad) in &boxes {
        let mut d = mid - &centre;
        for i in 0..n {
            d[(i, i)] += (0..n).map(|j| rad[(i, j)]).sum::<f64>();
        }
        let d = (&d + d.transpose()) * 0.5;
        lambda = lambda.max(d.symmetric_eigen().eigenvalues.max());
        smax2 = smax2.max(mid.clone().symmetric_eigen().eigenvalues.max());
    }
    // a tiny relative pad covers the rounding of the eigenvalue computation
    let lambda = lambda.max(0.0) * (1.0 + 1e-9) + 1e-12;
    Ok((centre + DMatrix::identity(n, n) * lambda, smax2, false))
}

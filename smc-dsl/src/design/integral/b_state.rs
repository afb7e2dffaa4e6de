//! A state-dependent input matrix B(e) in the integral surface (thesis (4.1), (4.10), (4.15)).
//!
//! Where B enters the proof: κ = −(1/r)B(e)ᵀPe (4.10) is evaluated per sample with the true
//! B(e); N(e) = (I − B(HB)⁻¹H)E(e) of (4.9) is formed symbolically with the symbolic (HB(e))⁻¹
//! (whose uniform invertibility is the interval check of `hb.invertible`) and bounded by the
//! same sound W̄ ⪰ N(e)N(e)ᵀ as the constant case; and (4.15) needs, at every e of the domain,
//!
//! ```text
//! ½(PF + FᵀP) − P[B(e)B(e)ᵀ/r − N(e)N(e)ᵀ/(4ρ²)]P + γ3·I ≺ 0.
//! ```
//!
//! B(e)B(e)ᵀ enters with a minus sign, so any Loewner lower bound L ⪯ B(e)B(e)ᵀ (for all e) gives
//! a residual R(P; L) ⪰ R(P; B(e)); certifying R(P; L) ≺ 0 certifies (4.15) for every e. With
//! B0 the midpoint of B(e)'s entrywise interval hull and Δ(e) = B(e) − B0,
//!
//! ```text
//! BBᵀ = B0B0ᵀ + B0Δᵀ + ΔB0ᵀ + ΔΔᵀ ⪰ (1 − θ)B0B0ᵀ + (1 − 1/θ)ΔΔᵀ ⪰ (1 − θ)B0B0ᵀ − (1/θ − 1)δ̄²I
//! ```
//!
//! for every θ ∈ (0, 1), because (√θB0 + Δ/√θ)(√θB0 + Δ/√θ)ᵀ ⪰ 0 and ΔΔᵀ ⪯ ‖Δ‖²I ⪯ δ̄²I with
//! δ̄ = ‖[rad_ij]‖_F ≥ ‖Δ(e)‖_F ≥ ‖Δ(e)‖ (each |Δ_ij(e)| ≤ rad_ij, the radius of the entry's
//! interval enclosure over the domain); where B varies in a few rows only, the diagonal
//! D = diag(Σ_k (RRᵀ)_ik) ⪰ ΔΔᵀ (R the radii) is ⪯ δ̄²I and replaces it. The LMI layer takes B and
//! W: L/r − W̄/(4ρ²) is exactly B′B′ᵀ/r − W′/(4ρ²) with B′ = √(1 − θ)·B0 and
//! W′ = W̄ + (4ρ²/r)(1/θ − 1)·D (D = δ̄²I or the diagonal one), so (4.15) is
//! solved and certified at B′, W′ (at every vertex of F's hull), θ scanned over 0.05, 0.10, …,
//! 0.95 and the certified θ with the largest margin kept. The price of the bound is the extra
//! (1/θ − 1)δ̄²/r in the unmatched-disturbance term: it works when B varies little over the domain.

use crate::ir::Model;
use crate::sym::{Arena, Id};
use nalgebra::DMatrix;

/// B(e)'s interval hull: its midpoint B0 and δ̄ ≥ max ‖B(e) − B0‖ over the domain.
#[derive(Clone, Debug)]
pub(super) struct BHull {
    /// The midpoint matrix.
    pub b0: DMatrix<f64>,
    /// δ̄ = ‖entrywise radii‖_F.
    pub delta: f64,
    /// The entrywise radii R ≥ |B(e) − B0|.
    pub radii: DMatrix<f64>,
}

impl BHull {
    /// A constant D ⪰ ΔBΔBᵀ for every ΔB = B(e) − B0: with S = RRᵀ ≥ |ΔBΔBᵀ| entrywise,
    /// D = diag(Σ_k S_ik) (D − ΔBΔBᵀ is diagonally dominant), where that is ⪯ δ̄²I (B varies in a
    /// few rows only), else δ̄²I.
    pub fn variation_bound(&self) -> DMatrix<f64> {
        let n = self.b0.nrows();
        let s = &self.radii * self.radii.transpose();
        let rows: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|k| s[(i, k)]).sum::<f64>() * (1.0 + 1e-12))
            .collect();
        let d2 = self.delta * self.delta;
        if rows.iter().all(|&r| r <= d2) {
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(rows))
        } else {
            DMatrix::identity(n, n) * d2
        }
    }
}

/// The θ scanned for the Loewner lower bound.
pub(super) const THETAS: [f64; 19] = [
    0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85,
    0.9, 0.95,
];

/// The hull of B(e) (rows `b[i][k]`) over the domain.
pub(super) fn b_hull(m: &Model, b: &[Vec<Id>]) -> Result<BHull, String> {
    let n = b.len();
    let mi = b.first().map_or(0, Vec::len);
    let mut b0 = DMatrix::zeros(n, mi);
    let mut radii = DMatrix::zeros(n, mi);
    let mut d2 = 0.0;
    for (i, row) in b.iter().enumerate() {
        for (k, &e) in row.iter().enumerate() {
            match m.arena.as_const(e) {
                Some(c) => b0[(i, k)] = c,
                None => {
                    let iv = crate::design::common::bounds::eval_over_domain(m, e)?;
                    b0[(i, k)] = iv.mid();
                    // the radius about the rounded midpoint, padded for its rounding
                    let rad = (iv.hi - b0[(i, k)]).max(b0[(i, k)] - iv.lo) * (1.0 + 1e-12)
                        + 1e-15 * b0[(i, k)].abs();
                    radii[(i, k)] = rad;
                    d2 += rad * rad;
                }
            }
        }
    }
    Ok(BHull {
        b0,
        delta: d2.sqrt() * (1.0 + 1e-12),
        radii,
    })
}

/// B′ = √(1 − θ)·B0 and W′ = W̄ + (4ρ²/r)(1/θ − 1)·D with D ⪰ ΔBΔBᵀ
/// ([`BHull::variation_bound`], at most δ̄²I): (4.15) at B′, W′ implies it at B(e).
pub(super) fn loewner_b_w(
    hull: &BHull,
    wbar: &DMatrix<f64>,
    r: f64,
    rho: f64,
    theta: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let scale = 4.0 * rho * rho / r * (1.0 / theta - 1.0);
    // pad upwards: W′ only needs to dominate
    let extra = hull.variation_bound() * (scale * (1.0 + 1e-12));
    (
        &hull.b0 * (1.0 - theta).sqrt() * (1.0 - 1e-15),
        wbar + extra,
    )
}

/// M(e) = I − B(e)(HB(e))⁻¹H symbolically, `inv` row-major m×m, H row-major m×n.
pub(super) fn m_symbolic(a: &mut Arena, b: &[Vec<Id>], inv: &[Id], h: &[f64]) -> Vec<Vec<Id>> {
    let n = b.len();
    let mi = b.first().map_or(0, Vec::len);
    let zero = a.num(0.0);
    let one = a.num(1.0);
    // G = (HB)⁻¹H, m×n
    let mut g = vec![vec![zero; n]; mi];
    for (r, row) in g.iter_mut().enumerate() {
        for (k, gk) in row.iter_mut().enumerate() {
            let mut s = zero;
            for c in 0..mi {
                let hc = h[c * n + k];
                if hc != 0.0 {
                    let hn = a.num(hc);
                    let t = a.mul(inv[r * mi + c], hn);
                    s = a.add(s, t);
                }
            }
            *gk = s;
        }
    }
    let mut out = vec![vec![zero; n]; n];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, o) in row.iter_mut().enumerate() {
            let mut s = if i == k { one } else { zero };
            for (r, gr) in g.iter().enumerate() {
                let t = a.mul(b[i][r], gr[k]);
                s = a.sub(s, t);
            }
            *o = a.simplify(s).map(|x| x.0).unwrap_or(s);
        }
    }
    out
}

#[cfg(test)]
#[path = "b_state_tests.rs"]
mod tests;

//! The m×m matrix HB of the integral sliding-mode design with m ≥ 1 inputs (thesis (4.4)–(4.5)):
//! its entries, the sound invertibility check, its inverse (for κ = −(HB)⁻¹Hf of the linear
//! baseline and for N = (I − B(HB)⁻¹H)E) and the gain g ≥ ‖(HB)⁻¹H‖ that β of (4.5) multiplies
//! β_u with.
//!
//! A constant HB (constant B) is inverted numerically; its smallest singular value is the
//! invertibility margin and g is the spectral norm, padded for the rounding of the SVD. A
//! state-dependent HB(e) is inverted symbolically by the adjugate (m ≤ 3), its determinant is
//! enclosed by interval arithmetic over the domain (min |det HB(e)| > 0 is the sound uniform
//! invertibility the thesis assumes), and g is the Frobenius norm ‖(HB)⁻¹H‖_F ≥ ‖(HB)⁻¹H‖,
//! evaluated per sample.

use crate::design::checks::{Check, CheckKind};
use crate::design::common::bounds::eval_over_domain;
use crate::diag::SpanRange;
use crate::ir::Model;
use crate::sym::{Arena, Id};
use nalgebra::DMatrix;

/// The remedy of an HB that is not uniformly invertible.
pub(super) const HB_REMEDY: &str = "choose H so that H·B is invertible over the whole domain (or shrink the domain where HB(e) vanishes)";

/// HB, its inverse and the β gain.
#[derive(Clone, Debug)]
pub struct HbParts {
    /// HB, row-major m×m.
    pub hb: Vec<Id>,
    /// (HB)⁻¹, row-major m×m.
    pub inv: Vec<Id>,
    /// g ≥ ‖(HB)⁻¹H‖ (a constant or an expression in e).
    pub gain: Id,
    /// The numeric HB when it is constant.
    pub constant: Option<DMatrix<f64>>,
    /// The invertibility check.
    pub check: Check,
    /// The margin: σ_min(HB) (constant) or min |det HB(e)| over the domain.
    pub margin: f64,
}

/// HB = H·B with H row-major m×n and B as rows `b[i][k]` (n×m).
pub fn hb_entries(a: &mut Arena, h: &[f64], b: &[Vec<Id>], mi: usize) -> Vec<Id> {
    let n = b.len();
    let zero = a.num(0.0);
    let mut out = Vec::with_capacity(mi * mi);
    for r in 0..mi {
        for c in 0..mi {
            let mut s = zero;
            for (i, bi) in b.iter().enumerate().take(n) {
                let hc = h[r * n + i];
                if hc != 0.0 {
                    let hn = a.num(hc);
                    let t = a.mul(hn, bi[c]);
                    s = a.add(s, t);
                }
            }
            out.push(s);
        }
    }
    out
}

/// The numeric matrix when every entry is constant.
pub fn constant_matrix(a: &Arena, e: &[Id], rows: usize, cols: usize) -> Option<DMatrix<f64>> {
    let v: Option<Vec<f64>> = e.iter().map(|&x| a.as_const(x)).collect();
    v.map(|v| DMatrix::from_row_slice(rows, cols, &v))
}

/// det and adjugate (row-major) of a symbolic m×m matrix, m ≤ 3.
fn det_adj(a: &mut Arena, x: &[Id], mi: usize) -> Option<(Id, Vec<Id>)> {
    match mi {
        1 => {
            let one = a.num(1.0);
            Some((x[0], vec![one]))
        }
        2 => {
            let (p, q) = (a.mul(x[0], x[3]), a.mul(x[1], x[2]));
            let det = a.sub(p, q);
            let (n1, n2) = (a.neg(x[1]), a.neg(x[2]));
            Some((det, vec![x[3], n1, n2, x[0]]))
        }
        3 => {
            // cofactor C_ij of entry (i, j); adj = Cᵀ
            let mut cof = [x[0]; 9];
            for i in 0..3 {
                for j in 0..3 {
                    let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
                    let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
                    let p = a.mul(x[r0 * 3 + c0], x[r1 * 3 + c1]);
                    let q = a.mul(x[r0 * 3 + c1], x[r1 * 3 + c0]);
                    cof[i * 3 + j] = a.sub(p, q);
                }
            }
            let zero = a.num(0.0);
            let mut det = zero;
            for j in 0..3 {
                let t = a.mul(x[j], cof[j]);
                det = a.add(det, t);
            }
            let adj = (0..9).map(|k| cof[(k % 3) * 3 + k / 3]).collect();
            Some((det, adj))
        }
        _ => None,
    }
}

/// HB, its inverse, the invertibility check (at `span`) and g ≥ ‖(HB)⁻¹H‖.
pub fn hb_parts(
    m: &mut Model,
    h: &[f64],
    b: &[Vec<Id>],
    mi: usize,
    span: SpanRange,
) -> Result<HbParts, String> {
    let n = b.len();
    let hb = hb_entries(&mut m.arena, h, b, mi);
    let hm = DMatrix::from_row_slice(mi, n, h);
    if let Some(c) = constant_matrix(&m.arena, &hb, mi, mi) {
        let smin = c.clone().svd(false, false).singular_values.min();
        if smin.is_nan() || smin <= 1e-12 * c.norm().max(1.0) {
            return Err(format!(
                "HB = H·B is singular (σ_min(HB) = {smin:e}); (4.4)/(4.5) need HB invertible: choose H so that H·B is nonsingular (for B = [0; I] the last m columns of H must form an invertible matrix)"
            ));
        }
        let inv = c
            .clone()
            .try_inverse()
            .ok_or("HB = H·B could not be inverted; choose H with H·B well conditioned")?;
        let g = (&inv * &hm).svd(false, false).singular_values.max();
        // pad for the rounding of the inverse and the SVD (relative, far above f64 epsilon)
        let g = g * (1.0 + 1e-9);
        let a = &mut m.arena;
        let inv_ids = inv.transpose().iter().map(|&v| a.num(v)).collect();
        let gain = a.num(g);
        return Ok(HbParts {
            hb,
            inv: inv_ids,
            gain,
            constant: Some(c),
            check: Check::greater(smin, 0.0)
                .id("hb.invertible")
                .remedy(HB_REMEDY)
                .reference("(4.4)/(4.5): HB uniformly invertible")
                .statement("σ_min(HB) > 0 (HB constant)")
                .kind(CheckKind::Exact)
                .hard()
                .span(span),
            margin: smin,
        });
    }
    let Some((det, adj)) = det_adj(&mut m.arena, &hb, mi) else {
        return Err(format!(
            "HB(e) depends on the states and has m = {mi} inputs; the symbolic inverse is generated for m ≤ 3 only: reduce the inputs or make B constant"
        ));
    };
    let iv = eval_over_domain(m, det)?;
    let mig = iv.mig();
    let a = &mut m.arena;
    let inv: Vec<Id> = adj.iter().map(|&x| a.div(x, det)).collect();
    // g = ‖(HB)⁻¹H‖_F = √Σ ((HB)⁻¹H)_ij²  ≥ the spectral norm
    let zero = a.num(0.0);
    let mut s2 = zero;
    for r in 0..mi {
        for j in 0..n {
            let mut e = zero;
            for k in 0..mi {
                let hc = h[k * n + j];
                if hc != 0.0 {
                    let hn = a.num(hc);
                    let t = a.mul(inv[r * mi + k], hn);
                    e = a.add(e, t);
                }
            }
            let sq = a.mul(e, e);
            s2 = a.add(s2, sq);
        }
    }
    let gain = a.sqrt(s2);
    Ok(HbParts {
        hb,
        inv,
        gain,
        constant: None,
        check: Check::greater(mig, 0.0)
            .id("hb.invertible")
            .remedy(HB_REMEDY)
            .reference("(4.4)/(4.5): HB(e) uniformly invertible")
            .statement("min |det HB(e)| over the domain > 0")
            .kind(CheckKind::Interval)
            .hard()
            .span(span),
        margin: mig,
    })
}

/// (HB)⁻¹v for symbolic v (m entries).
pub fn inv_times(a: &mut Arena, inv: &[Id], v: &[Id]) -> Vec<Id> {
    let mi = v.len();
    let zero = a.num(0.0);
    (0..mi)
        .map(|r| {
            let mut s = zero;
            for (k, &vk) in v.iter().enumerate() {
                let t = a.mul(inv[r * mi + k], vk);
                s = a.add(s, t);
            }
            s
        })
        .collect()
}

//! Packing LMIs into clarabel's scaled upper-triangle PSD cone.

use super::LmiProblem;
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;
use nalgebra::DMatrix;
use std::f64::consts::SQRT_2;

/// Clarabel's `svec`: the upper triangle of a symmetric `n × n` matrix,
/// column by column (`(0,0), (0,1), (1,1), (0,2), …`), off-diagonal entries
/// multiplied by √2 so that `svec(A)·svec(B) = trace(A·B)`. Only the upper
/// triangle of `m` is read. The one packing routine of this crate.
pub fn svec(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows().min(m.ncols());
    let mut v = Vec::with_capacity(n * (n + 1) / 2);
    for j in 0..n {
        for i in 0..=j {
            v.push(if i == j {
                m[(i, j)]
            } else {
                SQRT_2 * m[(i, j)]
            });
        }
    }
    v
}

/// The inverse of [`svec`]: a symmetric `n × n` matrix from its packed form
/// (entries beyond `v.len()` are taken as zero).
pub fn smat(v: &[f64], n: usize) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(n, n);
    let mut k = 0;
    for j in 0..n {
        for i in 0..=j {
            let x = v.get(k).copied().unwrap_or(0.0);
            let x = if i == j { x } else { x / SQRT_2 };
            m[(i, j)] = x;
            m[(j, i)] = x;
            k += 1;
        }
    }
    m
}

/// Clarabel's data `min qᵀx s.t. Ax + s = b, s ∈ K` for an LMI problem.
pub(crate) struct Assembled {
    pub(crate) q: Vec<f64>,
    pub(crate) a: CscMatrix<f64>,
    pub(crate) b: Vec<f64>,
    pub(crate) cones: Vec<SupportedConeT<f64>>,
    /// Offset of each constraint's block in `s`/`z`.
    pub(crate) offsets: Vec<usize>,
}

/// `Fₖ(x) − marginₖ I = F₀ − marginₖ I + Σ xᵢFᵢ ⪰ 0` becomes
/// `s = svec(F₀ − marginₖ I) − A x` with column `i` of `A` equal to `−svec(Fᵢ)`.
pub(crate) fn assemble(p: &LmiProblem) -> Assembled {
    let mut q = vec![0.0; p.nvars];
    for (k, c) in &p.objective.coeffs {
        q[*k] += c;
    }
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let (mut b, mut cones, mut offsets) = (Vec::new(), Vec::new(), Vec::new());
    for c in &p.constraints {
        let n = c.expr.shape().0;
        let off = b.len();
        offsets.push(off);
        let shifted = &c.expr.constant - DMatrix::identity(n, n) * c.margin;
        b.extend(svec(&shifted));
        for (var, m) in &c.expr.coeffs {
            for (r, v) in svec(m).into_iter().enumerate() {
                if v != 0.0 {
                    rows.push(off + r);
                    cols.push(*var);
                    vals.push(-v);
                }
            }
        }
        cones.push(SupportedConeT::PSDTriangleConeT(n));
    }
    let a = CscMatrix::new_from_triplets(b.len(), p.nvars, rows, cols, vals);
    Assembled {
        q,
        a,
        b,
        cones,
        offsets,
    }
}

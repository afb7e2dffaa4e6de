//! Sequential faer kernels for the small dense matrices of this crate.
//!
//! faer's operator overloads and high-level decompositions use the *global*
//! parallelism (rayon by default). For n ≤ 40 the thread hand-off costs far
//! more than the arithmetic (measured: ~10× slower CARE at n = 2 on a loaded
//! 2-core machine), and a library must not change the global setting for its
//! caller, so these wrappers call faer's kernels with `Par::Seq`.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::matmul::matmul;
use faer::linalg::{lu, qr};
use faer::{Accum, Mat, MatRef, Par};

/// `a · b`.
pub(crate) fn mul(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(a.nrows(), b.ncols());
    matmul(out.as_mut(), Accum::Replace, a, b, 1.0, Par::Seq);
    out
}

/// `a · b · c`.
pub(crate) fn mul3(a: MatRef<'_, f64>, b: MatRef<'_, f64>, c: MatRef<'_, f64>) -> Mat<f64> {
    mul(mul(a, b).as_ref(), c)
}

/// Gauss–Jordan inversion with partial (row) pivoting of the column-major
/// `n×n` matrix in `a`, in place; returns `ln|det a|`, or `None` when a pivot
/// is exactly zero or an entry of the inverse is not finite. `piv` (length
/// `n`) is scratch.
///
/// Why not faer's LU + `inverse`: for the 4…40-row iterates of the sign
/// function, faer's recursive triangular inversion and its workspace set-up
/// cost more than the n³ flops themselves (callgrind: 41 % of a CARE solve at
/// n = 8). Gauss–Jordan does the same n³ flops in one cache-resident sweep,
/// with no allocation, and is as accurate as LU-based inversion with partial
/// pivoting for the purpose (Byers' sign iteration uses it too); the
/// pivots' product is the determinant the scaling needs.
pub(crate) fn invert_in_place(a: &mut [f64], n: usize, piv: &mut [usize]) -> Option<f64> {
    debug_assert_eq!(a.len(), n * n);
    let mut logdet = 0.0;
    let mut colk = vec![0.0f64; n];
    for k in 0..n {
        // pivot row
        let (mut p, mut best) = (k, a[k + k * n].abs());
        for i in k + 1..n {
            let v = a[i + k * n].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        piv[k] = p;
        if p != k {
            for j in 0..n {
                a.swap(k + j * n, p + j * n);
            }
        }
        logdet += best.ln();
        // column k becomes e_k, row k is divided by the pivot, then every
        // other row eliminates with the old column k as multipliers
        colk.copy_from_slice(&a[k * n..(k + 1) * n]);
        let inv = 1.0 / colk[k];
        // a zero multiplier for row k itself keeps the inner loop branch-free
        // (and so vectorisable)
        colk[k] = 0.0;
        a[k * n..(k + 1) * n].fill(0.0);
        a[k + k * n] = 1.0;
        for col in a.chunks_exact_mut(n) {
            let akj = col[k] * inv;
            col[k] = akj;
            if akj != 0.0 {
                for (v, &f) in col.iter_mut().zip(colk.iter()) {
                    *v -= f * akj;
                }
            }
        }
    }
    // undo the row interchanges as column interchanges, in reverse order
    for k in (0..n).rev() {
        let p = piv[k];
        if p != k {
            for i in 0..n {
                a.swap(i + k * n, i + p * n);
            }
        }
    }
    a.iter().all(|v| v.is_finite()).then_some(logdet)
}

/// Workspace of [`invert_blocked`] for one order `n` (allocated once per
/// sign iteration, reused by every step).
pub(crate) struct BlockedInverse {
    lu: Mat<f64>,
    inv: Mat<f64>,
    fwd: Vec<usize>,
    bwd: Vec<usize>,
    buf: MemBuffer,
}

impl BlockedInverse {
    pub(crate) fn new(n: usize) -> Self {
        let req = StackReq::any_of(&[
            lu::partial_pivoting::factor::lu_in_place_scratch::<usize, f64>(
                n,
                n,
                Par::Seq,
                Default::default(),
            ),
            lu::partial_pivoting::inverse::inverse_scratch::<usize, f64>(n, Par::Seq),
        ]);
        Self {
            lu: Mat::zeros(n, n),
            inv: Mat::zeros(n, n),
            fwd: vec![0; n],
            bwd: vec![0; n],
            buf: MemBuffer::new(req),
        }
    }
}

/// Inverts the column-major `n×n` matrix in `a` in place through faer's
/// blocked LU with partial pivoting (`Par::Seq`) and its triangular
/// inverses; returns `ln|det a|` as [`invert_in_place`] does. For large `n`
/// this is the sign iteration's whole cost: Gauss–Jordan sweeps the full
/// matrix once per pivot (memory bound beyond the cache, ~8× slower at
/// n = 842), faer's kernels run at matrix-multiply speed.
pub(crate) fn invert_blocked(a: &mut [f64], ws: &mut BlockedInverse) -> Option<f64> {
    let n = ws.lu.nrows();
    debug_assert_eq!(a.len(), n * n);
    for j in 0..n {
        for i in 0..n {
            ws.lu[(i, j)] = a[i + j * n];
        }
    }
    let stack = MemStack::new(&mut ws.buf);
    let (_, perm) = lu::partial_pivoting::factor::lu_in_place(
        ws.lu.as_mut(),
        &mut ws.fwd,
        &mut ws.bwd,
        Par::Seq,
        stack,
        Default::default(),
    );
    let mut logdet = 0.0;
    for k in 0..n {
        let u = ws.lu[(k, k)].abs();
        if u == 0.0 || !u.is_finite() {
            return None;
        }
        logdet += u.ln();
    }
    // L (unit lower) and U are read from their triangles of the one LU matrix
    lu::partial_pivoting::inverse::inverse(
        ws.inv.as_mut(),
        ws.lu.as_ref(),
        ws.lu.as_ref(),
        perm,
        Par::Seq,
        stack,
    );
    for j in 0..n {
        for i in 0..n {
            a[i + j * n] = ws.inv[(i, j)];
        }
    }
    a.iter().all(|v| v.is_finite()).then_some(logdet)
}

/// Frobenius norm of a column-major slice: a plain sum of squares, rescaled
/// by the largest entry only if that sum overflows or underflows (NaN
/// propagates). faer's `norm_l2` always does the scaled pairwise
/// sum, which showed up at 14 % of a small CARE solve.
pub(crate) fn fro_slice(v: &[f64]) -> f64 {
    let ss: f64 = v.iter().map(|x| x * x).sum();
    if ss.is_nan() || ss.is_finite() && ss > f64::MIN_POSITIVE {
        return ss.sqrt();
    }
    let big = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    if big == 0.0 || !big.is_finite() {
        return big;
    }
    let ss: f64 = v.iter().map(|x| (x / big) * (x / big)).sum();
    big * ss.sqrt()
}

/// Frobenius norm of a faer matrix (see [`fro_slice`]).
pub(crate) fn fro(m: MatRef<'_, f64>) -> f64 {
    let entries = || (0..m.ncols()).flat_map(move |j| (0..m.nrows()).map(move |i| m[(i, j)]));
    let ss: f64 = entries().map(|x| x * x).sum();
    if ss.is_nan() || ss.is_finite() && ss > f64::MIN_POSITIVE {
        return ss.sqrt();
    }
    let big = entries().fold(0.0f64, |a, x| a.max(x.abs()));
    if big == 0.0 || !big.is_finite() {
        return big;
    }
    let ss: f64 = entries().map(|x| (x / big) * (x / big)).sum();
    big * ss.sqrt()
}

/// Least-squares solution of `m x ≈ rhs` (`m` tall, full column rank
/// expected) by column-pivoted Householder QR, with `|r_nn|/|r_11|` as a
/// cheap reciprocal-condition estimate of `m` (0 when `r_11 = 0`).
pub(crate) fn lstsq_col_piv(m: MatRef<'_, f64>, rhs: MatRef<'_, f64>) -> (Mat<f64>, f64) {
    let (rows, cols) = (m.nrows(), m.ncols());
    let bs = qr::no_pivoting::factor::recommended_block_size::<f64>(rows, cols);
    let mut a = m.to_owned();
    let mut coeff = Mat::<f64>::zeros(bs, cols.min(rows));
    let mut fwd = vec![0usize; cols];
    let mut bwd = vec![0usize; cols];
    let mut buf = MemBuffer::new(qr::col_pivoting::factor::qr_in_place_scratch::<usize, f64>(
        rows,
        cols,
        bs,
        Par::Seq,
        Default::default(),
    ));
    let (_, perm) = qr::col_pivoting::factor::qr_in_place(
        a.as_mut(),
        coeff.as_mut(),
        &mut fwd,
        &mut bwd,
        Par::Seq,
        MemStack::new(&mut buf),
        Default::default(),
    );
    let r11 = a[(0, 0)].abs();
    let rnn = a[(cols - 1, cols - 1)].abs();
    let rcond = if r11 > 0.0 { rnn / r11 } else { 0.0 };
    let mut x = rhs.to_owned();
    let mut buf = MemBuffer::new(qr::col_pivoting::solve::solve_lstsq_in_place_scratch::<
        usize,
        f64,
    >(rows, cols, bs, rhs.ncols(), Par::Seq));
    qr::col_pivoting::solve::solve_lstsq_in_place_with_conj(
        a.as_ref(),
        coeff.as_ref(),
        a.as_ref(),
        perm,
        faer::Conj::No,
        x.as_mut(),
        Par::Seq,
        MemStack::new(&mut buf),
    );
    (x.subrows(0, cols).to_owned(), rcond)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inverse and `ln|det a|`; `None` if a pivot is exactly zero or the result
    /// is not finite. Allocating wrapper of
    /// [`invert_in_place`].
    fn inverse_logdet(a: MatRef<'_, f64>) -> Option<(Mat<f64>, f64)> {
        let n = a.nrows();
        let mut buf: Vec<f64> = (0..n * n).map(|k| a[(k % n, k / n)]).collect();
        let mut piv = vec![0usize; n];
        let logdet = invert_in_place(&mut buf, n, &mut piv)?;
        Some((Mat::from_fn(n, n, |i, j| buf[i + j * n]), logdet))
    }

    fn test_matrix(r: usize, c: usize) -> Mat<f64> {
        Mat::from_fn(r, c, |i, j| {
            ((i * 7 + j * 5 + 3) % 13) as f64 - 6.0 + if i == j { 4.0 } else { 0.0 }
        })
    }

    #[test]
    fn inverse_and_logdet() {
        for n in [1, 2, 5, 12, 40] {
            let a = test_matrix(n, n);
            let (inv, logdet) = inverse_logdet(a.as_ref()).expect("regular");
            let err = (mul(a.as_ref(), inv.as_ref()) - Mat::<f64>::identity(n, n)).norm_l2();
            assert!(err < 1e-12 * n as f64, "n={n} err={err}");
            let det: f64 = a.as_ref().determinant();
            assert!((logdet - det.abs().ln()).abs() < 1e-10, "n={n}");
        }
        assert!(inverse_logdet(Mat::<f64>::zeros(3, 3).as_ref()).is_none());
    }

    #[test]
    fn least_squares_consistent_system() {
        let m = test_matrix(10, 4);
        let x = test_matrix(4, 3);
        let rhs = mul(m.as_ref(), x.as_ref());
        let (sol, rcond) = lstsq_col_piv(m.as_ref(), rhs.as_ref());
        assert!((sol - &x).norm_l2() < 1e-12 * x.norm_l2());
        assert!(rcond > 0.0 && rcond <= 1.0);
    }
}

//! Sequential faer kernels for the small dense matrices of this crate.
//!
//! faer's operator overloads and high-level decompositions use the *global*
//! parallelism (rayon by default). For n ≤ 40 the thread hand-off costs far
//! more than the arithmetic (measured: ~10× slower CARE at n = 2 on a loaded
//! 2-core machine), and a library must not change the global setting for its
//! caller, so these wrappers call faer's kernels with `Par::Seq`.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, inverse};
use faer::linalg::matmul::matmul;
use faer::linalg::qr;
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

/// Inverse by LU with partial pivoting, and `ln|det a|`; `None` if a pivot is
/// exactly zero or the result is not finite.
pub(crate) fn inverse_logdet(a: MatRef<'_, f64>) -> Option<(Mat<f64>, f64)> {
    let n = a.nrows();
    let mut lu = a.to_owned();
    let mut fwd = vec![0usize; n];
    let mut bwd = vec![0usize; n];
    let mut buf = MemBuffer::new(factor::lu_in_place_scratch::<usize, f64>(
        n,
        n,
        Par::Seq,
        Default::default(),
    ));
    let (_, perm) = factor::lu_in_place(
        lu.as_mut(),
        &mut fwd,
        &mut bwd,
        Par::Seq,
        MemStack::new(&mut buf),
        Default::default(),
    );
    let mut logdet = 0.0;
    for i in 0..n {
        let d = lu[(i, i)].abs();
        if d == 0.0 || !d.is_finite() {
            return None;
        }
        logdet += d.ln();
    }
    let mut out = Mat::<f64>::zeros(n, n);
    let mut buf = MemBuffer::new(inverse::inverse_scratch::<usize, f64>(n, Par::Seq));
    inverse::inverse(
        out.as_mut(),
        lu.as_ref(),
        lu.as_ref(),
        perm,
        Par::Seq,
        MemStack::new(&mut buf),
    );
    out.is_all_finite().then_some((out, logdet))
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

//! Level-3 BLAS: `dgemm_`, `dsyrk_`, `dsyr2k_` over faer's matrix product.
//!
//! Reference-BLAS semantics: with `beta = 0` the output is overwritten without
//! being read (NaN in `C` does not propagate), with `alpha = 0` the inputs are
//! not read, and `dsyrk_`/`dsyr2k_` touch only the `UPLO` triangle of `C`.

use super::{flag, int, no_unwind};
use faer::linalg::matmul::matmul;
use faer::prelude::ReborrowMut;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use std::ffi::{c_char, c_int};

/// Column-major read-only view of an `nrows × ncols` matrix with leading dimension `ld`.
///
/// # Safety
/// `ptr` must be valid for reads of `ld * (ncols - 1) + nrows` elements, with
/// `nrows, ncols > 0` and `ld >= nrows`, for the lifetime `'a`.
unsafe fn view<'a>(ptr: *const f64, nrows: usize, ncols: usize, ld: usize) -> MatRef<'a, f64> {
    // SAFETY: forwarded from the caller; strides are (1, ld) for column-major storage.
    unsafe { MatRef::from_raw_parts(ptr, nrows, ncols, 1, ld as isize) }
}

/// Column-major mutable view, see [`view`].
///
/// # Safety
/// As for [`view`], plus exclusive access to those elements for `'a`.
unsafe fn view_mut<'a>(ptr: *mut f64, nrows: usize, ncols: usize, ld: usize) -> MatMut<'a, f64> {
    // SAFETY: forwarded from the caller.
    unsafe { MatMut::from_raw_parts_mut(ptr, nrows, ncols, 1, ld as isize) }
}

/// `Some(transposed?)` for a valid `TRANS` flag (`N`, `T`, `C`; real data so `C = T`).
fn trans(f: u8) -> Option<bool> {
    match f {
        b'N' => Some(false),
        b'T' | b'C' => Some(true),
        _ => None,
    }
}

/// `C := alpha·op(A)·op(B) + beta·C` with `op(X) = X` or `Xᵀ`; `C` is `m × n`.
///
/// # Safety
/// Reference-BLAS contract: every pointer is valid, `A`, `B`, `C` hold the
/// dimensions given by the flags and leading dimensions, and `C` does not
/// overlap `A` or `B`. Invalid arguments are detected and make the call a no-op.
#[no_mangle]
pub unsafe extern "C" fn dgemm_(
    transa: *const c_char,
    transb: *const c_char,
    m: *const c_int,
    n: *const c_int,
    k: *const c_int,
    alpha: *const f64,
    a: *const f64,
    lda: *const c_int,
    b: *const f64,
    ldb: *const c_int,
    beta: *const f64,
    c: *mut f64,
    ldc: *const c_int,
) {
    super::count(0);
    // SAFETY: scalar arguments are readable by the BLAS contract.
    let (ta, tb, m, n, k, lda, ldb, ldc, alpha, beta) = unsafe {
        (
            trans(flag(transa)),
            trans(flag(transb)),
            int(m),
            int(n),
            int(k),
            int(lda),
            int(ldb),
            int(ldc),
            *alpha,
            *beta,
        )
    };
    let (Some(ta), Some(tb)) = (ta, tb) else {
        return;
    };
    let (nrowa, ncola) = if ta { (k, m) } else { (m, k) };
    let (nrowb, ncolb) = if tb { (n, k) } else { (k, n) };
    if m < 0 || n < 0 || k < 0 || lda < nrowa.max(1) || ldb < nrowb.max(1) || ldc < m.max(1) {
        return;
    }
    if m == 0 || n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    let (m, n, k) = (m as usize, n as usize, k as usize);
    // SAFETY: dimensions validated above; C is m×n with leading dimension ldc.
    let mut cm = unsafe { view_mut(c, m, n, ldc as usize) };
    scale(cm.rb_mut(), beta);
    if alpha == 0.0 || k == 0 {
        return;
    }
    // SAFETY: A is nrowa×ncola (lda), B is nrowb×ncolb (ldb), both non-empty here.
    let (am, bm) = unsafe {
        (
            view(a, nrowa as usize, ncola as usize, lda as usize),
            view(b, nrowb as usize, ncolb as usize, ldb as usize),
        )
    };
    let am = if ta { am.transpose() } else { am };
    let bm = if tb { bm.transpose() } else { bm };
    debug_assert!(am.nrows() == m && am.ncols() == k && bm.ncols() == n);
    no_unwind((), || matmul(cm, Accum::Add, am, bm, alpha, Par::Seq));
}

/// `C := beta·C`, overwriting with zeros (not reading) when `beta = 0`.
fn scale(mut c: MatMut<'_, f64>, beta: f64) {
    if beta == 1.0 {
        return;
    }
    for j in 0..c.ncols() {
        for i in 0..c.nrows() {
            let v = if beta == 0.0 { 0.0 } else { beta * c[(i, j)] };
            c[(i, j)] = v;
        }
    }
}

/// Writes `C_tri := alpha·T_sym + beta·C_tri` on the chosen triangle, where
/// `T_sym(i, j) = t(i, j)` for `dsyrk` and `t(i, j) + t(j, i)` for `dsyr2k`.
fn update_triangle(
    mut c: MatMut<'_, f64>,
    upper: bool,
    alpha: f64,
    beta: f64,
    t: Option<&Mat<f64>>,
    symmetrise: bool,
) {
    let n = c.nrows();
    for j in 0..n {
        let rows = if upper { 0..j + 1 } else { j..n };
        for i in rows {
            let prod = match t {
                Some(t) if symmetrise => t[(i, j)] + t[(j, i)],
                Some(t) => t[(i, j)],
                None => 0.0,
            };
            let old = if beta == 0.0 { 0.0 } else { beta * c[(i, j)] };
            c[(i, j)] = if t.is_some() { alpha * prod + old } else { old };
        }
    }
}

/// Shared argument handling of `dsyrk_`/`dsyr2k_`: returns `(upper, trans, n, k)`.
fn syr_args(
    uplo: u8,
    tr: u8,
    n: i64,
    k: i64,
    lda: i64,
    ldb: i64,
    ldc: i64,
) -> Option<(bool, bool, usize, usize)> {
    let upper = match uplo {
        b'U' => true,
        b'L' => false,
        _ => return None,
    };
    let t = trans(tr)?;
    let nrowa = if t { k } else { n };
    if n < 0 || k < 0 || lda < nrowa.max(1) || ldb < nrowa.max(1) || ldc < n.max(1) {
        return None;
    }
    Some((upper, t, n as usize, k as usize))
}

/// Symmetric rank-k update: `C := alpha·A·Aᵀ + beta·C` (`TRANS = N`, `A` is
/// `n × k`) or `C := alpha·Aᵀ·A + beta·C` (`TRANS = T`/`C`, `A` is `k × n`);
/// only the `UPLO` triangle of the `n × n` matrix `C` is referenced.
///
/// # Safety
/// Reference-BLAS contract (valid pointers and dimensions, `C` not overlapping
/// `A`). Invalid arguments make the call a no-op.
#[no_mangle]
pub unsafe extern "C" fn dsyrk_(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const c_int,
    k: *const c_int,
    alpha: *const f64,
    a: *const f64,
    lda: *const c_int,
    beta: *const f64,
    c: *mut f64,
    ldc: *const c_int,
) {
    super::count(1);
    // SAFETY: scalar arguments are readable by the BLAS contract.
    let (uplo, tr, n, k, lda, ldc, alpha, beta) = unsafe {
        (
            flag(uplo),
            flag(trans),
            int(n),
            int(k),
            int(lda),
            int(ldc),
            *alpha,
            *beta,
        )
    };
    let Some((upper, t, n, k)) = syr_args(uplo, tr, n, k, lda, lda, ldc) else {
        return;
    };
    if n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    // SAFETY: C is n×n with leading dimension ldc (validated).
    let cm = unsafe { view_mut(c, n, n, ldc as usize) };
    if alpha == 0.0 || k == 0 {
        update_triangle(cm, upper, alpha, beta, None, false);
        return;
    }
    let (r, cl) = if t { (k, n) } else { (n, k) };
    // SAFETY: A is r×cl with leading dimension lda (validated), non-empty.
    let am = unsafe { view(a, r, cl, lda as usize) };
    let opa = if t { am.transpose() } else { am };
    let mut tmp = Mat::<f64>::zeros(n, n);
    no_unwind((), || {
        matmul(
            tmp.as_mut(),
            Accum::Replace,
            opa,
            opa.transpose(),
            1.0,
            Par::Seq,
        )
    });
    update_triangle(cm, upper, alpha, beta, Some(&tmp), false);
}

/// Symmetric rank-2k update: `C := alpha·(A·Bᵀ + B·Aᵀ) + beta·C` (`TRANS = N`,
/// `A`, `B` are `n × k`) or `C := alpha·(Aᵀ·B + Bᵀ·A) + beta·C` (`TRANS = T`/`C`,
/// `k × n`); only the `UPLO` triangle of `C` is referenced.
///
/// # Safety
/// Reference-BLAS contract (valid pointers and dimensions, `C` not overlapping
/// `A`, `B`). Invalid arguments make the call a no-op.
#[no_mangle]
pub unsafe extern "C" fn dsyr2k_(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const c_int,
    k: *const c_int,
    alpha: *const f64,
    a: *const f64,
    lda: *const c_int,
    b: *const f64,
    ldb: *const c_int,
    beta: *const f64,
    c: *mut f64,
    ldc: *const c_int,
) {
    super::count(2);
    // SAFETY: scalar arguments are readable by the BLAS contract.
    let (uplo, tr, n, k, lda, ldb, ldc, alpha, beta) = unsafe {
        (
            flag(uplo),
            flag(trans),
            int(n),
            int(k),
            int(lda),
            int(ldb),
            int(ldc),
            *alpha,
            *beta,
        )
    };
    let Some((upper, t, n, k)) = syr_args(uplo, tr, n, k, lda, ldb, ldc) else {
        return;
    };
    if n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    // SAFETY: C is n×n with leading dimension ldc (validated).
    let cm = unsafe { view_mut(c, n, n, ldc as usize) };
    if alpha == 0.0 || k == 0 {
        update_triangle(cm, upper, alpha, beta, None, true);
        return;
    }
    let (r, cl) = if t { (k, n) } else { (n, k) };
    // SAFETY: A and B are r×cl with leading dimensions lda, ldb (validated), non-empty.
    let (am, bm) = unsafe { (view(a, r, cl, lda as usize), view(b, r, cl, ldb as usize)) };
    let (opa, opb) = if t {
        (am.transpose(), bm.transpose())
    } else {
        (am, bm)
    };
    let mut tmp = Mat::<f64>::zeros(n, n);
    no_unwind((), || {
        matmul(
            tmp.as_mut(),
            Accum::Replace,
            opa,
            opb.transpose(),
            1.0,
            Par::Seq,
        )
    });
    update_triangle(cm, upper, alpha, beta, Some(&tmp), true);
}

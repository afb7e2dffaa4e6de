//! Cholesky factorisation and solve: `dpotrf_`, `dpotrs_`, written by hand.
//!
//! Clarabel factors every PSD-cone block each iteration and uses `INFO > 0`
//! ("not positive definite") as control flow in its step-length search, so the
//! exact LAPACK failure semantics matter more than blocking: a pivot fails when
//! `d ≤ 0` or `d` is NaN, and `INFO = j` names the first leading
//! minor that is not positive definite (1-based), leaving columns `1..j-1`
//! factored. The cone blocks are small (tens of rows), where an unblocked
//! column-oriented loop with contiguous inner loops is as fast as anything.

// Index loops mirror the textbook/LAPACK formulation of the triangular sweeps.
#![allow(clippy::needless_range_loop)]

use super::{flag, int, no_unwind};
use std::ffi::{c_char, c_int};

/// Column-major `n × n` matrix with leading dimension `ld` over a raw slice.
struct Col<'a> {
    a: &'a mut [f64],
    ld: usize,
}

impl Col<'_> {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i + j * self.ld]
    }
    fn set(&mut self, i: usize, j: usize, v: f64) {
        self.a[i + j * self.ld] = v;
    }
}

/// Lower Cholesky in place, `A = L·Lᵀ`; returns LAPACK's `INFO` (0 or the failing minor).
fn factor_lower(m: &mut Col<'_>, n: usize) -> i32 {
    for j in 0..n {
        // column j := A(j.., j) - sum_p L(j.., p) L(j, p)
        for p in 0..j {
            let ljp = m.at(j, p);
            if ljp != 0.0 {
                for i in j..n {
                    let v = m.at(i, j) - m.at(i, p) * ljp;
                    m.set(i, j, v);
                }
            }
        }
        let d = m.at(j, j);
        if d.is_nan() || d <= 0.0 {
            return (j + 1) as i32;
        }
        let ljj = d.sqrt();
        m.set(j, j, ljj);
        for i in j + 1..n {
            let v = m.at(i, j) / ljj;
            m.set(i, j, v);
        }
    }
    0
}

/// Upper Cholesky in place, `A = Uᵀ·U`; returns LAPACK's `INFO`.
fn factor_upper(m: &mut Col<'_>, n: usize) -> i32 {
    for j in 0..n {
        for p in 0..j {
            let mut s = m.at(p, j);
            for q in 0..p {
                s -= m.at(q, p) * m.at(q, j);
            }
            let v = s / m.at(p, p);
            m.set(p, j, v);
        }
        let mut d = m.at(j, j);
        for q in 0..j {
            d -= m.at(q, j) * m.at(q, j);
        }
        if d.is_nan() || d <= 0.0 {
            return (j + 1) as i32;
        }
        m.set(j, j, d.sqrt());
    }
    0
}

/// Cholesky factorisation of a symmetric positive definite matrix:
/// `A = L·Lᵀ` (`UPLO = L`) or `A = Uᵀ·U` (`UPLO = U`), in place; the other
/// triangle is not referenced.
///
/// `INFO = 0` on success, `-i` if argument `i` is invalid, `j > 0` if the
/// leading minor of order `j` is not positive definite (including NaN).
///
/// # Safety
/// LAPACK contract: valid pointers, `A` holds `n` columns of leading dimension `lda`.
#[no_mangle]
pub unsafe extern "C" fn dpotrf_(
    uplo: *const c_char,
    n: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    info: *mut c_int,
) {
    super::count(4);
    // SAFETY: scalar arguments are readable, `info` writable (LAPACK contract).
    let (uplo, n, lda) = unsafe { (flag(uplo), int(n), int(lda)) };
    let code = if uplo != b'U' && uplo != b'L' {
        -1
    } else if n < 0 {
        -2
    } else if lda < n.max(1) {
        -4
    } else if n == 0 {
        0
    } else {
        let (n, ld) = (n as usize, lda as usize);
        // SAFETY: A has n columns of stride lda; the last column needs n entries.
        let a = unsafe { std::slice::from_raw_parts_mut(a, ld * (n - 1) + n) };
        let mut m = Col { a, ld };
        no_unwind((n + 1) as i32, || {
            if uplo == b'L' {
                factor_lower(&mut m, n)
            } else {
                factor_upper(&mut m, n)
            }
        })
    };
    // SAFETY: `info` is writable by the LAPACK contract.
    unsafe { *info = code };
}

/// Solves `A·X = B` with the Cholesky factor from [`dpotrf_`]; `B` (`n × nrhs`)
/// is overwritten with `X`.
///
/// # Safety
/// LAPACK contract: valid pointers, `A` is `n × n` (`lda`), `B` is `n × nrhs` (`ldb`).
#[no_mangle]
pub unsafe extern "C" fn dpotrs_(
    uplo: *const c_char,
    n: *const c_int,
    nrhs: *const c_int,
    a: *const f64,
    lda: *const c_int,
    b: *mut f64,
    ldb: *const c_int,
    info: *mut c_int,
) {
    super::count(5);
    // SAFETY: scalar arguments are readable (LAPACK contract).
    let (uplo, n, nrhs, lda, ldb) = unsafe { (flag(uplo), int(n), int(nrhs), int(lda), int(ldb)) };
    let code = if uplo != b'U' && uplo != b'L' {
        -1
    } else if n < 0 {
        -2
    } else if nrhs < 0 {
        -3
    } else if lda < n.max(1) {
        -5
    } else if ldb < n.max(1) {
        -7
    } else {
        0
    };
    if code == 0 && n > 0 && nrhs > 0 {
        let (n, nrhs, lda, ldb) = (n as usize, nrhs as usize, lda as usize, ldb as usize);
        // SAFETY: A has n columns (lda), B has nrhs columns (ldb); lengths as computed.
        let (a, b) = unsafe {
            (
                std::slice::from_raw_parts(a, lda * (n - 1) + n),
                std::slice::from_raw_parts_mut(b, ldb * (nrhs - 1) + n),
            )
        };
        let f = |i: usize, j: usize| a[i + j * lda];
        for r in 0..nrhs {
            let x = &mut b[r * ldb..r * ldb + n];
            if uplo == b'L' {
                // L y = b (column sweep), then Lᵀ x = y (dot products down columns)
                for j in 0..n {
                    x[j] /= f(j, j);
                    let xj = x[j];
                    for i in j + 1..n {
                        x[i] -= f(i, j) * xj;
                    }
                }
                for j in (0..n).rev() {
                    let mut s = x[j];
                    for i in j + 1..n {
                        s -= f(i, j) * x[i];
                    }
                    x[j] = s / f(j, j);
                }
            } else {
                // Uᵀ y = b (dot products down columns), then U x = y (column sweep)
                for j in 0..n {
                    let mut s = x[j];
                    for i in 0..j {
                        s -= f(i, j) * x[i];
                    }
                    x[j] = s / f(j, j);
                }
                for j in (0..n).rev() {
                    x[j] /= f(j, j);
                    let xj = x[j];
                    for i in 0..j {
                        x[i] -= f(i, j) * xj;
                    }
                }
            }
        }
    }
    // SAFETY: `info` is writable by the LAPACK contract.
    unsafe { *info = code };
}

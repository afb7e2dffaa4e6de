//! Symmetric eigenvalues/eigenvectors: `dsyevr_` over faer's self-adjoint EVD.

use super::{flag, int, no_unwind};
use faer::{Mat, Side};
use std::ffi::{c_char, c_int};

/// Eigenvalues (ascending) and, if asked, eigenvectors of the symmetric matrix
/// `a` (full storage); `None` if faer does not converge.
fn evd(a: &Mat<f64>, vectors: bool) -> Option<(Vec<f64>, Option<Mat<f64>>)> {
    if vectors {
        let e = a.self_adjoint_eigen(Side::Lower).ok()?;
        let w = e.S().column_vector().iter().copied().collect();
        Some((w, Some(e.U().to_owned())))
    } else {
        a.self_adjoint_eigenvalues(Side::Lower)
            .ok()
            .map(|w| (w, None))
    }
}

/// LAPACK's minimum `LWORK`/`LIWORK` for `dsyevr`: `max(1, 26n)`, `max(1, 10n)`.
fn min_work(n: i64) -> (i64, i64) {
    ((26 * n).max(1), (10 * n).max(1))
}

/// Selected eigenvalues and optionally eigenvectors of a real symmetric matrix.
///
/// `JOBZ = N|V`, `RANGE = A` (all), `V` (those in `(VL, VU]`), `I` (the `IL`-th
/// to `IU`-th, 1-based, ascending); `UPLO` names the triangle of `A` that is
/// read. Outputs: `M` eigenvalues in `W` (ascending), eigenvectors in the first
/// `M` columns of `Z` (`LDZ`), and for `JOBZ = V` the exact support (first and
/// last nonzero row, 1-based) of each vector in `ISUPPZ`. `A` is not modified.
/// `LWORK = -1` or `LIWORK = -1` is a workspace query: `WORK(1) = max(1, 26n)`,
/// `IWORK(1) = max(1, 10n)`. `INFO = -i` for an invalid argument `i`, `INFO = 1`
/// if the eigen-iteration fails. Non-finite input yields NaN output with
/// `INFO = 0` (see the module docs for why).
///
/// # Safety
/// LAPACK contract: valid pointers; `W` holds `n` values, `Z` is `LDZ × n`
/// when `JOBZ = V`, `ISUPPZ` holds `2n`, `WORK`/`IWORK` at least one element.
#[no_mangle]
pub unsafe extern "C" fn dsyevr_(
    jobz: *const c_char,
    range: *const c_char,
    uplo: *const c_char,
    n: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    vl: *const f64,
    vu: *const f64,
    il: *const c_int,
    iu: *const c_int,
    _abstol: *const f64,
    m: *mut c_int,
    w: *mut f64,
    z: *mut f64,
    ldz: *const c_int,
    isuppz: *mut c_int,
    work: *mut f64,
    lwork: *const c_int,
    iwork: *mut c_int,
    liwork: *const c_int,
    info: *mut c_int,
) {
    super::count(3);
    // SAFETY: flags and integers are readable (LAPACK contract).
    let (jobz, range, uplo, n, lda, ldz, lwork, liwork) = unsafe {
        (
            flag(jobz),
            flag(range),
            flag(uplo),
            int(n),
            int(lda),
            int(ldz),
            int(lwork),
            int(liwork),
        )
    };
    let (vl, vu, il, iu) = match range {
        // SAFETY: VL/VU are read only for RANGE = V, IL/IU only for RANGE = I (LAPACK contract).
        b'V' => unsafe { (*vl, *vu, 0, 0) },
        // SAFETY: as above.
        b'I' => unsafe { (0.0, 0.0, int(il), int(iu)) },
        _ => (0.0, 0.0, 0, 0),
    };
    let (min_lw, min_liw) = min_work(n.max(0));
    let query = lwork == -1 || liwork == -1;
    let wantz = jobz == b'V';
    let code = if jobz != b'N' && !wantz {
        -1
    } else if !matches!(range, b'A' | b'V' | b'I') {
        -2
    } else if uplo != b'L' && uplo != b'U' {
        -3
    } else if n < 0 {
        -4
    } else if lda < n.max(1) {
        -6
    } else if range == b'V' && n > 0 && vu <= vl {
        -8
    } else if range == b'I' && (il < 1 || il > n.max(1)) {
        -9
    } else if range == b'I' && (iu < n.min(il) || iu > n) {
        -10
    } else if ldz < 1 || (wantz && ldz < n) {
        -15
    } else if lwork < min_lw && !query {
        -18
    } else if liwork < min_liw && !query {
        -20
    } else {
        0
    };
    if code != 0 || query {
        if code == 0 {
            // SAFETY: WORK and IWORK hold at least one element (LAPACK contract).
            unsafe {
                *work = min_lw as f64;
                *iwork = min_liw as c_int;
            }
        }
        // SAFETY: `info` is writable.
        unsafe { *info = code };
        return;
    }
    // SAFETY: `m` and `info` are writable.
    unsafe {
        *m = 0;
        *info = 0;
    }
    if n == 0 {
        return;
    }
    let (nu, ld) = (n as usize, lda as usize);
    // SAFETY: A has n columns of leading dimension lda.
    let aslice = unsafe { std::slice::from_raw_parts(a as *const f64, ld * (nu - 1) + nu) };
    let full = Mat::<f64>::from_fn(nu, nu, |i, j| {
        let (r, c) = if (uplo == b'U') == (i <= j) {
            (i, j)
        } else {
            (j, i)
        };
        aslice[r + c * ld]
    });
    let finite = (0..nu).all(|j| (0..nu).all(|i| full[(i, j)].is_finite()));
    let result = if finite {
        match no_unwind(None, || evd(&full, wantz)) {
            Some(r) => r,
            None => {
                // SAFETY: `info` is writable.
                unsafe { *info = 1 };
                return;
            }
        }
    } else {
        (
            vec![f64::NAN; nu],
            wantz.then(|| Mat::from_fn(nu, nu, |_, _| f64::NAN)),
        )
    };
    let (vals, vecs) = result;
    let selected: Vec<usize> = match range {
        b'A' => (0..nu).collect(),
        b'I' => ((il - 1) as usize..iu as usize).collect(),
        _ => (0..nu)
            .filter(|&k| (vals[k] > vl && vals[k] <= vu) || !finite)
            .collect(),
    };
    // SAFETY: W holds n values, Z is ldz × n when wanted, ISUPPZ holds 2n (LAPACK contract);
    // at most n eigenpairs are written.
    unsafe {
        let w = std::slice::from_raw_parts_mut(w, nu);
        for (out, &k) in selected.iter().enumerate() {
            w[out] = vals[k];
        }
        if let Some(v) = vecs {
            let ldz = ldz as usize;
            let z = std::slice::from_raw_parts_mut(z, ldz * (nu - 1) + nu);
            let supp = std::slice::from_raw_parts_mut(isuppz, 2 * nu);
            for (out, &k) in selected.iter().enumerate() {
                let mut first = nu;
                let mut last = 0;
                for i in 0..nu {
                    let x = v[(i, k)];
                    z[i + out * ldz] = x;
                    if x != 0.0 {
                        first = first.min(i);
                        last = i;
                    }
                }
                supp[2 * out] = if first == nu { 1 } else { first as c_int + 1 };
                supp[2 * out + 1] = if first == nu { 1 } else { last as c_int + 1 };
            }
        }
        *m = selected.len() as c_int;
    }
}

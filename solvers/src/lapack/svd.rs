//! Singular value decomposition: `dgesdd_` and `dgesvd_` over faer's SVD.
//!
//! Both drivers share one implementation (faer's bidiagonal divide and conquer);
//! they differ only in how the flags name the wanted vectors.

use super::{flag, int, no_unwind};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::svd::{svd, svd_scratch, ComputeSvdVectors};
use faer::{Mat, MatRef, Par};
use std::ffi::{c_char, c_int};

/// Where a factor goes: not wanted, its own array, or over `A`.
#[derive(Clone, Copy, PartialEq)]
enum Dest {
    None,
    Thin,
    Full,
    OverA,
}

impl Dest {
    fn compute(self) -> ComputeSvdVectors {
        match self {
            Dest::None => ComputeSvdVectors::No,
            Dest::Thin | Dest::OverA => ComputeSvdVectors::Thin,
            Dest::Full => ComputeSvdVectors::Full,
        }
    }
}

/// Singular values (descending), `U` and `V` (each if requested).
type SvdParts = (Vec<f64>, Option<Mat<f64>>, Option<Mat<f64>>);

/// Singular values (descending) and the requested `U` and `V` of `a`.
fn factor(a: MatRef<'_, f64>, cu: ComputeSvdVectors, cv: ComputeSvdVectors) -> Option<SvdParts> {
    let (m, n) = a.shape();
    let k = m.min(n);
    let cols = |c: ComputeSvdVectors, dim: usize| match c {
        ComputeSvdVectors::No => None,
        ComputeSvdVectors::Thin => Some(Mat::<f64>::zeros(dim, k)),
        ComputeSvdVectors::Full => Some(Mat::<f64>::zeros(dim, dim)),
    };
    let mut u = cols(cu, m);
    let mut v = cols(cv, n);
    let mut s = Diag::<f64>::zeros(k);
    let mut mem = MemBuffer::new(svd_scratch::<f64>(
        m,
        n,
        cu,
        cv,
        Par::Seq,
        Default::default(),
    ));
    svd(
        a,
        s.as_mut(),
        u.as_mut().map(|u| u.as_mut()),
        v.as_mut().map(|v| v.as_mut()),
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .ok()?;
    Some((s.column_vector().iter().copied().collect(), u, v))
}

/// Everything both drivers need after argument checking.
struct Job {
    m: usize,
    n: usize,
    lda: usize,
    ldu: usize,
    ldvt: usize,
    u: Dest,
    vt: Dest,
}

/// Copies `A` out, factors it and writes `S`, `U`, `VT` per `job`; returns `INFO`.
///
/// # Safety
/// Pointers valid for the sizes implied by `job` (checked by the caller against
/// the LAPACK argument rules).
unsafe fn run(
    job: &Job,
    a: *mut f64,
    s: *mut f64,
    u: *mut f64,
    vt: *mut f64,
    nan_info: c_int,
) -> c_int {
    let (m, n, k) = (job.m, job.n, job.m.min(job.n));
    if m == 0 || n == 0 {
        return 0;
    }
    // SAFETY: A is m × n with leading dimension lda >= m.
    let a_slice = unsafe { std::slice::from_raw_parts_mut(a, job.lda * (n - 1) + m) };
    let am = Mat::<f64>::from_fn(m, n, |i, j| a_slice[i + j * job.lda]);
    if !(0..n).all(|j| (0..m).all(|i| am[(i, j)].is_finite())) {
        return nan_info;
    }
    let Some((sv, uf, vf)) = no_unwind(None, || {
        factor(am.as_ref(), job.u.compute(), job.vt.compute())
    }) else {
        return 1;
    };
    // SAFETY: S holds min(m, n) values.
    unsafe { std::slice::from_raw_parts_mut(s, k) }.copy_from_slice(&sv);
    if let Some(uf) = uf {
        let (dst, ld): (*mut f64, usize) = if job.u == Dest::OverA {
            (a, job.lda)
        } else {
            (u, job.ldu)
        };
        let cols = uf.ncols();
        // SAFETY: the destination holds `cols` columns of m rows with leading dimension ld.
        let d = unsafe { std::slice::from_raw_parts_mut(dst, ld * (cols - 1) + m) };
        for j in 0..cols {
            for i in 0..m {
                d[i + j * ld] = uf[(i, j)];
            }
        }
    }
    if let Some(vf) = vf {
        // VT = Vᵀ: row r of VT is column r of V
        let (dst, ld): (*mut f64, usize) = if job.vt == Dest::OverA {
            (a, job.lda)
        } else {
            (vt, job.ldvt)
        };
        let rows = vf.ncols();
        // SAFETY: the destination holds n columns of `rows` rows with leading dimension ld >= rows.
        let d = unsafe { std::slice::from_raw_parts_mut(dst, ld * (n - 1) + rows) };
        for j in 0..n {
            for r in 0..rows {
                d[r + j * ld] = vf[(j, r)];
            }
        }
    }
    0
}

/// LAPACK's minimum `LWORK` for `dgesdd`.
fn gesdd_min_work(jobz: u8, m: i64, n: i64) -> i64 {
    let (mn, mx) = (m.min(n), m.max(n));
    let w = match jobz {
        b'N' => 3 * mn + mx.max(7 * mn),
        b'O' => 3 * mn + mx.max(5 * mn * mn + 4 * mn),
        b'S' => 4 * mn * mn + 7 * mn,
        _ => 4 * mn * mn + 6 * mn + mx,
    };
    w.max(1)
}

/// SVD `A = U·diag(S)·VT` (divide-and-conquer driver's interface).
///
/// `JOBZ = A`: all `m` columns of `U`, all `n` rows of `VT`; `S`: the first
/// `min(m, n)`; `O`: as `S`, but `U` overwrites `A` if `m ≥ n`, else `VT`
/// overwrites `A` (the other goes to its array in full); `N`: values only.
/// `S` is descending. `LWORK = -1` is a workspace query (answer: LAPACK's
/// documented minimum, ≥ 1). `INFO = -i` for a bad argument `i` (`-4` for NaN/∞
/// in `A`), `1` if the iteration fails. `A` is overwritten only for `JOBZ = O`.
///
/// # Safety
/// LAPACK contract: valid pointers with the documented sizes; `IWORK` (8·min(m, n)) is unused.
#[no_mangle]
pub unsafe extern "C" fn dgesdd_(
    jobz: *const c_char,
    m: *const c_int,
    n: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    s: *mut f64,
    u: *mut f64,
    ldu: *const c_int,
    vt: *mut f64,
    ldvt: *const c_int,
    work: *mut f64,
    lwork: *const c_int,
    _iwork: *mut c_int,
    info: *mut c_int,
) {
    super::count(6);
    // SAFETY: flags and integers are readable (LAPACK contract).
    let (jobz, m, n, lda, ldu, ldvt, lwork) = unsafe {
        (
            flag(jobz),
            int(m),
            int(n),
            int(lda),
            int(ldu),
            int(ldvt),
            int(lwork),
        )
    };
    let (mn, wide) = (m.min(n), m < n);
    let min_w = gesdd_min_work(jobz, m.max(0), n.max(0));
    let code = if !matches!(jobz, b'A' | b'S' | b'O' | b'N') {
        -1
    } else if m < 0 {
        -2
    } else if n < 0 {
        -3
    } else if lda < m.max(1) {
        -5
    } else if ldu < 1 || ((jobz == b'A' || jobz == b'S' || (jobz == b'O' && wide)) && ldu < m) {
        -8
    } else if ldvt < 1
        || (jobz == b'A' && ldvt < n)
        || (jobz == b'S' && ldvt < mn)
        || (jobz == b'O' && !wide && ldvt < n)
    {
        -10
    } else if lwork < min_w && lwork != -1 {
        -12
    } else {
        0
    };
    if code != 0 || lwork == -1 {
        if code == 0 {
            // SAFETY: WORK holds at least one element.
            unsafe { *work = min_w as f64 };
        }
        // SAFETY: `info` is writable.
        unsafe { *info = code };
        return;
    }
    let (ud, vd) = match jobz {
        b'A' => (Dest::Full, Dest::Full),
        b'S' => (Dest::Thin, Dest::Thin),
        b'O' if wide => (Dest::Full, Dest::OverA),
        b'O' => (Dest::OverA, Dest::Full),
        _ => (Dest::None, Dest::None),
    };
    let job = Job {
        m: m as usize,
        n: n as usize,
        lda: lda as usize,
        ldu: ldu as usize,
        ldvt: ldvt as usize,
        u: ud,
        vt: vd,
    };
    // SAFETY: arguments validated against the LAPACK rules above.
    let code = unsafe { run(&job, a, s, u, vt, -4) };
    // SAFETY: `info` is writable.
    unsafe { *info = code };
}

/// SVD `A = U·diag(S)·VT` (QR-iteration driver's interface).
///
/// `JOBU`/`JOBVT` each `A` (all), `S` (first `min(m, n)`), `O` (first
/// `min(m, n)` over `A`), `N` (none); not both `O`. `LWORK = -1` is a workspace
/// query (answer `max(1, 3·min + max, 5·min)`, LAPACK's minimum). `INFO = -i`
/// for a bad argument (`-5` for NaN/∞ in `A`), `1` if the iteration fails.
///
/// # Safety
/// LAPACK contract: valid pointers with the documented sizes.
#[no_mangle]
pub unsafe extern "C" fn dgesvd_(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const c_int,
    n: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    s: *mut f64,
    u: *mut f64,
    ldu: *const c_int,
    vt: *mut f64,
    ldvt: *const c_int,
    work: *mut f64,
    lwork: *const c_int,
    info: *mut c_int,
) {
    super::count(7);
    // SAFETY: flags and integers are readable (LAPACK contract).
    let (jobu, jobvt, m, n, lda, ldu, ldvt, lwork) = unsafe {
        (
            flag(jobu),
            flag(jobvt),
            int(m),
            int(n),
            int(lda),
            int(ldu),
            int(ldvt),
            int(lwork),
        )
    };
    let mn = m.min(n).max(0);
    let min_w = (3 * mn + m.max(n).max(0)).max(5 * mn).max(1);
    let valid = |f: u8| matches!(f, b'A' | b'S' | b'O' | b'N');
    let code = if !valid(jobu) {
        -1
    } else if !valid(jobvt) || (jobu == b'O' && jobvt == b'O') {
        -2
    } else if m < 0 {
        -3
    } else if n < 0 {
        -4
    } else if lda < m.max(1) {
        -6
    } else if ldu < 1 || (matches!(jobu, b'A' | b'S') && ldu < m) {
        -9
    } else if ldvt < 1 || (jobvt == b'A' && ldvt < n) || (jobvt == b'S' && ldvt < mn) {
        -11
    } else if lwork < min_w && lwork != -1 {
        -13
    } else {
        0
    };
    if code != 0 || lwork == -1 {
        if code == 0 {
            // SAFETY: WORK holds at least one element.
            unsafe { *work = min_w as f64 };
        }
        // SAFETY: `info` is writable.
        unsafe { *info = code };
        return;
    }
    let dest = |f: u8| match f {
        b'A' => Dest::Full,
        b'S' => Dest::Thin,
        b'O' => Dest::OverA,
        _ => Dest::None,
    };
    let job = Job {
        m: m as usize,
        n: n as usize,
        lda: lda as usize,
        ldu: ldu as usize,
        ldvt: ldvt as usize,
        u: dest(jobu),
        vt: dest(jobvt),
    };
    // SAFETY: arguments validated against the LAPACK rules above.
    let code = unsafe { run(&job, a, s, u, vt, -5) };
    // SAFETY: `info` is writable.
    unsafe { *info = code };
}

//! Each provided BLAS/LAPACK routine against a naive reference implementation
//! (seeded random matrices, tolerances scaled by ε·n), called through the
//! exported Fortran-ABI symbols exactly as clarabel calls them.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

use solvers::lapack::{dgemm_, dgesdd_, dgesvd_, dpotrf_, dpotrs_, dsyevr_, dsyr2k_, dsyrk_};
use std::ffi::c_char;

const EPS: f64 = f64::EPSILON;

/// splitmix64: a tiny seeded generator (no dev-dependency needed).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    /// Column-major `r × c` with leading dimension `ld ≥ r`, padding = 999.
    fn mat(&mut self, r: usize, c: usize, ld: usize) -> Vec<f64> {
        let mut v = vec![999.0; ld * c.max(1)];
        for j in 0..c {
            for i in 0..r {
                v[i + j * ld] = self.next();
            }
        }
        v
    }
}

fn ch(c: u8) -> c_char {
    c as c_char
}

fn at(a: &[f64], ld: usize, i: usize, j: usize) -> f64 {
    a[i + j * ld]
}

/// `op(A)(i, j)` for an `A` stored with leading dimension `ld`.
fn op(a: &[f64], ld: usize, t: bool, i: usize, j: usize) -> f64 {
    if t {
        at(a, ld, j, i)
    } else {
        at(a, ld, i, j)
    }
}

#[test]
fn dgemm_matches_naive_product_for_all_transposes() {
    let mut rng = Rng(1);
    for &(m, n, k) in &[(1, 1, 1), (4, 4, 4), (5, 3, 7), (13, 9, 6), (2, 11, 1)] {
        for &(ta, tb) in &[
            (b'N', b'N'),
            (b'T', b'N'),
            (b'N', b'T'),
            (b'T', b'T'),
            (b'c', b'n'),
        ] {
            let (tra, trb) = (
                !ta.eq_ignore_ascii_case(&b'N'),
                !tb.eq_ignore_ascii_case(&b'N'),
            );
            let (ra, ca) = if tra { (k, m) } else { (m, k) };
            let (rb, cb) = if trb { (n, k) } else { (k, n) };
            let (lda, ldb, ldc) = (ra + 2, rb + 1, m + 3);
            let a = rng.mat(ra, ca, lda);
            let b = rng.mat(rb, cb, ldb);
            for &(alpha, beta) in &[(1.3, 0.0), (-0.7, 1.0), (2.0, -0.5), (0.0, 0.25)] {
                let mut c = rng.mat(m, n, ldc);
                if beta == 0.0 {
                    c[0] = f64::NAN; // must not be read
                }
                let c0 = c.clone();
                let (mi, ni, ki, ldai, ldbi, ldci) = (
                    m as i32, n as i32, k as i32, lda as i32, ldb as i32, ldc as i32,
                );
                // SAFETY: all buffers have the sizes the arguments describe.
                unsafe {
                    dgemm_(
                        &ch(ta),
                        &ch(tb),
                        &mi,
                        &ni,
                        &ki,
                        &alpha,
                        a.as_ptr(),
                        &ldai,
                        b.as_ptr(),
                        &ldbi,
                        &beta,
                        c.as_mut_ptr(),
                        &ldci,
                    );
                }
                for j in 0..n {
                    for i in 0..m {
                        let mut s = 0.0;
                        for p in 0..k {
                            s += op(&a, lda, tra, i, p) * op(&b, ldb, trb, p, j);
                        }
                        let old = if beta == 0.0 {
                            0.0
                        } else {
                            beta * at(&c0, ldc, i, j)
                        };
                        let want = alpha * s + old;
                        let got = at(&c, ldc, i, j);
                        assert!(
                            (got - want).abs() <= 4.0 * (k + 2) as f64 * EPS * 4.0,
                            "{ta} {tb} {m}x{n}x{k}: {got} vs {want}"
                        );
                    }
                    for i in m..ldc {
                        assert_eq!(at(&c, ldc, i, j), 999.0, "padding touched");
                    }
                }
            }
        }
    }
}

fn check_syr(two: bool) {
    let mut rng = Rng(2);
    for &(n, k) in &[(1, 1), (4, 4), (6, 3), (9, 12)] {
        for &uplo in b"UL" {
            for &tr in b"NT" {
                let t = tr == b'T';
                let (r, c) = if t { (k, n) } else { (n, k) };
                let (lda, ldb, ldc) = (r + 1, r + 2, n + 1);
                let a = rng.mat(r, c, lda);
                let b = rng.mat(r, c, ldb);
                let (alpha, beta) = (0.9, if n % 2 == 0 { 0.0 } else { -1.5 });
                let mut cm = rng.mat(n, n, ldc);
                let c0 = cm.clone();
                let (ni, ki, ldai, ldbi, ldci) =
                    (n as i32, k as i32, lda as i32, ldb as i32, ldc as i32);
                // SAFETY: buffers sized as described by the arguments.
                unsafe {
                    if two {
                        dsyr2k_(
                            &ch(uplo),
                            &ch(tr),
                            &ni,
                            &ki,
                            &alpha,
                            a.as_ptr(),
                            &ldai,
                            b.as_ptr(),
                            &ldbi,
                            &beta,
                            cm.as_mut_ptr(),
                            &ldci,
                        );
                    } else {
                        dsyrk_(
                            &ch(uplo),
                            &ch(tr),
                            &ni,
                            &ki,
                            &alpha,
                            a.as_ptr(),
                            &ldai,
                            &beta,
                            cm.as_mut_ptr(),
                            &ldci,
                        );
                    }
                }
                // op(A) is n × k
                let opa = |i: usize, p: usize| op(&a, lda, t, i, p);
                let opb = |i: usize, p: usize| op(&b, ldb, t, i, p);
                for j in 0..n {
                    for i in 0..n {
                        let in_tri = if uplo == b'U' { i <= j } else { i >= j };
                        let got = at(&cm, ldc, i, j);
                        if !in_tri {
                            assert_eq!(got, at(&c0, ldc, i, j), "other triangle touched");
                            continue;
                        }
                        let mut s = 0.0;
                        for p in 0..k {
                            s += if two {
                                opa(i, p) * opb(j, p) + opb(i, p) * opa(j, p)
                            } else {
                                opa(i, p) * opa(j, p)
                            };
                        }
                        let old = if beta == 0.0 {
                            0.0
                        } else {
                            beta * at(&c0, ldc, i, j)
                        };
                        let want = alpha * s + old;
                        assert!(
                            (got - want).abs() <= 8.0 * (k + 2) as f64 * EPS * 4.0,
                            "{got} vs {want}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn dsyrk_matches_naive() {
    check_syr(false);
}

#[test]
fn dsyr2k_matches_naive() {
    check_syr(true);
}

/// Random symmetric positive definite `n × n` (`M Mᵀ + n I`), leading dimension `ld`.
fn spd(rng: &mut Rng, n: usize, ld: usize) -> Vec<f64> {
    let m = rng.mat(n, n, n);
    let mut a = vec![999.0; ld * n];
    for j in 0..n {
        for i in 0..n {
            let mut s = if i == j { n as f64 } else { 0.0 };
            for p in 0..n {
                s += m[i + p * n] * m[j + p * n];
            }
            a[i + j * ld] = s;
        }
    }
    a
}

fn potrf(uplo: u8, n: usize, a: &mut [f64], ld: usize) -> i32 {
    let (ni, ldi, mut info) = (n as i32, ld as i32, 77);
    // SAFETY: `a` holds n columns of leading dimension ld.
    unsafe { dpotrf_(&ch(uplo), &ni, a.as_mut_ptr(), &ldi, &mut info) };
    info
}

#[test]
fn dpotrf_factors_spd_and_matches_naive_cholesky() {
    let mut rng = Rng(3);
    for &n in &[1, 4, 7, 16] {
        for &uplo in b"LU" {
            let ld = n + 2;
            let a0 = spd(&mut rng, n, ld);
            let mut a = a0.clone();
            assert_eq!(potrf(uplo, n, &mut a, ld), 0);
            // naive reference Cholesky (lower), in a plain n×n array
            let mut l = vec![0.0; n * n];
            for j in 0..n {
                for i in j..n {
                    let mut s = at(&a0, ld, i, j);
                    for p in 0..j {
                        s -= l[i + p * n] * l[j + p * n];
                    }
                    l[i + j * n] = if i == j { s.sqrt() } else { s / l[j + j * n] };
                }
            }
            let scale = (n as f64) * 4.0;
            for j in 0..n {
                for i in 0..n {
                    let lower = i >= j;
                    let stored_in_tri = if uplo == b'L' {
                        lower
                    } else {
                        !lower || i == j
                    };
                    let got = at(&a, ld, i, j);
                    if !stored_in_tri {
                        assert_eq!(got, at(&a0, ld, i, j), "other triangle touched");
                        continue;
                    }
                    let want = if uplo == b'L' {
                        l[i + j * n]
                    } else {
                        l[j + i * n]
                    };
                    assert!(
                        (got - want).abs() <= 16.0 * n as f64 * EPS * scale,
                        "{got} vs {want}"
                    );
                }
            }
        }
    }
}

#[test]
fn dpotrf_reports_first_non_positive_minor_and_nan() {
    // leading 2×2 is PD, leading 3×3 is not
    let n = 4;
    let mut a = vec![0.0; 16];
    for (i, d) in [2.0, 3.0, -1.0, 5.0].iter().enumerate() {
        a[i + i * n] = *d;
    }
    a[1] = 0.5;
    a[4] = 0.5;
    for uplo in [b'L', b'U'] {
        assert_eq!(potrf(uplo, n, &mut a.clone(), n), 3);
    }
    // semidefinite (singular) is not PD either
    let mut z = vec![1.0; 16];
    assert_eq!(potrf(b'L', 4, &mut z, 4), 2);
    // NaN in the referenced triangle, below the diagonal
    let mut rng = Rng(4);
    let mut s = spd(&mut rng, 5, 5);
    s[3] = f64::NAN; // (3, 0): lower triangle
    let info = potrf(b'L', 5, &mut s, 5);
    assert!(info > 0 && info <= 5, "info {info}");
    // NaN in the unreferenced triangle is ignored
    let mut s = spd(&mut rng, 5, 5);
    s[5 * 3] = f64::NAN; // (0, 3): upper triangle
    assert_eq!(potrf(b'L', 5, &mut s, 5), 0);
    // bad arguments
    assert_eq!(potrf(b'X', 4, &mut a.clone(), 4), -1);
    assert_eq!(potrf(b'L', 4, &mut a.clone(), 3), -4);
}

#[test]
fn dpotrs_solves_spd_systems() {
    let mut rng = Rng(5);
    for &n in &[1, 5, 12] {
        for &uplo in b"LU" {
            let (ld, ldb, nrhs) = (n + 1, n + 3, 3);
            let a0 = spd(&mut rng, n, ld);
            let mut f = a0.clone();
            assert_eq!(potrf(uplo, n, &mut f, ld), 0);
            let b0 = rng.mat(n, nrhs, ldb);
            let mut x = b0.clone();
            let (ni, nr, ldi, ldbi, mut info) = (n as i32, nrhs as i32, ld as i32, ldb as i32, 9);
            // SAFETY: buffers sized as described.
            unsafe {
                dpotrs_(
                    &ch(uplo),
                    &ni,
                    &nr,
                    f.as_ptr(),
                    &ldi,
                    x.as_mut_ptr(),
                    &ldbi,
                    &mut info,
                )
            };
            assert_eq!(info, 0);
            for r in 0..nrhs {
                for i in 0..n {
                    let mut s = 0.0;
                    for j in 0..n {
                        s += at(&a0, ld, i, j) * at(&x, ldb, j, r);
                    }
                    assert!(
                        (s - at(&b0, ldb, i, r)).abs() <= 64.0 * n as f64 * EPS * 4.0 * n as f64,
                        "residual"
                    );
                }
            }
        }
    }
}

/// Cyclic Jacobi eigenvalues of a symmetric matrix (reference).
fn jacobi_eigs(mut a: Vec<f64>, n: usize) -> Vec<f64> {
    for _ in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|j| (0..n).filter(move |&i| i != j).map(move |i| (i, j)))
            .map(|(i, j)| a[i + j * n].powi(2))
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p + q * n];
                if apq == 0.0 {
                    continue;
                }
                // classical Jacobi rotation annihilating a[p, q]
                let theta = (a[q + q * n] - a[p + p * n]) / (2.0 * apq);
                let sign = if theta >= 0.0 { 1.0 } else { -1.0 };
                let t = sign / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k + p * n], a[k + q * n]);
                    a[k + p * n] = c * akp - s * akq;
                    a[k + q * n] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p + k * n], a[q + k * n]);
                    a[p + k * n] = c * apk - s * aqk;
                    a[q + k * n] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut d: Vec<f64> = (0..n).map(|i| a[i + i * n]).collect();
    d.sort_by(f64::total_cmp);
    d
}

fn sym(rng: &mut Rng, n: usize) -> Vec<f64> {
    let m = rng.mat(n, n, n);
    let mut a = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            a[i + j * n] = m[i + j * n] + m[j + i * n];
        }
    }
    a
}

/// Calls dsyevr_ with a workspace query first, as clarabel does.
fn syevr(
    jobz: u8,
    range: u8,
    uplo: u8,
    n: usize,
    a: &mut [f64],
    vl: f64,
    vu: f64,
    il: i32,
    iu: i32,
) -> (i32, Vec<f64>, Vec<f64>, i32) {
    let ni = n as i32;
    let (mut m, mut info) = (0, 0);
    let mut w = vec![0.0; n];
    let mut z = vec![0.0; n * n.max(1)];
    let mut isuppz = vec![0; 2 * n.max(1)];
    let (mut work, mut iwork) = (vec![0.0; 1], vec![0; 1]);
    let abstol = -1.0;
    let ldz = n.max(1) as i32;
    for pass in 0..2 {
        let (lwork, liwork) = if pass == 0 {
            (-1, -1)
        } else {
            (work.len() as i32, iwork.len() as i32)
        };
        // SAFETY: buffers sized per the LAPACK documentation (work/iwork after the query).
        unsafe {
            dsyevr_(
                &ch(jobz),
                &ch(range),
                &ch(uplo),
                &ni,
                a.as_mut_ptr(),
                &ni,
                &vl,
                &vu,
                &il,
                &iu,
                &abstol,
                &mut m,
                w.as_mut_ptr(),
                z.as_mut_ptr(),
                &ldz,
                isuppz.as_mut_ptr(),
                work.as_mut_ptr(),
                &lwork,
                iwork.as_mut_ptr(),
                &liwork,
                &mut info,
            );
        }
        if info != 0 {
            return (info, w, z, m);
        }
        if pass == 0 {
            assert!(
                work[0] >= (26 * n).max(1) as f64 && iwork[0] >= (10 * n).max(1) as i32,
                "query answer"
            );
            work.resize(work[0] as usize, 0.0);
            iwork.resize(iwork[0] as usize, 0);
        }
    }
    (info, w, z, m)
}

#[test]
fn dsyevr_matches_jacobi_and_returns_orthonormal_vectors() {
    let mut rng = Rng(6);
    for &n in &[1, 4, 7, 12] {
        let a0 = sym(&mut rng, n);
        let reference = jacobi_eigs(a0.clone(), n);
        let norm: f64 = a0.iter().map(|v| v * v).sum::<f64>().sqrt();
        let tol = 16.0 * n as f64 * EPS * norm.max(1.0);
        for &uplo in b"UL" {
            // only the named triangle may be read: poison the other one
            let mut a = a0.clone();
            for j in 0..n {
                for i in 0..n {
                    if (uplo == b'U' && i > j) || (uplo == b'L' && i < j) {
                        a[i + j * n] = f64::NAN;
                    }
                }
            }
            let (info, w, _, m) = syevr(b'N', b'A', uplo, n, &mut a.clone(), 0.0, 0.0, 0, 0);
            assert_eq!((info, m), (0, n as i32));
            for (x, y) in w.iter().zip(&reference) {
                assert!((x - y).abs() <= tol, "{x} vs {y}");
            }
            let (info, w, z, _) = syevr(b'V', b'A', uplo, n, &mut a.clone(), 0.0, 0.0, 0, 0);
            assert_eq!(info, 0);
            for k in 0..n {
                for i in 0..n {
                    let az: f64 = (0..n).map(|j| a0[i + j * n] * z[j + k * n]).sum();
                    assert!((az - w[k] * z[i + k * n]).abs() <= tol, "A z = λ z");
                }
                for l in 0..n {
                    let d: f64 = (0..n).map(|i| z[i + k * n] * z[i + l * n]).sum();
                    assert!((d - if k == l { 1.0 } else { 0.0 }).abs() <= 16.0 * n as f64 * EPS);
                }
            }
        }
        // index and value ranges
        if n >= 4 {
            let (info, w, _, m) = syevr(b'N', b'I', b'U', n, &mut a0.clone(), 0.0, 0.0, 2, 3);
            assert_eq!((info, m), (0, 2));
            assert!((w[0] - reference[1]).abs() <= tol && (w[1] - reference[2]).abs() <= tol);
            let (vl, vu) = (reference[0] + 1e-6, reference[n - 1] + 1.0);
            let (info, _, _, m) = syevr(b'N', b'V', b'U', n, &mut a0.clone(), vl, vu, 0, 0);
            assert_eq!((info, m), (0, n as i32 - 1));
        }
    }
}

#[test]
fn dsyevr_nan_input_gives_nan_not_error_and_bad_args_are_negative() {
    let mut a = vec![
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        2.0,
        0.0,
        0.0,
        0.0,
        0.0,
        3.0,
        0.0,
        0.0,
        0.0,
        0.0,
        f64::NAN,
    ];
    let (info, w, _, _) = syevr(b'N', b'A', b'U', 4, &mut a, 0.0, 0.0, 0, 0);
    assert_eq!(info, 0);
    assert!(w.iter().all(|v| v.is_nan()));
    let (info, ..) = syevr(b'Q', b'A', b'U', 4, &mut a, 0.0, 0.0, 0, 0);
    assert_eq!(info, -1);
    let (info, ..) = syevr(b'N', b'I', b'U', 4, &mut a, 0.0, 0.0, 3, 2);
    assert_eq!(info, -10);
}

/// One-sided Jacobi singular values (reference), descending.
fn jacobi_svals(mut a: Vec<f64>, m: usize, n: usize) -> Vec<f64> {
    for _ in 0..60 {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for i in 0..m {
                    alpha += a[i + p * m].powi(2);
                    beta += a[i + q * m].powi(2);
                    gamma += a[i + p * m] * a[i + q * m];
                }
                if gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for i in 0..m {
                    let (x, y) = (a[i + p * m], a[i + q * m]);
                    a[i + p * m] = c * x - s * y;
                    a[i + q * m] = s * x + c * y;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    let mut s: Vec<f64> = (0..n)
        .map(|j| (0..m).map(|i| a[i + j * m].powi(2)).sum::<f64>().sqrt())
        .collect();
    s.sort_by(|x, y| y.total_cmp(x));
    s
}

fn transpose(a: &[f64], m: usize, n: usize) -> Vec<f64> {
    let mut t = vec![0.0; m * n];
    for j in 0..n {
        for i in 0..m {
            t[j + i * n] = a[i + j * m];
        }
    }
    t
}

/// Runs dgesdd_ (query, then compute) or dgesvd_ with the same flag for U and VT.
fn svd(
    gesdd: bool,
    job: u8,
    m: usize,
    n: usize,
    a: &mut [f64],
) -> (i32, Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mi, ni, k) = (m as i32, n as i32, m.min(n));
    let (ucols, vtrows) = match job {
        b'A' => (m, n),
        _ => (k, k),
    };
    let ldu = m.max(1) as i32;
    let ldvt = vtrows.max(1) as i32;
    let mut s = vec![0.0; k];
    let mut u = vec![0.0; m * m];
    let mut vt = vec![0.0; vtrows.max(1) * n];
    let mut work = vec![0.0; 1];
    let mut iwork = vec![0; 8 * k];
    let mut info = 0;
    let _ = ucols;
    for pass in 0..2 {
        let lwork = if pass == 0 { -1 } else { work.len() as i32 };
        // SAFETY: buffers sized per the LAPACK documentation for this job.
        unsafe {
            if gesdd {
                dgesdd_(
                    &ch(job),
                    &mi,
                    &ni,
                    a.as_mut_ptr(),
                    &mi,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ldu,
                    vt.as_mut_ptr(),
                    &ldvt,
                    work.as_mut_ptr(),
                    &lwork,
                    iwork.as_mut_ptr(),
                    &mut info,
                );
            } else {
                dgesvd_(
                    &ch(job),
                    &ch(job),
                    &mi,
                    &ni,
                    a.as_mut_ptr(),
                    &mi,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ldu,
                    vt.as_mut_ptr(),
                    &ldvt,
                    work.as_mut_ptr(),
                    &lwork,
                    &mut info,
                );
            }
        }
        if info != 0 {
            return (info, s, u, vt);
        }
        if pass == 0 {
            assert!(work[0] >= 1.0, "query must answer a positive size");
            work.resize(work[0] as usize, 0.0);
        }
    }
    (info, s, u, vt)
}

#[test]
fn svd_drivers_match_jacobi_and_reconstruct() {
    let mut rng = Rng(7);
    for &(m, n) in &[(4, 4), (7, 7), (9, 5), (5, 9), (1, 3)] {
        let a0 = rng.mat(m, n, m);
        let reference = if m >= n {
            jacobi_svals(a0.clone(), m, n)
        } else {
            jacobi_svals(transpose(&a0, m, n), n, m)
        };
        let norm: f64 = a0.iter().map(|v| v * v).sum::<f64>().sqrt();
        let tol = 16.0 * (m + n) as f64 * EPS * norm;
        for gesdd in [true, false] {
            for job in [b'S', b'A', b'N'] {
                let (info, s, u, vt) = svd(gesdd, job, m, n, &mut a0.clone());
                assert_eq!(info, 0);
                for (x, y) in s.iter().zip(&reference) {
                    assert!((x - y).abs() <= tol, "{x} vs {y}");
                }
                if job == b'N' {
                    continue;
                }
                let k = m.min(n);
                let ldvt = if job == b'A' { n } else { k };
                for j in 0..n {
                    for i in 0..m {
                        let r: f64 = (0..k).map(|p| u[i + p * m] * s[p] * vt[p + j * ldvt]).sum();
                        assert!((r - a0[i + j * m]).abs() <= tol, "reconstruction");
                    }
                }
            }
        }
    }
}

#[test]
fn svd_overwrite_jobs_nan_and_bad_args() {
    let mut rng = Rng(8);
    // JOBZ = O, tall: U overwrites A
    let (m, n) = (6, 4);
    let a0 = rng.mat(m, n, m);
    let mut a = a0.clone();
    let (mi, ni) = (m as i32, n as i32);
    let (mut s, mut u, mut vt) = (vec![0.0; n], vec![0.0; 1], vec![0.0; n * n]);
    let mut work = vec![0.0; 1];
    let mut iwork = vec![0; 8 * n];
    let (mut info, one) = (0, 1);
    let mut lwork = -1;
    for _ in 0..2 {
        // SAFETY: buffers sized for JOBZ = O with m >= n (U in A, LDU = 1 allowed).
        unsafe {
            dgesdd_(
                &ch(b'O'),
                &mi,
                &ni,
                a.as_mut_ptr(),
                &mi,
                s.as_mut_ptr(),
                u.as_mut_ptr(),
                &one,
                vt.as_mut_ptr(),
                &ni,
                work.as_mut_ptr(),
                &lwork,
                iwork.as_mut_ptr(),
                &mut info,
            )
        };
        assert_eq!(info, 0);
        if lwork == -1 {
            lwork = work[0] as i32;
            work.resize(lwork as usize, 0.0);
        }
    }
    for j in 0..n {
        for i in 0..m {
            let r: f64 = (0..n).map(|p| a[i + p * m] * s[p] * vt[p + j * n]).sum();
            assert!((r - a0[i + j * m]).abs() <= 1e-13, "JOBZ=O reconstruction");
        }
    }
    // NaN input: INFO = -4 (dgesdd) / -5 (dgesvd), as LAPACK >= 3.7
    let mut bad = rng.mat(4, 4, 4);
    bad[5] = f64::NAN;
    assert_eq!(svd(true, b'S', 4, 4, &mut bad.clone()).0, -4);
    assert_eq!(svd(false, b'S', 4, 4, &mut bad.clone()).0, -5);
    assert_eq!(svd(true, b'X', 4, 4, &mut bad.clone()).0, -1);
}

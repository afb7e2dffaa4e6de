//! Real Schur decomposition `A = Z T Zᵀ` on faer.
//!
//! faer 0.24 computes real Schur forms internally (for `eigen`) but keeps the
//! QR sweep private, so only its Hessenberg reduction and Householder
//! accumulation are used here; the Schur iteration itself is a compact
//! Francis double-shift QR in the style of LAPACK's `dlahqr` (small-subdiagonal
//! deflation, an exceptional shift after every 10 sweeps without a deflation —
//! alternately from the top and the bottom of the active block, as LAPACK
//! 3.10's `dlahqr` — and at most `30·max(10, n)` sweeps per deflation). A
//! schedule with only two exceptional shifts (sweeps 10 and 20) cycled without
//! converging on the closed loop of CAREX example 6 (‖A − SX‖_F = 1e6 with an
//! eigenvalue −3.6e-3). The 2×2 diagonal blocks are not standardised: a
//! block may hold two real eigenvalues, which Bartels–Stewart and
//! [`block_eigenvalues`] handle as they are. Intended for the small dense
//! matrices of this crate (n up to a few hundred).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::evd::hessenberg;
use faer::linalg::{householder, qr};
use faer::{Auto, Conj, Mat, MatRef, Par};

/// A real Schur form: `a = z * t * zᵀ`, `t` upper quasi-triangular with 1×1
/// and 2×2 diagonal blocks (a 2×2 block holds a complex-conjugate pair).
pub(crate) struct RealSchur {
    /// Quasi-triangular factor.
    pub t: Mat<f64>,
    /// Orthogonal factor.
    pub z: Mat<f64>,
}

/// Computes the real Schur form of a square, finite matrix, or `None` when the
/// QR iteration does not converge (or the input is not finite).
pub(crate) fn real_schur(a: MatRef<'_, f64>) -> Option<RealSchur> {
    let n = a.nrows();
    if n == 0 {
        return Some(RealSchur {
            t: Mat::zeros(0, 0),
            z: Mat::zeros(0, 0),
        });
    }
    if !a.is_all_finite() {
        return None;
    }
    let par = Par::Seq;
    let mut t = a.to_owned();
    let mut z = Mat::<f64>::identity(n, n);
    if n > 1 {
        let bs = qr::no_pivoting::factor::recommended_block_size::<f64>(n - 1, n - 1);
        let hess_params = <hessenberg::HessenbergParams as Auto<f64>>::auto();
        let req = StackReq::any_of(&[
            hessenberg::hessenberg_in_place_scratch::<f64>(n, bs, par, hess_params.into()),
            householder::apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(
                n - 1,
                bs,
                n - 1,
            ),
        ]);
        let mut buf = MemBuffer::new(req);
        let stack = MemStack::new(&mut buf);
        let mut hh = Mat::<f64>::zeros(bs, n - 1);
        hessenberg::hessenberg_in_place(t.as_mut(), hh.as_mut(), par, stack, hess_params.into());
        householder::apply_block_householder_sequence_on_the_right_in_place_with_conj(
            t.as_ref().submatrix(1, 0, n - 1, n - 1),
            hh.as_ref(),
            Conj::No,
            z.as_mut().submatrix_mut(1, 1, n - 1, n - 1),
            par,
            stack,
        );
        for j in 0..n {
            for i in j + 2..n {
                t[(i, j)] = 0.0;
            }
        }
    }
    if !francis_qr(&mut t, &mut z) {
        return None;
    }
    // The QR sweep leaves rounding noise below the quasi-triangle only where
    // it deflated; zero everything strictly below the first subdiagonal.
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
    Some(RealSchur { t, z })
}

/// Francis double-shift QR on an upper Hessenberg `h`, accumulating the
/// transformations into `z` (`A = z h zᵀ` is maintained). Returns false if
/// the iteration limit is hit or the iterate becomes non-finite.
fn francis_qr(h: &mut Mat<f64>, z: &mut Mat<f64>) -> bool {
    let n = h.nrows();
    if n < 2 {
        return true;
    }
    let eps = f64::EPSILON;
    let small = f64::MIN_POSITIVE * (n as f64 / eps);
    let itmax = 30 * n.max(10);
    let mut i = n - 1; // last row of the active block
    let mut its = 0usize; // sweeps since the last deflation
    loop {
        // find the start l of the unreduced block ending at i
        let mut l = i;
        while l > 0 {
            let sub = h[(l, l - 1)].abs();
            let mut tst = h[(l - 1, l - 1)].abs() + h[(l, l)].abs();
            if tst == 0.0 {
                if l >= 2 {
                    tst += h[(l - 1, l - 2)].abs();
                }
                if l < i {
                    tst += h[(l + 1, l)].abs();
                }
            }
            if sub <= small || sub <= eps * tst {
                h[(l, l - 1)] = 0.0;
                break;
            }
            l -= 1;
        }
        if l == i || l + 1 == i {
            // 1×1 or 2×2 block converged
            its = 0;
            if l < 2 {
                return true;
            }
            i = l - 1;
            continue;
        }
        its += 1;
        if its > itmax {
            return false;
        }
        // shifts: trailing 2×2 (trace s, determinant t), or exceptional
        // (every 10th sweep without deflation: from the bottom on multiples
        // of 20, from the top otherwise)
        let (s, t) = if its.is_multiple_of(10) {
            let bottom = its.is_multiple_of(20);
            let w = if bottom {
                h[(i, i - 1)].abs() + h[(i - 1, i - 2)].abs()
            } else {
                h[(l + 1, l)].abs() + h[(l + 2, l + 1)].abs()
            };
            let base = if bottom { h[(i, i)] } else { h[(l, l)] };
            let h11 = 0.75 * w + base;
            (2.0 * h11, h11 * h11 + 0.4375 * w * w)
        } else {
            let (a, b, c, d) = (h[(i - 1, i - 1)], h[(i - 1, i)], h[(i, i - 1)], h[(i, i)]);
            (a + d, a * d - b * c)
        };
        // first column of (H − σ₁)(H − σ₂) restricted to rows l..l+2
        let mut x = h[(l, l)] * h[(l, l)] + h[(l, l + 1)] * h[(l + 1, l)] - s * h[(l, l)] + t;
        let mut y = h[(l + 1, l)] * (h[(l, l)] + h[(l + 1, l + 1)] - s);
        let mut zz = h[(l + 1, l)] * h[(l + 2, l + 1)];
        for k in l..i {
            let nr = (i - k + 1).min(3);
            if k > l {
                x = h[(k, k - 1)];
                y = h[(k + 1, k - 1)];
                zz = if nr == 3 { h[(k + 2, k - 1)] } else { 0.0 };
            }
            let xnorm = y.hypot(zz);
            if xnorm == 0.0 {
                continue;
            }
            let beta = -x.signum() * x.hypot(xnorm);
            let tau = (beta - x) / beta;
            let v1 = y / (x - beta);
            let v2 = zz / (x - beta);
            if k > l {
                h[(k, k - 1)] = beta;
                h[(k + 1, k - 1)] = 0.0;
                if nr == 3 {
                    h[(k + 2, k - 1)] = 0.0;
                }
            }
            // left: rows k..k+nr, columns k..n
            for j in k..n {
                let mut sum = h[(k, j)] + v1 * h[(k + 1, j)];
                if nr == 3 {
                    sum += v2 * h[(k + 2, j)];
                }
                let ts = tau * sum;
                h[(k, j)] -= ts;
                h[(k + 1, j)] -= ts * v1;
                if nr == 3 {
                    h[(k + 2, j)] -= ts * v2;
                }
            }
            // right: columns k..k+nr, rows 0..=min(k+3, i)
            let rmax = (k + 3).min(i);
            for r in 0..=rmax {
                let mut sum = h[(r, k)] + v1 * h[(r, k + 1)];
                if nr == 3 {
                    sum += v2 * h[(r, k + 2)];
                }
                let ts = tau * sum;
                h[(r, k)] -= ts;
                h[(r, k + 1)] -= ts * v1;
                if nr == 3 {
                    h[(r, k + 2)] -= ts * v2;
                }
            }
            for r in 0..n {
                let mut sum = z[(r, k)] + v1 * z[(r, k + 1)];
                if nr == 3 {
                    sum += v2 * z[(r, k + 2)];
                }
                let ts = tau * sum;
                z[(r, k)] -= ts;
                z[(r, k + 1)] -= ts * v1;
                if nr == 3 {
                    z[(r, k + 2)] -= ts * v2;
                }
            }
        }
        if !h[(i, i - 1)].is_finite() {
            return false;
        }
    }
}

/// Eigenvalues `(re, im)` of a quasi-triangular matrix, read off its 1×1 and
/// 2×2 diagonal blocks.
pub(crate) fn block_eigenvalues(t: MatRef<'_, f64>) -> Vec<(f64, f64)> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let mean = 0.5 * (a + d);
            let half = 0.5 * (a - d);
            let disc = half * half + b * c;
            if disc >= 0.0 {
                let r = disc.sqrt();
                // avoid cancellation: larger-magnitude root first
                let r1 = mean + r.copysign(mean);
                let det = a * d - b * c;
                let r2 = if r1 != 0.0 {
                    det / r1
                } else {
                    mean - r.copysign(mean)
                };
                out.push((r1, 0.0));
                out.push((r2, 0.0));
            } else {
                let im = (-disc).sqrt();
                out.push((mean, im));
                out.push((mean, -im));
            }
            i += 2;
        } else {
            out.push((t[(i, i)], 0.0));
            i += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reconstructs_and_is_quasi_triangular() {
        let n = 7;
        let a = Mat::<f64>::from_fn(n, n, |i, j| {
            ((i * 7 + j * 3) % 11) as f64 - 5.0 + (i == j) as u8 as f64
        });
        let s = real_schur(a.as_ref()).expect("schur");
        let back = &s.z * &s.t * s.z.transpose();
        let err = (&back - &a).norm_l2();
        assert!(err < 1e-12 * a.norm_l2(), "err {err}");
        let orth = (s.z.transpose() * &s.z - Mat::<f64>::identity(n, n)).norm_l2();
        assert!(orth < 1e-13, "orth {orth}");
        for j in 0..n.saturating_sub(2) {
            // no two consecutive nonzero subdiagonals: blocks are at most 2×2
            assert!(s.t[(j + 1, j)] == 0.0 || s.t[(j + 2, j + 1)] == 0.0);
        }
    }
}

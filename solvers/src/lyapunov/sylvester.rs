//! Back-substitution for `TᵀY + YT = −C` with `T` upper quasi-triangular.
//!
//! Block `(k, l)` of `Y` satisfies
//! `T_kkᵀ Y_kl + Y_kl T_ll = −C_kl − Σ_{i<k} T_ikᵀ Y_il − Σ_{j<l} Y_kj T_jl`,
//! so sweeping block columns left to right and block rows top to bottom every
//! right-hand side is known when it is needed. `C` need not be symmetric.

use faer::{Mat, MatRef};

/// Diagonal block boundaries of a quasi-triangular matrix: `(start, size)`.
fn blocks(t: MatRef<'_, f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            out.push((i, 2));
            i += 2;
        } else {
            out.push((i, 1));
            i += 1;
        }
    }
    out
}

/// Solves `TᵀY + YT = −C`; the flag is true when a block system was
/// numerically singular (its pivot was replaced by a tiny positive number).
pub(crate) fn solve_quasi_triangular_lyapunov(
    t: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> (Mat<f64>, bool) {
    let n = t.nrows();
    let mut y = Mat::<f64>::zeros(n, n);
    let bl = blocks(t);
    let tnorm = (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .fold(0.0f64, |m, (i, j)| m.max(t[(i, j)].abs()));
    let smin = (8.0 * f64::EPSILON * tnorm).max(f64::MIN_POSITIVE);
    let mut singular = false;
    for &(l0, q) in &bl {
        for &(k0, p) in &bl {
            // right-hand side
            let mut rhs = [0.0f64; 4];
            for b in 0..q {
                for a in 0..p {
                    let (ka, lb) = (k0 + a, l0 + b);
                    let mut r = -c[(ka, lb)];
                    for i in 0..k0 {
                        r -= t[(i, ka)] * y[(i, lb)];
                    }
                    for j in 0..l0 {
                        r -= y[(ka, j)] * t[(j, lb)];
                    }
                    rhs[a + p * b] = r;
                }
            }
            // block system matrix: unknown u(a, b) = a + p b
            let m = p * q;
            let mut mat = [[0.0f64; 4]; 4];
            for b in 0..q {
                for a in 0..p {
                    let row = a + p * b;
                    for a2 in 0..p {
                        mat[row][a2 + p * b] += t[(k0 + a2, k0 + a)];
                    }
                    for b2 in 0..q {
                        mat[row][a + p * b2] += t[(l0 + b2, l0 + b)];
                    }
                }
            }
            singular |= solve_small(&mut mat, &mut rhs, m, smin);
            for b in 0..q {
                for a in 0..p {
                    y[(k0 + a, l0 + b)] = rhs[a + p * b];
                }
            }
        }
    }
    (y, singular)
}

/// Gaussian elimination with complete pivoting on an `m×m` system (`m ≤ 4`),
/// solution left in `rhs`. Pivots below `smin` are replaced by `smin`
/// (returns true), as LAPACK's `dlasy2` does, so the result stays finite.
fn solve_small(mat: &mut [[f64; 4]; 4], rhs: &mut [f64; 4], m: usize, smin: f64) -> bool {
    let mut perm_col = [0usize, 1, 2, 3];
    let mut perturbed = false;
    for k in 0..m {
        let (mut pi, mut pj, mut best) = (k, k, -1.0);
        for (i, row) in mat.iter().enumerate().take(m).skip(k) {
            for (j, v) in row.iter().enumerate().take(m).skip(k) {
                if v.abs() > best {
                    best = v.abs();
                    pi = i;
                    pj = j;
                }
            }
        }
        mat.swap(k, pi);
        rhs.swap(k, pi);
        if pj != k {
            for row in mat.iter_mut() {
                row.swap(k, pj);
            }
            perm_col.swap(k, pj);
        }
        if mat[k][k].abs() < smin {
            mat[k][k] = smin;
            perturbed = true;
        }
        let (top, bottom) = mat.split_at_mut(k + 1);
        let pivot = &top[k];
        for (off, row) in bottom.iter_mut().take(m - k - 1).enumerate() {
            let f = row[k] / pivot[k];
            if f != 0.0 {
                for (dst, src) in row[k..m].iter_mut().zip(&pivot[k..m]) {
                    *dst -= f * src;
                }
                rhs[k + 1 + off] -= f * rhs[k];
            }
        }
    }
    let mut sol = [0.0f64; 4];
    for k in (0..m).rev() {
        let mut s = rhs[k];
        for j in k + 1..m {
            s -= mat[k][j] * sol[j];
        }
        sol[k] = s / mat[k][k];
    }
    for k in 0..m {
        rhs[perm_col[k]] = sol[k];
    }
    perturbed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_solver_matches_known_solution() {
        let mut mat = [[0.0; 4]; 4];
        let src = [
            [2.0, 1.0, 0.0, 3.0],
            [0.0, 0.5, 4.0, 1.0],
            [1.0, 0.0, 0.0, 2.0],
            [0.0, 7.0, 1.0, 0.0],
        ];
        let xs = [1.0, -2.0, 0.5, 3.0];
        let mut rhs = [0.0; 4];
        for i in 0..4 {
            mat[i] = src[i];
            rhs[i] = (0..4).map(|j| src[i][j] * xs[j]).sum();
        }
        assert!(!solve_small(&mut mat, &mut rhs, 4, 1e-300));
        for i in 0..4 {
            assert!((rhs[i] - xs[i]).abs() < 1e-14, "{rhs:?}");
        }
    }
}

//! Small dense linear algebra in plain f64 for the refuters (row-major `Vec<Vec<f64>>`, n ≤ 4):
//! independent of the solvers crate the compiler certifies with.
//! Index loops are kept where two rows or two matrices are read with the same index.
#![allow(clippy::needless_range_loop)]

pub type Mat = Vec<Vec<f64>>;

pub fn zeros(r: usize, c: usize) -> Mat {
    vec![vec![0.0; c]; r]
}

pub fn eye(n: usize) -> Mat {
    let mut m = zeros(n, n);
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

pub fn mul(a: &Mat, b: &Mat) -> Mat {
    let (r, k, c) = (a.len(), b.len(), b.first().map_or(0, |x| x.len()));
    let mut out = zeros(r, c);
    for i in 0..r {
        for j in 0..c {
            out[i][j] = (0..k).map(|l| a[i][l] * b[l][j]).sum();
        }
    }
    out
}

pub fn t(a: &Mat) -> Mat {
    let (r, c) = (a.len(), a.first().map_or(0, |x| x.len()));
    let mut out = zeros(c, r);
    for i in 0..r {
        for j in 0..c {
            out[j][i] = a[i][j];
        }
    }
    out
}

pub fn add(a: &Mat, b: &Mat, s: f64) -> Mat {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p + s * q).collect())
        .collect()
}

pub fn scale(a: &Mat, s: f64) -> Mat {
    a.iter()
        .map(|x| x.iter().map(|p| p * s).collect())
        .collect()
}

pub fn mat_vec(a: &Mat, x: &[f64]) -> Vec<f64> {
    a.iter()
        .map(|row| row.iter().zip(x).map(|(p, q)| p * q).sum())
        .collect()
}

pub fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

pub fn frobenius(a: &Mat) -> f64 {
    a.iter().flatten().map(|v| v * v).sum::<f64>().sqrt()
}

/// The eigenvalues of the symmetric part of `a`, ascending (cyclic Jacobi to 10⁻¹⁵ of the
/// off-diagonal mass).
pub fn sym_eig(a: &Mat) -> Vec<f64> {
    let n = a.len();
    let mut m: Mat = (0..n)
        .map(|i| (0..n).map(|j| 0.5 * (a[i][j] + a[j][i])).collect())
        .collect();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|(i, j)| i != j)
            .map(|(i, j)| m[i][j] * m[i][j])
            .sum();
        let total: f64 = m.iter().flatten().map(|v| v * v).sum();
        if off <= 1e-30 * total.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if m[p][q] == 0.0 {
                    continue;
                }
                let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                let tt = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let tt = if theta == 0.0 { 1.0 } else { tt };
                let c = 1.0 / (tt * tt + 1.0).sqrt();
                let s = tt * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[k][p], m[k][q]);
                    m[k][p] = c * mkp - s * mkq;
                    m[k][q] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p][k], m[q][k]);
                    m[p][k] = c * mpk - s * mqk;
                    m[q][k] = s * mpk + c * mqk;
                }
            }
        }
    }
    let mut ev: Vec<f64> = (0..n).map(|i| m[i][i]).collect();
    ev.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    ev
}

pub fn lambda_max(a: &Mat) -> f64 {
    sym_eig(a).last().copied().unwrap_or(f64::NAN)
}

pub fn lambda_min(a: &Mat) -> f64 {
    sym_eig(a).first().copied().unwrap_or(f64::NAN)
}

/// Largest and smallest singular values of `a`.
pub fn singular_extremes(a: &Mat) -> (f64, f64) {
    let ev = sym_eig(&mul(&t(a), a));
    (
        ev.last().copied().unwrap_or(0.0).max(0.0).sqrt(),
        ev.first().copied().unwrap_or(0.0).max(0.0).sqrt(),
    )
}

/// The inverse by Gauss–Jordan with partial pivoting (`None` when singular).
pub fn inv(a: &Mat) -> Option<Mat> {
    let n = a.len();
    let mut m: Mat = a
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let mut r = row.clone();
            r.extend((0..n).map(|j| if i == j { 1.0 } else { 0.0 }));
            r
        })
        .collect();
    for col in 0..n {
        let piv = (col..n).max_by(|&x, &y| {
            m[x][col]
                .abs()
                .partial_cmp(&m[y][col].abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        })?;
        if m[piv][col].abs() < 1e-300 {
            return None;
        }
        m.swap(col, piv);
        let d = m[col][col];
        for v in m[col].iter_mut() {
            *v /= d;
        }
        for r in 0..n {
            if r != col {
                let f = m[r][col];
                if f != 0.0 {
                    for k in 0..2 * n {
                        m[r][k] -= f * m[col][k];
                    }
                }
            }
        }
    }
    Some(m.into_iter().map(|r| r[n..].to_vec()).collect())
}

#[test]
fn eigenvalues_and_inverse_of_known_matrices() {
    let a = vec![
        vec![2.0, 1.0, 0.0],
        vec![1.0, 2.0, 0.0],
        vec![0.0, 0.0, -1.0],
    ];
    let ev = sym_eig(&a);
    for (g, w) in ev.iter().zip([-1.0, 1.0, 3.0]) {
        assert!((g - w).abs() < 1e-12, "{ev:?}");
    }
    let i = inv(&a).expect("invertible");
    let e = mul(&a, &i);
    assert!(frobenius(&add(&e, &eye(3), -1.0)) < 1e-12);
    assert!(inv(&vec![vec![1.0, 2.0], vec![2.0, 4.0]]).is_none());
    let (hi, lo) = singular_extremes(&vec![vec![3.0, 0.0], vec![0.0, -0.5]]);
    assert!((hi - 3.0).abs() < 1e-12 && (lo - 0.5).abs() < 1e-12);
}

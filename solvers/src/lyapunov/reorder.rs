//! Reordering a real Schur form `A = Z T Zᵀ` by swapping adjacent diagonal
//! blocks (the algorithm of LAPACK's `dtrexc`/`dlaexc`/`dtrsen`, written
//! here over plain faer matrices).
//!
//! * [`standardise`] puts every 2×2 diagonal block in standard form (a block
//!   with real eigenvalues is split into two 1×1 blocks by a rotation; a
//!   complex pair gets equal diagonal entries, `a ± √(bc)` with `bc < 0`), as
//!   `dlanv2`, so that each block is one real eigenvalue or one complex pair.
//! * [`swap_adjacent`] exchanges two adjacent blocks of sizes `p, q ∈ {1, 2}`:
//!   it solves the small Sylvester equation `T₁₁Y − YT₂₂ = γT₁₂` (Kronecker
//!   form, ≤ 4 unknowns, Gaussian elimination with complete pivoting and a
//!   `γ ≤ 1` that prevents overflow), so that `[−Y; γI]` spans the invariant
//!   subspace of `T₂₂`, takes the Householder QR `[−Y; γI] = QR` and applies
//!   `Q` to `T` from both sides and to `Z`. The swap is rejected (the caller
//!   gets `false`, `T` and `Z` untouched) when the block that should vanish
//!   after the transformation exceeds `10·ε·max|T_block|` — the eigenvalues
//!   are then too close to be exchanged stably.
//! * [`reorder`] moves every selected block to the top (stable eigenvalues
//!   first, for the Hamiltonian Schur method), one adjacent swap at a time.

use faer::Mat;

/// A 2×2 block `[[a, b], [c, d]]`.
type Block = [f64; 4];

/// The rotation `(cs, sn)` and the standardised block of `dlanv2`:
/// `[[a, b], [c, d]] = G [[a', b'], [c', d']] Gᵀ`, `G = [[cs, −sn], [sn, cs]]`,
/// with either `c' = 0` (real eigenvalues `a'`, `d'`) or `a' = d'` and
/// `b'c' < 0` (a complex pair).
fn standard_block([mut a, mut b, mut c, mut d]: Block) -> (Block, f64, f64) {
    let eps = f64::EPSILON;
    let sign = |x: f64, y: f64| x.abs().copysign(y);
    let (mut cs, mut sn);
    if c == 0.0 {
        cs = 1.0;
        sn = 0.0;
    } else if b == 0.0 {
        // swap the rows and columns: the block becomes upper triangular
        cs = 0.0;
        sn = 1.0;
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && b.signum() != c.signum() {
        cs = 1.0;
        sn = 0.0;
    } else {
        let temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * b.signum() * c.signum();
        let scale = p.abs().max(bcmax);
        let mut z = p / scale * p + bcmax / scale * bcmis;
        if z >= 4.0 * eps {
            // real eigenvalues: make the block upper triangular
            z = p + sign(scale.sqrt() * z.sqrt(), p);
            a = d + z;
            d -= bcmax / z * bcmis;
            let tau = c.hypot(z);
            cs = z / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // complex or nearly equal real eigenvalues: equalise the diagonal
            let sigma = b + c;
            let tau = sigma.hypot(temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sign(1.0, sigma);
            // [aa bb; cc dd] = [a b; c d] [cs −sn; sn cs]
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            // [a b; c d] = [cs sn; −sn cs] [aa bb; cc dd]
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            d = -bb * sn + dd * cs;
            let mid = 0.5 * (a + d);
            a = mid;
            d = mid;
            if c != 0.0 {
                if b != 0.0 {
                    if b.signum() == c.signum() {
                        // real after all: one more rotation to triangular
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        p = sign(sab * sac, c);
                        let tau = 1.0 / (b + c).abs().sqrt();
                        a = mid + p;
                        d = mid - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = cs * cs1 - sn * sn1;
                        sn = cs * sn1 + sn * cs1;
                        cs = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = cs;
                    cs = -sn;
                    sn = t;
                }
            }
        }
    }
    ([a, b, c, d], cs, sn)
}

/// Applies the rotation `G = [[cs, −sn], [sn, cs]]` in the plane `(k, k+1)`:
/// `T ← GᵀTG`, `Z ← ZG`.
fn rotate(t: &mut Mat<f64>, z: &mut Mat<f64>, k: usize, cs: f64, sn: f64) {
    let n = t.nrows();
    for j in 0..n {
        let (x, y) = (t[(k, j)], t[(k + 1, j)]);
        t[(k, j)] = cs * x + sn * y;
        t[(k + 1, j)] = cs * y - sn * x;
    }
    for i in 0..n {
        let (x, y) = (t[(i, k)], t[(i, k + 1)]);
        t[(i, k)] = cs * x + sn * y;
        t[(i, k + 1)] = cs * y - sn * x;
    }
    for i in 0..z.nrows() {
        let (x, y) = (z[(i, k)], z[(i, k + 1)]);
        z[(i, k)] = cs * x + sn * y;
        z[(i, k + 1)] = cs * y - sn * x;
    }
}

/// Standardises the 2×2 block at `k` (see [`standard_block`]) in place.
fn standardise_at(t: &mut Mat<f64>, z: &mut Mat<f64>, k: usize) {
    let blk = [t[(k, k)], t[(k, k + 1)], t[(k + 1, k)], t[(k + 1, k + 1)]];
    let (std, cs, sn) = standard_block(blk);
    if cs != 1.0 || sn != 0.0 {
        rotate(t, z, k, cs, sn);
    }
    t[(k, k)] = std[0];
    t[(k, k + 1)] = std[1];
    t[(k + 1, k)] = std[2];
    t[(k + 1, k + 1)] = std[3];
}

/// Puts every 2×2 diagonal block of the quasi-triangular `t` in standard
/// form, updating `z` (`A = Z T Zᵀ` is kept).
pub(crate) fn standardise(t: &mut Mat<f64>, z: &mut Mat<f64>) {
    let n = t.nrows();
    let mut k = 0;
    while k < n {
        if k + 1 < n && t[(k + 1, k)] != 0.0 {
            standardise_at(t, z, k);
            // a split block leaves two 1×1 blocks
            k += if t[(k + 1, k)] == 0.0 { 1 } else { 2 };
        } else {
            k += 1;
        }
    }
}

/// Size (1 or 2) of the diagonal block starting at `k`.
pub(crate) fn block_size(t: &Mat<f64>, k: usize) -> usize {
    if k + 1 < t.nrows() && t[(k + 1, k)] != 0.0 {
        2
    } else {
        1
    }
}

/// Solves the `p·q ≤ 4` unknowns of `T₁₁Y − YT₂₂ = γ·T₁₂` (`T₁₁` p×p at
/// `(j, j)`, `T₂₂` q×q at `(j+p, j+p)`) by Gaussian elimination with complete
/// pivoting on the Kronecker matrix `I⊗T₁₁ − T₂₂ᵀ⊗I`; a pivot below
/// `ε·max|K|` is replaced by that value (as `dlasy2`). Returns `Y`
/// (column-major, p×q) and `γ ∈ (0, 1]`.
#[allow(clippy::needless_range_loop)] // 4×4 kernels read clearer with indices
fn small_sylvester(t: &Mat<f64>, j: usize, p: usize, q: usize) -> ([f64; 4], f64) {
    let m = p * q;
    let mut k = [[0.0f64; 4]; 4];
    let mut rhs = [0.0f64; 4];
    // unknown index u = r + p·c for Y[r, c]
    for c in 0..q {
        for r in 0..p {
            let row = r + p * c;
            for rr in 0..p {
                k[row][rr + p * c] += t[(j + r, j + rr)];
            }
            for cc in 0..q {
                k[row][r + p * cc] -= t[(j + p + cc, j + p + c)];
            }
            rhs[row] = t[(j + r, j + p + c)];
        }
    }
    let kmax = k
        .iter()
        .take(m)
        .flat_map(|row| row.iter().take(m))
        .fold(0.0f64, |acc, v| acc.max(v.abs()));
    let smin = (f64::EPSILON * kmax).max(f64::MIN_POSITIVE / f64::EPSILON);
    let mut colperm = [0usize, 1, 2, 3];
    let mut gamma = 1.0;
    for s in 0..m {
        // complete pivoting
        let (mut pi, mut pj, mut best) = (s, s, -1.0);
        for (i, row) in k.iter().enumerate().take(m).skip(s) {
            for (jj, v) in row.iter().enumerate().take(m).skip(s) {
                if v.abs() > best {
                    best = v.abs();
                    pi = i;
                    pj = jj;
                }
            }
        }
        k.swap(s, pi);
        rhs.swap(s, pi);
        if pj != s {
            for row in k.iter_mut() {
                row.swap(s, pj);
            }
            colperm.swap(s, pj);
        }
        if k[s][s].abs() < smin {
            k[s][s] = smin;
        }
        for i in s + 1..m {
            let f = k[i][s] / k[s][s];
            if f != 0.0 {
                for jj in s..m {
                    k[i][jj] -= f * k[s][jj];
                }
                rhs[i] -= f * rhs[s];
            }
        }
    }
    // back substitution, scaling the right-hand side down if it would overflow
    let big = rhs.iter().take(m).fold(0.0f64, |a, v| a.max(v.abs()));
    let bignum = 1.0 / (f64::MIN_POSITIVE / f64::EPSILON);
    let dmin = (0..m).fold(f64::INFINITY, |a, s| a.min(k[s][s].abs()));
    if big > 0.0 && dmin < 1.0 && big > dmin * bignum / 4.0 {
        gamma = dmin * bignum / 4.0 / big;
        for v in rhs.iter_mut().take(m) {
            *v *= gamma;
        }
    }
    let mut sol = [0.0f64; 4];
    for s in (0..m).rev() {
        let mut v = rhs[s];
        for jj in s + 1..m {
            v -= k[s][jj] * sol[jj];
        }
        sol[s] = v / k[s][s];
    }
    let mut y = [0.0f64; 4];
    for s in 0..m {
        y[colperm[s]] = sol[s];
    }
    (y, gamma)
}

/// Exchanges the adjacent diagonal blocks of sizes `p` (at `j`) and `q` (at
/// `j + p`) of the quasi-triangular `t`, updating `z`. Returns `false` (and
/// leaves `t`, `z` unchanged) when the exchange would not be stable.
#[allow(clippy::needless_range_loop)] // 4×4 kernels read clearer with indices
pub(crate) fn swap_adjacent(
    t: &mut Mat<f64>,
    z: &mut Mat<f64>,
    j: usize,
    p: usize,
    q: usize,
) -> bool {
    let n = t.nrows();
    let k = p + q;
    let (y, gamma) = small_sylvester(t, j, p, q);
    // M = [−Y; γI] (k×q), Householder QR → explicit Q (k×k)
    let mut mm = [[0.0f64; 2]; 4];
    for c in 0..q {
        for r in 0..p {
            mm[r][c] = -y[r + p * c];
        }
        mm[p + c][c] = gamma;
    }
    let mut qm = [[0.0f64; 4]; 4];
    for (i, row) in qm.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for c in 0..q {
        // reflector H = I − τ v vᵀ with v[c] = 1 zeroing mm[c+1.., c]
        let alpha = mm[c][c];
        let xnorm = (c + 1..k).fold(0.0f64, |a, r| a.hypot(mm[r][c]));
        if xnorm == 0.0 {
            continue;
        }
        let beta = -alpha.hypot(xnorm).copysign(alpha);
        let tau = (beta - alpha) / beta;
        let mut v = [0.0f64; 4];
        v[c] = 1.0;
        for r in c + 1..k {
            v[r] = mm[r][c] / (alpha - beta);
        }
        mm[c][c] = beta;
        for r in c + 1..k {
            mm[r][c] = 0.0;
        }
        for cc in c + 1..q {
            let dot: f64 = (c..k).map(|r| v[r] * mm[r][cc]).sum();
            for r in c..k {
                mm[r][cc] -= tau * dot * v[r];
            }
        }
        // Q ← Q H
        for row in qm.iter_mut().take(k) {
            let dot: f64 = (c..k).map(|r| row[r] * v[r]).sum();
            for r in c..k {
                row[r] -= tau * dot * v[r];
            }
        }
    }
    // the transformed block Qᵀ D Q; its lower-left p×q part must vanish
    let mut d = [[0.0f64; 4]; 4];
    let mut dmax = 0.0f64;
    for (r, row) in d.iter_mut().enumerate().take(k) {
        for (c, v) in row.iter_mut().enumerate().take(k) {
            *v = t[(j + r, j + c)];
            dmax = dmax.max(v.abs());
        }
    }
    let mut qtdq = [[0.0f64; 4]; 4];
    for r in 0..k {
        for c in 0..k {
            let mut s = 0.0;
            for a in 0..k {
                let mut inner = 0.0;
                for b in 0..k {
                    inner += d[a][b] * qm[b][c];
                }
                s += qm[a][r] * inner;
            }
            qtdq[r][c] = s;
        }
    }
    let thresh = (10.0 * f64::EPSILON * dmax).max(f64::MIN_POSITIVE / f64::EPSILON);
    let leak = (q..k)
        .flat_map(|r| (0..q).map(move |c| (r, c)))
        .fold(0.0f64, |a, (r, c)| a.max(qtdq[r][c].abs()));
    if leak.is_nan() || leak > thresh {
        return false;
    }
    // apply Q to rows j..j+k (columns j..n) and columns j..j+k (rows 0..j+k) of T, and to Z
    let mut tmp = [0.0f64; 4];
    for col in j..n {
        for (r, v) in tmp.iter_mut().enumerate().take(k) {
            *v = (0..k).map(|a| qm[a][r] * t[(j + a, col)]).sum();
        }
        for r in 0..k {
            t[(j + r, col)] = tmp[r];
        }
    }
    for row in 0..(j + k) {
        for (c, v) in tmp.iter_mut().enumerate().take(k) {
            *v = (0..k).map(|a| t[(row, j + a)] * qm[a][c]).sum();
        }
        for c in 0..k {
            t[(row, j + c)] = tmp[c];
        }
    }
    for row in 0..z.nrows() {
        for (c, v) in tmp.iter_mut().enumerate().take(k) {
            *v = (0..k).map(|a| z[(row, j + a)] * qm[a][c]).sum();
        }
        for c in 0..k {
            z[(row, j + c)] = tmp[c];
        }
    }
    for r in q..k {
        for c in 0..q {
            t[(j + r, j + c)] = 0.0;
        }
    }
    // the two blocks are now q×q at j and p×p at j + q (everything below
    // them was zeroed above): restore the standard form of the 2×2 ones
    if q == 2 {
        standardise_at(t, z, j);
    }
    if p == 2 {
        standardise_at(t, z, j + q);
    }
    true
}

/// Moves every diagonal block whose eigenvalue real part satisfies `select`
/// to the top of the standardised quasi-triangular `t` (order among the
/// selected blocks and among the rest is kept), updating `z`. Returns the
/// number of selected eigenvalues, or `None` if a swap was rejected.
pub(crate) fn reorder(
    t: &mut Mat<f64>,
    z: &mut Mat<f64>,
    select: impl Fn(f64) -> bool,
) -> Option<usize> {
    let n = t.nrows();
    let mut ks = 0; // rows 0..ks hold selected blocks
    loop {
        // first selected block at or after ks
        let mut k = ks;
        while k < n && !select(t[(k, k)]) {
            k += block_size(t, k);
        }
        if k >= n {
            return Some(ks);
        }
        let mut here = k;
        while here > ks {
            let size = block_size(t, here);
            // the block just above `here` (all rows ks..here are unselected)
            let prev = if here >= ks + 2 && t[(here - 1, here - 2)] != 0.0 {
                2
            } else {
                1
            };
            if !swap_adjacent(t, z, here - prev, prev, size) {
                return None;
            }
            here -= prev;
            // a 2×2 block that split on the way continues as its first 1×1;
            // the second is found by the next scan
        }
        ks += block_size(t, ks);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lyapunov::schur::{block_eigenvalues, real_schur};

    fn check_similarity(a: &Mat<f64>, t: &Mat<f64>, z: &Mat<f64>) {
        let n = a.nrows();
        let back = z * t * z.transpose();
        let err = (&back - a).norm_l2();
        assert!(err < 1e-12 * a.norm_l2() * n as f64, "similarity {err:e}");
        let orth = (z.transpose() * z - Mat::<f64>::identity(n, n)).norm_l2();
        assert!(orth < 1e-13 * n as f64, "orthogonality {orth:e}");
        for j in 0..n {
            for i in j + 2..n {
                assert_eq!(t[(i, j)], 0.0);
            }
        }
    }

    #[test]
    fn standard_blocks_split_real_pairs() {
        // real eigenvalues 3 and −1 in one block; a complex pair 1 ± 2i
        for blk in [
            [1.0, 2.0, 2.0, 1.0],
            [0.0, 4.0, -1.0, 2.0],
            [2.0, 0.0, 5.0, 1.0],
        ] {
            let (s, cs, sn) = standard_block(blk);
            let g = Mat::<f64>::from_fn(2, 2, |i, j| [[cs, -sn], [sn, cs]][i][j]);
            let b = Mat::<f64>::from_fn(2, 2, |i, j| blk[2 * i + j]);
            let sm = Mat::<f64>::from_fn(2, 2, |i, j| s[2 * i + j]);
            let back = &g * &sm * g.transpose();
            assert!((&back - &b).norm_l2() < 1e-14 * 8.0, "{blk:?} → {s:?}");
            assert!(s[2] == 0.0 || (s[0] == s[3] && s[1] * s[2] < 0.0), "{s:?}");
        }
    }

    #[test]
    fn reorders_stable_eigenvalues_first() {
        // a matrix with real and complex eigenvalues of both signs
        let n = 9;
        let a = Mat::<f64>::from_fn(n, n, |i, j| {
            let v = ((i * 13 + j * 7 + 3) % 17) as f64 / 4.0 - 2.0;
            if i == j {
                v + if i % 2 == 0 { -1.5 } else { 1.0 }
            } else {
                v
            }
        });
        let sch = real_schur(a.as_ref()).expect("schur");
        let (mut t, mut z) = (sch.t, sch.z);
        standardise(&mut t, &mut z);
        check_similarity(&a, &t, &z);
        let before = block_eigenvalues(t.as_ref());
        let stable = before.iter().filter(|e| e.0 < 0.0).count();
        assert!(stable > 0 && stable < n, "test matrix needs both kinds");
        let got = reorder(&mut t, &mut z, |re| re < 0.0).expect("swaps");
        assert_eq!(got, stable);
        check_similarity(&a, &t, &z);
        let after = block_eigenvalues(t.as_ref());
        assert!(after[..stable].iter().all(|e| e.0 < 0.0), "{after:?}");
        assert!(after[stable..].iter().all(|e| e.0 >= 0.0), "{after:?}");
        // the same spectrum, to rounding
        let key = |v: &Vec<(f64, f64)>| {
            let mut s: Vec<(f64, f64)> = v.clone();
            s.sort_by(|x, y| x.partial_cmp(y).expect("finite"));
            s
        };
        for (x, y) in key(&before).iter().zip(key(&after).iter()) {
            assert!((x.0 - y.0).abs() + (x.1 - y.1).abs() < 1e-12, "{x:?} {y:?}");
        }
    }
}

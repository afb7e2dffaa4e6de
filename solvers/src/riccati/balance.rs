//! Symplectic diagonal balancing of the Hamiltonian.
//!
//! The similarity `T = diag(D, D⁻¹)`, `D = diag(d)`, keeps the Hamiltonian
//! structure: `T⁻¹HT` is the Hamiltonian of the scaled problem
//!
//! ```text
//! Ã = D⁻¹AD,   S̃ = D⁻¹SD⁻¹,   Q̃ = DQD,   X̃ = DXD ,
//! ```
//!
//! whose closed loop `Ã − S̃X̃ = D⁻¹(A − SX)D` has the same eigenvalues. In
//! `H`, column `i` and row `n+i` hold the same entries (`A[:, i]`, `Q[:, i]`),
//! and so do row `i` and column `n+i` (`A[i, :]`, `S[i, :]`), so scaling
//! coordinate `i` by `dᵢ` multiplies one pair by `dᵢ` and divides the other:
//! the LAPACK `dgebal` sweep (powers of 2, accept a scaling only when it
//! lowers `‖col‖ + ‖row‖` by 5 %, 2-norms without the diagonal of `A`)
//! applies as it is, on `n` coordinates instead of `2n`. Powers of 2 make the
//! scaling exact, so the unscaled `X = D⁻¹X̃D⁻¹` carries no rounding of its
//! own. On CAREX example 13 (`‖S‖_F = 10¹²`, `‖A‖_F = 1.9·10⁶`) it brings
//! `‖H‖_F` from 10¹² down to ~10⁶.

use faer::{Mat, MatRef};

/// Sweeps after which balancing stops even if a scaling still helps.
const MAX_SWEEPS: usize = 40;
/// Each `dᵢ` stays in `[2⁻²⁰⁰, 2²⁰⁰]` (no overflow of `dᵢ²·Q`).
const MAX_EXPONENT: i32 = 200;

/// The balanced problem and its scaling.
pub(crate) struct Balanced {
    /// `D⁻¹AD`.
    pub a: Mat<f64>,
    /// `D⁻¹SD⁻¹`.
    pub s: Mat<f64>,
    /// `DQD`.
    pub q: Mat<f64>,
    /// The diagonal of `D` (powers of 2); `None` when `D = I`.
    pub d: Option<Vec<f64>>,
}

/// Balances `(A, S, Q)`; returns them unchanged (`d = None`) when no
/// coordinate needs scaling.
pub(crate) fn balance(a: MatRef<'_, f64>, s: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Balanced {
    let n = a.nrows();
    let mut e = vec![0i32; n]; // dᵢ = 2^eᵢ
    let mut changed = false;
    let pow = |k: i32| 2f64.powi(k);
    for _ in 0..MAX_SWEEPS {
        let mut again = false;
        for i in 0..n {
            // column mass (scaled by dᵢ) and row mass (scaled by 1/dᵢ) of
            // coordinate i in the currently balanced problem
            let (mut c2, mut r2) = (0.0f64, 0.0f64);
            for k in 0..n {
                let (ek, ei) = (e[k], e[i]);
                if k != i {
                    let acol = a[(k, i)] * pow(ei - ek);
                    let arow = a[(i, k)] * pow(ek - ei);
                    c2 += acol * acol;
                    r2 += arow * arow;
                }
                let qv = q[(k, i)] * pow(ek + ei);
                let sv = s[(i, k)] * pow(-ek - ei);
                c2 += qv * qv;
                r2 += sv * sv;
            }
            let (mut c, mut r) = (c2.sqrt(), r2.sqrt());
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            let total = c + r;
            let mut f = 0i32;
            while c < r / 2.0 && e[i] + f < MAX_EXPONENT {
                c *= 2.0;
                r /= 2.0;
                f += 1;
            }
            while c >= 2.0 * r && e[i] + f > -MAX_EXPONENT {
                c /= 2.0;
                r *= 2.0;
                f -= 1;
            }
            if f != 0 && c + r < 0.95 * total {
                e[i] += f;
                again = true;
                changed = true;
            }
        }
        if !again {
            break;
        }
    }
    if !changed {
        return Balanced {
            a: a.to_owned(),
            s: s.to_owned(),
            q: q.to_owned(),
            d: None,
        };
    }
    let d: Vec<f64> = e.iter().map(|&k| pow(k)).collect();
    Balanced {
        a: Mat::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]),
        s: Mat::from_fn(n, n, |i, j| s[(i, j)] / (d[i] * d[j])),
        q: Mat::from_fn(n, n, |i, j| q[(i, j)] * (d[i] * d[j])),
        d: Some(d),
    }
}

/// `X = D⁻¹X̃D⁻¹` (exact: `d` holds powers of 2).
pub(crate) fn unscale(x: MatRef<'_, f64>, d: &[f64]) -> Mat<f64> {
    Mat::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)] / (d[i] * d[j]))
}

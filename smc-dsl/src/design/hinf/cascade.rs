//! Extraction of the cascaded form (3.1) from the plant equations.
//!
//! The user writes the plant as ordinary `dot(x) = …` equations; the toolkit finds the pieces:
//! the range-space states x2 are those whose equation contains an input, the others are the
//! null-space states x1. Along x1, `B1 = ∂ẋ1/∂x2` (constant, φ(x2) = x2), `C1 = ∂ẋ1/∂η1` with η1
//! the uncertainties of the x1 rows, `f1 = ẋ1|x2=0,η1=0`; along x2, `B2(I + ΔB2) = ∂ẋ2/∂u`
//! (ΔB2 from the uncertainties appearing in it, B2 its value at ΔB2 = 0), η2 the remaining
//! uncertainties, paired with the input whose column of ∂ẋ2/∂u they share, and
//! `f2 = ẋ2|u=0,η=0`. Every extraction is verified: the plant must equal
//! `f1 + B1 x2 + C1 η1` and `f2 + B2(I+ΔB2)(u + η2)` (symbolically, or at sample points).

// Matrix pieces are small Vec<Vec<Id>> indexed in step with each other: index loops read as the maths.
#![allow(clippy::needless_range_loop)]

use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;
use crate::sym::{Arena, Id};
use nalgebra::DMatrix;

/// The pieces of (3.1), expressions in the states and `t` (parameters at their nominal values).
#[derive(Clone, Debug)]
pub struct Cascade {
    /// State indices of x1 (null space), in declaration order.
    pub x1: Vec<usize>,
    /// State indices of x2 (range space); x2_j is driven by input j.
    pub x2: Vec<usize>,
    /// Uncertainty indices of η1 (the L2 disturbance of the x1 rows).
    pub eta1: Vec<usize>,
    /// Uncertainty indices of ΔB2.
    pub delta_b: Vec<usize>,
    /// Uncertainty index of η2 per input (None: no matched disturbance on that input).
    pub eta2: Vec<Option<usize>>,
    /// f1 + B1 φ(x2) (x1 rows with η1 = 0).
    pub f1_phi: Vec<Id>,
    /// f1 (x1 rows with x2 = 0, η1 = 0).
    pub f1: Vec<Id>,
    /// B1 (n × m), constant.
    pub b1: DMatrix<f64>,
    /// G1 = ∂f1/∂x1 (n × n) when constant (Remark 3.1, g1 = G1 e1).
    pub g1: Option<DMatrix<f64>>,
    /// C1 (n × l), row-major.
    pub c1: Vec<Vec<Id>>,
    /// f2 (m).
    pub f2: Vec<Id>,
    /// B2 (m × m), row-major, at ΔB2 = 0.
    pub b2: Vec<Vec<Id>>,
    /// ΔB2 (m × m), row-major, in the ΔB2 uncertainty symbols.
    pub delta_b2: Vec<Vec<Id>>,
    /// Whether every identity was verified symbolically (else at sample points).
    pub symbolic: bool,
    /// A declared φ(x2) ≠ x2 (`phi:`, one input) and its derivative D_x2φ; None: φ(x2) = x2.
    pub phi: Option<(Id, Id)>,
    /// A state-dependent B1(x1) (one input): its column as expressions in x1; `b1` then holds
    /// zeros and the design uses its Loewner lower bound ([`super::b1_state`]).
    pub b1_state: Option<Vec<Id>>,
}

fn simp(a: &mut Arena, e: Id) -> Id {
    a.simplify(e).map(|r| r.0).unwrap_or(e)
}

/// `e` is identically zero: symbolically after simplification, or (returning `Some(false)`) at
/// 64 pseudo-random points in [-2, 2] for every free symbol; `None` when it is not zero.
pub(crate) fn is_zero(a: &mut Arena, e: Id) -> Option<bool> {
    let e = simp(a, e);
    if a.as_const(e) == Some(0.0) {
        return Some(true);
    }
    let free = a.free_syms(e);
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    for _ in 0..64 {
        let vals: Vec<(Id, f64)> = free
            .iter()
            .map(|&s| {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (s, (seed % 4001) as f64 / 1000.0 - 2.0)
            })
            .collect();
        let v = a
            .eval(e, &|s| vals.iter().find(|p| p.0 == s).map(|p| p.1))
            .ok()?;
        if v.is_nan() || v.abs() > 1e-9 {
            return None;
        }
    }
    Some(false)
}

/// Extract the cascaded form, with errors at the plant's span. `phi` is a declared φ(x2) of a
/// single input with its span (B1 is then ∂ẋ1/∂x2 / φ'(x2), which must be constant, and the x1
/// rows are verified to equal f1 + B1φ(x2) + C1η1).
pub fn extract(
    m: &mut Model,
    diags: &mut Diagnostics,
    phi: Option<(Id, SpanRange)>,
) -> Option<Cascade> {
    let at: SpanRange = m.plant_span;
    let nx = m.states.len();
    let inputs: Vec<Id> = m.inputs.iter().map(|u| u.id).collect();
    let rhs = m.rhs().to_vec();
    crate::design::common::params::refuse_intervals(
        m,
        diags,
        "hinf",
        &[],
        "declare its effect as an uncertainty term: C1·η1 in the null-space rows, a matched η2 or ΔB2 in the range-space rows",
    )?;
    let psub: Vec<(Id, Id)> = m
        .params
        .iter()
        .map(|p| (p.sym.id, m.arena.num(p.nominal)))
        .collect();
    let a = &mut m.arena;
    let mut rows = Vec::with_capacity(nx);
    for &r in &rhs {
        rows.push(a.substitute(r, &psub).ok()?);
    }
    let (mut x1, mut x2) = (Vec::new(), Vec::new());
    for (i, &r) in rows.iter().enumerate() {
        if inputs.iter().any(|&u| a.depends_on(r, u)) {
            x2.push(i);
        } else {
            x1.push(i);
        }
    }
    let names = |v: &[usize]| {
        v.iter()
            .map(|&i| m.states[i].name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    if x1.is_empty() || x2.len() != inputs.len() {
        diags.error(
            at,
            format!(
                "the `hinf` scheme needs the cascaded form (3.1): null-space states x1 without the input and one range-space \
                 state per input; found x1 = [{}], x2 = [{}] (the states whose equation contains an input) for {} input(s)",
                names(&x1),
                names(&x2),
                inputs.len()
            ),
        );
        return None;
    }
    let (n, mm) = (x1.len(), x2.len());
    let phi = match phi {
        None => None,
        Some((e, sp)) => Some(super::phi::check_form(m, diags, &x2, e, sp)?),
    };
    let a = &mut m.arena;
    let unc: Vec<Id> = m.uncertainties.iter().map(|u| u.sym.id).collect();
    let zero = a.num(0.0);
    // η1: uncertainties of the x1 rows; they must not act on x2
    let eta1: Vec<usize> = (0..unc.len())
        .filter(|&k| x1.iter().any(|&i| a.depends_on(rows[i], unc[k])))
        .collect();
    for &k in &eta1 {
        if x2.iter().any(|&i| a.depends_on(rows[i], unc[k])) {
            diags.error(at, format!("uncertainty `{}` appears in both the null-space (x1) and the range-space (x2) equations; (3.1) has η1 in x1 only and η2 in x2 only — use two symbols", m.uncertainties[k].sym.name));
            return None;
        }
    }
    // B1 = ∂ẋ1/∂x2, constant (with a declared φ: ∂ẋ1/∂x2 = B1·φ'(x2))
    let mut b1 = DMatrix::zeros(n, mm);
    let x1_ids: Vec<Id> = x1.iter().map(|&i| m.states[i].id).collect();
    let mut b1_col: Vec<Id> = Vec::with_capacity(n);
    let mut b1_varies = false;
    for (r, &i) in x1.iter().enumerate() {
        for (c, &j) in x2.iter().enumerate() {
            let d = a.diff(rows[i], m.states[j].id).ok()?;
            let d = match phi {
                Some((_, dphi)) => super::phi::b1_entry(a, d, dphi, m.states[j].id),
                None => d,
            };
            let d = simp(a, d);
            if mm == 1 {
                b1_col.push(d);
            }
            match a.as_const(d) {
                Some(v) => b1[(r, c)] = v,
                // B1(x1) for one input: x1 only (not x2, t or an uncertainty)
                None if phi.is_none()
                    && mm == 1
                    && a.free_syms(d).iter().all(|s| x1_ids.contains(s)) =>
                {
                    b1_varies = true;
                }
                None if phi.is_some() => {
                    diags.error(at, format!("∂dot({})/∂{} / φ'({}) = {} is not constant: with `phi:` the x1 equations must be f1(x1, t) + B1·φ(x2) + C1·η1 with a constant B1 — declare the φ the plant uses", m.states[i].name, m.states[j].name, m.states[j].name, a.display(d)));
                    return None;
                }
                None => {
                    diags.error(at, format!("∂dot({})/∂{} = {} is not constant and not a function of x1 alone: the `hinf` scheme takes φ(x2) = x2 with B1 constant or (one input) B1(x1) (the x1 equations must be affine in x2), or declare φ with `phi:` (one input) when they are f1 + B1·φ(x2)", m.states[i].name, m.states[j].name, a.display(d)));
                    return None;
                }
            }
        }
    }
    // C1 = ∂ẋ1/∂η1 (must not contain η1: affine), f1+B1φ, f1
    let mut eta_zero: Vec<(Id, Id)> = unc.iter().map(|&s| (s, zero)).collect();
    let mut c1 = Vec::with_capacity(n);
    let (mut f1_phi, mut f1) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let x2_zero: Vec<(Id, Id)> = x2.iter().map(|&j| (m.states[j].id, zero)).collect();
    let mut symbolic = true;
    for &i in &x1 {
        let mut row = Vec::with_capacity(eta1.len());
        for &k in &eta1 {
            let d = a.diff(rows[i], unc[k]).ok()?;
            let d = simp(a, d);
            if eta1.iter().any(|&q| a.depends_on(d, unc[q])) {
                diags.error(
                    at,
                    format!(
                        "dot({}) is not affine in `{}` (∂/∂{} = {}): (3.1) has C1(x1, t)·η1",
                        m.states[i].name,
                        m.uncertainties[k].sym.name,
                        m.uncertainties[k].sym.name,
                        a.display(d)
                    ),
                );
                return None;
            }
            row.push(d);
        }
        let fp = a.substitute(rows[i], &eta_zero).ok()?;
        let fp = simp(a, fp);
        let f = a.substitute(fp, &x2_zero).ok()?;
        // with a declared φ: f1 = ẋ1|x2=0 − B1·φ(0)
        let f = match phi {
            Some((ph, _)) => {
                let r = f1.len();
                let p0 = a.substitute(ph, &x2_zero).ok()?;
                let k = a.num(b1[(r, 0)]);
                let t = a.mul(k, p0);
                a.sub(f, t)
            }
            None => f,
        };
        let f = simp(a, f);
        c1.push(row);
        f1_phi.push(fp);
        f1.push(f);
    }
    // verify ẋ1 = f1 + B1 x2 + C1 η1
    for (r, &i) in x1.iter().enumerate() {
        let mut rebuilt = f1[r];
        for (c, &j) in x2.iter().enumerate() {
            let k = if b1_varies {
                b1_col[r]
            } else {
                a.num(b1[(r, c)])
            };
            let t = a.mul(k, phi.map_or(m.states[j].id, |p| p.0));
            rebuilt = a.add(rebuilt, t);
        }
        for (q, &k) in eta1.iter().enumerate() {
            let t = a.mul(c1[r][q], unc[k]);
            rebuilt = a.add(rebuilt, t);
        }
        let diff = a.sub(rows[i], rebuilt);
        match is_zero(a, diff) {
            Some(s) => symbolic &= s,
            None => {
                diags.error(
                    at,
                    format!(
                        "dot({}) is not of the form f1(x1, t) + B1·φ(x2) + C1(x1, t)·η1 (3.1) (φ(x2) = x2 unless declared with `phi:`)",
                        m.states[i].name
                    ),
                );
                return None;
            }
        }
    }
    // G1 = ∂f1/∂x1 when constant
    let mut g1 = DMatrix::zeros(n, n);
    let mut g1_const = true;
    for r in 0..n {
        for (c, &j) in x1.iter().enumerate() {
            let d = a.diff(f1[r], m.states[j].id).ok()?;
            let d = simp(a, d);
            match a.as_const(d) {
                Some(v) => g1[(r, c)] = v,
                None => g1_const = false,
            }
        }
    }
    // x2 rows: ∂ẋ2/∂u = B2(I + ΔB2)
    let others: Vec<usize> = (0..unc.len()).filter(|k| !eta1.contains(k)).collect();
    let mut jac = vec![vec![zero; mm]; mm];
    for (r, &i) in x2.iter().enumerate() {
        for (c, &u) in inputs.iter().enumerate() {
            let d = a.diff(rows[i], u).ok()?;
            let d = simp(a, d);
            if inputs.iter().any(|&v| a.depends_on(d, v)) {
                diags.error(at, format!("dot({}) is not affine in the input (∂/∂{} = {}): (3.1) needs B2(I + ΔB2)(u + η2)", m.states[i].name, m.inputs[c].name, a.display(d)));
                return None;
            }
            jac[r][c] = d;
        }
    }
    let delta_b: Vec<usize> = others
        .iter()
        .copied()
        .filter(|&k| jac.iter().flatten().any(|&e| a.depends_on(e, unc[k])))
        .collect();
    let eta2_syms: Vec<usize> = others
        .iter()
        .copied()
        .filter(|k| !delta_b.contains(k))
        .filter(|&k| x2.iter().any(|&i| a.depends_on(rows[i], unc[k])))
        .collect();
    eta_zero.retain(|_| true);
    let b2: Vec<Vec<Id>> = jac
        .iter()
        .map(|row| {
            row.iter()
                .map(|&e| {
                    let v = a.substitute(e, &eta_zero).unwrap_or(e);
                    simp(a, v)
                })
                .collect()
        })
        .collect();
    for row in &b2 {
        for &e in row {
            if unc.iter().any(|&s| a.depends_on(e, s)) {
                diags.error(
                    at,
                    "B2 depends on an uncertainty; (3.1) has a known B2(x, t)",
                );
                return None;
            }
        }
    }
    // pair η2 symbols with inputs: ∂ẋ2/∂η must equal a column of ∂ẋ2/∂u
    let mut eta2: Vec<Option<usize>> = vec![None; mm];
    for &k in &eta2_syms {
        let col: Vec<Id> = x2
            .iter()
            .map(|&i| {
                let d = a.diff(rows[i], unc[k]).unwrap_or(zero);
                simp(a, d)
            })
            .collect();
        let mut found = None;
        for c in 0..mm {
            let mut all = true;
            for r in 0..mm {
                let d = a.sub(col[r], jac[r][c]);
                if is_zero(a, d).is_none() {
                    all = false;
                    break;
                }
            }
            if all {
                found = Some(c);
                break;
            }
        }
        match found {
            Some(c) if eta2[c].is_none() => eta2[c] = Some(k),
            _ => {
                diags.error(at, format!("uncertainty `{}` in the range-space equations is not matched: (3.1) has it as u + η2 inside B2(I + ΔB2)(u + η2)", m.uncertainties[k].sym.name));
                return None;
            }
        }
    }
    // f2 and the check ẋ2 = f2 + jac (u + η2)
    let mut f2 = Vec::with_capacity(mm);
    let mut all_zero = eta_zero.clone();
    all_zero.extend(inputs.iter().map(|&u| (u, zero)));
    for (r, &i) in x2.iter().enumerate() {
        let f = a.substitute(rows[i], &all_zero).ok()?;
        let f = simp(a, f);
        let mut rebuilt = f;
        for c in 0..mm {
            let v = match eta2[c] {
                Some(k) => a.add(inputs[c], unc[k]),
                None => inputs[c],
            };
            let t = a.mul(jac[r][c], v);
            rebuilt = a.add(rebuilt, t);
        }
        let d = a.sub(rows[i], rebuilt);
        match is_zero(a, d) {
            Some(s) => symbolic &= s,
            None => {
                diags.error(
                    at,
                    format!(
                        "dot({}) is not of the form f2(x, t) + B2(I + ΔB2)(u + η2) (3.1)",
                        m.states[i].name
                    ),
                );
                return None;
            }
        }
        f2.push(f);
    }
    // ΔB2 = B2⁻¹·jac − I (m ≤ 2: symbolic inverse)
    let inv = match mm {
        1 => {
            let one = a.num(1.0);
            vec![vec![a.div(one, b2[0][0])]]
        }
        2 => {
            let p = a.mul(b2[0][0], b2[1][1]);
            let q = a.mul(b2[0][1], b2[1][0]);
            let det = a.sub(p, q);
            let n01 = a.neg(b2[0][1]);
            let n10 = a.neg(b2[1][0]);
            vec![
                vec![a.div(b2[1][1], det), a.div(n01, det)],
                vec![a.div(n10, det), a.div(b2[0][0], det)],
            ]
        }
        _ => {
            diags.error(at, "the `hinf` scheme supports at most two inputs (ΔB2 = B2⁻¹·∂ẋ2/∂u − I is formed symbolically)");
            return None;
        }
    };
    let mut delta_b2 = vec![vec![zero; mm]; mm];
    for r in 0..mm {
        for c in 0..mm {
            let mut s = zero;
            for (k, row) in jac.iter().enumerate() {
                let t = a.mul(inv[r][k], row[c]);
                s = a.add(s, t);
            }
            if r == c {
                let one = a.num(1.0);
                s = a.sub(s, one);
            }
            delta_b2[r][c] = simp(a, s);
        }
    }
    Some(Cascade {
        x1,
        x2,
        eta1,
        delta_b,
        eta2,
        f1_phi,
        f1,
        b1,
        g1: g1_const.then_some(g1),
        c1,
        f2,
        b2,
        delta_b2,
        symbolic,
        phi,
        b1_state: b1_varies.then_some(b1_col),
    })
}

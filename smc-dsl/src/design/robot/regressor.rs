//! Linear-in-parameters separation τ = M q̈_r + C q̇_r + g = E(q, q̇, q̇_r, q̈_r) r (thesis (7.6)).
//!
//! The torque is expanded into Σ coefficient(state) × monomial(physical parameters); monomials
//! whose coefficient columns coincide are lumped into one parameter r_j (e.g. the thesis'
//! c1 = I1 + m1 lc1² + …). A subexpression where a parameter sits inside a function of the state
//! (`sin(m2*q2)`) or in a denominator with other terms cannot be separated: an error naming it.

use crate::sym::{Arena, Id, Op};
use std::collections::BTreeMap;

/// A monomial: (parameter index, power), sorted by index.
pub type Mono = Vec<(usize, i32)>;

/// Σ coefficient × monomial.
pub type Poly = BTreeMap<Mono, Id>;

/// Multiply two monomials.
fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut out: BTreeMap<usize, i32> = a.iter().copied().collect();
    for &(p, k) in b {
        *out.entry(p).or_insert(0) += k;
    }
    out.into_iter().filter(|&(_, k)| k != 0).collect()
}

fn add_term(a: &mut Arena, poly: &mut Poly, m: Mono, c: Id) {
    match poly.get(&m).copied() {
        Some(prev) => {
            let s = a.add(prev, c);
            poly.insert(m, s);
        }
        None => {
            poly.insert(m, c);
        }
    }
}

/// Separate `e` into Σ coef × monomial in the parameters `params` (arena symbols). On failure,
/// the smallest subexpression that mixes parameters into a function of the state.
pub fn separate(a: &mut Arena, e: Id, params: &[Id]) -> Result<Poly, Id> {
    let free = |a: &Arena, x: Id| params.iter().all(|&p| !a.depends_on(x, p));
    if free(a, e) {
        return Ok(Poly::from([(Vec::new(), e)]));
    }
    let node = *a.node(e);
    let ch = node.children().to_vec();
    match node.op {
        Op::Sym(_) => {
            let i = params.iter().position(|&p| p == e).ok_or(e)?;
            let one = a.num(1.0);
            Ok(Poly::from([(vec![(i, 1)], one)]))
        }
        Op::Add => {
            let mut p = separate(a, ch[0], params)?;
            for (m, c) in separate(a, ch[1], params)? {
                add_term(a, &mut p, m, c);
            }
            Ok(p)
        }
        Op::Neg => {
            let p = separate(a, ch[0], params)?;
            Ok(p.into_iter().map(|(m, c)| (m, a.neg(c))).collect())
        }
        Op::Mul => {
            let l = separate(a, ch[0], params)?;
            let r = separate(a, ch[1], params)?;
            let mut out = Poly::new();
            for (ml, cl) in &l {
                for (mr, cr) in &r {
                    let c = a.mul(*cl, *cr);
                    add_term(a, &mut out, mono_mul(ml, mr), c);
                }
            }
            Ok(out)
        }
        Op::PowI(k) => {
            let base = separate(a, ch[0], params)?;
            if k < 0 {
                // only a single monomial may be inverted: 1/(c·m) = c⁻¹·m⁻¹
                if base.len() != 1 {
                    return Err(e);
                }
                let (m, c) = base.into_iter().next().ok_or(e)?;
                let c = a.powi(c, k);
                let m = m.into_iter().map(|(p, j)| (p, j * k)).collect();
                return Ok(Poly::from([(m, c)]));
            }
            let one = a.num(1.0);
            let mut acc = Poly::from([(Vec::new(), one)]);
            for _ in 0..k {
                let mut out = Poly::new();
                for (ml, cl) in &acc {
                    for (mr, cr) in &base {
                        let c = a.mul(*cl, *cr);
                        add_term(a, &mut out, mono_mul(ml, mr), c);
                    }
                }
                acc = out;
            }
            Ok(acc)
        }
        _ => {
            // a function of a parameter: report the innermost such call
            for &c in &ch {
                if !free(a, c) {
                    separate(a, c, params)?;
                }
            }
            Err(e)
        }
    }
}

/// Build the expression of a monomial in the parameter symbols.
pub fn mono_expr(a: &mut Arena, m: &Mono, params: &[Id]) -> Id {
    let mut e = a.num(1.0);
    for &(p, k) in m {
        let f = a.powi(params[p], k);
        e = a.mul(e, f);
    }
    e
}

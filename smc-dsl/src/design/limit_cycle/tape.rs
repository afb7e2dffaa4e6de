//! Coefficient expressions compiled once into a tape that evaluates for any
//! [`solvers::freq::Scalar`]: `f64` at a parameter point, [`Interval`](solvers::interval::Interval)
//! over a parameter cell.
//!
//! Why: the certified worst-case search ([`solvers::freq::worst_crossover`]) builds the loop
//! transfer function through one generic `ParamFamily::build<T>`, so its coefficients — symbolic
//! expressions in the parameters — must evaluate in both number types from one definition. The
//! tape admits the operators [`Scalar`] has (+, ×, −, integer powers, sin, cos); anything else in
//! a coefficient is an error at compile time of the tape, with the coefficient named.

use crate::sym::{Arena, Id, Op};
use solvers::freq::Scalar;

#[derive(Clone, Copy, Debug)]
enum TOp {
    Num(f64),
    Param(usize),
    Add(usize, usize),
    Mul(usize, usize),
    Neg(usize),
    PowI(usize, i32),
    Sin(usize),
    Cos(usize),
}

/// A straight-line program over the parameters; every node of the compiled expressions once.
#[derive(Clone, Debug, Default)]
pub struct Tape {
    ops: Vec<TOp>,
}

impl Tape {
    /// Compile `roots` with the symbols `params` as inputs 0, 1, …; returns the slot of each root.
    pub fn compile(a: &Arena, roots: &[Id], params: &[Id]) -> Result<(Tape, Vec<usize>), String> {
        let order = a.reachable(roots);
        let mut slot = std::collections::HashMap::new();
        let mut ops = Vec::with_capacity(order.len());
        for &id in &order {
            let node = a.node(id);
            let arg = |k: usize| -> Result<usize, String> {
                node.children()
                    .get(k)
                    .and_then(|c| slot.get(c).copied())
                    .ok_or_else(|| "malformed expression".to_string())
            };
            let op = match node.op {
                Op::Num(_) => TOp::Num(node.as_num().unwrap_or(f64::NAN)),
                Op::Sym(_) => match params.iter().position(|&p| p == id) {
                    Some(i) => TOp::Param(i),
                    None => {
                        return Err(format!(
                            "`{}` is not a parameter; a transfer-function coefficient may use constants and parameters only",
                            a.sym_name(id).unwrap_or("?")
                        ))
                    }
                },
                Op::Add => TOp::Add(arg(0)?, arg(1)?),
                Op::Mul => TOp::Mul(arg(0)?, arg(1)?),
                Op::Neg => TOp::Neg(arg(0)?),
                Op::PowI(n) => TOp::PowI(arg(0)?, n),
                Op::Sin => TOp::Sin(arg(0)?),
                Op::Cos => TOp::Cos(arg(0)?),
                _ => {
                    return Err(format!(
                        "`{}` uses an operation the frequency analysis cannot enclose; coefficients may use + − × ÷, integer powers, sin and cos of parameters",
                        a.display(id)
                    ))
                }
            };
            slot.insert(id, ops.len());
            ops.push(op);
        }
        let out = roots
            .iter()
            .map(|r| {
                slot.get(r)
                    .copied()
                    .ok_or_else(|| "malformed expression".to_string())
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok((Tape { ops }, out))
    }

    /// Every slot's value at the parameters `p`.
    pub fn eval<T: Scalar>(&self, p: &[T]) -> Vec<T> {
        let mut v: Vec<T> = Vec::with_capacity(self.ops.len());
        for op in &self.ops {
            let x = match *op {
                TOp::Num(c) => T::cst(c),
                TOp::Param(i) => p.get(i).copied().unwrap_or(T::cst(f64::NAN)),
                TOp::Add(a, b) => v[a] + v[b],
                TOp::Mul(a, b) if a == b => v[a].sqr(),
                TOp::Mul(a, b) => v[a] * v[b],
                TOp::Neg(a) => -v[a],
                TOp::PowI(a, n) => v[a].powi(n),
                TOp::Sin(a) => v[a].sin(),
                TOp::Cos(a) => v[a].cos(),
            };
            v.push(x);
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use solvers::interval::Interval;

    #[test]
    fn point_and_interval_evaluation_agree_and_enclose() {
        let mut a = Arena::new();
        let (p, q) = (a.sym("p"), a.sym("q"));
        let pq = a.mul(p, q);
        let one = a.num(1.0);
        let den = a.add(pq, one);
        let e = a.div(p, den); // p/(pq + 1)
        let (tape, out) = Tape::compile(&a, &[e], &[p, q]).unwrap();
        let v = tape.eval(&[2.0, 3.0])[out[0]];
        assert!((v - 2.0 / 7.0).abs() < 1e-15);
        let iv = tape.eval(&[Interval::new(1.0, 2.0), Interval::new(3.0, 4.0)])[out[0]];
        for (x, y) in [(1.0, 3.0), (2.0, 4.0), (1.5, 3.5)] {
            assert!(iv.contains(x / (x * y + 1.0)), "{iv:?}");
        }
        let x = a.sym("x1");
        let bad = a.mul(x, p);
        assert!(Tape::compile(&a, &[bad], &[p])
            .unwrap_err()
            .contains("not a parameter"));
        let s = a.abs(p);
        assert!(Tape::compile(&a, &[s], &[p]).is_err());
    }
}

//! Evaluation in f64 and over intervals: one loop over the topologically ordered nodes.

use super::arena::Arena;
use super::hash::IdMap;
use super::node::{Id, Op};
use super::{ops, SymError};
use solvers::interval::Interval;

impl Arena {
    /// Evaluates `e` in f64. `env` gives each symbol's value; an unbound symbol is
    /// [`SymError::Unbound`]. Domain errors are not errors: `ln(-1)` gives NaN, as the generated
    /// code would.
    pub fn eval(&self, e: Id, env: &dyn Fn(Id) -> Option<f64>) -> Result<f64, SymError> {
        let v = self.eval_with(&[e], env, ops::eval, 0.0)?;
        Ok(v.first().copied().unwrap_or(f64::NAN))
    }

    /// Evaluates several expressions in one pass over their shared subexpressions (each node
    /// once), in f64: what an interpreter needs per sample, where the outputs share most of
    /// their nodes. Same values as [`eval`](Self::eval) on each.
    pub fn eval_many(
        &self,
        es: &[Id],
        env: &dyn Fn(Id) -> Option<f64>,
    ) -> Result<Vec<f64>, SymError> {
        self.eval_with(es, env, ops::eval, 0.0)
    }

    /// An interval enclosing every value `e` takes when each symbol ranges over the interval
    /// `env` gives it (operator enclosures from [`ops::eval_interval`]; `x^2` is the tight
    /// square, not `x*x`).
    pub fn eval_interval(
        &self,
        e: Id,
        env: &dyn Fn(Id) -> Option<Interval>,
    ) -> Result<Interval, SymError> {
        let v = self.eval_with(&[e], env, ops::eval_interval, Interval::ENTIRE)?;
        Ok(v.first().copied().unwrap_or(Interval::ENTIRE))
    }

    fn eval_with<V: Copy>(
        &self,
        es: &[Id],
        env: impl Fn(Id) -> Option<V>,
        apply: impl Fn(Op, V, V) -> V,
        filler: V,
    ) -> Result<Vec<V>, SymError> {
        for &e in es {
            self.check_expr(e)?;
        }
        let order = self.reachable(es);
        let bound = es.iter().map(|e| e.index() + 1).max().unwrap_or(0);
        let mut slot = IdMap::with_bound(bound);
        let mut vals: Vec<V> = Vec::with_capacity(order.len());
        for (i, &id) in order.iter().enumerate() {
            let node = self.node(id);
            let v = match node.op {
                Op::Sym(_) => env(id).ok_or_else(|| {
                    SymError::Unbound(self.sym_name(id).unwrap_or("?").to_owned())
                })?,
                Op::Poison => return Err(self.size_error()),
                op => {
                    let arg = |k: usize| {
                        node.children()
                            .get(k)
                            .and_then(|&c| slot.get(c))
                            .map_or(filler, |j| vals[j as usize])
                    };
                    // The same child twice (`x*x`, never built by the constructors) is a square:
                    // over intervals `x^2` is tight where `x*x` is not.
                    let op = if op == Op::Mul && node.args[0] == node.args[1] {
                        Op::PowI(2)
                    } else {
                        op
                    };
                    apply(op, arg(0), arg(1))
                }
            };
            slot.insert(id, i as u32);
            vals.push(v);
        }
        Ok(es
            .iter()
            .map(|&e| slot.get(e).map_or(filler, |j| vals[j as usize]))
            .collect())
    }
}

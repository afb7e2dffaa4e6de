//! Symbolic differentiation (forward accumulation over the DAG) and substitution.

use super::arena::Arena;
use super::hash::IdMap;
use super::node::{Id, Op};
use super::{ops, SymError};

impl Arena {
    /// `∂e/∂wrt` for a symbol `wrt`, using the operator table's partials (kink conventions in
    /// [`ops`]). One pass over `e`'s nodes in topological order; nodes that do not depend on
    /// `wrt` are skipped, so the cost is linear in the part of `e` that does.
    pub fn diff(&mut self, e: Id, wrt: Id) -> Result<Id, SymError> {
        self.check_expr(e)?;
        self.valid(wrt)?;
        if !matches!(self.op(wrt), Op::Sym(_)) {
            return Err(SymError::NotASymbol(self.display(wrt)));
        }
        let order = self.reachable(&[e]);
        // Derivatives of the nodes that depend on `wrt` (absent = 0).
        let mut d = IdMap::with_bound(e.index() + 1);
        for id in order {
            if id == wrt {
                let one = self.num(1.0);
                d.insert(id, one.0);
                continue;
            }
            let node = *self.node(id);
            let mut acc: Option<Id> = None;
            for (k, c) in node.children().iter().enumerate() {
                let Some(dc) = d.get_id(*c) else { continue };
                let p = ops::partial(self, id, k);
                let term = self.mul(p, dc);
                acc = Some(match acc {
                    None => term,
                    Some(a) => self.add(a, term),
                });
            }
            if let Some(a) = acc {
                if self.is_poison(a) {
                    return Err(self.size_error());
                }
                if !self.is_num(a, 0.0) {
                    d.insert(id, a.0);
                }
            }
        }
        match d.get_id(e) {
            Some(r) => self.check_expr(r),
            None => Ok(self.num(0.0)),
        }
    }

    /// Replaces every occurrence of each `map` key (usually a symbol, but any subexpression
    /// works) by its replacement, rebuilding through the smart constructors (so the result is
    /// simplified again). Later entries win for duplicate keys.
    pub fn substitute(&mut self, e: Id, map: &[(Id, Id)]) -> Result<Id, SymError> {
        self.check_expr(e)?;
        for &(k, v) in map {
            self.valid(k)?;
            self.check_expr(v)?;
        }
        let mut new = IdMap::with_bound(e.index() + 1);
        for &(k, v) in map {
            new.insert(k, v.0);
        }
        let order = self.reachable(&[e]);
        let r = self.rebuild_all(&order, &mut new);
        self.check_expr(r.unwrap_or(e))
    }

    /// Rebuilds `order` (topological) bottom-up with `new` holding already-mapped nodes; returns
    /// the image of the last node.
    pub(crate) fn rebuild_all(&mut self, order: &[Id], new: &mut IdMap) -> Option<Id> {
        let mut last = None;
        for &id in order {
            let img = if let Some(m) = new.get_id(id) {
                m
            } else {
                let node = *self.node(id);
                let mut args = node.args;
                let mut changed = false;
                for a in &mut args[..node.op.arity()] {
                    if let Some(m) = new.get_id(*a) {
                        changed |= m != *a;
                        *a = m;
                    }
                }
                let m = if changed {
                    self.rebuild(node.op, args)
                } else {
                    id
                };
                new.insert(id, m.0);
                m
            };
            last = Some(img);
        }
        last
    }
}

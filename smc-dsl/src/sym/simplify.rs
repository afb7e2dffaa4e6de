//! Simplification beyond the constructors' canonical forms: named rewrite rules, each applied
//! only where it lowers the cost, driven by a runner with an iteration and a node budget that
//! says why it stopped (egg's `Runner`).
//!
//! The constructors already fold constants, collect like terms and merge powers; the rules here
//! are the rewrites that are not always improvements or need a look across terms:
//!
//! | rule | rewrite |
//! |---|---|
//! | `factor` | `a*x + a*y + z → a*(x + y) + z` (the most frequent common factor, numeric or not) |
//! | `expand` | `c*(x + y) + z → c*x + c*y + z` when terms then cancel |
//! | `pythagoras` | `c*sin(x)^2 + c*cos(x)^2 → c` |
//! | `abs-sign` | `x*sign(x) → |x|`, `|x|*sign(x) → x` |
//! | `exp-merge` | `exp(a)*exp(b) → exp(a + b)` |
//! | `ln-merge` | `c*ln(a) + c*ln(b) → c*ln(a*b)` (valid where both logarithms are defined) |

use super::arena::Arena;
use super::build::{Expo, COLLECT_BUDGET};
use super::hash::IdMap;
use super::node::{Id, Op};
use super::SymError;

/// Limits of one [`Arena::simplify_with`] run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SimplifyConfig {
    /// Passes over the expression before giving up.
    pub iter_limit: usize,
    /// New nodes the run may add to the arena before stopping.
    pub node_limit: usize,
}

impl Default for SimplifyConfig {
    fn default() -> Self {
        SimplifyConfig {
            iter_limit: 16,
            node_limit: 20_000,
        }
    }
}

/// Why a simplification run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// A pass changed nothing: no rule improves the expression further.
    Saturated,
    /// [`SimplifyConfig::iter_limit`] passes were made.
    IterationLimit,
    /// The run added [`SimplifyConfig::node_limit`] nodes.
    NodeLimit,
    /// The arena reached its own node limit; the best expression found so far is returned.
    ArenaFull,
}

/// What a simplification run did.
#[derive(Clone, Debug, PartialEq)]
pub struct SimplifyReport {
    /// Passes made.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: StopReason,
    /// DAG cost (see [`Arena::dag_cost`]) before and after.
    pub cost_before: u64,
    /// DAG cost after.
    pub cost_after: u64,
    /// DAG size before.
    pub size_before: usize,
    /// DAG size after.
    pub size_after: usize,
    /// How often each rule fired (rules that never fired are left out).
    pub applied: Vec<(&'static str, usize)>,
}

/// A named rewrite: returns a replacement for a node, or `None` if it does not match.
struct Rule {
    name: &'static str,
    apply: fn(&mut Arena, Id) -> Option<Id>,
}

const RULES: [Rule; 6] = [
    Rule {
        name: "pythagoras",
        apply: pythagoras,
    },
    Rule {
        name: "expand",
        apply: expand,
    },
    Rule {
        name: "abs-sign",
        apply: abs_sign,
    },
    Rule {
        name: "exp-merge",
        apply: exp_merge,
    },
    Rule {
        name: "ln-merge",
        apply: ln_merge,
    },
    Rule {
        name: "factor",
        apply: factor,
    },
];

impl Arena {
    /// [`Arena::simplify_with`] with the default limits.
    pub fn simplify(&mut self, e: Id) -> Result<(Id, SimplifyReport), SymError> {
        self.simplify_with(e, SimplifyConfig::default())
    }

    /// Rewrites `e` bottom-up with the rules, keeping a rewrite only where it lowers the tree
    /// cost, pass after pass until nothing changes or a limit is hit. Returns the cheapest
    /// expression (by DAG cost) seen. Errors only for an input past the size limit.
    pub fn simplify_with(
        &mut self,
        e: Id,
        cfg: SimplifyConfig,
    ) -> Result<(Id, SimplifyReport), SymError> {
        self.check_expr(e)?;
        let start_len = self.len();
        let cost_before = self.dag_cost(e);
        let size_before = self.size(e);
        let mut counts = [0usize; RULES.len()];
        let (mut best, mut best_cost) = (e, cost_before);
        let mut cur = e;
        let mut iterations = 0;
        let stop = loop {
            if iterations >= cfg.iter_limit {
                break StopReason::IterationLimit;
            }
            iterations += 1;
            let order = self.reachable(&[cur]);
            // Inner nodes of a sum or product spine: the rules see the whole spine at its top,
            // so applying them to every prefix as well would only repeat work.
            let mut inner = IdMap::with_bound(cur.index() + 1);
            for &id in &order {
                let node = self.node(id);
                if matches!(node.op, Op::Add | Op::Mul) {
                    for &c in node.children() {
                        if self.op(c) == node.op {
                            inner.insert(c, 0);
                        }
                    }
                }
            }
            let mut new = IdMap::with_bound(cur.index() + 1);
            let mut full = false;
            for &id in &order {
                let node = *self.node(id);
                let mut args = node.args;
                let mut changed = false;
                for a in &mut args[..node.op.arity()] {
                    if let Some(m) = new.get_id(*a) {
                        changed |= m != *a;
                        *a = m;
                    }
                }
                let mut img = if changed {
                    self.rebuild(node.op, args)
                } else {
                    id
                };
                let skip = inner.contains(id)
                    || !matches!(self.op(img), Op::Add | Op::Mul | Op::Neg)
                    || self.stable.get(img.index()).copied().unwrap_or(false);
                let before = img;
                for (k, rule) in RULES.iter().enumerate() {
                    if skip || self.is_poison(img) {
                        break;
                    }
                    if let Some(r) = (rule.apply)(self, img) {
                        if !self.is_poison(r) && self.tree_cost(r) < self.tree_cost(img) {
                            img = r;
                            counts[k] += 1;
                        }
                    }
                }
                if !skip && img == before {
                    if self.stable.len() <= img.index() {
                        self.stable.resize(self.nodes.len(), false);
                    }
                    self.stable[img.index()] = true;
                }
                if self.is_poison(img) {
                    full = true;
                    break;
                }
                new.insert(id, img.0);
            }
            if full {
                break StopReason::ArenaFull;
            }
            let next = new.get_id(cur).unwrap_or(cur);
            let c = self.dag_cost(next);
            if c < best_cost || (c == best_cost && self.tree_cost(next) < self.tree_cost(best)) {
                best = next;
                best_cost = c;
            }
            if next == cur {
                break StopReason::Saturated;
            }
            cur = next;
            if self.len() - start_len >= cfg.node_limit {
                break StopReason::NodeLimit;
            }
        };
        let report = SimplifyReport {
            iterations,
            stop,
            cost_before,
            cost_after: best_cost,
            size_before,
            size_after: self.size(best),
            applied: RULES
                .iter()
                .zip(counts)
                .filter(|(_, n)| *n > 0)
                .map(|(r, n)| (r.name, n))
                .collect(),
        };
        Ok((best, report))
    }

    /// Counts the terms of a sum spine (coefficients stripped) satisfying `pred`, without
    /// allocating: the rules' cheap pre-check.
    fn count_terms(&self, e: Id, pred: impl Fn(&Arena, Id) -> bool) -> usize {
        self.count_spine(e, Op::Add, &pred)
    }

    fn count_factors(&self, e: Id, pred: impl Fn(&Arena, Id) -> bool) -> usize {
        let node = self.node(e);
        let p = match node.op {
            Op::Neg => node.args[0],
            Op::Mul if self.as_const(node.args[0]).is_some() => node.args[1],
            _ => e,
        };
        self.count_spine(p, Op::Mul, &pred)
    }

    fn count_spine(&self, e: Id, op: Op, pred: &dyn Fn(&Arena, Id) -> bool) -> usize {
        let strip = |t: Id| {
            let n = self.node(t);
            match n.op {
                Op::Neg => n.args[0],
                Op::Mul if op == Op::Add && self.as_const(n.args[0]).is_some() => n.args[1],
                _ => t,
            }
        };
        let mut n = 0;
        let mut x = e;
        for _ in 0..COLLECT_BUDGET {
            let node = self.node(x);
            if node.op == op {
                n += usize::from(pred(self, strip(node.args[1])));
                x = node.args[0];
            } else {
                return n + usize::from(pred(self, strip(x)));
            }
        }
        n
    }

    fn terms_of(&self, e: Id) -> Option<(Vec<(Id, f64)>, f64)> {
        if self.op(e) != Op::Add {
            return None;
        }
        let (mut terms, mut konst, mut budget) = (Vec::new(), 0.0, COLLECT_BUDGET);
        self.collect_terms(e, 1.0, &mut terms, &mut konst, &mut budget)
            .then_some((terms, konst))
    }

    fn factors_of(&self, e: Id) -> Option<(Vec<(Id, Expo)>, f64)> {
        let (mut factors, mut coef, mut budget) = (Vec::new(), 1.0, COLLECT_BUDGET);
        self.collect_factors(e, &mut factors, &mut coef, &mut budget)
            .then_some((factors, coef))
    }
}

/// `c*sin(x)^2 + c*cos(x)^2 → c`.
fn pythagoras(ar: &mut Arena, e: Id) -> Option<Id> {
    let sq = |op: Op| {
        move |ar: &Arena, t: Id| ar.op(t) == Op::PowI(2) && ar.op(ar.node(t).args[0]) == op
    };
    if ar.count_terms(e, sq(Op::Sin)) == 0 || ar.count_terms(e, sq(Op::Cos)) == 0 {
        return None;
    }
    let (mut terms, mut konst) = ar.terms_of(e)?;
    let square_of = |ar: &Arena, t: Id, op: Op| -> Option<Id> {
        let n = ar.node(t);
        (n.op == Op::PowI(2) && ar.op(n.args[0]) == op).then(|| ar.node(n.args[0]).args[0])
    };
    let mut hit = false;
    let mut i = 0;
    while i < terms.len() {
        let (t, c) = terms[i];
        if let Some(x) = square_of(ar, t, Op::Sin) {
            if let Some(j) = terms
                .iter()
                .position(|&(u, d)| d == c && square_of(ar, u, Op::Cos) == Some(x))
            {
                konst += c;
                let (lo, hi) = if i < j { (i, j) } else { (j, i) };
                terms.remove(hi);
                terms.remove(lo);
                hit = true;
                continue;
            }
        }
        i += 1;
    }
    hit.then(|| ar.sum_of(terms, konst))
}

/// Distributes numeric coefficients over inner sums: `c*(x + y) + z → c*x + c*y + z`.
fn expand(ar: &mut Arena, e: Id) -> Option<Id> {
    if ar.count_terms(e, |ar, t| ar.op(t) == Op::Add) == 0 {
        return None;
    }
    let (terms, konst) = ar.terms_of(e)?;
    let mut out = Vec::with_capacity(terms.len());
    let mut k = konst;
    let mut hit = false;
    for (t, c) in terms {
        if ar.op(t) == Op::Add {
            let mut budget = COLLECT_BUDGET;
            if ar.collect_terms(t, c, &mut out, &mut k, &mut budget) {
                hit = true;
                continue;
            }
        }
        out.push((t, c));
    }
    hit.then(|| ar.sum_of(out, k))
}

/// `x*sign(x) → |x|`, `|x|*sign(x) → x`.
fn abs_sign(ar: &mut Arena, e: Id) -> Option<Id> {
    if ar.op(e) != Op::Mul && ar.op(e) != Op::Neg
        || ar.count_factors(e, |ar, f| ar.op(f) == Op::Sign) == 0
    {
        return None;
    }
    let (mut factors, coef) = ar.factors_of(e)?;
    let sign_pos = factors
        .iter()
        .position(|&(b, x)| x == Expo::Int(1) && ar.op(b) == Op::Sign)?;
    let arg = ar.node(factors[sign_pos].0).args[0];
    let abs = ar.abs(arg);
    let (pos, repl) = if let Some(p) = factors
        .iter()
        .position(|&(b, x)| x == Expo::Int(1) && b == arg)
    {
        (p, abs)
    } else if let Some(p) = factors
        .iter()
        .position(|&(b, x)| x == Expo::Int(1) && b == abs)
    {
        (p, arg)
    } else {
        return None;
    };
    factors[pos] = (repl, Expo::Int(1));
    factors.remove(sign_pos);
    Some(ar.product_of(factors, coef))
}

/// `exp(a)*exp(b) → exp(a + b)`.
fn exp_merge(ar: &mut Arena, e: Id) -> Option<Id> {
    if ar.op(e) != Op::Mul && ar.op(e) != Op::Neg
        || ar.count_factors(e, |ar, f| ar.op(f) == Op::Exp) < 2
    {
        return None;
    }
    let (factors, coef) = ar.factors_of(e)?;
    let mut rest = Vec::with_capacity(factors.len());
    let mut args = Vec::new();
    for (b, x) in factors {
        if x == Expo::Int(1) && ar.op(b) == Op::Exp {
            args.push(ar.node(b).args[0]);
        } else {
            rest.push((b, x));
        }
    }
    if args.len() < 2 {
        return None;
    }
    let mut s = args[0];
    for &a in &args[1..] {
        s = ar.add(s, a);
    }
    let ex = ar.exp(s);
    rest.push((ex, Expo::Int(1)));
    Some(ar.product_of(rest, coef))
}

/// `c*ln(a) + c*ln(b) → c*ln(a*b)`.
fn ln_merge(ar: &mut Arena, e: Id) -> Option<Id> {
    if ar.count_terms(e, |ar, t| ar.op(t) == Op::Ln) < 2 {
        return None;
    }
    let (terms, konst) = ar.terms_of(e)?;
    let mut groups: Vec<(f64, Vec<Id>)> = Vec::new();
    let mut rest = Vec::new();
    for (t, c) in terms {
        if ar.op(t) == Op::Ln {
            let a = ar.node(t).args[0];
            match groups.iter_mut().find(|g| g.0 == c) {
                Some(g) => g.1.push(a),
                None => groups.push((c, vec![a])),
            }
        } else {
            rest.push((t, c));
        }
    }
    let mut hit = false;
    for (c, args) in groups {
        if args.len() >= 2 {
            hit = true;
            let mut p = args[0];
            for &a in &args[1..] {
                p = ar.mul(p, a);
            }
            let l = ar.ln(p);
            rest.push((l, c));
        } else {
            for a in args {
                let l = ar.ln(a);
                rest.push((l, c));
            }
        }
    }
    hit.then(|| ar.sum_of(rest, konst))
}

/// Pulls the most frequent common factor (a base with a positive integer power, or a shared
/// numeric coefficient) out of the terms that have it.
fn factor(ar: &mut Arena, e: Id) -> Option<Id> {
    let (terms, konst) = ar.terms_of(e)?;
    if terms.len() < 2 {
        return None;
    }
    let split: Vec<(Vec<(Id, Expo)>, f64)> = terms
        .iter()
        .map(|&(t, c)| {
            ar.factors_of(t)
                .map(|(f, k)| (f, k * c))
                .unwrap_or((vec![(t, Expo::Int(1))], c))
        })
        .collect();
    // Count, per base, the terms where it appears with a positive integer power (and the least).
    let mut count: Vec<(Id, usize, i32)> = Vec::new();
    for (fs, _) in &split {
        for &(b, x) in fs {
            if let Expo::Int(n) = x {
                if n > 0 {
                    match count.iter_mut().find(|c| c.0 == b) {
                        Some(c) => {
                            c.1 += 1;
                            c.2 = c.2.min(n);
                        }
                        None => count.push((b, 1, n)),
                    }
                }
            }
        }
    }
    let best = count
        .iter()
        .filter(|c| c.1 >= 2)
        .max_by_key(|c| (c.1, std::cmp::Reverse(c.0)))
        .map(|c| (c.0, c.2));
    let mut inner = Vec::new();
    let mut outer = Vec::new();
    let common: Id;
    match best {
        Some((base, m)) => {
            for (i, (fs, c)) in split.iter().enumerate() {
                let pos = fs
                    .iter()
                    .position(|&(b, x)| b == base && matches!(x, Expo::Int(n) if n > 0));
                match pos {
                    Some(p) => {
                        let mut fs = fs.clone();
                        if let Expo::Int(n) = fs[p].1 {
                            fs[p].1 = Expo::Int(n - m);
                        }
                        let r = ar.product_of(fs, 1.0);
                        inner.push((r, *c));
                    }
                    None => outer.push(terms[i]),
                }
            }
            common = ar.power_node(base, Expo::Int(m));
        }
        None => {
            // A numeric coefficient shared (up to sign) by several terms.
            let mut by_mag: Vec<f64> = split
                .iter()
                .map(|s| s.1.abs())
                .filter(|&c| c != 1.0)
                .collect();
            by_mag.sort_by(f64::total_cmp);
            let mut best_c = None;
            let mut run = 1;
            for w in by_mag.windows(2) {
                if w[0] == w[1] {
                    run += 1;
                    if run >= 2 {
                        best_c = Some(w[0]);
                    }
                } else {
                    run = 1;
                }
            }
            let c0 = best_c?;
            for (i, (_, c)) in split.iter().enumerate() {
                if c.abs() == c0 {
                    inner.push((terms[i].0, terms[i].1 / c0));
                } else {
                    outer.push(terms[i]);
                }
            }
            common = ar.num(c0);
        }
    }
    let s = ar.sum_of(inner, 0.0);
    let f = ar.mul(common, s);
    outer.push((f, 1.0));
    Some(ar.sum_of(outer, konst))
}

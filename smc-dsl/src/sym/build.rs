//! Smart constructors: fold constants and keep the canonical forms of the module docs.
//!
//! Collecting terms or factors walks at most [`COLLECT_BUDGET`] nodes of the operands; past it the
//! constructor builds a plain node. That keeps every construction O(1) amortised, so building a
//! 100 000-term sum is linear, at the price of not collecting like terms across huge sums.

use super::arena::Arena;
use super::node::{Func, Id, Op};
use super::{ops, SymError};

/// How many nodes a constructor may look through to collect terms or factors.
pub(crate) const COLLECT_BUDGET: usize = 64;

/// An exponent of a factor in a product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Expo {
    Int(i32),
    Real(f64),
    Expr(Id),
}

impl Arena {
    fn poisoned(&self, ids: &[Id]) -> Option<Id> {
        ids.iter().copied().find(|&i| self.is_poison(i))
    }

    /// A constant if finite, else `None` (non-finite results are left symbolic).
    fn fold(&mut self, v: f64) -> Option<Id> {
        if v.is_finite() {
            Some(self.num(v))
        } else {
            None
        }
    }

    // ----- sums ------------------------------------------------------------------------------

    /// Terms `(term, coefficient)` and the constant of `e` scaled by `coef`; `false` when the
    /// budget ran out.
    pub(crate) fn collect_terms(
        &self,
        e: Id,
        coef: f64,
        terms: &mut Vec<(Id, f64)>,
        konst: &mut f64,
        budget: &mut usize,
    ) -> bool {
        let mut stack = vec![(e, coef)];
        while let Some((id, c)) = stack.pop() {
            if *budget == 0 {
                return false;
            }
            *budget -= 1;
            let node = *self.node(id);
            match node.op {
                Op::Add => {
                    stack.push((node.args[1], c));
                    stack.push((node.args[0], c));
                }
                Op::Num(bits) => *konst += c * f64::from_bits(bits),
                Op::Neg => terms.push((node.args[0], -c)),
                Op::Mul => match self.as_const(node.args[0]) {
                    Some(k) => terms.push((node.args[1], c * k)),
                    None => terms.push((id, c)),
                },
                _ => terms.push((id, c)),
            }
        }
        true
    }

    /// `c * t` for a coefficient-free term `t`.
    pub(crate) fn scaled(&mut self, c: f64, t: Id) -> Id {
        if c == 1.0 {
            t
        } else if c == -1.0 {
            self.mk(Op::Neg, [t, Id::NONE])
        } else if c == 0.0 {
            self.num(0.0)
        } else {
            let k = self.num(c);
            self.mk(Op::Mul, [k, t])
        }
    }

    /// The canonical sum of `terms` plus `konst`: like terms merged, sorted, constant last.
    pub(crate) fn sum_of(&mut self, mut terms: Vec<(Id, f64)>, konst: f64) -> Id {
        terms.sort_by_key(|t| t.0);
        let mut merged: Vec<(Id, f64)> = Vec::with_capacity(terms.len());
        for (t, c) in terms {
            match merged.last_mut() {
                Some(last) if last.0 == t => last.1 += c,
                _ => merged.push((t, c)),
            }
        }
        let mut acc: Option<Id> = None;
        for (t, c) in merged {
            if c == 0.0 {
                continue;
            }
            let term = self.scaled(c, t);
            acc = Some(match acc {
                None => term,
                Some(a) => self.mk(Op::Add, [a, term]),
            });
        }
        match acc {
            None => self.num(konst),
            Some(a) if konst == 0.0 => a,
            Some(a) => {
                let k = self.num(konst);
                self.mk(Op::Add, [a, k])
            }
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        if let Some(p) = self.poisoned(&[a, b]) {
            return p;
        }
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => {
                if let Some(r) = self.fold(x + y) {
                    return r;
                }
            }
            (Some(0.0), _) => return b,
            (_, Some(0.0)) => return a,
            _ => {}
        }
        if let Some(r) = self.add_fast(a, b).or_else(|| self.add_fast(b, a)) {
            return r;
        }
        let (mut terms, mut konst, mut budget) = (Vec::new(), 0.0, COLLECT_BUDGET);
        if self.collect_terms(a, 1.0, &mut terms, &mut konst, &mut budget)
            && self.collect_terms(b, 1.0, &mut terms, &mut konst, &mut budget)
            && konst.is_finite()
        {
            return self.sum_of(terms, konst);
        }
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        self.mk(Op::Add, [lo, hi])
    }

    /// `(term, coefficient)` of a node that is a single non-constant term.
    fn term_parts(&self, x: Id) -> Option<(Id, f64)> {
        let node = self.node(x);
        match node.op {
            Op::Add | Op::Num(_) | Op::Poison => None,
            Op::Neg => Some((node.args[0], -1.0)),
            Op::Mul => match self.as_const(node.args[0]) {
                Some(k) => Some((node.args[1], k)),
                None => Some((x, 1.0)),
            },
            _ => Some((x, 1.0)),
        }
    }

    /// O(1) cases of [`Arena::add`] giving the same canonical result as the general path:
    /// two single terms, or appending a term past the end of a sorted sum.
    fn add_fast(&mut self, a: Id, b: Id) -> Option<Id> {
        let (tb, cb) = self.term_parts(b)?;
        if let Some((ta, ca)) = self.term_parts(a) {
            return Some(match ta.cmp(&tb) {
                std::cmp::Ordering::Equal => {
                    let c = ca + cb;
                    if !c.is_finite() {
                        return None;
                    }
                    self.scaled(c, ta)
                }
                std::cmp::Ordering::Less => self.mk(Op::Add, [a, b]),
                std::cmp::Ordering::Greater => self.mk(Op::Add, [b, a]),
            });
        }
        let node = *self.node(a);
        if node.op != Op::Add {
            return None;
        }
        let [spine, last] = node.args;
        if self.as_const(last).is_some() {
            // a = S + k with S free of constants.
            let (tl, _) = self.term_parts(spine).or_else(|| {
                let n = self.node(spine);
                (n.op == Op::Add)
                    .then(|| self.term_parts(n.args[1]))
                    .flatten()
            })?;
            if tl < tb && self.as_const(spine).is_none() {
                let s = self.mk(Op::Add, [spine, b]);
                return Some(self.mk(Op::Add, [s, last]));
            }
            return None;
        }
        let (tl, _) = self.term_parts(last)?;
        (tl < tb).then(|| self.mk(Op::Add, [a, b]))
    }

    /// `a - b` (built as `a + (-b)`).
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `-a`; distributes over sums (free: it turns `+` into `-`).
    pub fn neg(&mut self, a: Id) -> Id {
        if let Some(p) = self.poisoned(&[a]) {
            return p;
        }
        let node = *self.node(a);
        match node.op {
            Op::Num(bits) => self.num(-f64::from_bits(bits)),
            Op::Neg => node.args[0],
            Op::Mul => match self.as_const(node.args[0]) {
                Some(k) => self.scaled(-k, node.args[1]),
                None => self.mk(Op::Neg, [a, Id::NONE]),
            },
            Op::Add => {
                let (mut terms, mut konst, mut budget) = (Vec::new(), 0.0, COLLECT_BUDGET);
                if self.collect_terms(a, -1.0, &mut terms, &mut konst, &mut budget) {
                    self.sum_of(terms, konst)
                } else {
                    self.mk(Op::Neg, [a, Id::NONE])
                }
            }
            _ => self.mk(Op::Neg, [a, Id::NONE]),
        }
    }

    // ----- products --------------------------------------------------------------------------

    /// Factors `(base, exponent)` and the numeric coefficient of `e`; `false` when the budget ran
    /// out.
    pub(crate) fn collect_factors(
        &self,
        e: Id,
        factors: &mut Vec<(Id, Expo)>,
        coef: &mut f64,
        budget: &mut usize,
    ) -> bool {
        let mut stack = vec![e];
        while let Some(id) = stack.pop() {
            if *budget == 0 {
                return false;
            }
            *budget -= 1;
            let node = *self.node(id);
            match node.op {
                Op::Mul => {
                    stack.push(node.args[1]);
                    stack.push(node.args[0]);
                }
                Op::Num(bits) => *coef *= f64::from_bits(bits),
                Op::Neg => {
                    *coef = -*coef;
                    stack.push(node.args[0]);
                }
                Op::PowI(n) => factors.push((node.args[0], Expo::Int(n))),
                Op::Pow => match self.as_const(node.args[1]) {
                    Some(p) => factors.push((node.args[0], Expo::Real(p))),
                    None => factors.push((node.args[0], Expo::Expr(node.args[1]))),
                },
                _ => factors.push((id, Expo::Int(1))),
            }
        }
        true
    }

    fn expo_add(&mut self, x: Expo, y: Expo) -> Expo {
        match (x, y) {
            (Expo::Int(a), Expo::Int(b)) => match a.checked_add(b) {
                Some(s) => Expo::Int(s),
                None => Expo::Real(f64::from(a) + f64::from(b)),
            },
            (Expo::Expr(_), _) | (_, Expo::Expr(_)) => {
                let a = self.expo_id(x);
                let b = self.expo_id(y);
                Expo::Expr(self.add(a, b))
            }
            _ => Expo::Real(self.expo_f64(x) + self.expo_f64(y)),
        }
    }

    fn expo_scale(&mut self, x: Expo, n: i32) -> Expo {
        match x {
            Expo::Int(a) => match a.checked_mul(n) {
                Some(s) => Expo::Int(s),
                None => Expo::Real(f64::from(a) * f64::from(n)),
            },
            Expo::Real(p) => Expo::Real(p * f64::from(n)),
            Expo::Expr(e) => {
                let k = self.num(f64::from(n));
                Expo::Expr(self.mul(e, k))
            }
        }
    }

    fn expo_f64(&self, x: Expo) -> f64 {
        match x {
            Expo::Int(a) => f64::from(a),
            Expo::Real(p) => p,
            Expo::Expr(_) => f64::NAN,
        }
    }

    fn expo_id(&mut self, x: Expo) -> Id {
        match x {
            Expo::Int(a) => self.num(f64::from(a)),
            Expo::Real(p) => self.num(p),
            Expo::Expr(e) => e,
        }
    }

    /// Normal form of an exponent: integral reals become `Int`, constant expressions numbers.
    fn expo_norm(&self, x: Expo) -> Expo {
        let p = match x {
            Expo::Int(_) => return x,
            Expo::Real(p) => p,
            Expo::Expr(e) => match self.as_const(e) {
                Some(p) => p,
                None => return x,
            },
        };
        if p.fract() == 0.0 && p.abs() <= f64::from(i32::MAX) {
            Expo::Int(p as i32)
        } else {
            Expo::Real(p)
        }
    }

    /// `base^e` as a node (no further simplification).
    pub(crate) fn power_node(&mut self, base: Id, e: Expo) -> Id {
        match e {
            Expo::Int(0) => self.num(1.0),
            Expo::Int(1) => base,
            Expo::Int(n) => self.mk(Op::PowI(n), [base, Id::NONE]),
            Expo::Real(p) => {
                let k = self.num(p);
                self.mk(Op::Pow, [base, k])
            }
            Expo::Expr(x) => self.mk(Op::Pow, [base, x]),
        }
    }

    /// The canonical product `coef * Π base^e`: equal bases merged, sorted, coefficient on top.
    pub(crate) fn product_of(&mut self, mut factors: Vec<(Id, Expo)>, mut coef: f64) -> Id {
        let mut merged: Vec<(Id, Expo)> = Vec::with_capacity(factors.len());
        // Two rounds: merging can make |x|^odd + |x|^odd even, which turns into x^even.
        for _round in 0..2 {
            factors.sort_by_key(|f| f.0);
            merged.clear();
            for (b, e) in factors.drain(..) {
                let e = self.expo_norm(e);
                match merged.last_mut() {
                    Some(last) if last.0 == b => {
                        let s = self.expo_add(last.1, e);
                        last.1 = self.expo_norm(s);
                    }
                    _ => merged.push((b, e)),
                }
            }
            let mut changed = false;
            for (b, e) in merged.drain(..) {
                let node = *self.node(b);
                match (node.op, e) {
                    (_, Expo::Int(0)) => {}
                    // Numeric bases fold into the coefficient when the power is finite.
                    (Op::Num(bits), _) if !matches!(e, Expo::Expr(_)) => {
                        let x = f64::from_bits(bits);
                        let v = match e {
                            Expo::Int(n) => x.powi(n),
                            _ => ops::powf(x, self.expo_f64(e)),
                        };
                        if v.is_finite() {
                            coef *= v;
                        } else {
                            factors.push((b, e));
                        }
                    }
                    // |x|^(2k) = x^(2k)
                    (Op::Abs, Expo::Int(n)) if n % 2 == 0 => {
                        // Through `powi`, so that `|x*y|^2` becomes `x^2*y^2`, not `(x*y)^2`.
                        let p = self.powi(node.args[0], n);
                        let (mut fs, mut c, mut budget) = (Vec::new(), 1.0, COLLECT_BUDGET);
                        if self.collect_factors(p, &mut fs, &mut c, &mut budget) && c.is_finite() {
                            coef *= c;
                            factors.extend(fs);
                        } else {
                            factors.push((p, Expo::Int(1)));
                        }
                        changed = true;
                    }
                    _ => factors.push((b, e)),
                }
            }
            if !changed {
                break;
            }
        }
        if coef == 0.0 {
            return self.num(0.0);
        }
        factors.sort_by_key(|f| f.0);
        let mut acc: Option<Id> = None;
        for (b, e) in factors {
            let f = self.power_node(b, e);
            acc = Some(match acc {
                None => f,
                Some(a) => self.mk(Op::Mul, [a, f]),
            });
        }
        match acc {
            None => self.num(coef),
            // -1 times a sum is the negated sum (as `neg` builds it).
            Some(p) if coef == -1.0 && self.op(p) == Op::Add => self.neg(p),
            Some(p) => self.scaled(coef, p),
        }
    }

    /// `a * b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        if let Some(p) = self.poisoned(&[a, b]) {
            return p;
        }
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => {
                if let Some(r) = self.fold(x * y) {
                    return r;
                }
            }
            (Some(x), _) | (_, Some(x)) if x == 0.0 => return self.num(0.0),
            (Some(1.0), _) => return b,
            (_, Some(1.0)) => return a,
            _ => {}
        }
        if let Some(r) = self.mul_fast(a, b).or_else(|| self.mul_fast(b, a)) {
            return r;
        }
        let (mut factors, mut coef, mut budget) = (Vec::new(), 1.0, COLLECT_BUDGET);
        if self.collect_factors(a, &mut factors, &mut coef, &mut budget)
            && self.collect_factors(b, &mut factors, &mut coef, &mut budget)
            && coef.is_finite()
        {
            return self.product_of(factors, coef);
        }
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        self.mk(Op::Mul, [lo, hi])
    }

    /// `(base, n)` of a node that is a single factor `base^n` with a symbolic base.
    fn factor_parts(&self, x: Id) -> Option<(Id, i32)> {
        let node = self.node(x);
        let (base, n) = match node.op {
            Op::Mul | Op::Neg | Op::Num(_) | Op::Pow | Op::Poison => return None,
            Op::PowI(n) => (node.args[0], n),
            _ => (x, 1),
        };
        // Numeric bases fold and |x|^even becomes x^even: the general path handles those.
        if matches!(self.op(base), Op::Num(_) | Op::Abs) {
            None
        } else {
            Some((base, n))
        }
    }

    /// O(1) cases of [`Arena::mul`] giving the same canonical result as the general path.
    fn mul_fast(&mut self, a: Id, b: Id) -> Option<Id> {
        if let Some(c) = self.as_const(a) {
            let node = *self.node(b);
            return match node.op {
                Op::Num(_) => None,
                Op::Neg => Some(self.scaled(-c, node.args[0])),
                Op::Mul => match self.as_const(node.args[0]) {
                    Some(k) => (c * k)
                        .is_finite()
                        .then(|| self.scaled(c * k, node.args[1])),
                    None => Some(self.scaled(c, b)),
                },
                Op::Add if c == -1.0 => Some(self.neg(b)),
                _ => Some(self.scaled(c, b)),
            };
        }
        let (bb, nb) = self.factor_parts(b)?;
        if let Some((ba, na)) = self.factor_parts(a) {
            return match ba.cmp(&bb) {
                std::cmp::Ordering::Equal => {
                    let n = na.checked_add(nb)?;
                    Some(self.power_node(ba, Expo::Int(n)))
                }
                std::cmp::Ordering::Less => Some(self.mk(Op::Mul, [a, b])),
                std::cmp::Ordering::Greater => Some(self.mk(Op::Mul, [b, a])),
            };
        }
        // Appending past the end of a coefficient-free product spine.
        let node = *self.node(a);
        if node.op != Op::Mul || self.as_const(node.args[0]).is_some() {
            return None;
        }
        let (bl, _) = self.factor_parts(node.args[1])?;
        (bl < bb).then(|| self.mk(Op::Mul, [a, b]))
    }

    /// `a / b` (built as `a * b^-1`).
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        let r = self.powi(b, -1);
        self.mul(a, r)
    }

    /// `a^n` for an integer `n`; distributes over products (`(2xy)^2 = 4x^2y^2`).
    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        if let Some(p) = self.poisoned(&[a]) {
            return p;
        }
        if n == 0 {
            return self.num(1.0);
        }
        if n == 1 {
            return a;
        }
        if let Some(x) = self.as_const(a) {
            if let Some(r) = self.fold(x.powi(n)) {
                return r;
            }
            return self.mk(Op::PowI(n), [a, Id::NONE]);
        }
        let (mut factors, mut coef, mut budget) = (Vec::new(), 1.0, COLLECT_BUDGET);
        if self.collect_factors(a, &mut factors, &mut coef, &mut budget) {
            let c = coef.powi(n);
            if c.is_finite() && c != 0.0 {
                for f in &mut factors {
                    f.1 = self.expo_scale(f.1, n);
                }
                return self.product_of(factors, c);
            }
        }
        self.mk(Op::PowI(n), [a, Id::NONE])
    }

    /// `a^b`. Integer constant exponents become [`Arena::powi`]; `(x^(2k))^p = |x|^(2kp)`.
    pub fn pow(&mut self, a: Id, b: Id) -> Id {
        if let Some(p) = self.poisoned(&[a, b]) {
            return p;
        }
        let Some(p) = self.as_const(b) else {
            if self.is_num(a, 1.0) {
                return a;
            }
            return self.mk(Op::Pow, [a, b]);
        };
        if p.fract() == 0.0 && p.abs() <= f64::from(i32::MAX) {
            return self.powi(a, p as i32);
        }
        let node = *self.node(a);
        match node.op {
            Op::Num(bits) => {
                let x = f64::from_bits(bits);
                if let Some(r) = self.fold(ops::powf(x, p)) {
                    return r;
                }
            }
            Op::PowI(n) => {
                let base = if n % 2 == 0 {
                    self.abs(node.args[0])
                } else {
                    node.args[0]
                };
                let e = self.num(f64::from(n) * p);
                return self.pow(base, e);
            }
            Op::Pow => {
                if let Some(q) = self.as_const(node.args[1]) {
                    let e = self.num(q * p);
                    return self.pow(node.args[0], e);
                }
            }
            _ => {}
        }
        self.mk(Op::Pow, [a, b])
    }

    /// `sqrt(a)` (built as `a^0.5`).
    pub fn sqrt(&mut self, a: Id) -> Id {
        let h = self.num(0.5);
        self.pow(a, h)
    }

    // ----- functions -------------------------------------------------------------------------

    /// Whether `e` is written with a leading minus (`-p`, `c*p` with `c < 0`, a negative number).
    pub(crate) fn is_negative_form(&self, e: Id) -> bool {
        let node = self.node(e);
        match node.op {
            Op::Neg => true,
            Op::Num(bits) => f64::from_bits(bits) < 0.0,
            Op::Mul => self.as_const(node.args[0]).is_some_and(|c| c < 0.0),
            _ => false,
        }
    }

    fn unary(&mut self, op: Op, a: Id) -> Id {
        if let Some(p) = self.poisoned(&[a]) {
            return p;
        }
        if let Some(x) = self.as_const(a) {
            if let Some(r) = self.fold(ops::eval(op, x, 0.0)) {
                return r;
            }
        }
        self.mk(op, [a, Id::NONE])
    }

    /// `|a|`.
    pub fn abs(&mut self, a: Id) -> Id {
        let node = *self.node(a);
        match node.op {
            Op::Abs | Op::Exp => a,
            Op::Neg => self.abs(node.args[0]),
            Op::PowI(n) if n % 2 == 0 => a,
            Op::Pow if self.as_const(node.args[1]).is_some() => a,
            Op::Mul if self.as_const(node.args[0]).is_some() => {
                let c = self.as_const(node.args[0]).unwrap_or(1.0).abs();
                let inner = self.abs(node.args[1]);
                let k = self.num(c);
                self.mul(k, inner)
            }
            _ => self.unary(Op::Abs, a),
        }
    }

    /// `sign(a)` (`0` at `0`).
    pub fn sign(&mut self, a: Id) -> Id {
        let node = *self.node(a);
        match node.op {
            Op::Sign => a,
            Op::Exp => self.num(1.0),
            Op::Neg => {
                let s = self.sign(node.args[0]);
                self.neg(s)
            }
            Op::Mul if self.as_const(node.args[0]).is_some() => {
                let c = self.as_const(node.args[0]).unwrap_or(1.0);
                let s = self.sign(node.args[1]);
                if c < 0.0 {
                    self.neg(s)
                } else {
                    s
                }
            }
            _ => self.unary(Op::Sign, a),
        }
    }

    /// `step(a)`: `1` for `a > 0`, else `0`.
    pub fn step(&mut self, a: Id) -> Id {
        self.unary(Op::Step, a)
    }

    /// `sin(a)`; odd: `sin(-x) = -sin(x)`.
    pub fn sin(&mut self, a: Id) -> Id {
        self.odd(Op::Sin, a)
    }

    /// `tan(a)`; odd.
    pub fn tan(&mut self, a: Id) -> Id {
        self.odd(Op::Tan, a)
    }

    /// `cos(a)`; even: `cos(-x) = cos(x)`.
    pub fn cos(&mut self, a: Id) -> Id {
        if self.as_const(a).is_none() && self.is_negative_form(a) {
            let p = self.neg(a);
            return self.unary(Op::Cos, p);
        }
        self.unary(Op::Cos, a)
    }

    fn odd(&mut self, op: Op, a: Id) -> Id {
        if self.as_const(a).is_none() && self.is_negative_form(a) {
            let p = self.neg(a);
            let f = self.unary(op, p);
            return self.neg(f);
        }
        self.unary(op, a)
    }

    /// `exp(a)`; `exp(ln x) = x`.
    pub fn exp(&mut self, a: Id) -> Id {
        if self.op(a) == Op::Ln {
            return self.node(a).args[0];
        }
        self.unary(Op::Exp, a)
    }

    /// `ln(a)`; `ln(exp x) = x`.
    pub fn ln(&mut self, a: Id) -> Id {
        if self.op(a) == Op::Exp {
            return self.node(a).args[0];
        }
        self.unary(Op::Ln, a)
    }

    fn binary_fn(&mut self, op: Op, a: Id, b: Id) -> Id {
        if let Some(p) = self.poisoned(&[a, b]) {
            return p;
        }
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            if let Some(r) = self.fold(ops::eval(op, x, y)) {
                return r;
            }
        }
        self.mk(op, [a, b])
    }

    /// `min(a, b)`.
    pub fn min(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return a;
        }
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        self.binary_fn(Op::Min, lo, hi)
    }

    /// `max(a, b)`.
    pub fn max(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return a;
        }
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        self.binary_fn(Op::Max, lo, hi)
    }

    /// `sat(x, a)`: `x/a` inside `|x| < a`, `sign(x)` outside.
    pub fn sat(&mut self, x: Id, a: Id) -> Id {
        self.binary_fn(Op::Sat, x, a)
    }

    /// The function called `name` in the DSL, with its arity.
    pub fn func_by_name(name: &str) -> Option<(Func, usize)> {
        Func::BY_NAME
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, f)| (f, f.arity()))
    }

    /// Applies `f` to `args`, checking the arity.
    pub fn call(&mut self, f: Func, args: &[Id]) -> Result<Id, SymError> {
        if args.len() != f.arity() {
            return Err(SymError::Arity {
                func: f.name(),
                expected: f.arity(),
                got: args.len(),
                usage: f.usage(),
            });
        }
        for &a in args {
            self.valid(a)?;
        }
        let a = args[0];
        Ok(match f {
            Func::Abs => self.abs(a),
            Func::Sign => self.sign(a),
            Func::Sqrt => self.sqrt(a),
            Func::Sin => self.sin(a),
            Func::Cos => self.cos(a),
            Func::Tan => self.tan(a),
            Func::Exp => self.exp(a),
            Func::Ln => self.ln(a),
            Func::Step => self.step(a),
            Func::Min => self.min(a, args[1]),
            Func::Max => self.max(a, args[1]),
            Func::Sat => self.sat(a, args[1]),
        })
    }

    /// Rebuilds a node with new children through the smart constructors.
    pub(crate) fn rebuild(&mut self, op: Op, args: [Id; 2]) -> Id {
        let [a, b] = args;
        match op {
            Op::Num(_) | Op::Sym(_) | Op::Poison => self.mk(op, args),
            Op::Add => self.add(a, b),
            Op::Mul => self.mul(a, b),
            Op::Neg => self.neg(a),
            Op::PowI(n) => self.powi(a, n),
            Op::Pow => self.pow(a, b),
            Op::Abs => self.abs(a),
            Op::Sign => self.sign(a),
            Op::Step => self.step(a),
            Op::Sin => self.sin(a),
            Op::Cos => self.cos(a),
            Op::Tan => self.tan(a),
            Op::Exp => self.exp(a),
            Op::Ln => self.ln(a),
            Op::Min => self.min(a, b),
            Op::Max => self.max(a, b),
            Op::Sat => self.sat(a, b),
        }
    }
}

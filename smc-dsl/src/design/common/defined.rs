//! `program.defined`: every partial operation the generated `step()` evaluates is proven defined
//! over the domain × time range, by interval arithmetic over the controller program itself.
//!
//! Why here, once: every scheme lowers its law into one [`Program`], and codegen prints exactly
//! that program, so a proof over the program covers the code of every scheme (issue 13 item 6: a
//! law `-x2/x1` over `x1 in [-2, 2]` passed every theorem check and blew up at `x1 = 0`).
//!
//! # What is proven
//! The walk runs the statements in order over intervals: the measured states take their `domain`
//! boxes (unbounded when none is declared), `t` its `domain` range (`[0, ∞)` otherwise),
//! parameters their folded values (the code uses the nominal value), registers (integrators,
//! filter states, estimates, adaptive gains) are unbounded. At every partial operation the
//! argument must lie where the operation is defined:
//! - a division (`a/b`, `x^-n`): the divisor's enclosure excludes 0;
//! - `sqrt`, a non-integer power: the base ≥ 0 (> 0 for a negative exponent), `ln`: argument > 0,
//!   a symbolic exponent `a^b`: base > 0;
//! - `tan`: no pole in the argument's enclosure;
//! - any operation with bounded arguments: a bounded result (no overflow to ±∞).
//!
//! The runtime blocks (`sat`, `zinober`, the fractional interpolation, `vector::unit`/`norm`,
//! the filters, table lookups) are total by construction (they guard their own divisions), so
//! they need no proof. An `if` whose condition the intervals decide walks only the taken branch.
//!
//! When the whole box fails, it is bisected (widest finite side first) to tell an
//! over-approximation (every sub-box proven: pass) from a true singularity (a small sub-box that
//! still fails: the error names the expression and that sub-box).

use crate::design::checks::{Check, CheckKind};
use crate::ir::Model;
use crate::program::{Bin, Binding, Call, ConstValue, Elem, Expr, Len, Program, Stmt, Ty, Un, Var};
use crate::sym::{ops, Arena, Id, Op};
use solvers::interval::Interval;
use std::collections::HashMap;

/// The remedy of a law that is not defined over the domain.
pub const REMEDY: &str = "keep every divisor away from 0 and every sqrt/ln argument positive over the declared `domain` (declare or narrow `domain: { x1 in [lo, hi] }` to exclude the singular sub-box), or rewrite the plant/surface so the law has no singularity there";

/// The check's identifier.
pub const ID: &str = "program.defined";

/// Boxes the bisection may evaluate before it gives up (each is one walk of the program).
const BUDGET: usize = 3000;

/// Halvings per bisected side before a still-failing box is reported as the offending one.
const HALVINGS: usize = 10;

/// The `program.defined` check of `p`, the program designed for `m` (whose arena it reads).
pub fn check(m: &Model, p: &Program) -> Check {
    let dims = dims(m, p);
    let full: Vec<Interval> = dims.iter().map(|d| d.range).collect();
    let mut w = Walker::new(&m.arena, p, &dims);
    let first = match w.run(&full) {
        Ok(n) => return pass(m, n, false),
        Err(f) => f,
    };
    match bisect(&mut w, &dims, full, first) {
        Ok(n) => pass(m, n, true),
        Err(f) => fail(m, &dims, f),
    }
}

/// A dimension of the box: a state argument element or `t`.
struct Dim {
    var: Var,
    name: String,
    range: Interval,
}

/// The bisected variables: every bound state element and `t`, with their declared ranges.
fn dims(m: &Model, p: &Program) -> Vec<Dim> {
    let declared = |sym: Id| m.domain.iter().find(|(s, _)| *s == sym).map(|(_, i)| *i);
    let mut out = Vec::new();
    for (sym, b) in &p.bindings {
        let Binding::Var(var @ (Var::Arg { .. } | Var::Time)) = *b else {
            continue;
        };
        if out.iter().any(|d: &Dim| d.var == var) {
            continue;
        }
        let default = if var == Var::Time {
            Interval::new(0.0, f64::INFINITY)
        } else {
            Interval::ENTIRE
        };
        out.push(Dim {
            var,
            name: m.arena.sym_name(*sym).unwrap_or("?").to_owned(),
            range: declared(*sym).unwrap_or(default),
        });
    }
    out
}

/// A place the law may be undefined.
#[derive(Clone, Debug)]
struct Failure {
    /// The operation, readable (`1/x1`, `sqrt(x1)`).
    what: String,
    /// Why it is not proven (`the divisor x1 takes [-2, 2]`).
    why: String,
    /// The statement it belongs to (`u_c = …`).
    within: String,
    /// The box it was found on.
    region: Vec<Interval>,
}

/// Depth-first bisection of the failing box: `Ok(partials)` when every leaf is proven, the
/// smallest still-failing box otherwise.
fn bisect(
    w: &mut Walker,
    dims: &[Dim],
    full: Vec<Interval>,
    first: Failure,
) -> Result<usize, Failure> {
    let splittable: Vec<usize> = (0..dims.len())
        .filter(|&i| full[i].is_finite() && full[i].width() > 0.0)
        .collect();
    if splittable.is_empty() {
        return Err(first);
    }
    let mut stack = vec![(full.clone(), 0usize)];
    let mut evals = 0usize;
    let mut partials = 0usize;
    let mut worst = first;
    while let Some((b, depth)) = stack.pop() {
        evals += 1;
        if evals > BUDGET {
            return Err(worst);
        }
        match w.run(&b) {
            Ok(n) => partials = partials.max(n),
            Err(f) => {
                if depth >= HALVINGS * splittable.len() {
                    return Err(f);
                }
                worst = f;
                // widest side relative to its declared range
                let k = splittable
                    .iter()
                    .copied()
                    .max_by(|&i, &j| {
                        let ri = b[i].width() / full[i].width();
                        let rj = b[j].width() / full[j].width();
                        ri.total_cmp(&rj)
                    })
                    .unwrap_or(splittable[0]);
                let (l, r) = b[k].split();
                let (mut bl, mut br) = (b.clone(), b);
                bl[k] = l;
                br[k] = r;
                stack.push((br, depth + 1));
                stack.push((bl, depth + 1));
            }
        }
    }
    Ok(partials)
}

fn pass(m: &Model, partials: usize, bisected: bool) -> Check {
    let how = if bisected {
        " (proven on sub-boxes by bisection)"
    } else {
        ""
    };
    let mut c = Check::at_least(partials as f64, partials as f64)
        .id(ID)
        .remedy(REMEDY)
        .reference("SPEC §7 (the generated law is defined)")
        .statement(&format!(
            "every division, sqrt, ln, power and tan step() evaluates is defined and bounded over the domain × time range{how}: {partials} checked, all proven"
        ))
            .kind(CheckKind::Interval)
            .hard()
            .span(m.plant_span);
    c.pass = true;
    c
}

fn fail(m: &Model, dims: &[Dim], f: Failure) -> Check {
    let region: Vec<String> = dims
        .iter()
        .zip(&f.region)
        .map(|(d, r)| format!("{} in {}", d.name, show(*r)))
        .collect();
    let region = if region.is_empty() {
        "everywhere".to_owned()
    } else {
        region.join(", ")
    };
    let mut c = Check::at_least(0.0, 1.0)
        .id(ID)
        .remedy(REMEDY)
        .reference("SPEC §7 (the generated law is defined)")
        .statement(&format!(
            "`{}` in `{}` is not proven defined: {} on the sub-box {region}",
            f.what, f.within, f.why
        ))
        .kind(CheckKind::Interval)
        .hard()
        .span(m.plant_span);
    c.pass = false;
    c
}

/// `[lo, hi]` with short numbers.
fn show(i: Interval) -> String {
    let n = |v: f64| {
        if v.is_infinite() {
            if v > 0.0 { "∞" } else { "-∞" }.to_owned()
        } else {
            format!("{}", (v * 1e9).round() / 1e9)
        }
    };
    format!("[{}, {}]", n(i.lo), n(i.hi))
}

/// A value over intervals.
#[derive(Clone, Debug, PartialEq)]
enum Val {
    Real(Interval),
    /// A flag: `Some` when the intervals decide it.
    Bool(Option<bool>),
    Arr(Vec<Val>),
    /// Indices, counters, arrays of unknown length: never arguments of a partial operation.
    Other,
}

impl Val {
    fn real(&self) -> Interval {
        match self {
            Val::Real(i) => *i,
            _ => Interval::ENTIRE,
        }
    }

    fn hull(&self, o: &Val) -> Val {
        match (self, o) {
            (Val::Real(a), Val::Real(b)) => Val::Real(a.hull(*b)),
            (Val::Bool(a), Val::Bool(b)) if a == b => Val::Bool(*a),
            (Val::Bool(_), Val::Bool(_)) => Val::Bool(None),
            (Val::Arr(a), Val::Arr(b)) if a.len() == b.len() => {
                Val::Arr(a.iter().zip(b).map(|(x, y)| x.hull(y)).collect())
            }
            _ => Val::Other,
        }
    }

    /// The unknown value of a type.
    fn unknown(p: &Program, ty: Ty) -> Val {
        match ty {
            Ty::Real => Val::Real(Interval::ENTIRE),
            Ty::Bool => Val::Bool(None),
            Ty::Array(e, len @ Len::Fixed(_)) => {
                let one = Val::unknown(p, if e == Elem::Real { Ty::Real } else { Ty::Bool });
                Val::Arr(vec![one; p.len_value(len)])
            }
            _ => Val::Other,
        }
    }
}

/// One walk of the program over a box.
struct Walker<'a> {
    ar: &'a Arena,
    p: &'a Program,
    binding: HashMap<Id, Binding>,
    dim_of: HashMap<Var, usize>,
    locals: Vec<Val>,
    region: Vec<Interval>,
    partials: usize,
}

type Walk<T> = Result<T, Failure>;

impl<'a> Walker<'a> {
    fn new(ar: &'a Arena, p: &'a Program, dims: &[Dim]) -> Walker<'a> {
        Walker {
            ar,
            p,
            binding: p.bindings.iter().copied().collect(),
            dim_of: dims.iter().enumerate().map(|(i, d)| (d.var, i)).collect(),
            locals: Vec::new(),
            region: Vec::new(),
            partials: 0,
        }
    }

    /// Walk every task, output, accessor and function over `region`; `Ok(number of partial
    /// operations proven)`.
    fn run(&mut self, region: &[Interval]) -> Walk<usize> {
        self.region = region.to_vec();
        self.partials = 0;
        self.locals = self
            .p
            .locals
            .iter()
            .map(|l| Val::unknown(self.p, l.ty))
            .collect();
        let p = self.p;
        for task in &p.tasks {
            self.stmts(&task.body)?;
        }
        for o in &p.outputs {
            self.expr(&o.value, &o.name)?;
        }
        for a in &p.accessors {
            self.expr(&a.value, &a.name)?;
        }
        for f in &p.functions {
            let ids: Vec<Id> = f.values.iter().map(|(_, id)| *id).collect();
            self.arena(&ids, &f.name)?;
        }
        Ok(self.partials)
    }

    fn var(&self, v: Var) -> Val {
        match v {
            Var::Local(l) => self.locals.get(l.0 as usize).cloned().unwrap_or(Val::Other),
            Var::Reg(r) => self
                .p
                .reg(r)
                .map_or(Val::Other, |r| Val::unknown(self.p, r.ty)),
            Var::Time | Var::Arg { .. } => Val::Real(
                self.dim_of
                    .get(&v)
                    .and_then(|&i| self.region.get(i).copied())
                    .unwrap_or(Interval::ENTIRE),
            ),
        }
    }

    fn set(&mut self, l: crate::program::LocalId, v: Val) {
        if let Some(s) = self.locals.get_mut(l.0 as usize) {
            *s = v;
        }
    }

    fn local_name(&self, l: crate::program::LocalId) -> String {
        self.p
            .local(l)
            .map_or_else(|| format!("local{}", l.0), |l| l.name.clone())
    }

    fn stmts(&mut self, body: &[Stmt]) -> Walk<()> {
        for s in body {
            self.stmt(s)?;
        }
        Ok(())
    }

    fn stmt(&mut self, s: &Stmt) -> Walk<()> {
        match s {
            Stmt::Eval(pairs) => {
                for (l, id) in pairs {
                    let name = self.local_name(*l);
                    let v = self.arena(&[*id], &name)?;
                    self.set(*l, Val::Real(v[0]));
                }
            }
            Stmt::Let(l, e) => {
                let name = self.local_name(*l);
                let v = self.expr(e, &name)?;
                self.set(*l, v);
            }
            Stmt::Unpack(ls, e) => {
                let v = self.expr(e, "an unpacked array")?;
                for (k, l) in ls.iter().enumerate() {
                    if let Some(l) = l {
                        let x = match &v {
                            Val::Arr(xs) => xs.get(k).cloned().unwrap_or(Val::Other),
                            _ => Val::Real(Interval::ENTIRE),
                        };
                        self.set(*l, x);
                    }
                }
            }
            Stmt::Set(r, e) => {
                let name = self.p.reg(*r).map_or("a register", |r| r.name.as_str());
                self.expr(e, &format!("self.{name}"))?;
            }
            Stmt::Store { index, value, .. } => {
                self.expr(index, "a stored index")?;
                self.expr(value, "a stored value")?;
            }
            Stmt::If(c, a, b) => match self.expr(c, "a condition")? {
                Val::Bool(Some(true)) => self.stmts(a)?,
                Val::Bool(Some(false)) => self.stmts(b)?,
                _ => {
                    let before = self.locals.clone();
                    self.stmts(a)?;
                    let after_a = std::mem::replace(&mut self.locals, before);
                    self.stmts(b)?;
                    for (x, y) in self.locals.iter_mut().zip(&after_a) {
                        *x = x.hull(y);
                    }
                }
            },
            Stmt::FaultUnless(c) => {
                self.expr(c, "a fault condition")?;
            }
            Stmt::Ode { rhs, .. } => {
                // The reference model's state is a register: unbounded.
                self.arena(rhs, "the reference model")?;
            }
            Stmt::Lookup {
                table,
                x,
                values,
                slopes,
            } => {
                self.expr(x, "a table position")?;
                let (vals, slps) = self.table_ranges(*table, values.len());
                for (l, v) in values.iter().zip(vals) {
                    self.set(*l, Val::Real(v));
                }
                for (l, v) in slopes.iter().zip(slps) {
                    self.set(*l, Val::Real(v));
                }
            }
        }
        Ok(())
    }

    /// The hull of a table's node values and cell slopes (interpolation stays inside it).
    fn table_ranges(&self, t: crate::program::ConstId, k: usize) -> (Vec<Interval>, Vec<Interval>) {
        let none = || vec![Interval::ENTIRE; k];
        let Some(ConstValue::Table(tab)) = self.p.constant(t).map(|c| &c.value) else {
            return (none(), none());
        };
        let mut vals: Vec<Option<Interval>> = vec![None; k];
        let mut slopes: Vec<Option<Interval>> = vec![Some(Interval::point(0.0)); k];
        for (l, r) in &tab.cells {
            for j in 0..k {
                let (a, b) = (
                    l.get(j).copied().unwrap_or(f64::NAN),
                    r.get(j).copied().unwrap_or(f64::NAN),
                );
                let v = Interval::new(a, b);
                vals[j] = Some(vals[j].map_or(v, |x| x.hull(v)));
                let s = (Interval::point(b) - Interval::point(a)) / Interval::point(tab.h);
                slopes[j] = slopes[j].map(|x| x.hull(s));
            }
        }
        let fin = |v: Vec<Option<Interval>>| {
            v.into_iter()
                .map(|x| x.unwrap_or(Interval::ENTIRE))
                .collect()
        };
        (fin(vals), fin(slopes))
    }

    /// Enclosures of arena expressions, checking every partial node on the way.
    fn arena(&mut self, roots: &[Id], within: &str) -> Walk<Vec<Interval>> {
        let order = self.ar.reachable(roots);
        let mut val: HashMap<Id, Interval> = HashMap::with_capacity(order.len());
        let mut nonneg: HashMap<Id, bool> = HashMap::with_capacity(order.len());
        for id in order {
            let node = *self.ar.node(id);
            let v = match node.op {
                Op::Sym(_) => match self.binding.get(&id) {
                    Some(Binding::Value(x)) => Interval::point(*x),
                    Some(Binding::Var(v)) => self.var(*v).real(),
                    None => Interval::ENTIRE,
                },
                op => {
                    let arg = |k: usize| {
                        node.children()
                            .get(k)
                            .and_then(|c| val.get(c).copied())
                            .unwrap_or(Interval::ENTIRE)
                    };
                    let op = if op == Op::Mul && node.args[0] == node.args[1] {
                        Op::PowI(2)
                    } else {
                        op
                    };
                    let (a, b) = (arg(0), arg(1));
                    let mut r = ops::eval_interval(op, a, b);
                    let nn = |k: usize| {
                        node.children()
                            .get(k)
                            .is_some_and(|c| nonneg.get(c).copied().unwrap_or(false))
                    };
                    let sign_free = structurally_nonneg(op, nn(0), nn(1), a);
                    if sign_free {
                        // A sum of squares is ≥ 0 in floating point too; the outward rounding
                        // of `0 + 0` to −5e-324 must not make `sqrt` of it look undefined.
                        r = Interval::new(r.lo.max(0.0), r.hi.max(0.0));
                    }
                    nonneg.insert(id, sign_free);
                    if let Some(why) = arena_partial(self.ar, op, node.children(), a, b, r) {
                        return Err(self.failure(self.ar.display(id), why, within));
                    }
                    if is_partial(op) {
                        self.partials += 1;
                    }
                    r
                }
            };
            val.insert(id, v);
        }
        Ok(roots
            .iter()
            .map(|r| val.get(r).copied().unwrap_or(Interval::ENTIRE))
            .collect())
    }

    fn failure(&self, what: String, why: String, within: &str) -> Failure {
        Failure {
            what,
            why,
            within: within.to_owned(),
            region: self.region.clone(),
        }
    }

    fn expr(&mut self, e: &Expr, within: &str) -> Walk<Val> {
        Ok(match e {
            Expr::Real(x) => Val::Real(Interval::point(*x)),
            Expr::Bool(b) => Val::Bool(Some(*b)),
            Expr::Index(_) | Expr::Count(_) | Expr::Len(_) => Val::Other,
            Expr::Var(v) => self.var(*v),
            Expr::Un(op, a) => {
                let x = self.expr(a, within)?;
                match (op, x) {
                    (Un::Neg, Val::Real(i)) => Val::Real(-i),
                    (Un::Abs, Val::Real(i)) => Val::Real(i.abs()),
                    (Un::Sqrt, Val::Real(i)) => {
                        self.partials += 1;
                        if i.lo < 0.0 {
                            let what = format!("sqrt({})", self.show_expr(a));
                            let why = format!("its argument takes {}, below 0", show(i));
                            return Err(self.failure(what, why, within));
                        }
                        Val::Real(i.sqrt())
                    }
                    (Un::Not, Val::Bool(b)) => Val::Bool(b.map(|b| !b)),
                    (Un::IsFinite, Val::Real(i)) => Val::Bool(i.is_finite().then_some(true)),
                    (Un::IsFinite, _) => Val::Bool(None),
                    (Un::ToIndex, _) => Val::Other,
                    _ => Val::Other,
                }
            }
            Expr::Bin(op, a, b) => {
                let (x, y) = (self.expr(a, within)?, self.expr(b, within)?);
                self.binary(*op, a, b, x, y, within)?
            }
            Expr::Call(c, args) => {
                let vals = args
                    .iter()
                    .map(|a| self.expr(a, within))
                    .collect::<Walk<Vec<Val>>>()?;
                call_range(*c, &vals)
            }
            Expr::If(c, a, b) => match self.expr(c, within)? {
                Val::Bool(Some(true)) => self.expr(a, within)?,
                Val::Bool(Some(false)) => self.expr(b, within)?,
                _ => {
                    let x = self.expr(a, within)?;
                    x.hull(&self.expr(b, within)?)
                }
            },
            Expr::Array(items) => Val::Arr(
                items
                    .iter()
                    .map(|a| self.expr(a, within))
                    .collect::<Walk<Vec<Val>>>()?,
            ),
            Expr::Load(r, i) => {
                self.expr(i, within)?;
                match self.p.reg(*r).map(|r| r.ty) {
                    Some(Ty::Array(Elem::Real, _)) => Val::Real(Interval::ENTIRE),
                    Some(Ty::Array(Elem::Bool, _)) => Val::Bool(None),
                    _ => Val::Other,
                }
            }
            Expr::Filter(c, y, u) => {
                let (y, u) = (self.expr(y, within)?.real(), self.expr(u, within)?.real());
                match self.p.constant(*c).map(|c| &c.value) {
                    Some(ConstValue::LowPass { a, b }) => Val::Real(*a * y + *b * u),
                    _ => Val::Real(Interval::ENTIRE),
                }
            }
        })
    }

    fn binary(&mut self, op: Bin, a: &Expr, b: &Expr, x: Val, y: Val, within: &str) -> Walk<Val> {
        let (Val::Real(i), Val::Real(j)) = (&x, &y) else {
            return Ok(match (op, x, y) {
                (Bin::And, Val::Bool(p), Val::Bool(q)) => Val::Bool(match (p, q) {
                    (Some(false), _) | (_, Some(false)) => Some(false),
                    (Some(true), Some(true)) => Some(true),
                    _ => None,
                }),
                (Bin::Or, Val::Bool(p), Val::Bool(q)) => Val::Bool(match (p, q) {
                    (Some(true), _) | (_, Some(true)) => Some(true),
                    (Some(false), Some(false)) => Some(false),
                    _ => None,
                }),
                (Bin::Lt | Bin::Le | Bin::Gt | Bin::Ge | Bin::Eq, _, _) => Val::Bool(None),
                _ => Val::Other,
            });
        };
        let (i, j) = (*i, *j);
        Ok(match op {
            Bin::Add => Val::Real(i + j),
            Bin::Sub => Val::Real(i - j),
            Bin::Mul => Val::Real(i * j),
            Bin::Div => {
                self.partials += 1;
                if j.contains(0.0) {
                    let what = format!("{} / {}", self.show_expr(a), self.show_expr(b));
                    let why = format!("the divisor takes {}, which contains 0", show(j));
                    return Err(self.failure(what, why, within));
                }
                Val::Real(i / j)
            }
            Bin::Min => Val::Real(i.min(j)),
            Bin::Max => Val::Real(i.max(j)),
            Bin::Powf => {
                self.partials += 1;
                let r = ops::eval_interval(Op::Pow, i, j);
                if let Some(why) = pow_partial(i, j, r) {
                    let what = format!("powf({}, {})", self.show_expr(a), self.show_expr(b));
                    return Err(self.failure(what, why, within));
                }
                Val::Real(r)
            }
            Bin::Lt => Val::Bool(decide(i.hi < j.lo, i.lo >= j.hi)),
            Bin::Le => Val::Bool(decide(i.hi <= j.lo, i.lo > j.hi)),
            Bin::Gt => Val::Bool(decide(i.lo > j.hi, i.hi <= j.lo)),
            Bin::Ge => Val::Bool(decide(i.lo >= j.hi, i.hi < j.lo)),
            Bin::Eq | Bin::Rem | Bin::And | Bin::Or => Val::Other,
        })
    }

    /// A glue expression, readable (`sigma / phi`).
    fn show_expr(&self, e: &Expr) -> String {
        match e {
            Expr::Real(x) => crate::sym::format_num(*x),
            Expr::Var(Var::Local(l)) => self.local_name(*l),
            Expr::Var(Var::Reg(r)) => {
                format!("self.{}", self.p.reg(*r).map_or("?", |r| r.name.as_str()))
            }
            Expr::Var(Var::Time) => "t".to_owned(),
            Expr::Var(Var::Arg { arg, elem }) => self
                .p
                .args
                .get(*arg)
                .and_then(|a| a.elems.get(*elem))
                .cloned()
                .unwrap_or_else(|| "?".to_owned()),
            Expr::Un(Un::Neg, a) => format!("-{}", self.show_expr(a)),
            Expr::Un(Un::Abs, a) => format!("|{}|", self.show_expr(a)),
            Expr::Un(Un::Sqrt, a) => format!("sqrt({})", self.show_expr(a)),
            Expr::Bin(op, a, b) => {
                let o = match op {
                    Bin::Add => "+",
                    Bin::Sub => "-",
                    Bin::Mul => "*",
                    Bin::Div => "/",
                    _ => "∘",
                };
                format!("({} {o} {})", self.show_expr(a), self.show_expr(b))
            }
            _ => "…".to_owned(),
        }
    }
}

/// `Some(true)` when `yes` is proven, `Some(false)` when `no` is, `None` otherwise.
fn decide(yes: bool, no: bool) -> Option<bool> {
    if yes {
        Some(true)
    } else if no {
        Some(false)
    } else {
        None
    }
}

/// Whether the node's value is ≥ 0 by its form alone, in real and in round-to-nearest floating
/// point alike (squares, |·|, exp, √, and sums and products of such), given whether its
/// children are (`a`: the first child's enclosure, for constants).
fn structurally_nonneg(op: Op, first: bool, second: bool, a: Interval) -> bool {
    match op {
        Op::Num(bits) => f64::from_bits(bits) >= 0.0,
        Op::PowI(n) => n % 2 == 0 || first,
        Op::Abs | Op::Exp | Op::Step => true,
        Op::Add | Op::Mul | Op::Min => first && second,
        Op::Max => first || second,
        Op::Pow => first || a.lo >= 0.0,
        _ => false,
    }
}

/// Whether an arena operator is partial (or may overflow on its own: `exp`, powers).
fn is_partial(op: Op) -> bool {
    matches!(op, Op::PowI(_) | Op::Pow | Op::Ln | Op::Tan)
}

/// Why an arena node may be undefined, given its argument enclosures `a`, `b` and result `r`.
fn arena_partial(
    ar: &Arena,
    op: Op,
    kids: &[Id],
    a: Interval,
    b: Interval,
    r: Interval,
) -> Option<String> {
    let arg = || kids.first().map_or_else(String::new, |&k| ar.display(k));
    match op {
        Op::PowI(n) if n < 0 && a.contains(0.0) => Some(format!(
            "the divisor `{}` takes {}, which contains 0",
            arg(),
            show(a)
        )),
        Op::Pow => pow_partial(a, b, r).map(|w| format!("the base `{}`: {w}", arg())),
        Op::Ln if a.lo <= 0.0 => Some(format!(
            "the argument `{}` of ln takes {}, not > 0",
            arg(),
            show(a)
        )),
        Op::Tan if !r.is_finite() => Some(format!(
            "the argument `{}` of tan takes {}, which may contain a pole π/2 + kπ",
            arg(),
            show(a)
        )),
        _ if a.is_finite() && (op.arity() < 2 || b.is_finite()) && !r.is_finite() => {
            Some(format!("it overflows: bounded arguments give {}", show(r)))
        }
        _ => None,
    }
}

/// Why `a^b` may be undefined (`b` a point: the exponent the code uses).
fn pow_partial(a: Interval, b: Interval, r: Interval) -> Option<String> {
    let p = (b.lo == b.hi).then_some(b.lo);
    let integer = p.is_some_and(|p| p.fract() == 0.0);
    let negative = p.is_some_and(|p| p < 0.0);
    if integer {
        if negative && a.contains(0.0) {
            return Some(format!(
                "takes {}, which contains 0 (a negative power)",
                show(a)
            ));
        }
    } else if p.is_none() || negative {
        if a.lo <= 0.0 {
            return Some(format!("takes {}, not > 0", show(a)));
        }
    } else if a.lo < 0.0 {
        return Some(format!("takes {}, below 0 (a non-integer power)", show(a)));
    }
    if a.is_finite() && b.is_finite() && !r.is_finite() {
        return Some(format!("the power overflows: {}", show(r)));
    }
    None
}

/// The range of a runtime block (they are total: no proof needed).
fn call_range(c: Call, args: &[Val]) -> Val {
    let unit = Interval::new(-1.0, 1.0);
    match c {
        Call::Sign | Call::Sat | Call::Zinober => Val::Real(unit),
        // (|σ| + δ1)σ/(|σ| + δ)²: |·| ≤ max(1, δ1/δ) (the factor 1 + (δ1−δ)/(|σ|+δ) is at most δ1/δ).
        Call::NewFractionalUnit => {
            let d = args.get(1).map(Val::real);
            let d1 = args.get(2).map(Val::real);
            match (d, d1) {
                (Some(d), Some(d1)) if d.lo > 0.0 && d1.lo >= 0.0 && d1.is_finite() => {
                    let m = (d1 / d).hi.max(1.0);
                    Val::Real(Interval::new(-m, m))
                }
                _ => Val::Real(Interval::ENTIRE),
            }
        }
        // τ − max(10⁻⁶·|T_s|, 8ε|τ|): within [τ − 10⁻⁶|T_s| − 8ε|τ|, τ] (ε of f32, the coarser)
        Call::Onset => match (args.first().map(Val::real), args.get(1).map(Val::real)) {
            (Some(t), Some(ts)) => {
                let tol = ts.mag() * smc_runtime::time::SAMPLE_FRACTION
                    + t.mag() * f64::from(f32::EPSILON) * smc_runtime::time::ULPS;
                Val::Real(Interval::new(t.lo - tol, t.hi))
            }
            _ => Val::Real(Interval::ENTIRE),
        },
        Call::Unit => match args.first() {
            Some(Val::Arr(xs)) => Val::Arr(vec![Val::Real(unit); xs.len()]),
            _ => Val::Other,
        },
        Call::Norm => match args.first() {
            Some(Val::Arr(xs)) => {
                let mut ss = Interval::point(0.0);
                for x in xs {
                    ss = ss + x.real().sqr();
                }
                Val::Real(ss.sqrt())
            }
            _ => Val::Real(Interval::new(0.0, f64::INFINITY)),
        },
    }
}

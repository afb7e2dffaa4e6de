//! Validation of a [`Program`]: what the printer and the interpreter rely on, checked once.
//!
//! Every local is defined once, before it is read, in a scope that encloses the read; outputs
//! read only locals of the base-rate tasks' top level (a slower task's values reach an output
//! through a register); names are unique; every id is in range; expressions are well typed.

use super::{
    Bin, Binding, Call, ConstValue, Elem, Expr, Init, Len, LocalId, Program, Stmt, Ty, Un, Var,
};
use std::collections::HashSet;

/// A program that is not well formed (a scheme's bug, reported instead of printing bad code).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the controller program is not well formed: {0}")]
pub struct ProgramError(pub String);

fn err<T>(msg: impl Into<String>) -> Result<T, ProgramError> {
    Err(ProgramError(msg.into()))
}

struct Scope<'p> {
    p: &'p Program,
    /// Whether reads of locals are checked against the scope (off for [`Program::expr_ty`]).
    scoped: bool,
    /// Locals visible here (a stack of scopes flattened: entries past a mark are dropped on exit).
    visible: Vec<LocalId>,
    defined: HashSet<LocalId>,
}

impl Program {
    /// Check the program (see the module docs).
    pub fn validate(&self) -> Result<(), ProgramError> {
        unique(self.regs.iter().map(|r| r.name.as_str()), "register")?;
        unique(self.locals.iter().map(|l| l.name.as_str()), "local")?;
        unique(self.consts.iter().map(|c| c.name.as_str()), "constant")?;
        unique(self.outputs.iter().map(|o| o.name.as_str()), "output")?;
        for r in &self.regs {
            init_matches(self, &r.ty, &r.init)
                .map_err(|e| ProgramError(format!("register `{}`: {}", r.name, e.0)))?;
        }
        for (_, b) in &self.bindings {
            if let Binding::Var(v) = b {
                self.var_ty(*v)?;
            }
        }
        if self.tasks.is_empty() {
            return err("it has no task");
        }
        let mut scope = Scope {
            p: self,
            scoped: true,
            visible: Vec::new(),
            defined: HashSet::new(),
        };
        // the top-level locals of a base-rate task stay visible to the tasks after it and to
        // the outputs; a slower task's locals end with it (it does not run every sample)
        for t in &self.tasks {
            if t.divisor == 0 {
                return err(format!("task `{}` has divisor 0", t.name));
            }
            let mark = scope.visible.len();
            scope.block(&t.body)?;
            if t.divisor > 1 {
                scope.visible.truncate(mark);
            }
        }
        for o in &self.outputs {
            let ty = scope.expr(&o.value)?;
            if ty != o.ty {
                return err(format!(
                    "output `{}` is {:?} but its value is {ty:?}",
                    o.name, o.ty
                ));
            }
        }
        scope.visible.clear();
        for a in &self.accessors {
            scope.expr(&a.value)?;
            if let Some(w) = &a.when {
                expect(scope.expr(w)?, Ty::Bool, "an accessor condition")?;
            }
        }
        Ok(())
    }

    /// The type of an expression (locals are not checked against a scope).
    pub fn expr_ty(&self, e: &Expr) -> Result<Ty, ProgramError> {
        Scope {
            p: self,
            scoped: false,
            visible: Vec::new(),
            defined: HashSet::new(),
        }
        .expr(e)
    }

    /// The type of a variable.
    pub fn var_ty(&self, v: Var) -> Result<Ty, ProgramError> {
        match v {
            Var::Time => Ok(Ty::Real),
            Var::Arg { arg, elem } => match self.args.get(arg) {
                Some(a) if elem < a.elems.len() => Ok(Ty::Real),
                _ => err(format!("argument element {arg}.{elem} does not exist")),
            },
            Var::Local(l) => self
                .local(l)
                .map(|l| l.ty)
                .ok_or_else(|| ProgramError(format!("local {} does not exist", l.0))),
            Var::Reg(r) => self
                .reg(r)
                .map(|r| r.ty)
                .ok_or_else(|| ProgramError(format!("register {} does not exist", r.0))),
        }
    }
}

fn unique<'a>(names: impl Iterator<Item = &'a str>, what: &str) -> Result<(), ProgramError> {
    let mut seen = HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return err(format!("two {what}s are named `{n}`"));
        }
    }
    Ok(())
}

fn init_matches(p: &Program, ty: &Ty, init: &Init) -> Result<(), ProgramError> {
    let ok = match (ty, init) {
        (Ty::Real, Init::Real(_))
        | (Ty::Bool, Init::Bool(_))
        | (Ty::Index, Init::Index(_))
        | (Ty::Count, Init::Count(_))
        | (Ty::Array(Elem::Real, _), Init::FillReal(_))
        | (Ty::Array(Elem::Bool, _), Init::FillBool(_)) => true,
        (Ty::Array(Elem::Real, Len::Fixed(n)), Init::Reals(v)) => v.len() == *n,
        (Ty::Array(Elem::Bool, Len::Fixed(n)), Init::Bools(v)) => v.len() == *n,
        _ => false,
    };
    if let Ty::Array(_, Len::Generic(g)) = ty {
        if *g >= p.generics.len() {
            return err(format!("const generic {g} does not exist"));
        }
    }
    if ok {
        Ok(())
    } else {
        err(format!("the initial value {init:?} does not fit {ty:?}"))
    }
}

fn expect(got: Ty, want: Ty, what: &str) -> Result<(), ProgramError> {
    if got == want {
        Ok(())
    } else {
        err(format!("{what} must be {want:?}, found {got:?}"))
    }
}

impl Scope<'_> {
    fn define(&mut self, l: LocalId) -> Result<Ty, ProgramError> {
        let ty = self.p.var_ty(Var::Local(l))?;
        if !self.defined.insert(l) {
            let name = self.p.local(l).map_or("?", |x| x.name.as_str());
            return err(format!("local `{name}` is defined twice"));
        }
        self.visible.push(l);
        Ok(ty)
    }

    fn block(&mut self, body: &[Stmt]) -> Result<(), ProgramError> {
        for s in body {
            self.stmt(s)?;
        }
        Ok(())
    }

    fn scoped(&mut self, body: &[Stmt]) -> Result<(), ProgramError> {
        let mark = self.visible.len();
        self.block(body)?;
        self.visible.truncate(mark);
        Ok(())
    }

    fn stmt(&mut self, s: &Stmt) -> Result<(), ProgramError> {
        match s {
            Stmt::Eval(outs) => {
                for (l, _) in outs {
                    expect(self.define(*l)?, Ty::Real, "an evaluated local")?;
                }
            }
            Stmt::Let(l, e) => {
                let got = self.expr(e)?;
                let want = self.define(*l)?;
                let name = self.p.local(*l).map_or("?", |x| x.name.as_str());
                expect(got, want, &format!("the value of `{name}`"))?;
            }
            Stmt::Unpack(ls, e) => {
                let got = self.expr(e)?;
                let Ty::Array(elem, len) = got else {
                    return err(format!("unpacking a {got:?}"));
                };
                if self.p.len_value(len) != ls.len() || matches!(len, Len::Generic(_)) {
                    return err(format!("unpacking {} elements of a {got:?}", ls.len()));
                }
                let want = match elem {
                    Elem::Real => Ty::Real,
                    Elem::Bool => Ty::Bool,
                };
                for l in ls.iter().flatten() {
                    expect(self.define(*l)?, want, "an unpacked local")?;
                }
            }
            Stmt::Set(r, e) => {
                let got = self.expr(e)?;
                let want = self.p.var_ty(Var::Reg(*r))?;
                expect(got, want, "the value of a register")?;
            }
            Stmt::Store { reg, index, value } => {
                let Ty::Array(elem, _) = self.p.var_ty(Var::Reg(*reg))? else {
                    return err("storing into a register that is not an array");
                };
                expect(self.expr(index)?, Ty::Index, "an index")?;
                let want = if elem == Elem::Real {
                    Ty::Real
                } else {
                    Ty::Bool
                };
                expect(self.expr(value)?, want, "a stored element")?;
            }
            Stmt::If(c, a, b) => {
                expect(self.expr(c)?, Ty::Bool, "a condition")?;
                self.scoped(a)?;
                self.scoped(b)?;
            }
            Stmt::FaultUnless(c) => expect(self.expr(c)?, Ty::Bool, "a fault condition")?,
            Stmt::Ode {
                rk4,
                state,
                syms,
                rhs,
            } => {
                match self.p.constant(*rk4).map(|c| &c.value) {
                    Some(ConstValue::Rk4 { .. }) => {}
                    _ => return err("an ODE step names a constant that is not an RK4 step"),
                }
                let n = syms.len();
                expect(
                    self.p.var_ty(Var::Reg(*state))?,
                    Ty::Array(Elem::Real, Len::Fixed(n)),
                    "an ODE state",
                )?;
                if rhs.len() != n || n == 0 {
                    return err("an ODE step needs one right-hand side per state element");
                }
            }
            Stmt::Lookup {
                table,
                x,
                values,
                slopes,
            } => {
                let Some(ConstValue::Table(t)) = self.p.constant(*table).map(|c| &c.value) else {
                    return err("a lookup names a constant that is not a table");
                };
                let k = values.len();
                if t.cells.is_empty()
                    || slopes.len() != k
                    || t.cells.iter().any(|(a, b)| a.len() != k || b.len() != k)
                    || !(t.h > 0.0 && t.h.is_finite() && t.lo.is_finite())
                {
                    return err("a lookup's table does not match its outputs");
                }
                expect(self.expr(x)?, Ty::Real, "a lookup argument")?;
                for l in values.iter().chain(slopes) {
                    expect(self.define(*l)?, Ty::Real, "a looked-up local")?;
                }
            }
        }
        Ok(())
    }

    fn expr(&self, e: &Expr) -> Result<Ty, ProgramError> {
        Ok(match e {
            Expr::Real(_) => Ty::Real,
            Expr::Bool(_) => Ty::Bool,
            Expr::Index(_) => Ty::Index,
            Expr::Len(l) => {
                if let Len::Generic(g) = l {
                    if *g >= self.p.generics.len() {
                        return err(format!("const generic {g} does not exist"));
                    }
                }
                Ty::Index
            }
            Expr::Count(_) => Ty::Count,
            Expr::Var(v) => {
                if let Var::Local(l) = v {
                    if self.scoped && !self.visible.contains(l) {
                        let name = self.p.local(*l).map_or("?", |x| x.name.as_str());
                        return err(format!("local `{name}` is read where it is not defined"));
                    }
                }
                self.p.var_ty(*v)?
            }
            Expr::Un(op, a) => {
                let t = self.expr(a)?;
                match op {
                    Un::Neg | Un::Abs | Un::Sqrt => {
                        expect(t, Ty::Real, "an arithmetic operand")?;
                        Ty::Real
                    }
                    Un::Not => {
                        expect(t, Ty::Bool, "a negated condition")?;
                        Ty::Bool
                    }
                    Un::IsFinite => {
                        expect(t, Ty::Real, "a finiteness test")?;
                        Ty::Bool
                    }
                    Un::ToIndex => {
                        expect(t, Ty::Real, "a cast to an index")?;
                        Ty::Index
                    }
                }
            }
            Expr::Bin(op, a, b) => {
                let (ta, tb) = (self.expr(a)?, self.expr(b)?);
                if ta != tb {
                    return err(format!("{op:?} of {ta:?} and {tb:?}"));
                }
                match op {
                    Bin::Add | Bin::Sub | Bin::Mul | Bin::Rem => {
                        if !matches!(ta, Ty::Real | Ty::Index | Ty::Count) {
                            return err(format!("{op:?} of {ta:?}"));
                        }
                        ta
                    }
                    Bin::Div | Bin::Min | Bin::Max | Bin::Powf => {
                        expect(ta, Ty::Real, "an arithmetic operand")?;
                        Ty::Real
                    }
                    Bin::Lt | Bin::Le | Bin::Gt | Bin::Ge | Bin::Eq => {
                        if !matches!(ta, Ty::Real | Ty::Index | Ty::Count) {
                            return err(format!("comparing {ta:?}"));
                        }
                        Ty::Bool
                    }
                    Bin::And | Bin::Or => {
                        expect(ta, Ty::Bool, "a logical operand")?;
                        Ty::Bool
                    }
                }
            }
            Expr::Call(block, args) => {
                if args.len() != block.arity() {
                    return err(format!("{block:?} takes {} arguments", block.arity()));
                }
                let tys = args
                    .iter()
                    .map(|a| self.expr(a))
                    .collect::<Result<Vec<_>, _>>()?;
                match block {
                    Call::Unit | Call::Norm => {
                        let Some(&t @ Ty::Array(Elem::Real, Len::Fixed(_))) = tys.first() else {
                            return err(format!("{block:?} takes an array of scalars"));
                        };
                        if *block == Call::Unit {
                            t
                        } else {
                            Ty::Real
                        }
                    }
                    _ => {
                        for t in tys {
                            expect(t, Ty::Real, "a switching-function argument")?;
                        }
                        Ty::Real
                    }
                }
            }
            Expr::If(c, a, b) => {
                expect(self.expr(c)?, Ty::Bool, "a condition")?;
                let (ta, tb) = (self.expr(a)?, self.expr(b)?);
                if ta != tb {
                    return err(format!("the branches of an `if` are {ta:?} and {tb:?}"));
                }
                ta
            }
            Expr::Array(items) => {
                let mut elem = None;
                for i in items {
                    let t = self.expr(i)?;
                    let e = match t {
                        Ty::Real => Elem::Real,
                        Ty::Bool => Elem::Bool,
                        _ => return err(format!("an array of {t:?}")),
                    };
                    if elem.is_some_and(|x| x != e) {
                        return err("an array mixes scalars and flags");
                    }
                    elem = Some(e);
                }
                Ty::Array(elem.unwrap_or(Elem::Real), Len::Fixed(items.len()))
            }
            Expr::Filter(c, y, u) => {
                match self.p.constant(*c).map(|c| &c.value) {
                    Some(ConstValue::LowPass { .. }) => {}
                    _ => return err("a filter names a constant that is not a low-pass filter"),
                }
                expect(self.expr(y)?, Ty::Real, "a filter state")?;
                expect(self.expr(u)?, Ty::Real, "a filter input")?;
                Ty::Real
            }
            Expr::Load(r, i) => {
                expect(self.expr(i)?, Ty::Index, "an index")?;
                match self.p.var_ty(Var::Reg(*r))? {
                    Ty::Array(Elem::Real, _) => Ty::Real,
                    Ty::Array(Elem::Bool, _) => Ty::Bool,
                    t => return err(format!("indexing a {t:?}")),
                }
            }
        })
    }
}

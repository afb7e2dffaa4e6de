//! The program interpreter: a [`Program`] evaluated in f64, statement by statement, with the
//! semantics the printed code has (see [`crate::program`]).
//!
//! The glue operations call the same `smc-runtime` functions the generated code calls
//! (`switching::*`, `vector::unit`, `LowPass::step`, `Rk4::step_slices`, `table::locate`), so
//! interpreter and generated f64 code round alike there; the arena blocks are evaluated by
//! [`Arena::eval_many`](crate::sym::Arena::eval_many), which agrees with the printed expressions to
//! rounding (it evaluates `a·b⁻¹` where the printer writes `a / b`).

use crate::program::{
    AccessorTy, Bin, Binding, Call, ConstValue, Elem, Expr, Init, Program, Stmt, Ty, Un, Var,
};
use crate::sym::{Arena, Id};
use smc_runtime::filter::LowPass;
use smc_runtime::integrator::Rk4;
use smc_runtime::Real;
use std::collections::HashMap;

/// Why the interpreter could not evaluate a program.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("interpreting the controller program: {0}")]
pub struct MachineError(pub String);

fn fail<T>(msg: impl Into<String>) -> Result<T, MachineError> {
    Err(MachineError(msg.into()))
}

/// A value of a register, local or output.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A scalar.
    Real(f64),
    /// A flag.
    Bool(bool),
    /// An index.
    Index(usize),
    /// A counter.
    Count(u32),
    /// An array of scalars.
    Reals(Vec<f64>),
    /// An array of flags.
    Bools(Vec<bool>),
}

impl Value {
    /// The scalar, if this is one.
    pub fn as_real(&self) -> Option<f64> {
        match self {
            Value::Real(v) => Some(*v),
            _ => None,
        }
    }

    /// The flag, if this is one.
    pub fn as_bool(&self) -> Option<bool> {
        match self {
            Value::Bool(v) => Some(*v),
            _ => None,
        }
    }

    /// The scalars: one for a scalar, all for an array of scalars.
    pub fn reals(&self) -> Vec<f64> {
        match self {
            Value::Real(v) => vec![*v],
            Value::Reals(v) => v.clone(),
            _ => Vec::new(),
        }
    }

    /// The default value of a type (what a fault output holds).
    fn default_of(p: &Program, ty: Ty) -> Value {
        match ty {
            Ty::Real => Value::Real(0.0),
            Ty::Bool => Value::Bool(false),
            Ty::Index => Value::Index(0),
            Ty::Count => Value::Count(0),
            Ty::Array(Elem::Real, l) => Value::Reals(vec![0.0; p.len_value(l)]),
            Ty::Array(Elem::Bool, l) => Value::Bools(vec![false; p.len_value(l)]),
        }
    }
}

/// One evaluated sample: the output fields in program order, and the fault flag.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// `(name, value)` per output field.
    pub fields: Vec<(String, Value)>,
    /// The sample was a fault (the fields then hold their defaults).
    pub fault: bool,
}

impl Sample {
    /// The field of that name.
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.fields.iter().find(|f| f.0 == name).map(|f| &f.1)
    }

    /// The scalar field of that name (the first element of an array field).
    pub fn real(&self, name: &str) -> Option<f64> {
        self.get(name).and_then(|v| v.reals().first().copied())
    }

    /// The scalars of a field (one for a scalar field).
    pub fn reals(&self, name: &str) -> Vec<f64> {
        self.get(name).map(Value::reals).unwrap_or_default()
    }
}

/// A program with its memory: what a generated controller struct is, interpreted.
#[derive(Clone, Debug)]
pub struct Machine {
    program: Program,
    arena: Arena,
    bindings: HashMap<Id, Binding>,
    regs: Vec<Value>,
    tick: u32,
    faults: u32,
}

/// The evaluation state of one sample.
struct Frame<'a> {
    t: f64,
    args: &'a [&'a [f64]],
    locals: Vec<Option<Value>>,
}

/// Why a sample stopped early.
enum Stop {
    Fault,
    Error(MachineError),
}

impl From<MachineError> for Stop {
    fn from(e: MachineError) -> Self {
        Stop::Error(e)
    }
}

impl Machine {
    /// A machine in its initial state; the program is validated first.
    pub fn new(program: Program, arena: Arena) -> Result<Self, MachineError> {
        program
            .validate()
            .map_err(|e| MachineError(e.to_string()))?;
        let bindings = program.bindings.iter().copied().collect();
        let mut m = Machine {
            regs: Vec::new(),
            program,
            arena,
            bindings,
            tick: 0,
            faults: 0,
        };
        m.reset();
        Ok(m)
    }

    /// The program.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// The arena its expressions live in.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// Back to the initial state (`reset()`).
    pub fn reset(&mut self) {
        let p = &self.program;
        self.regs = p
            .regs
            .iter()
            .map(|r| init_value(p, r.ty, &r.init))
            .collect();
        self.tick = 0;
        self.faults = 0;
    }

    /// Number of fault samples since the last reset.
    pub fn faults(&self) -> u32 {
        self.faults
    }

    /// A register's value by name.
    pub fn register(&self, name: &str) -> Option<&Value> {
        let i = self.program.regs.iter().position(|r| r.name == name)?;
        self.regs.get(i)
    }

    /// The value of an accessor (`None` for an optional accessor whose condition fails).
    pub fn accessor(&self, name: &str) -> Result<Option<Value>, MachineError> {
        let Some(a) = self.program.accessors.iter().find(|a| a.name == name) else {
            return fail(format!("no accessor `{name}`"));
        };
        let f = Frame {
            t: f64::NAN,
            args: &[],
            locals: Vec::new(),
        };
        if a.ty == AccessorTy::OptionReal {
            let Some(w) = &a.when else {
                return fail("an optional accessor without a condition");
            };
            if !as_bool(&self.expr(&f, w)?)? {
                return Ok(None);
            }
        }
        Ok(Some(self.expr(&f, &a.value)?))
    }

    /// An associated function of `t` (e.g. `reference`).
    pub fn function(&self, name: &str, t: f64) -> Result<Vec<f64>, MachineError> {
        let Some(f) = self.program.functions.iter().find(|f| f.name == name) else {
            return fail(format!("no function `{name}`"));
        };
        let ids: Vec<Id> = f.values.iter().map(|v| v.1).collect();
        let env = |id: Id| match self.bindings.get(&id) {
            Some(Binding::Var(Var::Time)) => Some(t),
            _ => None,
        };
        self.arena
            .eval_many(&ids, &env)
            .map_err(|e| MachineError(e.to_string()))
    }

    /// One sample at `t` with the measured arguments (one slice per [`crate::program::Arg`]),
    /// advancing the memory as the generated `step` does.
    pub fn step(&mut self, t: f64, args: &[&[f64]]) -> Result<Sample, MachineError> {
        let p = &self.program;
        if args.len() != p.args.len() {
            return fail(format!(
                "{} arguments given, the program takes {}",
                args.len(),
                p.args.len()
            ));
        }
        for (a, given) in p.args.iter().zip(args) {
            if given.len() != a.elems.len() {
                return fail(format!(
                    "argument `{}` has {} elements, {} given",
                    a.name,
                    a.elems.len(),
                    given.len()
                ));
            }
        }
        let tick = self.tick;
        if p.is_multi_rate() {
            let next = tick.wrapping_add(1);
            self.tick = if next >= p.tick_period() { 0 } else { next };
        }
        if !(t.is_finite() && args.iter().all(|a| a.iter().all(|v| v.is_finite()))) {
            return Ok(self.fault());
        }
        let mut f = Frame {
            t,
            args,
            locals: vec![None; p.locals.len()],
        };
        let tasks = p.tasks.clone();
        for task in &tasks {
            // the printed test: `__tick.checked_rem(d) == Some(0)`
            if task.divisor > 1 && tick.checked_rem(task.divisor) != Some(0) {
                continue;
            }
            match self.block(&mut f, &task.body) {
                Ok(()) => {}
                Err(Stop::Fault) => return Ok(self.fault()),
                Err(Stop::Error(e)) => return Err(e),
            }
        }
        let fields = self
            .program
            .outputs
            .iter()
            .map(|o| Ok((o.name.clone(), self.expr(&f, &o.value)?)))
            .collect::<Result<Vec<_>, MachineError>>()?;
        Ok(Sample {
            fields,
            fault: false,
        })
    }

    fn fault(&mut self) -> Sample {
        self.faults = self.faults.saturating_add(1);
        let p = &self.program;
        Sample {
            fields: p
                .outputs
                .iter()
                .map(|o| (o.name.clone(), Value::default_of(p, o.ty)))
                .collect(),
            fault: true,
        }
    }

    fn block(&mut self, f: &mut Frame, body: &[Stmt]) -> Result<(), Stop> {
        for s in body {
            self.stmt(f, s)?;
        }
        Ok(())
    }

    fn set_local(f: &mut Frame, l: crate::program::LocalId, v: Value) -> Result<(), MachineError> {
        match f.locals.get_mut(l.0 as usize) {
            Some(slot) => {
                *slot = Some(v);
                Ok(())
            }
            None => fail("a local that does not exist"),
        }
    }

    fn reg_mut(&mut self, r: crate::program::RegId) -> Result<&mut Value, MachineError> {
        self.regs
            .get_mut(r.0 as usize)
            .ok_or_else(|| MachineError("a register that does not exist".into()))
    }

    fn stmt(&mut self, f: &mut Frame, s: &Stmt) -> Result<(), Stop> {
        match s {
            Stmt::Eval(outs) => {
                let ids: Vec<Id> = outs.iter().map(|o| o.1).collect();
                let vals = self.eval_ids(f, &ids)?;
                for ((l, _), v) in outs.iter().zip(vals) {
                    Self::set_local(f, *l, Value::Real(v))?;
                }
            }
            Stmt::Let(l, e) => {
                let v = self.expr(f, e)?;
                Self::set_local(f, *l, v)?;
            }
            Stmt::Unpack(ls, e) => {
                let vals: Vec<Value> = match self.expr(f, e)? {
                    Value::Reals(v) => v.into_iter().map(Value::Real).collect(),
                    Value::Bools(v) => v.into_iter().map(Value::Bool).collect(),
                    _ => return Err(MachineError("unpacking a scalar".into()).into()),
                };
                for (l, v) in ls.iter().zip(vals) {
                    if let Some(l) = l {
                        Self::set_local(f, *l, v)?;
                    }
                }
            }
            Stmt::Set(r, e) => {
                let v = self.expr(f, e)?;
                *self.reg_mut(*r)? = v;
            }
            Stmt::Store { reg, index, value } => {
                let i = as_index(&self.expr(f, index)?)?;
                let v = self.expr(f, value)?;
                match (self.reg_mut(*reg)?, v) {
                    (Value::Reals(a), Value::Real(v)) => {
                        if let Some(slot) = a.get_mut(i) {
                            *slot = v;
                        }
                    }
                    (Value::Bools(a), Value::Bool(v)) => {
                        if let Some(slot) = a.get_mut(i) {
                            *slot = v;
                        }
                    }
                    _ => return Err(MachineError("a store of the wrong type".into()).into()),
                }
            }
            Stmt::If(c, a, b) => {
                if as_bool(&self.expr(f, c)?)? {
                    self.block(f, a)?;
                } else {
                    self.block(f, b)?;
                }
            }
            Stmt::FaultUnless(c) => {
                if !as_bool(&self.expr(f, c)?)? {
                    return Err(Stop::Fault);
                }
            }
            Stmt::Ode {
                rk4,
                state,
                syms,
                rhs,
            } => self.ode(f, *rk4, *state, syms, rhs)?,
            Stmt::Lookup {
                table,
                x,
                values,
                slopes,
            } => {
                let Some(ConstValue::Table(tab)) =
                    self.program.constant(*table).map(|c| c.value.clone())
                else {
                    return Err(MachineError("a lookup that is not a table".into()).into());
                };
                let x = as_real(&self.expr(f, x)?)?;
                let located =
                    smc_runtime::table::locate(x, 1.0 / tab.h, -tab.lo / tab.h, tab.cells.len());
                let Some((cell, frac, s)) = located else {
                    return Err(Stop::Fault);
                };
                let Some((a, b)) = tab.cells.get(cell) else {
                    return Err(Stop::Fault);
                };
                for (((lv, ld), ai), bi) in values.iter().zip(slopes).zip(a).zip(b) {
                    Self::set_local(
                        f,
                        *lv,
                        Value::Real(smc_runtime::table::lerp(*ai, *bi, frac)),
                    )?;
                    Self::set_local(f, *ld, Value::Real(smc_runtime::table::slope(*ai, *bi, s)))?;
                }
            }
        }
        Ok(())
    }

    fn ode(
        &mut self,
        f: &Frame,
        rk4: crate::program::ConstId,
        state: crate::program::RegId,
        syms: &[Id],
        rhs: &[Id],
    ) -> Result<(), MachineError> {
        let Some(ConstValue::Rk4 { h }) = self.program.constant(rk4).map(|c| c.value.clone())
        else {
            return fail("an ODE step that is not an RK4 step");
        };
        let mut x = match self.regs.get(state.0 as usize) {
            Some(Value::Reals(v)) => v.clone(),
            _ => return fail("an ODE state that is not an array"),
        };
        let n = x.len();
        let (mut k1, mut k2, mut k3, mut k4, mut y) = (
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
        );
        let t_sym = self
            .bindings
            .iter()
            .find(|(_, b)| **b == Binding::Var(Var::Time))
            .map(|(s, _)| *s);
        let mut error = None;
        let r = Rk4::from_coefficients(h, 0.5 * h, h / 6.0);
        let ok = r.step_slices(
            &mut x,
            f.t,
            [&mut k1, &mut k2, &mut k3, &mut k4, &mut y],
            |t, xs, out| {
                let env = |id: Id| {
                    if Some(id) == t_sym {
                        return Some(t);
                    }
                    syms.iter()
                        .position(|s| *s == id)
                        .and_then(|i| xs.get(i).copied())
                };
                match self.arena.eval_many(rhs, &env) {
                    Ok(v) => out.iter_mut().zip(v).for_each(|(o, v)| *o = v),
                    Err(e) => {
                        error = Some(e.to_string());
                        out.fill(f64::NAN);
                    }
                }
            },
        );
        if let Some(e) = error {
            return fail(e);
        }
        if !ok {
            return fail("RK4 scratch space too short");
        }
        *self.reg_mut(state)? = Value::Reals(x);
        Ok(())
    }

    fn eval_ids(&self, f: &Frame, ids: &[Id]) -> Result<Vec<f64>, MachineError> {
        let env = |id: Id| -> Option<f64> {
            match self.bindings.get(&id)? {
                Binding::Value(v) => Some(*v),
                Binding::Var(v) => self.var(f, *v).ok().and_then(|v| v.as_real()),
            }
        };
        self.arena
            .eval_many(ids, &env)
            .map_err(|e| MachineError(e.to_string()))
    }

    fn var(&self, f: &Frame, v: Var) -> Result<Value, MachineError> {
        match v {
            Var::Time => Ok(Value::Real(f.t)),
            Var::Arg { arg, elem } => f
                .args
                .get(arg)
                .and_then(|a| a.get(elem))
                .map(|v| Value::Real(*v))
                .ok_or_else(|| MachineError("an argument element that does not exist".into())),
            Var::Local(l) => f
                .locals
                .get(l.0 as usize)
                .and_then(|v| v.clone())
                .ok_or_else(|| MachineError(format!("local {} read before it is defined", l.0))),
            Var::Reg(r) => self
                .regs
                .get(r.0 as usize)
                .cloned()
                .ok_or_else(|| MachineError("a register that does not exist".into())),
        }
    }

    fn expr(&self, f: &Frame, e: &Expr) -> Result<Value, MachineError> {
        Ok(match e {
            Expr::Real(v) => Value::Real(*v),
            Expr::Bool(b) => Value::Bool(*b),
            Expr::Index(i) => Value::Index(*i),
            Expr::Count(c) => Value::Count(*c),
            Expr::Len(l) => Value::Index(self.program.len_value(*l)),
            Expr::Filter(c, y, u) => {
                let Some(ConstValue::LowPass { a, b }) =
                    self.program.constant(*c).map(|c| &c.value)
                else {
                    return fail("a filter that is not a low-pass");
                };
                let (y, u) = (as_real(&self.expr(f, y)?)?, as_real(&self.expr(f, u)?)?);
                Value::Real(LowPass::from_coefficients(*a, *b).next(y, u))
            }
            Expr::Var(v) => self.var(f, *v)?,
            Expr::Un(op, a) => {
                let a = self.expr(f, a)?;
                match op {
                    Un::Neg => Value::Real(-as_real(&a)?),
                    Un::Not => Value::Bool(!as_bool(&a)?),
                    Un::Abs => Value::Real(Real::abs(as_real(&a)?)),
                    Un::Sqrt => Value::Real(Real::sqrt(as_real(&a)?)),
                    Un::IsFinite => Value::Bool(as_real(&a)?.is_finite()),
                    Un::ToIndex => Value::Index(as_real(&a)? as usize),
                }
            }
            Expr::Bin(op, a, b) => binary(*op, self.expr(f, a)?, self.expr(f, b)?)?,
            Expr::Call(block, args) => {
                let a = args
                    .iter()
                    .map(|x| self.expr(f, x))
                    .collect::<Result<Vec<_>, _>>()?;
                call(*block, &a)?
            }
            Expr::If(c, a, b) => {
                if as_bool(&self.expr(f, c)?)? {
                    self.expr(f, a)?
                } else {
                    self.expr(f, b)?
                }
            }
            Expr::Array(items) => {
                let v = items
                    .iter()
                    .map(|x| self.expr(f, x))
                    .collect::<Result<Vec<_>, _>>()?;
                if v.iter().all(|x| matches!(x, Value::Bool(_))) && !v.is_empty() {
                    Value::Bools(v.iter().filter_map(Value::as_bool).collect())
                } else {
                    Value::Reals(v.iter().map(as_real).collect::<Result<_, _>>()?)
                }
            }
            Expr::Load(r, i) => {
                let i = as_index(&self.expr(f, i)?)?;
                match self.regs.get(r.0 as usize) {
                    Some(Value::Reals(a)) => Value::Real(a.get(i).copied().unwrap_or(0.0)),
                    Some(Value::Bools(a)) => Value::Bool(a.get(i).copied().unwrap_or(false)),
                    _ => return fail("a load from a register that is not an array"),
                }
            }
        })
    }
}

fn init_value(p: &Program, ty: Ty, init: &Init) -> Value {
    let len = match ty {
        Ty::Array(_, l) => p.len_value(l),
        _ => 0,
    };
    match init {
        Init::Real(v) => Value::Real(*v),
        Init::Bool(b) => Value::Bool(*b),
        Init::Index(i) => Value::Index(*i),
        Init::Count(c) => Value::Count(*c),
        Init::Reals(v) => Value::Reals(v.clone()),
        Init::Bools(v) => Value::Bools(v.clone()),
        Init::FillReal(v) => Value::Reals(vec![*v; len]),
        Init::FillBool(b) => Value::Bools(vec![*b; len]),
    }
}

fn as_real(v: &Value) -> Result<f64, MachineError> {
    v.as_real()
        .ok_or_else(|| MachineError(format!("{v:?} where a scalar was expected")))
}

fn as_bool(v: &Value) -> Result<bool, MachineError> {
    v.as_bool()
        .ok_or_else(|| MachineError(format!("{v:?} where a flag was expected")))
}

fn as_index(v: &Value) -> Result<usize, MachineError> {
    match v {
        Value::Index(i) => Ok(*i),
        _ => fail(format!("{v:?} where an index was expected")),
    }
}

fn binary(op: Bin, a: Value, b: Value) -> Result<Value, MachineError> {
    use Value::{Bool, Count, Index, Real as R};
    Ok(match (op, a, b) {
        (Bin::Add, R(a), R(b)) => R(a + b),
        (Bin::Sub, R(a), R(b)) => R(a - b),
        (Bin::Mul, R(a), R(b)) => R(a * b),
        (Bin::Div, R(a), R(b)) => R(a / b),
        (Bin::Min, R(a), R(b)) => R(Real::min(a, b)),
        (Bin::Max, R(a), R(b)) => R(Real::max(a, b)),
        (Bin::Powf, R(a), R(b)) => R(Real::powf(a, b)),
        (Bin::Lt, R(a), R(b)) => Bool(a < b),
        (Bin::Le, R(a), R(b)) => Bool(a <= b),
        (Bin::Gt, R(a), R(b)) => Bool(a > b),
        (Bin::Ge, R(a), R(b)) => Bool(a >= b),
        (Bin::Add, Index(a), Index(b)) => Index(a.wrapping_add(b)),
        (Bin::Sub, Index(a), Index(b)) => Index(a.wrapping_sub(b)),
        (Bin::Mul, Index(a), Index(b)) => Index(a.wrapping_mul(b)),
        (Bin::Rem, Index(a), Index(b)) => Index(a.checked_rem(b).unwrap_or(0)),
        (Bin::Add, Count(a), Count(b)) => Count(a.wrapping_add(b)),
        (Bin::Sub, Count(a), Count(b)) => Count(a.wrapping_sub(b)),
        (Bin::Mul, Count(a), Count(b)) => Count(a.wrapping_mul(b)),
        (Bin::Rem, Count(a), Count(b)) => Count(a.checked_rem(b).unwrap_or(0)),
        (Bin::Lt, Index(a), Index(b)) => Bool(a < b),
        (Bin::Le, Index(a), Index(b)) => Bool(a <= b),
        (Bin::Gt, Index(a), Index(b)) => Bool(a > b),
        (Bin::Ge, Index(a), Index(b)) => Bool(a >= b),
        (Bin::Eq, Index(a), Index(b)) => Bool(a == b),
        (Bin::Lt, Count(a), Count(b)) => Bool(a < b),
        (Bin::Le, Count(a), Count(b)) => Bool(a <= b),
        (Bin::Gt, Count(a), Count(b)) => Bool(a > b),
        (Bin::Ge, Count(a), Count(b)) => Bool(a >= b),
        (Bin::Eq, Count(a), Count(b)) => Bool(a == b),
        (Bin::Eq, R(a), R(b)) => Bool(a == b),
        (Bin::And, Bool(a), Bool(b)) => Bool(a && b),
        (Bin::Or, Bool(a), Bool(b)) => Bool(a || b),
        (op, a, b) => return fail(format!("{op:?} of {a:?} and {b:?}")),
    })
}

/// `vector::unit`/`norm` are const generic: dispatch on the length the program gives.
macro_rules! by_len {
    ($v:expr, $f:ident; $($n:literal)*) => {
        match $v.len() {
            $($n => {
                let a: [f64; $n] = match $v.try_into() {
                    Ok(a) => a,
                    Err(_) => return fail("a vector of the wrong length"),
                };
                $f(&a)
            })*
            n => return fail(format!("vector blocks of length {n} are not interpreted (1–16 are)")),
        }
    };
}

fn call(block: Call, a: &[Value]) -> Result<Value, MachineError> {
    use smc_runtime::switching as sw;
    let r = |i: usize| -> Result<f64, MachineError> {
        a.get(i)
            .ok_or_else(|| MachineError("a missing argument".into()))
            .and_then(as_real)
    };
    Ok(match block {
        Call::Sign => Value::Real(sw::sign(r(0)?)),
        Call::Sat => Value::Real(sw::sat(r(0)?, r(1)?)),
        Call::Zinober => Value::Real(sw::zinober(r(0)?, r(1)?)),
        Call::NewFractionalUnit => Value::Real(sw::new_fractional_unit(r(0)?, r(1)?, r(2)?)),
        Call::Onset => Value::Real(smc_runtime::time::onset(r(0)?, r(1)?)),
        Call::Unit | Call::Norm => {
            let v = match a.first() {
                Some(Value::Reals(v)) => v.as_slice(),
                _ => return fail("a vector block without a vector"),
            };
            if block == Call::Unit {
                by_len!(v, unit_value; 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
            } else {
                by_len!(v, norm_value; 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
            }
        }
    })
}

fn unit_value<const N: usize>(a: &[f64; N]) -> Value {
    Value::Reals(smc_runtime::vector::unit(a).to_vec())
}

fn norm_value<const N: usize>(a: &[f64; N]) -> Value {
    Value::Real(smc_runtime::vector::norm(a))
}

//! The controller program: the one object every scheme's design produces and every consumer
//! reads (CasADi's `Function`).
//!
//! A design lowers its control law into a [`Program`]: typed state registers with their initial
//! values, per-rate [`Task`]s of statements, the outputs of one sample and the calls of
//! `smc-runtime` blocks. The code generator (`codegen`) *prints* it as a `no_std` Rust struct with
//! `new`/`reset`/`step`; [`crate::interp`] *evaluates* it in f64 for `smc sim`. Neither knows a
//! scheme's law by name, so a law is written once, here, and a scheme contributes its theorem
//! and this program, never its own copy of the plumbing.
//!
//! # Shape
//! - [`Arg`]s are the measured signals `step` takes (`x: &[T; n]`, or `q`, `dq` for a robot);
//!   each element is bound to an arena symbol through [`Program::bindings`].
//! - [`Reg`]isters are the controller's memory (fields of the struct); [`Local`]s are the
//!   per-sample values (`let` bindings of `step`).
//! - [`Stmt::Eval`] evaluates arena expressions (the CSE-lowered σ, u_c, bounds …) whose leaves
//!   are bound to arguments, registers, locals or constants; the glue between them (phase logic,
//!   filters, switching functions) is small [`Expr`] trees over those variables.
//! - A [`Task`] runs every `divisor`-th base sample (T_s · divisor): a multi-rate controller is
//!   one base-rate `step` with the schedule inside (chapter 8).
//!
//! # Semantics shared by every consumer
//! 1. A non-finite `t` or argument element makes the sample a *fault*: the outputs take their
//!    default values (0, `false`), `fault` is set, the fault counter advances, no register changes.
//! 2. Statements run in order; [`Stmt::FaultUnless`] turns the rest of the sample into a fault
//!    (registers written before it keep their new values, exactly as the printed code does).
//! 3. Outputs are evaluated after every task of the sample has run.

mod build;
mod check;
mod expr;

pub use build::ProgramBuilder;
pub use check::ProgramError;
pub use expr::{Bin, Call, Expr, Un};

use crate::sym::Id;

/// A per-sample value: an index into [`Program::locals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LocalId(pub u32);

/// A piece of controller memory: an index into [`Program::regs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RegId(pub u32);

/// A named constant of the controller (a filter's coefficients, a table): an index into
/// [`Program::consts`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ConstId(pub u32);

/// The length of an array register or value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Len {
    /// A length fixed at design time.
    Fixed(usize),
    /// A const generic parameter of the controller type (index into [`Program::generics`]),
    /// e.g. the N bins of an iterative-learning memory.
    Generic(usize),
}

/// The element type of an array.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Elem {
    /// The controller's scalar (`f32` or `f64`).
    Real,
    /// `bool`.
    Bool,
}

/// The type of a register, local or output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ty {
    /// The controller's scalar (`f32` or `f64`).
    Real,
    /// `bool`.
    Bool,
    /// `usize`: an index into an array register.
    Index,
    /// `u32`: a counter (wraps).
    Count,
    /// `[elem; len]`.
    Array(Elem, Len),
}

/// A variable an expression reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Var {
    /// The sample time `t` argument of `step`.
    Time,
    /// Element `elem` of argument `arg`.
    Arg {
        /// Which argument of `step`.
        arg: usize,
        /// Which element.
        elem: usize,
    },
    /// A local of the current sample.
    Local(LocalId),
    /// A register.
    Reg(RegId),
}

/// What an arena symbol stands for in the program.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Binding {
    /// A program variable (a state, `t`, a register, a local).
    Var(Var),
    /// A constant (a parameter's nominal value the design did not fold).
    Value(f64),
}

/// A measured-signal argument of `step`: `name: &[T; n]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    /// The parameter name (`x`, `q`, `dq`).
    pub name: String,
    /// The element names, in order (the states; they become locals of `step` when used).
    pub elems: Vec<String>,
    /// The associated constant listing the element names (`STATES`), if any.
    pub names_const: Option<String>,
    /// Doc line of the names constant.
    pub names_doc: String,
}

/// The initial value of a register.
#[derive(Clone, Debug, PartialEq)]
pub enum Init {
    /// A scalar.
    Real(f64),
    /// A flag.
    Bool(bool),
    /// An index.
    Index(usize),
    /// A counter.
    Count(u32),
    /// An array of scalars, one value per element (fixed length).
    Reals(Vec<f64>),
    /// An array of flags (fixed length).
    Bools(Vec<bool>),
    /// An array of any length filled with one scalar (`[v; N]`).
    FillReal(f64),
    /// An array of any length filled with one flag.
    FillBool(bool),
}

/// A register: a field of the controller struct.
#[derive(Clone, Debug, PartialEq)]
pub struct Reg {
    /// The field name.
    pub name: String,
    /// Its type.
    pub ty: Ty,
    /// Its value after `new()` / `reset()`.
    pub init: Init,
}

/// A local of `step`.
#[derive(Clone, Debug, PartialEq)]
pub struct Local {
    /// The binding name (generated names carry the `__` prefix the DSL reserves, or are reserved
    /// words such as `sigma`, `u_c`, `u_s`, so they never shadow a user's state).
    pub name: String,
    /// Its type.
    pub ty: Ty,
}

/// A uniform piecewise-linear table (a design-time solution on a grid, e.g. P̂(x) of thesis
/// Example 3.2): cell c covers `[lo + c·h, lo + (c+1)·h]` and holds the K values at its two ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Per cell: the values at its left and right node.
    pub cells: Vec<(Vec<f64>, Vec<f64>)>,
    /// Left end of the table.
    pub lo: f64,
    /// Cell width.
    pub h: f64,
}

/// The value of a named constant.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstValue {
    /// A scalar of the controller's type.
    Real(f64),
    /// An `f64` whatever the controller's scalar (model data for simulation).
    F64(f64),
    /// A `usize` (a dimension).
    Usize(usize),
    /// A list of `f64`.
    F64s(Vec<f64>),
    /// A list of names.
    Strs(Vec<String>),
    /// A first-order low-pass filter `y ← a·y + b·u` (`smc_runtime::filter::LowPass`).
    LowPass {
        /// Pole.
        a: f64,
        /// Input coefficient.
        b: f64,
    },
    /// One RK4 step of length `h` (`smc_runtime::integrator::Rk4`), with `h/2` and `h/6`
    /// computed in f64 at design time.
    Rk4 {
        /// Step.
        h: f64,
    },
    /// A piecewise-linear table (`smc_runtime::table`).
    Table(Table),
}

/// An associated constant of the controller type.
#[derive(Clone, Debug, PartialEq)]
pub struct Const {
    /// Its name (SCREAMING_CASE).
    pub name: String,
    /// Doc line; private when empty.
    pub doc: String,
    /// Its value.
    pub value: ConstValue,
}

/// A statement of a task.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// Evaluate arena expressions into locals; shared subexpressions are computed once (one CSE
    /// block), leaves resolve through [`Program::bindings`].
    Eval(Vec<(LocalId, Id)>),
    /// `let local = expr;`
    Let(LocalId, Expr),
    /// `let [a, _, c] = array;` (`None` elements are not bound).
    Unpack(Vec<Option<LocalId>>, Expr),
    /// `self.reg = expr;`
    Set(RegId, Expr),
    /// `self.reg[index] = value` when the index is in range (nothing otherwise).
    Store {
        /// An array register.
        reg: RegId,
        /// The index (an [`Ty::Index`] expression).
        index: Expr,
        /// The new element.
        value: Expr,
    },
    /// `if cond { then } else { otherwise }`.
    If(Expr, Vec<Stmt>, Vec<Stmt>),
    /// The sample is a fault unless `cond` holds.
    FaultUnless(Expr),
    /// One RK4 step over `[t, t + h]` of the ODE ẋ = f(x, t) whose state is an array register
    /// (a reference model inside the controller): `syms` are the arena symbols of the state's
    /// elements, `rhs` their derivatives in `syms` and `t`.
    Ode {
        /// A [`ConstValue::Rk4`].
        rk4: ConstId,
        /// The state (an array register of `syms.len()` scalars).
        state: RegId,
        /// The symbols of its elements.
        syms: Vec<Id>,
        /// ẋ_i in the symbols and `t`.
        rhs: Vec<Id>,
    },
    /// Linear interpolation in a table at `x` (clamped to the table's range, zero slopes
    /// outside): binds the K values and their derivatives d/dx; a non-finite `x` is a fault.
    Lookup {
        /// A [`ConstValue::Table`].
        table: ConstId,
        /// Where.
        x: Expr,
        /// The interpolated values.
        values: Vec<LocalId>,
        /// Their slopes.
        slopes: Vec<LocalId>,
    },
}

/// Statements that run every `divisor`-th base sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// Name (documentation, logging).
    pub name: String,
    /// Runs at base samples k with k mod divisor = 0; its period is T_s·divisor.
    pub divisor: u32,
    /// Its statements.
    pub body: Vec<Stmt>,
}

/// A field of the output of one sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// Field name.
    pub name: String,
    /// Doc line.
    pub doc: String,
    /// Type.
    pub ty: Ty,
    /// Its value (over locals of the base-rate task, registers and constants).
    pub value: Expr,
}

/// The return type of an accessor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AccessorTy {
    /// A plain value.
    Plain(Ty),
    /// `Option<T>`: `Some(value)` when `when` holds.
    OptionReal,
}

/// A read-only method `fn name(&self) -> ty` over the registers.
#[derive(Clone, Debug, PartialEq)]
pub struct Accessor {
    /// Method name.
    pub name: String,
    /// Doc line.
    pub doc: String,
    /// Return type.
    pub ty: AccessorTy,
    /// The value (registers and constants only).
    pub value: Expr,
    /// For [`AccessorTy::OptionReal`]: the condition under which it is `Some`.
    pub when: Option<Expr>,
}

/// An associated function `fn name(t: T) -> [T; n]` of arena expressions in `t` (e.g. the
/// reference trajectory, for plots and for users who log the tracking error).
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    /// Name.
    pub name: String,
    /// Doc line.
    pub doc: String,
    /// The returned values, named (the names become locals of the function).
    pub values: Vec<(String, Id)>,
}

/// A const generic parameter of the controller type.
#[derive(Clone, Debug, PartialEq)]
pub struct Generic {
    /// Its name (`N`).
    pub name: String,
    /// The value the interpreter uses and the doc suggests.
    pub default: usize,
}

/// A whole controller program.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// Type name of the controller.
    pub name: String,
    /// The user's doc lines.
    pub docs: Vec<String>,
    /// One line naming the scheme and its thesis reference.
    pub scheme_doc: String,
    /// The derived law, one `name = expression` line each.
    pub law_doc: Vec<String>,
    /// Base sample time T_s in seconds.
    pub sample_time: f64,
    /// The input names (`INPUTS`).
    pub inputs: Vec<String>,
    /// Measured-signal arguments of `step`.
    pub args: Vec<Arg>,
    /// Controller memory.
    pub regs: Vec<Reg>,
    /// Per-sample values.
    pub locals: Vec<Local>,
    /// Named constants.
    pub consts: Vec<Const>,
    /// Tasks in the order they run within a base sample.
    pub tasks: Vec<Task>,
    /// Output fields, in order (`fault` is added by every consumer).
    pub outputs: Vec<Output>,
    /// Read-only methods.
    pub accessors: Vec<Accessor>,
    /// Associated functions of `t`.
    pub functions: Vec<Function>,
    /// What each arena symbol the statements read stands for.
    pub bindings: Vec<(Id, Binding)>,
    /// Const generic parameters.
    pub generics: Vec<Generic>,
}

impl Program {
    /// The register.
    pub fn reg(&self, r: RegId) -> Option<&Reg> {
        self.regs.get(r.0 as usize)
    }

    /// The local.
    pub fn local(&self, l: LocalId) -> Option<&Local> {
        self.locals.get(l.0 as usize)
    }

    /// The constant.
    pub fn constant(&self, c: ConstId) -> Option<&Const> {
        self.consts.get(c.0 as usize)
    }

    /// The binding of an arena symbol.
    pub fn binding(&self, sym: Id) -> Option<Binding> {
        self.bindings
            .iter()
            .find(|(s, _)| *s == sym)
            .map(|(_, b)| *b)
    }

    /// The output field of that name.
    pub fn output(&self, name: &str) -> Option<&Output> {
        self.outputs.iter().find(|o| o.name == name)
    }

    /// The concrete length of `len` (a const generic takes its default).
    pub fn len_value(&self, len: Len) -> usize {
        match len {
            Len::Fixed(n) => n,
            Len::Generic(g) => self.generics.get(g).map_or(0, |g| g.default),
        }
    }

    /// Whether any task runs slower than the base rate (then `step` keeps a tick counter).
    pub fn is_multi_rate(&self) -> bool {
        self.tasks.iter().any(|t| t.divisor > 1)
    }

    /// The tick counter's period: the least common multiple of the divisors.
    pub fn tick_period(&self) -> u32 {
        fn gcd(a: u32, b: u32) -> u32 {
            if b == 0 {
                a
            } else {
                gcd(b, a % b)
            }
        }
        self.tasks
            .iter()
            .map(|t| t.divisor.max(1))
            .fold(1u32, |acc, d| (acc / gcd(acc, d)).saturating_mul(d))
    }
}

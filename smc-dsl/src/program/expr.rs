//! The glue expressions of a program: phase logic, filter inputs, switching calls, outputs.
//!
//! The heavy algebra (σ, u_c, bounds) lives in the symbolic arena and reaches a program through
//! [`Stmt::Eval`](super::Stmt::Eval); these trees are the few operations around it, kept in the
//! order the law writes them so that the printed code and the interpreter round the same way.

use super::{ConstId, Len, LocalId, RegId, Var};

/// A unary operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Un {
    /// `-a`.
    Neg,
    /// `!a` (flags).
    Not,
    /// `|a|` (`Real::abs`).
    Abs,
    /// `√a` (`Real::sqrt`).
    Sqrt,
    /// Whether `a` is finite (a flag).
    IsFinite,
    /// A saturating cast of a scalar to an index (`a as usize`: NaN and negatives give 0).
    ToIndex,
}

/// A binary operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Bin {
    /// `a + b` (scalars; indices and counters wrap).
    Add,
    /// `a - b`.
    Sub,
    /// `a * b`.
    Mul,
    /// `a / b`.
    Div,
    /// `a % b` (indices and counters; `b = 0` gives 0, never a panic).
    Rem,
    /// `Real::min(a, b)`.
    Min,
    /// `Real::max(a, b)`.
    Max,
    /// `Real::powf(a, b)`.
    Powf,
    /// `a < b`.
    Lt,
    /// `a <= b`.
    Le,
    /// `a > b`.
    Gt,
    /// `a >= b`.
    Ge,
    /// `a == b` (indices and counters).
    Eq,
    /// `a && b`.
    And,
    /// `a || b`.
    Or,
}

/// A call of an `smc-runtime` block.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Call {
    /// `switching::sign(σ)` (6.2); 0 at 0 and for NaN.
    Sign,
    /// `switching::sat(σ, α)` (6.6).
    Sat,
    /// `switching::zinober(σ, δ)` (6.3).
    Zinober,
    /// `switching::new_fractional_unit(σ, δ, δ1)` (6.7).
    NewFractionalUnit,
    /// `vector::unit(&v)` (3.17): an array of the argument's length, 0 at v = 0.
    Unit,
    /// `vector::norm(&v)`: the Euclidean norm without spurious overflow.
    Norm,
    /// `time::onset(τ, T_s)`: the earliest sampled time that counts as reaching the threshold τ
    /// (the one sample-boundary rule of every time threshold).
    Onset,
}

impl Call {
    /// Number of arguments (for [`Call::Unit`] and [`Call::Norm`]: one array).
    pub fn arity(self) -> usize {
        match self {
            Call::Sign | Call::Unit | Call::Norm => 1,
            Call::Sat | Call::Zinober | Call::Onset => 2,
            Call::NewFractionalUnit => 3,
        }
    }
}

/// A glue expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A scalar constant of the controller's type.
    Real(f64),
    /// A flag constant.
    Bool(bool),
    /// An index constant.
    Index(usize),
    /// A counter constant.
    Count(u32),
    /// A variable.
    Var(Var),
    /// A unary operation.
    Un(Un, Box<Expr>),
    /// A binary operation.
    Bin(Bin, Box<Expr>, Box<Expr>),
    /// A runtime block.
    Call(Call, Vec<Expr>),
    /// `if c { a } else { b }`.
    If(Box<Expr>, Box<Expr>, Box<Expr>),
    /// `[a, b, …]`.
    Array(Vec<Expr>),
    /// Element `index` of an array register; 0 (or `false`) when out of range.
    Load(RegId, Box<Expr>),
    /// A length (fixed or a const generic) as an index.
    Len(Len),
    /// The next state `a·y + b·u` of a low-pass filter constant (`LowPass::next(y, u)`).
    Filter(ConstId, Box<Expr>, Box<Expr>),
}

impl Expr {
    /// A local.
    pub fn local(l: LocalId) -> Expr {
        Expr::Var(Var::Local(l))
    }

    /// A register.
    pub fn reg(r: RegId) -> Expr {
        Expr::Var(Var::Reg(r))
    }

    /// Time.
    pub fn time() -> Expr {
        Expr::Var(Var::Time)
    }

    /// `op self`.
    pub fn un(self, op: Un) -> Expr {
        Expr::Un(op, Box::new(self))
    }

    /// `self op other`.
    pub fn bin(self, op: Bin, other: Expr) -> Expr {
        Expr::Bin(op, Box::new(self), Box::new(other))
    }

    /// `self + other`.
    #[allow(clippy::should_implement_trait)]
    pub fn add(self, other: Expr) -> Expr {
        self.bin(Bin::Add, other)
    }

    /// `self - other`.
    #[allow(clippy::should_implement_trait)]
    pub fn sub(self, other: Expr) -> Expr {
        self.bin(Bin::Sub, other)
    }

    /// `self * other`.
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, other: Expr) -> Expr {
        self.bin(Bin::Mul, other)
    }

    /// `self / other`.
    #[allow(clippy::should_implement_trait)]
    pub fn div(self, other: Expr) -> Expr {
        self.bin(Bin::Div, other)
    }

    /// `-self`.
    #[allow(clippy::should_implement_trait)]
    pub fn neg(self) -> Expr {
        self.un(Un::Neg)
    }

    /// `!self`.
    #[allow(clippy::should_implement_trait)]
    pub fn not(self) -> Expr {
        self.un(Un::Not)
    }

    /// `self && other`.
    pub fn and(self, other: Expr) -> Expr {
        self.bin(Bin::And, other)
    }

    /// `self || other`.
    pub fn or(self, other: Expr) -> Expr {
        self.bin(Bin::Or, other)
    }

    /// `if self { a } else { b }`.
    pub fn select(self, a: Expr, b: Expr) -> Expr {
        Expr::If(Box::new(self), Box::new(a), Box::new(b))
    }

    /// `is_finite(self)`.
    pub fn is_finite(self) -> Expr {
        self.un(Un::IsFinite)
    }

    /// The next state of the low-pass filter `lpf` from state `y` and input `u`.
    pub fn filter(lpf: ConstId, y: Expr, u: Expr) -> Expr {
        Expr::Filter(lpf, Box::new(y), Box::new(u))
    }

    /// A runtime block call.
    pub fn call(block: Call, args: Vec<Expr>) -> Expr {
        Expr::Call(block, args)
    }

    /// The conjunction of `terms` (`true` when empty).
    pub fn all(terms: impl IntoIterator<Item = Expr>) -> Expr {
        let mut it = terms.into_iter();
        match it.next() {
            None => Expr::Bool(true),
            Some(first) => it.fold(first, Expr::and),
        }
    }

    /// Visit every variable this expression reads.
    pub fn for_each_var(&self, f: &mut dyn FnMut(Var)) {
        match self {
            Expr::Real(_) | Expr::Bool(_) | Expr::Index(_) | Expr::Count(_) | Expr::Len(_) => {}
            Expr::Var(v) => f(*v),
            Expr::Un(_, a) => a.for_each_var(f),
            Expr::Bin(_, a, b) => {
                a.for_each_var(f);
                b.for_each_var(f);
            }
            Expr::Call(_, args) | Expr::Array(args) => {
                for a in args {
                    a.for_each_var(f);
                }
            }
            Expr::If(c, a, b) => {
                c.for_each_var(f);
                a.for_each_var(f);
                b.for_each_var(f);
            }
            Expr::Load(r, i) => {
                f(Var::Reg(*r));
                i.for_each_var(f);
            }
            Expr::Filter(_, y, u) => {
                y.for_each_var(f);
                u.for_each_var(f);
            }
        }
    }
}

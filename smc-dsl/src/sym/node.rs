//! Node vocabulary: ids, operators, functions.

/// An expression: the index of its root node in its [`Arena`](super::Arena).
///
/// Ids are ordered topologically (a node's children have smaller ids), so sorting ids sorts
/// expressions children-first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub(crate) u32);

impl Id {
    /// Filler for the unused argument slots of nodes with fewer than two children.
    pub(crate) const NONE: Id = Id(u32::MAX);

    /// The index of the node in the arena (useful for dense side tables).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A named symbol (state, parameter, input, `t`, ...): an index into the arena's name table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SymId(pub(crate) u32);

/// An operator. The children live in [`Node::args`]; [`Op::arity`] says how many are used.
///
/// There is no `Sub`, `Div` or `Sqrt` node: the canonical forms are `a + (-b)`, `a * b^-1` and
/// `a^0.5` (see the module docs); the printers restore the operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    /// A constant, stored as `f64::to_bits` so nodes can be hashed (`-0.0` is normalised to `0.0`).
    Num(u64),
    /// A named symbol.
    Sym(SymId),
    /// `a + b`.
    Add,
    /// `a * b`.
    Mul,
    /// `-a`.
    Neg,
    /// `a^n` for an integer `n`.
    PowI(i32),
    /// `a^b` for a real exponent `b` (defined for `a > 0`, or `a = 0` with `b > 0`).
    Pow,
    /// `|a|`.
    Abs,
    /// `sign(a)`: `1`, `-1`, or `0` at zero (and for NaN, like the runtime's `Real::signum`).
    Sign,
    /// `step(a)`: `1` if `a > 0`, else `0`. Appears in derivatives of `min`, `max`, `sat`.
    Step,
    /// `sin(a)`.
    Sin,
    /// `cos(a)`.
    Cos,
    /// `tan(a)`.
    Tan,
    /// `exp(a)`.
    Exp,
    /// `ln(a)` (natural logarithm).
    Ln,
    /// `min(a, b)`.
    Min,
    /// `max(a, b)`.
    Max,
    /// `sat(x, a)`: `x/a` if `|x| < a`, else `sign(x)`.
    Sat,
    /// The result of a construction past the node limit; absorbs everything built from it.
    Poison,
}

impl Op {
    /// Number of children.
    pub fn arity(self) -> usize {
        match self {
            Op::Num(_) | Op::Sym(_) | Op::Poison => 0,
            Op::Neg
            | Op::PowI(_)
            | Op::Abs
            | Op::Sign
            | Op::Step
            | Op::Sin
            | Op::Cos
            | Op::Tan
            | Op::Exp
            | Op::Ln => 1,
            Op::Add | Op::Mul | Op::Pow | Op::Min | Op::Max | Op::Sat => 2,
        }
    }
}

/// One arena entry: an operator and its children (unused slots hold a filler id).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Node {
    /// The operator.
    pub op: Op,
    /// The children; only the first `op.arity()` are meaningful.
    pub args: [Id; 2],
}

impl Node {
    /// The children actually used by the operator.
    pub fn children(&self) -> &[Id] {
        &self.args[..self.op.arity()]
    }

    /// The constant value if this is a number node.
    pub fn as_num(&self) -> Option<f64> {
        match self.op {
            Op::Num(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }
}

/// A function callable by name from the DSL.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    /// `abs(x)`.
    Abs,
    /// `sign(x)`.
    Sign,
    /// `sqrt(x)`.
    Sqrt,
    /// `sin(x)`.
    Sin,
    /// `cos(x)`.
    Cos,
    /// `tan(x)`.
    Tan,
    /// `exp(x)`.
    Exp,
    /// `ln(x)`.
    Ln,
    /// `min(a, b)`.
    Min,
    /// `max(a, b)`.
    Max,
    /// `sat(x, a)`: the saturation `x/a` clipped to `[-1, 1]` (thesis (6.6)).
    Sat,
    /// `step(x)`: `1` for `x > 0`, else `0` (not callable by name; derivatives use it).
    Step,
}

impl Func {
    /// All functions callable by name, with their names.
    pub const BY_NAME: [(&'static str, Func); 11] = [
        ("abs", Func::Abs),
        ("sign", Func::Sign),
        ("sqrt", Func::Sqrt),
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("tan", Func::Tan),
        ("exp", Func::Exp),
        ("ln", Func::Ln),
        ("min", Func::Min),
        ("max", Func::Max),
        ("sat", Func::Sat),
    ];

    /// The function's name as written in the DSL.
    pub fn name(self) -> &'static str {
        match self {
            Func::Abs => "abs",
            Func::Sign => "sign",
            Func::Sqrt => "sqrt",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Min => "min",
            Func::Max => "max",
            Func::Sat => "sat",
            Func::Step => "step",
        }
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Func::Min | Func::Max | Func::Sat => 2,
            _ => 1,
        }
    }

    /// A correct call, for error messages.
    pub fn usage(self) -> &'static str {
        match self {
            Func::Abs => "abs(x)",
            Func::Sign => "sign(x)",
            Func::Sqrt => "sqrt(x)",
            Func::Sin => "sin(x)",
            Func::Cos => "cos(x)",
            Func::Tan => "tan(x)",
            Func::Exp => "exp(x)",
            Func::Ln => "ln(x)",
            Func::Min => "min(a, b)",
            Func::Max => "max(a, b)",
            Func::Sat => "sat(x, a)",
            Func::Step => "step(x)",
        }
    }
}

//! The syntax tree of a controller description, with spans kept for every construct.

use crate::diag::SpanRange;
use proc_macro2::Ident;

/// Binary operators of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^` (power, right associative, binds tighter than unary minus)
    Pow,
}

/// An expression node.
#[derive(Clone, Debug)]
pub enum ExprKind {
    /// A numeric literal.
    Num(f64),
    /// A name: state, input, parameter, error `e1…`, `t`, `pi`.
    Var(Ident),
    /// `-a`
    Neg(Box<Expr>),
    /// `a op b`
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `f(a, b, …)`
    Call(Ident, Vec<Expr>),
    /// `|a|`
    Abs(Box<Expr>),
    /// `[a, b, …]`
    List(Vec<Expr>),
    /// `a%` (percent, only meaningful in tolerances)
    Percent(Box<Expr>),
}

/// An expression with its source range.
#[derive(Clone, Debug)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where it is.
    pub span: SpanRange,
}

/// `dot(x) = rhs` or `name = rhs`: one equation of a plant, reference or definition block.
#[derive(Clone, Debug)]
pub struct Equation {
    /// Whether the left side is `dot(name)`.
    pub is_derivative: bool,
    /// The defined name.
    pub name: Ident,
    /// The right side.
    pub rhs: Expr,
    /// The whole equation.
    pub span: SpanRange,
}

/// One parameter declaration: `k = 10`, `b in [1, 2]`, `b = 1.5 in [1, 2]`, `m = 3 +- 50%`.
#[derive(Clone, Debug)]
pub struct ParamDecl {
    /// Parameter name.
    pub name: Ident,
    /// Nominal value, if given.
    pub nominal: Option<Expr>,
    /// Interval `[lo, hi]`, if given.
    pub interval: Option<(Expr, Expr)>,
    /// Relative or absolute tolerance after `+-`.
    pub tolerance: Option<Expr>,
    /// The declaration.
    pub span: SpanRange,
}

/// A bound on an uncertainty: `|eta| <= 10` or `|dot(eta)| <= 50`.
#[derive(Clone, Debug)]
pub struct BoundDecl {
    /// The bounded uncertainty name.
    pub name: Ident,
    /// Whether the bound is on the time derivative.
    pub derivative: bool,
    /// The bound (an expression, possibly in the states and `t`).
    pub bound: Expr,
    /// The declaration.
    pub span: SpanRange,
}

/// A value in an option tree (schemes, switching functions, simulation settings).
#[derive(Clone, Debug)]
pub enum OptValue {
    /// An expression (numbers, names, lists).
    Expr(Expr),
    /// `name { key: value, … }` — a named block of options, e.g. `new_fractional { delta: 0.2 }`.
    Block(Ident, Vec<Opt>),
    /// A bare block `{ key: value, … }`.
    Bare(Vec<Opt>),
}

/// `key: value` in an option tree.
#[derive(Clone, Debug)]
pub struct Opt {
    /// Option name.
    pub key: Ident,
    /// Its value.
    pub value: OptValue,
    /// The whole option.
    pub span: SpanRange,
}

/// The surface declaration.
#[derive(Clone, Debug)]
pub enum SurfaceDecl {
    /// `sigma = expr`
    Expr(Expr),
    /// `hurwitz [c1, …, c_{n-1}]`: σ = e_n + Σ c_i e_i.
    Hurwitz(Vec<Expr>, SpanRange),
}

/// The reference declaration.
#[derive(Clone, Debug)]
pub enum ReferenceDecl {
    /// `{ x1 = f(t), … }`: explicit signals in `t`; missing higher states follow by differentiation.
    Explicit(Vec<Equation>),
    /// `model { dot(x1d) = … } with { … }`: a reference model ODE (thesis (2.2)).
    Model {
        /// The ODE.
        equations: Vec<Equation>,
        /// Its parameters and initial values.
        with: Vec<Equation>,
    },
}

/// One top-level entry `key: value` of the description.
#[derive(Clone, Debug)]
pub enum Item {
    /// `name: Ident`
    Name(Ident),
    /// `scalar: f32|f64`
    Scalar(Ident),
    /// `sample_time: expr`
    SampleTime(Expr),
    /// `states: [x1, x2]`
    States(Vec<Ident>),
    /// `input: u`
    Input(Vec<Ident>),
    /// `plant: { dot(x1) = …, … }`
    Plant(Vec<Equation>),
    /// `params: { … }`
    Params(Vec<ParamDecl>),
    /// `reference: …`
    Reference(ReferenceDecl),
    /// `uncertainty: { |eta| <= … }`
    Uncertainty(Vec<BoundDecl>),
    /// `surface: …`
    Surface(SurfaceDecl),
    /// `scheme: name { … }`
    Scheme(Ident, Vec<Opt>),
    /// `simulate: { … }`
    Simulate(Vec<Opt>),
    /// `domain: { x1 in [lo, hi], … }`
    Domain(Vec<ParamDecl>),
    /// `robot: { q: […], M: […], … }` or `robot: planar_revolute { … }` (chapter 7, robot form).
    Robot(OptValue),
    /// `unmodelled: { actuator: tf([…], […]), sensors: { x1: lag { … } }, delay: sampling }`
    /// (chapter 9: linear blocks between the controller and the plant the design ignores).
    Unmodelled(OptValue),
}

/// A top-level item with the span of its key.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The key as written.
    pub key: Ident,
    /// The parsed item.
    pub item: Item,
    /// The whole entry.
    pub span: SpanRange,
}

/// A whole controller description.
#[derive(Clone, Debug)]
pub struct Description {
    /// Doc comments (`/// …`) before the first entry.
    pub docs: Vec<String>,
    /// The entries in source order.
    pub entries: Vec<Entry>,
    /// The whole body.
    pub span: SpanRange,
}

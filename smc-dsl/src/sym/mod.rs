//! The symbolic core: a hash-consed expression arena with calculus, simplification, evaluation
//! (f64 and interval) and lowering to Rust.
//!
//! # Representation
//! Expressions live in an [`Arena`]: a `Vec<Node>` in which every node's children come before it
//! (egg's `RecExpr`). Nodes are hash-consed, so structurally equal expressions share one [`Id`]:
//! common subexpressions are found by construction and equality is `==` on ids.
//!
//! The smart constructors ([`Arena::add`], [`Arena::mul`], ...) keep expressions in a canonical
//! form as they build, so that cheap identities never need a rewrite pass:
//! - a sum is a left-leaning spine of [`Op::Add`] over terms sorted by id, like terms collected,
//!   the constant last; a term is `c*p` ([`Op::Mul`] with a [`Op::Num`] first), `-p` ([`Op::Neg`],
//!   for `c = -1`) or `p`;
//! - a product is a spine of [`Op::Mul`] over factors sorted by id, equal bases merged by adding
//!   exponents (`x*x → x^2`, `x/x → 1`), the numeric coefficient on top; `a - b` is `a + (-b)`,
//!   `a / b` is `a * b^-1` and `sqrt(a)` is `a^0.5` — the printers turn them back into `-`, `/`,
//!   `sqrt`;
//! - constants are folded whenever the result is finite (`1/0` stays symbolic so the error stays
//!   visible where it is evaluated).
//!
//! Rewrites that hold only where the original expression is defined are applied (as in every
//! CAS): `x/x → 1`, `sqrt(x)^2 → x`, `exp(ln x) → x`. They never change a value where the input
//! was defined; they may define it at points where it was not.
//!
//! # Limits
//! Every construction is counted against the arena's node limit. When the limit is reached the
//! constructors return a *poison* node, which absorbs every expression built from it; every
//! fallible operation (and [`Arena::check`]) then reports [`SymError::SizeLimit`]. Nothing
//! recurses on expression depth: traversals are loops over the topologically ordered arena.
//!
//! # Kink conventions
//! Written down once, in [`ops`]: `d|x|/dx = sign(x)`, `d sign(x)/dx = 0`, `sat(x, a)` is
//! `x/a` for `|x| < a` and `sign(x)` otherwise with derivative `step(a - |x|)/a`, and `min`/`max`
//! take the derivative of the first argument at a tie.

mod arena;
mod build;
mod diff;
mod display;
pub mod emit;
mod eval;
mod hash;
mod layout;
mod node;
pub mod ops;
mod simplify;

pub use arena::{Arena, DEFAULT_LIMIT};
pub use display::{format_num, DISPLAY_MAX_CHARS};
pub use node::{Func, Id, Node, Op, SymId};
pub use simplify::{SimplifyConfig, SimplifyReport, StopReason};

/// What went wrong in the symbolic core; every message says what would fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SymError {
    /// The arena reached its node limit (expression blow-up).
    #[error(
        "expression is too large: it exceeds the limit of {limit} nodes; split it into \
         intermediate definitions, simplify the model, or raise the limit"
    )]
    SizeLimit {
        /// The node limit of the arena.
        limit: usize,
    },
    /// A function was called with the wrong number of arguments.
    #[error("`{func}` takes {expected} argument{} but {got} {} given; write it as `{usage}`",
        if *expected == 1 { "" } else { "s" }, if *got == 1 { "was" } else { "were" })]
    Arity {
        /// The function's name.
        func: &'static str,
        /// How many arguments it takes.
        expected: usize,
        /// How many it was given.
        got: usize,
        /// How a correct call looks, e.g. `sat(x, a)`.
        usage: &'static str,
    },
    /// Evaluation met a symbol that the environment does not bind.
    #[error("`{0}` has no value here; give it a value (declare it as a parameter with a value, or bind it in the environment)")]
    Unbound(String),
    /// Differentiation was asked with respect to something that is not a symbol.
    #[error("cannot differentiate with respect to `{0}`: it is not a symbol; differentiate with respect to a state, input, parameter or `t`")]
    NotASymbol(String),
    /// A constant that Rust code cannot spell as a literal (NaN or infinite).
    #[error("the constant `{0}` is not finite; check the expression for a division by zero or a logarithm of a non-positive constant")]
    NonFinite(String),
    /// An output or temporary name is not a Rust identifier.
    #[error("`{0}` is not usable as a Rust identifier; rename it (letters, digits and `_`, not starting with a digit)")]
    BadName(String),
    /// An id that does not belong to this arena.
    #[error("expression id {0} does not belong to this arena; build every expression in the arena that evaluates it")]
    ForeignId(u32),
}

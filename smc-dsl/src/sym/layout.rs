//! Infix layout shared by the text printer ([`Arena::display`]) and the Rust printer
//! ([`super::emit`]): canonical nodes are turned back into `-`, `/`, `sqrt`, with the minimal
//! parentheses for the target's precedences. Printing walks an explicit work stack, so deep
//! expressions cannot overflow the call stack.

use super::arena::Arena;
use super::build::Expo;
use super::node::{Id, Op};

pub(crate) const P_ADD: u8 = 1;
pub(crate) const P_MUL: u8 = 2;
pub(crate) const P_NEG: u8 = 3;
pub(crate) const P_POW: u8 = 4;
pub(crate) const P_ATOM: u8 = 5;

/// Target language of a layout.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mode {
    /// Readable math: `x^2`, `sqrt(x)`, `step(x)`.
    Text,
    /// Rust: `x * x`, `powi`, `sqrt`/`powf` calls, `if x > 0 { 1 } else { 0 }`.
    Rust,
}

/// A function the Rust backend spells as a call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Callee {
    Op(Op),
    Sqrt,
    Powi,
    Powf,
}

/// One printing instruction.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Piece {
    /// A subexpression (`neg`: print its negation), parenthesised if its precedence is `< min`.
    Node {
        id: Id,
        neg: bool,
        min: u8,
    },
    /// The virtual power `base^e` (positive numeric or symbolic exponent).
    Power {
        base: Id,
        e: Expo,
        min: u8,
    },
    Plus,
    Minus,
    Times,
    Over,
    UMinus,
    Caret,
    Open,
    Close,
    Comma,
    Call(Callee),
    Num(f64),
    Int(i32),
    /// A symbol, poison, or a reference to a named temporary.
    Leaf(Id),
    /// Rust only: `if` … `> 0 { 1 } else { 0 }` around the step argument.
    StepIf,
    StepTail,
}

/// Lays out `id` (negated if `neg`): its precedence and pieces. `is_ref` marks nodes printed
/// by name (temporaries); spines are not flattened through them.
pub(crate) fn layout(
    ar: &Arena,
    id: Id,
    neg: bool,
    mode: Mode,
    is_ref: &dyn Fn(Id) -> bool,
) -> (u8, Vec<Piece>) {
    let node = *ar.node(id);
    let child = |id: Id, min: u8| Piece::Node {
        id,
        neg: false,
        min,
    };
    match node.op {
        Op::Num(bits) => {
            let v = f64::from_bits(bits);
            let v = if neg { -v } else { v };
            let p = if v < 0.0 { P_NEG } else { P_ATOM };
            (p, vec![Piece::Num(v)])
        }
        _ if neg && node.op == Op::Neg => layout(ar, node.args[0], false, mode, is_ref),
        Op::Mul | Op::PowI(_) | Op::Pow if neg || is_product(ar, id) => {
            product(ar, id, neg, mode, is_ref)
        }
        _ if neg => (P_NEG, vec![Piece::UMinus, child(id, P_NEG + 1)]),
        Op::Sym(_) | Op::Poison => (P_ATOM, vec![Piece::Leaf(id)]),
        Op::Add => {
            let terms = flatten_add(ar, id, is_ref);
            let mut out = Vec::with_capacity(terms.len() * 2);
            for (i, &t) in terms.iter().enumerate() {
                if i == 0 {
                    out.push(child(t, P_ADD));
                } else if !is_ref(t) && ar.is_negative_form(t) {
                    out.push(Piece::Minus);
                    out.push(Piece::Node {
                        id: t,
                        neg: true,
                        min: P_ADD + 1,
                    });
                } else {
                    out.push(Piece::Plus);
                    out.push(child(t, P_ADD + 1));
                }
            }
            (P_ADD, out)
        }
        Op::Neg => {
            let x = node.args[0];
            if !is_ref(x) && is_product(ar, x) {
                product(ar, id, false, mode, is_ref)
            } else {
                (P_NEG, vec![Piece::UMinus, child(x, P_NEG + 1)])
            }
        }
        Op::Mul => product(ar, id, false, mode, is_ref),
        Op::PowI(n) => power(node.args[0], Expo::Int(n), mode),
        Op::Pow => {
            let e = match ar.as_const(node.args[1]) {
                Some(p) => Expo::Real(p),
                None => Expo::Expr(node.args[1]),
            };
            power(node.args[0], e, mode)
        }
        Op::Step if mode == Mode::Rust => (
            0,
            vec![Piece::StepIf, child(node.args[0], P_ADD), Piece::StepTail],
        ),
        op => {
            let mut out = vec![Piece::Call(Callee::Op(op)), Piece::Open];
            for (k, &a) in node.children().iter().enumerate() {
                if k > 0 {
                    out.push(Piece::Comma);
                }
                out.push(child(a, 0));
            }
            out.push(Piece::Close);
            (P_ATOM, out)
        }
    }
}

/// Whether a node prints as a product or quotient (`2*x`, `1/x`, `x^-0.5`).
fn is_product(ar: &Arena, id: Id) -> bool {
    let node = ar.node(id);
    match node.op {
        Op::Mul => true,
        Op::PowI(n) => n < 0,
        Op::Pow => ar.as_const(node.args[1]).is_some_and(|p| p < 0.0),
        _ => false,
    }
}

fn power(base: Id, e: Expo, mode: Mode) -> (u8, Vec<Piece>) {
    let atom = |min: u8| Piece::Node {
        id: base,
        neg: false,
        min,
    };
    let arg = Piece::Node {
        id: base,
        neg: false,
        min: 0,
    };
    match (mode, e) {
        (_, Expo::Int(1)) => (P_ATOM, vec![arg]),
        (_, Expo::Real(0.5)) => (
            P_ATOM,
            vec![Piece::Call(Callee::Sqrt), Piece::Open, arg, Piece::Close],
        ),
        (Mode::Text, Expo::Int(n)) => (P_POW, vec![atom(P_POW + 1), Piece::Caret, Piece::Int(n)]),
        (Mode::Text, Expo::Real(p)) => (P_POW, vec![atom(P_POW + 1), Piece::Caret, Piece::Num(p)]),
        (Mode::Text, Expo::Expr(x)) => (
            P_POW,
            vec![
                atom(P_POW + 1),
                Piece::Caret,
                Piece::Node {
                    id: x,
                    neg: false,
                    min: P_POW,
                },
            ],
        ),
        (Mode::Rust, Expo::Int(n)) if (2..=3).contains(&n) => {
            let mut out = vec![atom(P_ATOM)];
            for _ in 1..n {
                out.push(Piece::Times);
                out.push(atom(P_ATOM));
            }
            (P_MUL, out)
        }
        (Mode::Rust, Expo::Int(n)) => (
            P_ATOM,
            vec![
                Piece::Call(Callee::Powi),
                Piece::Open,
                arg,
                Piece::Comma,
                Piece::Int(n),
                Piece::Close,
            ],
        ),
        (Mode::Rust, Expo::Real(p)) => (
            P_ATOM,
            vec![
                Piece::Call(Callee::Powf),
                Piece::Open,
                arg,
                Piece::Comma,
                Piece::Num(p),
                Piece::Close,
            ],
        ),
        (Mode::Rust, Expo::Expr(x)) => (
            P_ATOM,
            vec![
                Piece::Call(Callee::Powf),
                Piece::Open,
                arg,
                Piece::Comma,
                Piece::Node {
                    id: x,
                    neg: false,
                    min: 0,
                },
                Piece::Close,
            ],
        ),
    }
}

/// Factors of a product as printed: walks `Mul`/`Neg` spines (not through references).
fn flatten_mul(ar: &Arena, id: Id, is_ref: &dyn Fn(Id) -> bool) -> (f64, Vec<(Id, Expo)>) {
    let mut coef = 1.0;
    let mut factors = Vec::new();
    let mut stack = vec![id];
    let mut first = true;
    while let Some(x) = stack.pop() {
        let node = *ar.node(x);
        if is_ref(x) && !first {
            factors.push((x, Expo::Int(1)));
            continue;
        }
        first = false;
        match node.op {
            Op::Mul => {
                stack.push(node.args[1]);
                stack.push(node.args[0]);
            }
            Op::Neg => {
                coef = -coef;
                stack.push(node.args[0]);
            }
            Op::Num(bits) => coef *= f64::from_bits(bits),
            Op::PowI(n) => factors.push((node.args[0], Expo::Int(n))),
            Op::Pow => match ar.as_const(node.args[1]) {
                Some(p) => factors.push((node.args[0], Expo::Real(p))),
                None => factors.push((node.args[0], Expo::Expr(node.args[1]))),
            },
            _ => factors.push((x, Expo::Int(1))),
        }
    }
    (coef, factors)
}

fn product(
    ar: &Arena,
    id: Id,
    neg: bool,
    _mode: Mode,
    is_ref: &dyn Fn(Id) -> bool,
) -> (u8, Vec<Piece>) {
    let (mut coef, factors) = flatten_mul(ar, id, is_ref);
    if neg {
        coef = -coef;
    }
    let mut num: Vec<(Id, Expo)> = Vec::new();
    let mut den: Vec<(Id, Expo)> = Vec::new();
    for (b, e) in factors {
        match e {
            Expo::Int(n) if n < 0 => den.push((b, Expo::Int(n.saturating_neg()))),
            Expo::Real(p) if p < 0.0 => den.push((b, Expo::Real(-p))),
            _ => num.push((b, e)),
        }
    }
    let factor = |(b, e): (Id, Expo), min: u8| match e {
        Expo::Int(1) => Piece::Node {
            id: b,
            neg: false,
            min,
        },
        _ => Piece::Power { base: b, e, min },
    };
    let mut out = Vec::new();
    let mut prec = P_MUL;
    let mut wrapped = false;
    if num.is_empty() {
        out.push(Piece::Num(coef));
    } else {
        if coef == -1.0 {
            out.push(Piece::UMinus);
            if num.len() == 1 && den.is_empty() {
                prec = P_NEG;
            } else if !is_ref(num[0].0) && ar.op(num[0].0) == Op::Add {
                // `-(a + b)*c` would read back as `(-a - b)*c`: write `-((a + b)*c)`.
                out.push(Piece::Open);
                wrapped = true;
            }
        } else if coef != 1.0 {
            out.push(Piece::Num(coef));
            out.push(Piece::Times);
        }
        for (i, &f) in num.iter().enumerate() {
            if i > 0 {
                out.push(Piece::Times);
            }
            // After a unary minus the factor must bind tighter than `-`.
            let min = if i == 0 && prec == P_NEG {
                P_NEG + 1
            } else {
                P_MUL
            };
            out.push(factor(f, min));
        }
    }
    if !den.is_empty() {
        out.push(Piece::Over);
        if den.len() == 1 {
            out.push(factor(den[0], P_NEG));
        } else {
            out.push(Piece::Open);
            for (i, &f) in den.iter().enumerate() {
                if i > 0 {
                    out.push(Piece::Times);
                }
                out.push(factor(f, P_MUL));
            }
            out.push(Piece::Close);
        }
    }
    if wrapped {
        out.push(Piece::Close);
    }
    (prec, out)
}

/// Terms of a sum in printing order (not through references).
fn flatten_add(ar: &Arena, id: Id, is_ref: &dyn Fn(Id) -> bool) -> Vec<Id> {
    let mut out = Vec::new();
    let mut stack = vec![id];
    let mut first = true;
    while let Some(x) = stack.pop() {
        let node = ar.node(x);
        if node.op == Op::Add && (first || !is_ref(x)) {
            stack.push(node.args[1]);
            stack.push(node.args[0]);
        } else {
            out.push(x);
        }
        first = false;
    }
    out
}

/// Drives a layout to a backend with an explicit work stack.
pub(crate) trait Sink {
    /// Emits one terminal piece (everything but `Node`/`Power`).
    fn piece(&mut self, p: Piece);
    /// Whether to stop early (output too long).
    fn full(&self) -> bool {
        false
    }
}

/// Prints `root` (its own layout, even if it is a reference) into `sink`; `false` if the sink
/// filled up before the end.
pub(crate) fn print(
    ar: &Arena,
    root: Id,
    mode: Mode,
    is_ref: &dyn Fn(Id) -> bool,
    sink: &mut dyn Sink,
) -> bool {
    let (_, pieces) = layout(ar, root, false, mode, is_ref);
    let mut stack: Vec<Piece> = pieces.into_iter().rev().collect();
    while let Some(p) = stack.pop() {
        if sink.full() {
            return false;
        }
        let (prec, inner, min) = match p {
            Piece::Node { id, neg, min } => {
                if is_ref(id) && !neg {
                    sink.piece(Piece::Leaf(id));
                    continue;
                }
                let (prec, inner) = layout(ar, id, neg, mode, is_ref);
                (prec, inner, min)
            }
            Piece::Power { base, e, min } => {
                let (prec, inner) = power(base, e, mode);
                (prec, inner, min)
            }
            other => {
                sink.piece(other);
                continue;
            }
        };
        if prec < min {
            stack.push(Piece::Close);
            stack.extend(inner.into_iter().rev());
            stack.push(Piece::Open);
        } else {
            stack.extend(inner.into_iter().rev());
        }
    }
    true
}

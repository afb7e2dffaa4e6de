//! The readable infix printer for diagnostics and reports.

use super::arena::Arena;
use super::layout::{print, Callee, Mode, Piece, Sink};
use super::node::{Id, Op};
use super::ops;

/// Longest text [`Arena::display`] produces; a DAG with heavy sharing can have an exponentially
/// long tree form, so the text is cut (with `…`) rather than exhausting memory.
pub const DISPLAY_MAX_CHARS: usize = 16_384;

/// Formats a number as the shortest text that reads back to the same `f64`; integers without
/// a fraction (`2`, not `2.0`).
pub fn format_num(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

struct Text<'a> {
    ar: &'a Arena,
    out: String,
}

impl Sink for Text<'_> {
    fn piece(&mut self, p: Piece) {
        let s = &mut self.out;
        match p {
            Piece::Plus => s.push_str(" + "),
            Piece::Minus => s.push_str(" - "),
            Piece::Times => s.push('*'),
            Piece::Over => s.push('/'),
            Piece::UMinus => s.push('-'),
            Piece::Caret => s.push('^'),
            Piece::Open => s.push('('),
            Piece::Close => s.push(')'),
            Piece::Comma => s.push_str(", "),
            Piece::Call(Callee::Op(op)) => s.push_str(ops::func_name(op).unwrap_or("?")),
            Piece::Call(Callee::Sqrt) => s.push_str("sqrt"),
            Piece::Call(Callee::Powi) => s.push_str("powi"),
            Piece::Call(Callee::Powf) => s.push_str("powf"),
            Piece::Num(v) => s.push_str(&format_num(v)),
            Piece::Int(n) => s.push_str(&n.to_string()),
            Piece::Leaf(id) => match self.ar.op(id) {
                Op::Poison => s.push_str("<too large>"),
                _ => s.push_str(self.ar.sym_name(id).unwrap_or("?")),
            },
            Piece::StepIf => s.push_str("step("),
            Piece::StepTail => s.push(')'),
            Piece::Node { .. } | Piece::Power { .. } => {}
        }
    }
    fn full(&self) -> bool {
        self.out.len() >= DISPLAY_MAX_CHARS
    }
}

impl Arena {
    /// Readable infix text of `e` with minimal parentheses (`x - 2*y`, `1/sqrt(x)`, `x^-1` never
    /// appears). Reading it back (same precedences: `^` binds tighter than unary `-`, which binds
    /// tighter than `*` `/`) gives the same expression. Cut with `…` past
    /// [`DISPLAY_MAX_CHARS`].
    pub fn display(&self, e: Id) -> String {
        if e.index() >= self.nodes.len() {
            return "<foreign id>".to_owned();
        }
        let mut sink = Text {
            ar: self,
            out: String::new(),
        };
        if !print(self, e, Mode::Text, &|_| false, &mut sink) {
            sink.out.push('…');
        }
        sink.out
    }
}

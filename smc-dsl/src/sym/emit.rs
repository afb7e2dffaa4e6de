//! Lowering to Rust: a flat list of assignments in dependency order (SymPy's `CodeBlock`), then a
//! printer to `let` statements.
//!
//! The generated statements need no imports and build under `no_std`: math goes through the
//! runtime's trait in UFCS form, `<f32 as ::smc_runtime::Real>::sin(x)`, and `sat` through
//! `::smc_runtime::switching::sat(x, a)`. They are written to pass `clippy::all` and rustc's
//! warnings: minimal parentheses, no `x * 1.0` / `x + 0.0` (folded before), no `x * -1.0`
//! (printed as `-x`), literals with the shortest digits that round-trip in the target type, and
//! literals that clippy would take for an approximate π, e, √2 … written as the exact constant
//! when they are one and by their bit pattern when they are not.

use super::arena::Arena;
use super::hash::FxMap;
use super::layout::{print, Callee, Mode, Piece, Sink};
use super::node::{Id, Op};
use super::SymError;
use proc_macro2::{Delimiter, Group, Ident, Literal, Punct, Spacing, Span, TokenStream, TokenTree};
use quote::quote;

/// Floating-point type of the generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scalar {
    /// `f32`.
    F32,
    /// `f64`.
    F64,
}

/// Assignments in dependency order: every temporary is defined before its first use.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Block {
    /// Temporaries (`t0`, `t1`, … by default): shared subexpressions, computed once.
    pub assigns: Vec<(String, Id)>,
    /// The requested outputs, in the order given.
    pub outputs: Vec<(String, Id)>,
    /// `(sin a, cos a)` pairs of one argument, both temporaries: printed as one
    /// `Real::sin_cos(a)` (one argument reduction instead of two, bit-identical results).
    pub sin_cos: Vec<(Id, Id)>,
}

/// Inline expressions deeper than this get a temporary, so that neither the printer's output nor
/// rustc meets pathological nesting.
pub const MAX_INLINE_DEPTH: u32 = 32;

/// [`lower_with_prefix`] with temporaries named `__t0`, `__t1`, …: the `__` prefix is reserved
/// in the DSL, so a temporary can never shadow a user's state or parameter of the same name.
pub fn lower(arena: &Arena, outputs: &[(String, Id)]) -> Block {
    lower_with_prefix(arena, outputs, "__t")
}

/// Lowers `outputs` to a [`Block`]. A node gets a temporary (named `prefix` + number) when it is
/// non-trivial (not a constant or symbol) and used at least twice (as a child or an output), when
/// it is the base of a square or cube (printed `x * x`), when it is a `step` (printed as an
/// `if`), when it is the sine or cosine of an argument whose cosine or sine the block also needs
/// (the pair is computed by one `sin_cos`), or when its inline depth would exceed
/// [`MAX_INLINE_DEPTH`].
pub fn lower_with_prefix(arena: &Arena, outputs: &[(String, Id)], prefix: &str) -> Block {
    let roots: Vec<Id> = outputs
        .iter()
        .map(|o| o.1)
        .filter(|id| id.index() < arena.nodes.len())
        .collect();
    let order = arena.reachable(&roots);
    let mut uses: FxMap<Id, u32> = FxMap::default();
    for &r in &roots {
        *uses.entry(r).or_default() += 1;
    }
    for &id in &order {
        let node = arena.node(id);
        for &c in node.children() {
            *uses.entry(c).or_default() += 1;
        }
        if let Op::PowI(n) = node.op {
            if (-3..=3).contains(&n) && n.abs() >= 2 {
                *uses.entry(node.args[0]).or_default() += 1;
            }
        }
    }
    let sin_cos = sin_cos_pairs(arena, &order);
    let paired: Vec<Id> = sin_cos.iter().flat_map(|&(s, c)| [s, c]).collect();
    let mut depth: FxMap<Id, u32> = FxMap::default();
    let mut assigns = Vec::new();
    for &id in &order {
        let node = arena.node(id);
        let trivial = matches!(node.op, Op::Num(_) | Op::Sym(_) | Op::Poison);
        if trivial {
            depth.insert(id, 0);
            continue;
        }
        let d = 1 + node
            .children()
            .iter()
            .map(|c| depth.get(c).copied().unwrap_or(0))
            .max()
            .unwrap_or(0);
        let shared = uses.get(&id).copied().unwrap_or(0) >= 2;
        if shared || node.op == Op::Step || d >= MAX_INLINE_DEPTH || paired.contains(&id) {
            assigns.push((format!("{prefix}{}", assigns.len()), id));
            depth.insert(id, 0);
        } else {
            depth.insert(id, d);
        }
    }
    Block {
        assigns,
        outputs: outputs.to_vec(),
        sin_cos,
    }
}

/// The `(sin a, cos a)` node pairs among `order`, in the order of their sines.
fn sin_cos_pairs(arena: &Arena, order: &[Id]) -> Vec<(Id, Id)> {
    let mut cosines: FxMap<Id, Id> = FxMap::default();
    for &id in order {
        let node = arena.node(id);
        if node.op == Op::Cos {
            cosines.insert(node.args[0], id);
        }
    }
    order
        .iter()
        .filter_map(|&id| {
            let node = arena.node(id);
            (node.op == Op::Sin)
                .then(|| cosines.get(&node.args[0]).map(|&c| (id, c)))
                .flatten()
        })
        .collect()
}

/// Prints `block` as Rust statements `let t0: f32 = …; … let out: f32 = …;`.
///
/// `leaf` maps each symbol to a primary expression (`self.x1`, `x[0]`, `t`); a symbol it does not
/// know is reported as [`SymError::Unbound`]. Never panics: every problem (unbound symbols,
/// non-finite constants, names that are not identifiers, expressions past the size limit) is
/// collected into the error list.
pub fn to_tokens(
    arena: &Arena,
    block: &Block,
    scalar: Scalar,
    leaf: &dyn Fn(Id) -> Option<TokenStream>,
) -> Result<TokenStream, Vec<SymError>> {
    let mut errors = Vec::new();
    let temps: FxMap<Id, Ident> = block
        .assigns
        .iter()
        .filter_map(|(name, id)| match ident(name) {
            Some(i) => Some((*id, i)),
            None => {
                errors.push(SymError::BadName(name.clone()));
                None
            }
        })
        .collect();
    let ty = match scalar {
        Scalar::F32 => quote!(f32),
        Scalar::F64 => quote!(f64),
    };
    let mut out = TokenStream::new();
    let lines = block
        .assigns
        .iter()
        .map(|(n, id)| (n, *id, true))
        .chain(block.outputs.iter().map(|(n, id)| (n, *id, false)));
    for (name, id, is_temp) in lines {
        if id.index() >= arena.nodes.len() {
            errors.push(SymError::ForeignId(id.0));
            continue;
        }
        if is_temp {
            match sin_cos_line(arena, block, id, scalar, leaf, &temps, &mut errors) {
                Some(Some(line)) => {
                    out.extend(line);
                    continue;
                }
                // the second of a pair: defined by the first's line
                Some(None) => continue,
                None => {}
            }
        }
        let Some(name) = ident(name) else {
            if !is_temp {
                errors.push(SymError::BadName(name.clone()));
            }
            continue;
        };
        let mut sink = Tokens {
            arena,
            scalar,
            leaf,
            temps: &temps,
            stack: vec![TokenStream::new()],
            errors: &mut errors,
        };
        sink.expr(id, !is_temp && temps.contains_key(&id));
        let expr = sink.finish();
        out.extend(quote!(let #name: #ty = #expr;));
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        errors.dedup();
        Err(errors)
    }
}

/// The line of temporary `id` when it belongs to a sin/cos pair: `Some(Some(let (s, c) = …))`
/// at the pair's first temporary, `Some(None)` at its second, `None` outside a pair.
fn sin_cos_line(
    arena: &Arena,
    block: &Block,
    id: Id,
    scalar: Scalar,
    leaf: &dyn Fn(Id) -> Option<TokenStream>,
    temps: &FxMap<Id, Ident>,
    errors: &mut Vec<SymError>,
) -> Option<Option<TokenStream>> {
    let &(sin, cos) = block.sin_cos.iter().find(|p| p.0 == id || p.1 == id)?;
    let position = |x: Id| block.assigns.iter().position(|a| a.1 == x);
    let other = if id == sin { cos } else { sin };
    if position(other) < position(id) {
        return Some(None);
    }
    let (Some(s), Some(c)) = (temps.get(&sin), temps.get(&cos)) else {
        return Some(None);
    };
    let arg = arena.node(sin).args[0];
    let mut sink = Tokens {
        arena,
        scalar,
        leaf,
        temps,
        stack: vec![TokenStream::new()],
        errors,
    };
    sink.expr(arg, temps.contains_key(&arg));
    let ty = sink.ty();
    let arg = sink.finish();
    Some(Some(
        quote!(let (#s, #c): (#ty, #ty) = <#ty as ::smc_runtime::Real>::sin_cos(#arg);),
    ))
}

/// A Rust identifier for `name` (raw for keywords that allow it), or `None`.
fn ident(name: &str) -> Option<Ident> {
    if let Ok(i) = syn::parse_str::<Ident>(name) {
        return Some(i);
    }
    let valid = name
        .chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_alphanumeric() || c == '_');
    if !valid || matches!(name, "self" | "Self" | "super" | "crate" | "_") {
        return None;
    }
    syn::parse_str::<Ident>(&format!("r#{name}")).ok()
}

struct Tokens<'a> {
    arena: &'a Arena,
    scalar: Scalar,
    leaf: &'a dyn Fn(Id) -> Option<TokenStream>,
    temps: &'a FxMap<Id, Ident>,
    /// Open parenthesis groups; the bottom one is the expression.
    stack: Vec<TokenStream>,
    errors: &'a mut Vec<SymError>,
}

impl Tokens<'_> {
    fn push(&mut self, t: impl Into<TokenTree>) {
        if let Some(top) = self.stack.last_mut() {
            top.extend([t.into()]);
        }
    }

    fn extend(&mut self, ts: TokenStream) {
        if let Some(top) = self.stack.last_mut() {
            top.extend(ts);
        }
    }

    fn punct(&mut self, c: char) {
        self.push(Punct::new(c, Spacing::Alone));
    }

    /// Print node `id`: by its temporary's name when `by_name`, else as an expression whose
    /// temporaries appear by name.
    fn expr(&mut self, id: Id, by_name: bool) {
        if by_name {
            self.piece(Piece::Leaf(id));
        } else {
            let temps = self.temps;
            let _complete = print(
                self.arena,
                id,
                Mode::Rust,
                &|x| temps.contains_key(&x),
                self,
            );
        }
    }

    fn finish(mut self) -> TokenStream {
        while self.stack.len() > 1 {
            let inner = self.stack.pop().unwrap_or_default();
            self.push(Group::new(Delimiter::Parenthesis, inner));
        }
        self.stack.pop().unwrap_or_default()
    }

    fn ty(&self) -> TokenStream {
        match self.scalar {
            Scalar::F32 => quote!(f32),
            Scalar::F64 => quote!(f64),
        }
    }

    fn number(&mut self, v: f64) {
        match literal(v, self.scalar) {
            Ok(ts) => self.extend(ts),
            Err(e) => {
                self.errors.push(e);
                self.extend(quote!(0.0));
            }
        }
    }
}

impl Sink for Tokens<'_> {
    fn piece(&mut self, p: Piece) {
        let ty = self.ty();
        match p {
            Piece::Plus => self.punct('+'),
            Piece::Minus | Piece::UMinus => self.punct('-'),
            Piece::Times => self.punct('*'),
            Piece::Over => self.punct('/'),
            Piece::Caret => self.punct('^'),
            Piece::Comma => self.punct(','),
            Piece::Open => self.stack.push(TokenStream::new()),
            Piece::Close => {
                if self.stack.len() > 1 {
                    let inner = self.stack.pop().unwrap_or_default();
                    self.push(Group::new(Delimiter::Parenthesis, inner));
                }
            }
            Piece::Call(c) => {
                let path = match c {
                    Callee::Sqrt => quote!(<#ty as ::smc_runtime::Real>::sqrt),
                    Callee::Powi => quote!(<#ty as ::smc_runtime::Real>::powi),
                    Callee::Powf => quote!(<#ty as ::smc_runtime::Real>::powf),
                    Callee::Op(Op::Sat) => quote!(::smc_runtime::switching::sat),
                    Callee::Op(op) => match real_method(op) {
                        Some(m) => {
                            let m = Ident::new(m, Span::call_site());
                            quote!(<#ty as ::smc_runtime::Real>::#m)
                        }
                        None => {
                            self.errors.push(SymError::NonFinite(format!("{op:?}")));
                            quote!(unsupported)
                        }
                    },
                };
                self.extend(path);
            }
            Piece::Num(v) => self.number(v),
            Piece::Int(n) => {
                if n < 0 {
                    self.punct('-');
                }
                self.push(Literal::i32_unsuffixed(n.saturating_abs()));
            }
            Piece::Leaf(id) => {
                if let Some(t) = self.temps.get(&id) {
                    let t = t.clone();
                    self.push(t);
                } else if self.arena.is_poison(id) {
                    self.errors.push(self.arena.size_error());
                } else {
                    match (self.leaf)(id) {
                        Some(ts) => self.extend(ts),
                        None => {
                            let name = self.arena.sym_name(id).unwrap_or("?").to_owned();
                            self.errors.push(SymError::Unbound(name));
                        }
                    }
                }
            }
            Piece::StepIf => {
                self.extend(quote!(if));
                self.stack.push(TokenStream::new());
            }
            Piece::StepTail => {
                let cond = if self.stack.len() > 1 {
                    self.stack.pop().unwrap_or_default()
                } else {
                    TokenStream::new()
                };
                self.extend(cond);
                let zero = literal(0.0, self.scalar).unwrap_or_default();
                let one = literal(1.0, self.scalar).unwrap_or_default();
                self.extend(quote!(> #zero { #one } else { #zero }));
            }
            Piece::Node { .. } | Piece::Power { .. } => {}
        }
    }
}

/// The `Real` method for a function-like operator.
fn real_method(op: Op) -> Option<&'static str> {
    Some(match op {
        Op::Abs => "abs",
        Op::Sign => "signum",
        Op::Sin => "sin",
        Op::Cos => "cos",
        Op::Tan => "tan",
        Op::Exp => "exp",
        Op::Ln => "ln",
        Op::Min => "min",
        Op::Max => "max",
        _ => return None,
    })
}

/// Constants clippy's `approx_constant` lint knows: `(value, name, digits it needs)`.
const KNOWN: [(f64, &str, usize); 19] = [
    (std::f64::consts::E, "E", 4),
    (std::f64::consts::FRAC_1_PI, "FRAC_1_PI", 4),
    (std::f64::consts::FRAC_1_SQRT_2, "FRAC_1_SQRT_2", 5),
    (std::f64::consts::FRAC_2_PI, "FRAC_2_PI", 5),
    (std::f64::consts::FRAC_2_SQRT_PI, "FRAC_2_SQRT_PI", 5),
    (std::f64::consts::FRAC_PI_2, "FRAC_PI_2", 5),
    (std::f64::consts::FRAC_PI_3, "FRAC_PI_3", 5),
    (std::f64::consts::FRAC_PI_4, "FRAC_PI_4", 5),
    (std::f64::consts::FRAC_PI_6, "FRAC_PI_6", 5),
    (std::f64::consts::FRAC_PI_8, "FRAC_PI_8", 5),
    (std::f64::consts::LN_10, "LN_10", 5),
    (std::f64::consts::LN_2, "LN_2", 5),
    (std::f64::consts::LOG10_E, "LOG10_E", 5),
    (std::f64::consts::LOG2_E, "LOG2_E", 5),
    (std::f64::consts::LOG2_10, "LOG2_10", 5),
    (std::f64::consts::LOG10_2, "LOG10_2", 5),
    (std::f64::consts::PI, "PI", 3),
    (std::f64::consts::SQRT_2, "SQRT_2", 5),
    (std::f64::consts::TAU, "TAU", 3),
];

/// Whether clippy's `approx_constant` would flag the literal text `s` as an approximation of
/// `c` (the same test clippy applies, with one digit of margin).
fn looks_like(c: f64, s: &str, digits: usize) -> bool {
    if s.len() < digits {
        return false;
    }
    if c.to_string().starts_with(s) {
        return true;
    }
    s.len() >= 2 && format!("{c:.*}", s.len() - 2) == s
}

/// The digits of `v` in the target type: shortest round-trip text, without suffix.
fn digits(v: f64, scalar: Scalar) -> String {
    let s = match scalar {
        Scalar::F32 => format!("{:?}", v as f32),
        Scalar::F64 => format!("{v:?}"),
    };
    // `{:?}` prints `1e-7`, `1e20`, `0.5`, `2.0`: all valid Rust float literals.
    s
}

/// `1_078_530_000_u32`: digits grouped by three (clippy's `unreadable_literal`) and suffixed.
fn grouped(v: u64, suffix: &str) -> String {
    let d = v.to_string();
    let head = d.len() % 3;
    let mut groups: Vec<&str> = Vec::new();
    if head > 0 {
        groups.push(&d[..head]);
    }
    groups.extend(
        d.as_bytes()[head..]
            .chunks(3)
            .filter_map(|c| std::str::from_utf8(c).ok()),
    );
    format!("{}_{suffix}", groups.join("_"))
}

/// Whether the shortest text of |v| in `scalar` would trip clippy's `approx_constant` (callers
/// that print their own literals route such values through [`literal`]).
pub fn looks_like_known_constant(v: f64, scalar: Scalar) -> bool {
    let a = match scalar {
        Scalar::F32 => f64::from(v as f32).abs(),
        Scalar::F64 => v.abs(),
    };
    let text = digits(a, scalar);
    KNOWN.iter().any(|k| looks_like(k.0, &text, k.2))
}

/// A typed literal for `v` (`-1.5_f32` as `-` + literal); an error for non-finite values.
pub fn literal(v: f64, scalar: Scalar) -> Result<TokenStream, SymError> {
    let in_type = match scalar {
        Scalar::F32 => f64::from(v as f32),
        Scalar::F64 => v,
    };
    if !in_type.is_finite() {
        return Err(SymError::NonFinite(format!("{v}")));
    }
    let (ty, suffix) = match scalar {
        Scalar::F32 => (quote!(f32), "f32"),
        Scalar::F64 => (quote!(f64), "f64"),
    };
    let mut out = TokenStream::new();
    let a = in_type.abs();
    if in_type < 0.0 {
        out.extend(quote!(-));
    }
    let text = digits(a, scalar);
    if let Some(&(c, name, _)) = KNOWN.iter().find(|k| looks_like(k.0, &text, k.2)) {
        let exact = match scalar {
            Scalar::F32 => (c as f32) == (a as f32),
            Scalar::F64 => c == a,
        };
        let name = Ident::new(name, Span::call_site());
        if exact {
            out.extend(quote!(::core::#ty::consts::#name));
        } else {
            // Not the constant: spell the exact value without a decimal literal.
            let (bits, int) = match scalar {
                Scalar::F32 => (u64::from((a as f32).to_bits()), "u32"),
                Scalar::F64 => (a.to_bits(), "u64"),
            };
            let bits: Literal = grouped(bits, int)
                .parse()
                .map_err(|_| SymError::NonFinite(text.clone()))?;
            out.extend(quote!(#ty::from_bits(#bits)));
        }
        return Ok(out);
    }
    let lit = format!("{text}_{suffix}");
    match lit.parse::<Literal>() {
        Ok(l) => out.extend([TokenTree::Literal(l)]),
        Err(_) => return Err(SymError::NonFinite(text)),
    }
    Ok(out)
}

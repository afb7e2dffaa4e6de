//! The expression parser: a Pratt parser over Rust tokens.
//!
//! Rust's own expression grammar does not fit control formulas (`^` is XOR with the wrong
//! precedence, `|x|` would be a closure), so expressions are parsed here with the usual
//! mathematical precedence: `+ -` < `* /` < unary `-` < `^` (right associative) < postfix `%`.
//! Nesting depth is limited so hostile input cannot overflow the stack.

use super::ast::{BinOp, Expr, ExprKind};
use crate::diag::SpanRange;
use proc_macro2::{Delimiter, Spacing};
use syn::ext::IdentExt;
use syn::parse::ParseStream;
use syn::{Ident, Token};

/// Deepest nesting of parentheses, calls and operators accepted.
pub const MAX_DEPTH: usize = 200;

/// Parse one expression.
pub fn parse_expr(input: ParseStream) -> syn::Result<Expr> {
    parse_bp(input, 0, 0, false).map(|(e, _)| e)
}

/// Parse the nominal value of a parameter declaration: an expression that ends before a `+`
/// directly followed by a `-`, however the two are spaced (`3 +- 50%`, `3 + - 50 %`: a
/// `macro_rules!` wrapper that forwards the body as `$($t:tt)*` re-spaces `+-` to `+ -`).
///
/// Why this is not ambiguous: only the top level of a parameter value reads `+ -` as the
/// tolerance; a sum with a negated term is written `a - b`, or `(a + -b)` (parentheses,
/// calls, lists and `|…|` parse as ordinary expressions), and every other entry (plant,
/// surface, bounds, options) keeps `a + -b` as a sum.
pub fn parse_param_value(input: ParseStream) -> syn::Result<Expr> {
    parse_bp(input, 0, 0, true).map(|(e, _)| e)
}

fn too_deep(input: ParseStream) -> syn::Error {
    input.error(format!(
        "expression nested more than {MAX_DEPTH} levels deep (a chain of operators counts one level per operator); \
         simplify it or split it into several entries"
    ))
}

/// Whether the next tokens are the tolerance operator of a parameter value: `+` then `-`, with
/// or without space between them (see [`parse_param_value`]).
pub fn peek_tolerance(input: ParseStream) -> bool {
    let c = input.cursor();
    if let Some((p, rest)) = c.punct() {
        if p.as_char() == '+' {
            if let Some((q, _)) = rest.punct() {
                return q.as_char() == '-';
            }
        }
    }
    false
}

/// Whether the next tokens are `+-` written without a space (never a binary operator).
pub fn peek_plus_minus(input: ParseStream) -> bool {
    let c = input.cursor();
    if let Some((p, rest)) = c.punct() {
        if p.as_char() == '+' && p.spacing() == Spacing::Joint {
            if let Some((q, _)) = rest.punct() {
                return q.as_char() == '-';
            }
        }
    }
    false
}

fn peek_binop(input: ParseStream, tol: bool) -> Option<(BinOp, u8, u8)> {
    if peek_plus_minus(input) || (tol && peek_tolerance(input)) {
        return None;
    }
    // (operator, left binding power, right binding power)
    if input.peek(Token![+]) && !input.peek(Token![+=]) {
        Some((BinOp::Add, 1, 2))
    } else if input.peek(Token![-]) && !input.peek(Token![->]) && !input.peek(Token![-=]) {
        Some((BinOp::Sub, 1, 2))
    } else if input.peek(Token![*]) && !input.peek(Token![*=]) {
        Some((BinOp::Mul, 3, 4))
    } else if input.peek(Token![/]) && !input.peek(Token![/=]) {
        Some((BinOp::Div, 3, 4))
    } else if input.peek(Token![^]) && !input.peek(Token![^=]) {
        Some((BinOp::Pow, 8, 7))
    } else {
        None
    }
}

const UNARY_BP: u8 = 5;

/// Parse with binding power `min_bp` at recursion `depth`; returns the expression and the height
/// of its tree. The height, not only the recursion depth, is limited: a long left-associative chain
/// `a + b + c + …` is a deep tree although it is parsed by a loop, and the passes after parsing
/// (lowering, `Drop`) walk the tree recursively.
/// `tol`: stop before a `+ -` tolerance (the top level of a parameter value).
fn parse_bp(input: ParseStream, min_bp: u8, depth: usize, tol: bool) -> syn::Result<(Expr, usize)> {
    if depth > MAX_DEPTH {
        return Err(too_deep(input));
    }
    let (mut lhs, mut height) = parse_prefix(input, depth, tol)?;
    loop {
        if height > MAX_DEPTH {
            return Err(too_deep(input));
        }
        if input.peek(Token![%]) {
            let p: Token![%] = input.parse()?;
            let span = lhs.span.to(SpanRange::single(p.span));
            lhs = Expr {
                kind: ExprKind::Percent(Box::new(lhs)),
                span,
            };
            height += 1;
            continue;
        }
        let Some((op, lbp, rbp)) = peek_binop(input, tol) else {
            break;
        };
        if lbp < min_bp {
            break;
        }
        // consume the operator token
        let _: proc_macro2::Punct = input.parse()?;
        let (rhs, h_rhs) = parse_bp(input, rbp, depth + 1, tol)?;
        let span = lhs.span.to(rhs.span);
        lhs = Expr {
            kind: ExprKind::Binary(op, Box::new(lhs), Box::new(rhs)),
            span,
        };
        height = height.max(h_rhs) + 1;
    }
    Ok((lhs, height))
}

fn parse_prefix(input: ParseStream, depth: usize, tol: bool) -> syn::Result<(Expr, usize)> {
    if depth > MAX_DEPTH {
        return Err(too_deep(input));
    }
    if input.peek(Token![-]) {
        let m: Token![-] = input.parse()?;
        let (inner, h) = parse_bp(input, UNARY_BP, depth + 1, tol)?;
        let span = SpanRange::single(m.span).to(inner.span);
        return Ok((
            Expr {
                kind: ExprKind::Neg(Box::new(inner)),
                span,
            },
            h + 1,
        ));
    }
    if input.peek(Token![+]) {
        let _: Token![+] = input.parse()?;
        return parse_bp(input, UNARY_BP, depth + 1, tol);
    }
    if input.peek(Token![|]) {
        let open: Token![|] = input.parse()?;
        let (inner, h) = parse_bp(input, 0, depth + 1, false)?;
        if !input.peek(Token![|]) {
            return Err(input.error("expected the closing `|` of an absolute value `|x|`"));
        }
        let close: Token![|] = input.parse()?;
        let span = SpanRange {
            start: open.span,
            end: close.span,
        };
        return Ok((
            Expr {
                kind: ExprKind::Abs(Box::new(inner)),
                span,
            },
            h + 1,
        ));
    }
    if input.peek(syn::LitInt) || input.peek(syn::LitFloat) {
        return parse_number(input).map(|e| (e, 1));
    }
    if input.peek(syn::token::Paren) {
        let content;
        let paren = syn::parenthesized!(content in input);
        let (inner, h) = parse_bp(&content, 0, depth + 1, false)?;
        expect_end(&content, "a closing `)`")?;
        let span = SpanRange {
            start: paren.span.open(),
            end: paren.span.close(),
        };
        return Ok((Expr { span, ..inner }, h));
    }
    if input.peek(syn::token::Bracket) {
        let content;
        let br = syn::bracketed!(content in input);
        let mut items = Vec::new();
        let mut h = 0;
        while !content.is_empty() {
            let (item, hi) = parse_bp(&content, 0, depth + 1, false)?;
            items.push(item);
            h = h.max(hi);
            if content.is_empty() {
                break;
            }
            let _: Token![,] = content.parse()?;
        }
        let span = SpanRange {
            start: br.span.open(),
            end: br.span.close(),
        };
        return Ok((
            Expr {
                kind: ExprKind::List(items),
                span,
            },
            h + 1,
        ));
    }
    if input.peek(Ident::peek_any) {
        let name = Ident::parse_any(input)?.unraw();
        if input.peek(syn::token::Paren) {
            let content;
            let paren = syn::parenthesized!(content in input);
            let mut args = Vec::new();
            let mut h = 0;
            while !content.is_empty() {
                let (arg, ha) = parse_bp(&content, 0, depth + 1, false)?;
                args.push(arg);
                h = h.max(ha);
                if content.is_empty() {
                    break;
                }
                let _: Token![,] = content.parse()?;
            }
            let span = SpanRange {
                start: name.span(),
                end: paren.span.close(),
            };
            return Ok((
                Expr {
                    kind: ExprKind::Call(name, args),
                    span,
                },
                h + 1,
            ));
        }
        let span = SpanRange::single(name.span());
        return Ok((
            Expr {
                kind: ExprKind::Var(name),
                span,
            },
            1,
        ));
    }
    if let Some((tt, _)) = input.cursor().token_tree() {
        if let proc_macro2::TokenTree::Group(g) = &tt {
            if g.delimiter() == Delimiter::Brace {
                return Err(syn::Error::new(
                    g.span(),
                    "braces `{ }` are not an expression; use parentheses `( )` to group",
                ));
            }
        }
        return Err(syn::Error::new(
            tt.span(),
            format!(
                "expected an expression (a number, a name, `f(x)`, `(…)` or `|x|`), found `{tt}`"
            ),
        ));
    }
    Err(input.error("expected an expression, found the end of the input"))
}

fn parse_number(input: ParseStream) -> syn::Result<Expr> {
    let (text, suffix, span) = if input.peek(syn::LitInt) {
        let l: syn::LitInt = input.parse()?;
        (
            l.base10_digits().to_string(),
            l.suffix().to_string(),
            l.span(),
        )
    } else {
        let l: syn::LitFloat = input.parse()?;
        (
            l.base10_digits().to_string(),
            l.suffix().to_string(),
            l.span(),
        )
    };
    if !suffix.is_empty() {
        return Err(syn::Error::new(
            span,
            format!("numeric literal with suffix `{suffix}`; write the plain number (the scalar type is chosen by `scalar:`)"),
        ));
    }
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Expr {
            kind: ExprKind::Num(v),
            span: SpanRange::single(span),
        }),
        _ => Err(syn::Error::new(
            span,
            format!("number `{text}` is not a finite f64; use a value below 1.8e308"),
        )),
    }
}

/// Require that a stream is exhausted.
pub fn expect_end(input: ParseStream, what: &str) -> syn::Result<()> {
    if input.is_empty() {
        Ok(())
    } else {
        Err(input.error(format!("unexpected tokens; expected {what}")))
    }
}

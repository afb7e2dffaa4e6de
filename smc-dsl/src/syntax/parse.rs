//! The description parser: `key: value` entries, each parsed on its own so that one mistake does not
//! hide the others (all errors are collected).

use super::ast::*;
use super::expr::{expect_end, parse_expr, parse_param_value, peek_tolerance};
use crate::diag::{Diagnostics, SpanRange};
use proc_macro2::{TokenStream, TokenTree};
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream, Parser};
use syn::{Ident, Token};

/// The top-level keys the grammar knows, in the order the grammar document lists them.
pub const KEYS: &[&str] = &[
    "name",
    "scalar",
    "sample_time",
    "states",
    "input",
    "plant",
    "params",
    "reference",
    "uncertainty",
    "surface",
    "scheme",
    "simulate",
    "domain",
    "robot",
    "unmodelled",
];

/// Parse a whole description from tokens. Every entry is parsed independently and all errors
/// are returned together.
pub fn parse_description(tokens: TokenStream) -> syn::Result<Description> {
    check_nesting(&tokens)?;
    let mut diags = Diagnostics::new();
    let (docs, rest) = split_docs(tokens, &mut diags);
    let mut entries = Vec::new();
    let mut whole = None::<SpanRange>;
    for chunk in split_top_level(rest) {
        let Some(first) = chunk.clone().into_iter().next() else {
            continue;
        };
        let last = chunk
            .clone()
            .into_iter()
            .last()
            .unwrap_or_else(|| first.clone());
        let span = SpanRange {
            start: first.span(),
            end: last.span(),
        };
        whole = Some(whole.map_or(span, |w| w.to(span)));
        match parse_entry.parse2(chunk) {
            Ok(e) => entries.push(e),
            Err(e) => diags.push(e),
        }
    }
    diags.finish()?;
    Ok(Description {
        docs,
        entries,
        span: whole.unwrap_or_default(),
    })
}

/// Deepest nesting of `( )`, `[ ]`, `{ }` groups accepted in a description.
pub const MAX_GROUP_DEPTH: usize = 2 * super::expr::MAX_DEPTH;

/// Reject absurdly nested groups before any recursive pass (syn's token buffer, the option parser)
/// sees them, so hostile input cannot overflow the stack. Walks the tree with an explicit stack.
fn check_nesting(tokens: &TokenStream) -> syn::Result<()> {
    let mut stack = vec![tokens.clone().into_iter()];
    while let Some(top) = stack.last_mut() {
        match top.next() {
            Some(TokenTree::Group(g)) => {
                if stack.len() > MAX_GROUP_DEPTH {
                    return Err(syn::Error::new(
                        g.span_open(),
                        format!("brackets nested more than {MAX_GROUP_DEPTH} levels deep; a description is a flat list of entries with short expressions"),
                    ));
                }
                stack.push(g.stream().into_iter());
            }
            Some(_) => {}
            None => {
                stack.pop();
            }
        }
    }
    Ok(())
}

/// Split off leading `#[doc = "…"]` attributes (`///` comments). Read token by token, never
/// through `syn::Attribute`: that parses an attribute's value as a Rust expression, and syn's
/// expression parser recurses without a limit (`#[a = || || || …]` overflowed the stack; found by
/// the `parse` fuzz target).
fn split_docs(tokens: TokenStream, diags: &mut Diagnostics) -> (Vec<String>, TokenStream) {
    let mut docs = Vec::new();
    let mut it = tokens.into_iter().peekable();
    let mut head = Vec::new();
    while let Some(TokenTree::Punct(p)) = it.peek() {
        if p.as_char() != '#' {
            break;
        }
        let hash = it.next();
        match it.next() {
            Some(TokenTree::Group(g)) if g.delimiter() == proc_macro2::Delimiter::Bracket => {
                match doc_text(g.stream()) {
                    Some(s) => docs.push(s),
                    None => {
                        let attr: TokenStream =
                            hash.into_iter().chain([TokenTree::Group(g)]).collect();
                        diags.push(syn::Error::new_spanned(
                            attr,
                            "only doc comments (`/// …`) may precede the entries of a controller",
                        ));
                    }
                }
            }
            // not an attribute: the entries' parser reports it
            other => {
                head.extend(hash);
                head.extend(other);
                break;
            }
        }
    }
    (docs, head.into_iter().chain(it).collect())
}

/// The text of `doc = "…"` (the inside of a doc attribute's brackets), or `None`. Invisible
/// groups (what `macro_rules!` wraps a forwarded `$meta` or `$lit` in) are looked through.
fn doc_text(inside: TokenStream) -> Option<String> {
    let mut tokens: Vec<TokenTree> = Vec::new();
    let mut todo: Vec<TokenTree> = inside.into_iter().collect();
    todo.reverse();
    while let Some(t) = todo.pop() {
        match t {
            TokenTree::Group(g) if g.delimiter() == proc_macro2::Delimiter::None => {
                // the doc attribute has three tokens: a deeper invisible nesting is not one
                if tokens.len() + todo.len() > 8 {
                    return None;
                }
                todo.extend(g.stream().into_iter().collect::<Vec<_>>().into_iter().rev());
            }
            t => tokens.push(t),
        }
    }
    let [TokenTree::Ident(name), TokenTree::Punct(eq), TokenTree::Literal(lit)] = tokens.as_slice()
    else {
        return None;
    };
    if name != "doc" || eq.as_char() != '=' {
        return None;
    }
    let s: syn::LitStr = syn::parse2(TokenTree::Literal(lit.clone()).into()).ok()?;
    Some(s.value().trim().to_string())
}

/// Split a token stream at top-level commas.
fn split_top_level(tokens: TokenStream) -> Vec<TokenStream> {
    let mut out = Vec::new();
    let mut cur = Vec::<TokenTree>::new();
    for tt in tokens {
        match &tt {
            TokenTree::Punct(p) if p.as_char() == ',' => {
                out.push(cur.drain(..).collect());
            }
            _ => cur.push(tt),
        }
    }
    if !cur.is_empty() {
        out.push(cur.into_iter().collect());
    }
    out
}

fn parse_entry(input: ParseStream) -> syn::Result<Entry> {
    let key = Ident::parse_any(input)?.unraw();
    if !input.peek(Token![:]) || input.peek(Token![::]) {
        return Err(syn::Error::new(
            key.span(),
            format!("expected `{key}: …`; every entry is written `key: value`"),
        ));
    }
    let _: Token![:] = input.parse()?;
    let k = key.to_string();
    let item = match k.as_str() {
        "name" => Item::Name(input.parse()?),
        "scalar" => Item::Scalar(Ident::parse_any(input)?.unraw()),
        "sample_time" => Item::SampleTime(parse_expr(input)?),
        "states" => Item::States(parse_ident_list(input)?),
        "input" | "inputs" => {
            if input.peek(syn::token::Bracket) {
                Item::Input(parse_ident_list(input)?)
            } else {
                Item::Input(vec![input.parse()?])
            }
        }
        "plant" => Item::Plant(parse_braced(input, parse_equation)?),
        "params" => Item::Params(parse_braced(input, parse_param)?),
        "domain" => Item::Domain(parse_braced(input, parse_param)?),
        "reference" => Item::Reference(parse_reference(input)?),
        "uncertainty" => Item::Uncertainty(parse_braced(input, parse_bound)?),
        "surface" => Item::Surface(parse_surface(input)?),
        "scheme" => {
            let name = Ident::parse_any(input)?.unraw();
            let opts = if input.peek(syn::token::Brace) {
                parse_braced(input, parse_opt)?
            } else {
                Vec::new()
            };
            Item::Scheme(name, opts)
        }
        "simulate" => Item::Simulate(parse_braced(input, parse_opt)?),
        "robot" => Item::Robot(parse_opt_value(input)?),
        "unmodelled" => Item::Unmodelled(parse_opt_value(input)?),
        _ => {
            return Err(syn::Error::new(
                key.span(),
                format!("unknown entry `{k}`; expected one of: {}", KEYS.join(", ")),
            ))
        }
    };
    expect_end(input, &format!("a `,` after the `{k}` entry"))?;
    let span = SpanRange::single(key.span());
    Ok(Entry { key, item, span })
}

fn parse_ident_list(input: ParseStream) -> syn::Result<Vec<Ident>> {
    let content;
    syn::bracketed!(content in input);
    let list = content.parse_terminated(Ident::parse, Token![,])?;
    // `r#x1` is the name `x1` (see `ir::names`): the AST keeps the unraw form only.
    Ok(list.into_iter().map(|i| i.unraw()).collect())
}

/// Parse `{ item, item, … }` with `item` parsed by `f`.
fn parse_braced<T>(
    input: ParseStream,
    f: fn(ParseStream) -> syn::Result<T>,
) -> syn::Result<Vec<T>> {
    let content;
    syn::braced!(content in input);
    let mut out = Vec::new();
    while !content.is_empty() {
        out.push(f(&content)?);
        if content.is_empty() {
            break;
        }
        let _: Token![,] = content.parse()?;
    }
    Ok(out)
}

fn parse_equation(input: ParseStream) -> syn::Result<Equation> {
    let head = Ident::parse_any(input)?.unraw();
    let (is_derivative, name) = if head == "dot" && input.peek(syn::token::Paren) {
        let content;
        syn::parenthesized!(content in input);
        let n = Ident::parse_any(&content)?.unraw();
        expect_end(&content, "one name inside `dot(…)`")?;
        (true, n)
    } else {
        (false, head.clone())
    };
    if !input.peek(Token![=]) || input.peek(Token![==]) {
        return Err(input.error(format!(
            "expected `=` after `{}`; write `dot(x) = …` or `name = …`",
            head
        )));
    }
    let _: Token![=] = input.parse()?;
    let rhs = parse_expr(input)?;
    let span = SpanRange::single(head.span()).to(rhs.span);
    Ok(Equation {
        is_derivative,
        name,
        rhs,
        span,
    })
}

fn parse_interval(input: ParseStream) -> syn::Result<(Expr, Expr)> {
    let content;
    syn::bracketed!(content in input);
    let lo = parse_expr(&content)?;
    let _: Token![,] = content
        .parse()
        .map_err(|e| syn::Error::new(e.span(), "an interval is written `[lo, hi]`"))?;
    let hi = parse_expr(&content)?;
    expect_end(&content, "`]` after `[lo, hi`")?;
    Ok((lo, hi))
}

fn parse_param(input: ParseStream) -> syn::Result<ParamDecl> {
    let name = Ident::parse_any(input)?.unraw();
    let mut nominal = None;
    let mut interval = None;
    let mut tolerance = None;
    if input.peek(Token![=]) {
        let _: Token![=] = input.parse()?;
        nominal = Some(parse_param_value(input)?);
    }
    if peek_tolerance(input) {
        let _: Token![+] = input.parse()?;
        let _: Token![-] = input.parse()?;
        tolerance = Some(parse_expr(input)?);
    }
    if input.peek(Token![in]) {
        let _: Token![in] = input.parse()?;
        interval = Some(parse_interval(input)?);
    }
    if nominal.is_none() && interval.is_none() {
        return Err(syn::Error::new(
            name.span(),
            format!("parameter `{name}` has no value; write `{name} = value`, `{name} in [lo, hi]` or both"),
        ));
    }
    let mut span = SpanRange::single(name.span());
    if let Some(e) = &nominal {
        span = span.to(e.span);
    }
    Ok(ParamDecl {
        name,
        nominal,
        interval,
        tolerance,
        span,
    })
}

fn parse_bound(input: ParseStream) -> syn::Result<BoundDecl> {
    let open: Token![|] = input.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            "a bound is written `|eta| <= value` or `|dot(eta)| <= value`",
        )
    })?;
    let head = Ident::parse_any(input)?.unraw();
    let (derivative, name) = if head == "dot" && input.peek(syn::token::Paren) {
        let content;
        syn::parenthesized!(content in input);
        let n = Ident::parse_any(&content)?.unraw();
        expect_end(&content, "one name inside `dot(…)`")?;
        (true, n)
    } else {
        (false, head)
    };
    let _: Token![|] = input.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!(
                "expected the closing `|` of `|{name}|`; a bound is written `|{name}| <= value`"
            ),
        )
    })?;
    if !input.peek(Token![<=]) && !input.peek(Token![<]) {
        return Err(input.error("expected `<=` after `|…|`; a bound is written `|eta| <= value`"));
    }
    if input.peek(Token![<=]) {
        let _: Token![<=] = input.parse()?;
    } else {
        let _: Token![<] = input.parse()?;
    }
    let bound = parse_expr(input)?;
    let span = SpanRange::single(open.span).to(bound.span);
    Ok(BoundDecl {
        name,
        derivative,
        bound,
        span,
    })
}

fn parse_surface(input: ParseStream) -> syn::Result<SurfaceDecl> {
    let head = Ident::parse_any(input)?.unraw();
    if head == "hurwitz" {
        let e = parse_expr(input)?;
        return match e.kind {
            ExprKind::List(items) => Ok(SurfaceDecl::Hurwitz(items, e.span)),
            _ => Err(e
                .span
                .error("`hurwitz` takes the coefficient list `[c1, …, c_{n-1}]`")),
        };
    }
    if !input.peek(Token![=]) {
        return Err(syn::Error::new(
            head.span(),
            "expected `sigma = <expression in e1…en>` or `hurwitz [c1, …]`",
        ));
    }
    let _: Token![=] = input.parse()?;
    Ok(SurfaceDecl::Expr(parse_expr(input)?))
}

fn parse_reference(input: ParseStream) -> syn::Result<ReferenceDecl> {
    if input.peek(syn::token::Brace) {
        return Ok(ReferenceDecl::Explicit(parse_braced(
            input,
            parse_equation,
        )?));
    }
    let head = Ident::parse_any(input)?.unraw();
    if head != "model" {
        return Err(syn::Error::new(
            head.span(),
            "expected `{ x1 = f(t), … }` or `model { dot(x1d) = … } with { … }`",
        ));
    }
    let equations = parse_braced(input, parse_equation)?;
    let mut with = Vec::new();
    if input.peek(Ident::peek_any) {
        let w = Ident::parse_any(input)?.unraw();
        if w != "with" {
            return Err(syn::Error::new(
                w.span(),
                "expected `with { … }` after the reference model",
            ));
        }
        with = parse_braced(input, parse_with_item)?;
    }
    Ok(ReferenceDecl::Model { equations, with })
}

/// `name = value` or `x1d(0) = value` inside `with { … }`.
fn parse_with_item(input: ParseStream) -> syn::Result<Equation> {
    let name = Ident::parse_any(input)?.unraw();
    let mut is_derivative = false;
    if input.peek(syn::token::Paren) {
        // initial value `x(0) = …`: recorded with is_derivative = true as "state initial value"
        let content;
        syn::parenthesized!(content in input);
        let _: syn::LitInt = content.parse()?;
        is_derivative = true;
    }
    let _: Token![=] = input.parse()?;
    let rhs = parse_expr(input)?;
    let span = SpanRange::single(name.span()).to(rhs.span);
    Ok(Equation {
        is_derivative,
        name,
        rhs,
        span,
    })
}

fn parse_opt(input: ParseStream) -> syn::Result<Opt> {
    let key = Ident::parse_any(input)?.unraw();
    if !input.peek(Token![:]) {
        return Err(syn::Error::new(
            key.span(),
            format!("expected `{key}: value`"),
        ));
    }
    let _: Token![:] = input.parse()?;
    let value = parse_opt_value(input)?;
    let span = SpanRange::single(key.span());
    Ok(Opt { key, value, span })
}

/// The value of an option: `{ … }`, `name { … }` or an expression.
fn parse_opt_value(input: ParseStream) -> syn::Result<OptValue> {
    Ok(if input.peek(syn::token::Brace) {
        OptValue::Bare(parse_braced(input, parse_opt)?)
    } else if input.peek(Ident::peek_any) && input.peek2(syn::token::Brace) {
        let name = Ident::parse_any(input)?.unraw();
        OptValue::Block(name, parse_braced(input, parse_opt)?)
    } else {
        OptValue::Expr(parse_expr(input)?)
    })
}

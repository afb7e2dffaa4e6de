//! No input makes the compiler panic, hang or overflow the stack (SPEC §7, issue 2 quality bar).
//!
//! Random token streams, mutations of the chapter-6 descriptions and random bytes go through
//! `smc_dsl::compile` / `compile_str` / `expand` under `catch_unwind`; every failure must be a
//! non-empty message. Hostile shapes (deep nesting, huge numbers, long inputs, expression blow-up)
//! must be rejected quickly with an error naming the limit.

use proc_macro2::{TokenStream, TokenTree};
use proptest::prelude::*;
use smc_dsl::CodegenOptions;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// Compile `tokens` through the library and the macro entry; fail on a panic or an empty message.
fn no_panic_tokens(tokens: TokenStream) -> Result<(), String> {
    let t2 = tokens.clone();
    let r = catch_unwind(AssertUnwindSafe(|| {
        smc_dsl::compile(tokens, CodegenOptions::default())
    }))
    .map_err(|_| "smc_dsl::compile panicked".to_string())?;
    if let Err(e) = r {
        check_messages(&e)?;
    }
    let out = catch_unwind(AssertUnwindSafe(|| smc_dsl::expand(t2)))
        .map_err(|_| "smc_dsl::expand panicked".to_string())?;
    // the macro output must itself be valid Rust items (code, or compile_error! + stub)
    syn::parse2::<syn::File>(out).map_err(|e| format!("expand produced unparsable tokens: {e}"))?;
    Ok(())
}

/// Compile text; fail on a panic or an empty message.
fn no_panic_str(src: &str) -> Result<Option<syn::Error>, String> {
    let r = catch_unwind(AssertUnwindSafe(|| {
        smc_dsl::compile_str(src, CodegenOptions::default())
    }))
    .map_err(|_| "smc_dsl::compile_str panicked".to_string())?;
    match r {
        Ok(_) => Ok(None),
        Err(e) => {
            check_messages(&e)?;
            Ok(Some(e))
        }
    }
}

fn check_messages(e: &syn::Error) -> Result<(), String> {
    for m in e.clone() {
        if m.to_string().trim().is_empty() {
            return Err("an error with an empty message".into());
        }
    }
    Ok(())
}

fn messages(e: &syn::Error) -> String {
    e.clone()
        .into_iter()
        .map(|m| m.to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

// ---------------------------------------------------------------- random token streams

/// Words that steer random streams into the grammar's corners.
const WORDS: &[&str] = &[
    "name",
    "scalar",
    "sample_time",
    "states",
    "input",
    "inputs",
    "plant",
    "params",
    "reference",
    "uncertainty",
    "surface",
    "scheme",
    "simulate",
    "domain",
    "dot",
    "sigma",
    "hurwitz",
    "classic",
    "switching",
    "sign",
    "sat",
    "zinober",
    "new_fractional",
    "delta",
    "delta1",
    "alpha",
    "k",
    "eps",
    "x1",
    "x2",
    "x3",
    "u",
    "eta",
    "e1",
    "e2",
    "t",
    "pi",
    "in",
    "model",
    "with",
    "sin",
    "sqrt",
    "min",
    "deg",
    "f32",
    "f64",
    "x0",
    "t_end",
    "surge",
    "at",
    "Ctl",
    "self",
    "fn",
    "__x",
    "r#type",
    "q",
];
const PUNCTS: &[&str] = &[
    ":", ",", "=", "+", "-", "*", "/", "^", "|", "%", "<=", "<", "+-", "::", "==", "->", "!", "#",
    ";", ".", "&",
];
const LITS: &[&str] = &[
    "0", "1", "2", "10", "-1", "0.02", "1e-3", "1e400", "1f32", "0x10", "\"s\"", "'c'", "1.5e308",
];

fn atom() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(WORDS).prop_map(str::to_string),
        4 => prop::sample::select(PUNCTS).prop_map(str::to_string),
        2 => prop::sample::select(LITS).prop_map(str::to_string),
        1 => (0u32..1_000_000).prop_map(|n| format!("{}.{}", n / 1000, n % 1000)),
    ]
}

/// Nested, balanced groups of atoms.
fn token_text() -> impl Strategy<Value = String> {
    let leaf = prop::collection::vec(atom(), 0..12).prop_map(|v| v.join(" "));
    leaf.prop_recursive(4, 64, 6, |inner| {
        (prop::collection::vec(inner, 0..6), 0u8..4).prop_map(|(parts, d)| {
            let body = parts.join(" , ");
            match d {
                0 => format!("( {body} )"),
                1 => format!("[ {body} ]"),
                2 => format!("{{ {body} }}"),
                _ => body,
            }
        })
    })
}

// ---------------------------------------------------------------- mutations of valid input

/// A description flattened to atoms (groups become open/close markers) so tokens can be moved
/// across group boundaries; re-lexing rejects unbalanced results, which are skipped.
fn flatten(ts: TokenStream, out: &mut Vec<String>) {
    for tt in ts {
        match tt {
            TokenTree::Group(g) => {
                let (o, c) = match g.delimiter() {
                    proc_macro2::Delimiter::Parenthesis => ("(", ")"),
                    proc_macro2::Delimiter::Bracket => ("[", "]"),
                    proc_macro2::Delimiter::Brace => ("{", "}"),
                    proc_macro2::Delimiter::None => ("", ""),
                };
                out.push(o.to_string());
                flatten(g.stream(), out);
                out.push(c.to_string());
            }
            TokenTree::Punct(p) => {
                // keep `+-`, `<=` together as written
                let s = p.as_char().to_string();
                match (p.spacing(), out.last_mut()) {
                    (_, Some(last)) if last.ends_with('\u{0}') => {
                        last.pop();
                        last.push_str(&s);
                    }
                    _ => out.push(s),
                }
                if p.spacing() == proc_macro2::Spacing::Joint {
                    out.last_mut().expect("just pushed").push('\u{0}');
                }
            }
            other => out.push(other.to_string()),
        }
    }
}

fn source_atoms() -> Vec<Vec<String>> {
    smc_examples::ch6::SOURCES
        .iter()
        .map(|(_, src)| {
            let ts: TokenStream = src.parse().expect("the examples lex");
            let mut v = Vec::new();
            flatten(ts, &mut v);
            v.into_iter()
                .map(|s| s.trim_end_matches('\u{0}').to_string())
                .collect()
        })
        .collect()
}

#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Replace(usize, String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0usize..1000).prop_map(Mutation::Delete),
        (0usize..1000).prop_map(Mutation::Duplicate),
        (0usize..1000, 0usize..1000).prop_map(|(a, b)| Mutation::Swap(a, b)),
        (0usize..1000, atom()).prop_map(|(a, s)| Mutation::Replace(a, s)),
    ]
}

fn apply(atoms: &mut Vec<String>, m: &Mutation) {
    let n = atoms.len();
    if n == 0 {
        return;
    }
    match m {
        Mutation::Delete(i) => {
            atoms.remove(i % n);
        }
        Mutation::Duplicate(i) => {
            let a = atoms[i % n].clone();
            atoms.insert(i % n, a);
        }
        Mutation::Swap(i, j) => atoms.swap(i % n, j % n),
        Mutation::Replace(i, s) => atoms[i % n] = s.clone(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_token_streams_never_panic(text in token_text()) {
        if let Ok(ts) = text.parse::<TokenStream>() {
            prop_assert_eq!(no_panic_tokens(ts), Ok(()), "input: {}", text);
        }
    }

    #[test]
    fn random_entry_lists_never_panic(entries in prop::collection::vec(
        (prop::sample::select(WORDS), token_text()), 0..8)) {
        let text = entries.iter().map(|(k, v)| format!("{k}: {v}")).collect::<Vec<_>>().join(", ");
        if let Ok(ts) = text.parse::<TokenStream>() {
            prop_assert_eq!(no_panic_tokens(ts), Ok(()), "input: {}", text);
        }
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
        let text = String::from_utf8_lossy(&bytes);
        prop_assert!(no_panic_str(&text).is_ok(), "input: {:?}", text);
    }

    #[test]
    fn random_ascii_never_panic(text in "[ -~\n]{0,200}") {
        prop_assert!(no_panic_str(&text).is_ok(), "input: {:?}", text);
    }
}

proptest! {
    // each case is a full compile of a chapter-6 controller (the design and codegen run when the
    // mutation leaves it valid), so fewer cases
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_examples_never_panic(which in 0usize..12, muts in prop::collection::vec(mutation(), 1..5)) {
        let all = source_atoms();
        let mut atoms = all[which % all.len()].clone();
        for m in &muts {
            apply(&mut atoms, m);
        }
        let text = atoms.join(" ");
        if let Ok(ts) = text.parse::<TokenStream>() {
            prop_assert_eq!(no_panic_tokens(ts), Ok(()), "mutations {:?} of example {}: {}", muts, which, text);
        }
    }
}

// ---------------------------------------------------------------- hostile shapes

const BASE: &str = "name: Ctl, sample_time: 0.02, states: [x1, x2], input: u, \
    plant: { dot(x1) = x2, dot(x2) = u + eta }, uncertainty: { |eta| <= 10 }, \
    surface: sigma = e2 + 5*e1, scheme: classic { k: 10.1, switching: sat { alpha: 0.1 } }";

fn with_reference(expr: &str) -> String {
    format!("{BASE}, reference: {{ x1 = {expr} }}")
}

/// Compile on the test thread's ordinary stack and within a time budget; return the messages.
fn rejected_quickly(src: &str, budget: Duration) -> String {
    let start = Instant::now();
    let e = no_panic_str(src)
        .expect("no panic")
        .expect("the description must be rejected");
    let took = start.elapsed();
    assert!(took < budget, "took {took:?} (budget {budget:?})");
    messages(&e)
}

#[test]
fn the_base_description_compiles() {
    // the hostile inputs below are variations of this one; it must be valid on its own
    assert_eq!(
        no_panic_str(&with_reference("1 - sin(t)")).map(|e| e.map(|e| messages(&e))),
        Ok(None)
    );
}

#[test]
fn deep_parentheses_are_rejected() {
    for depth in [201, 1_000, 10_000, 100_000] {
        let e = format!("{}t{}", "(".repeat(depth), ")".repeat(depth));
        let msg = rejected_quickly(&with_reference(&e), Duration::from_secs(5));
        assert!(msg.contains("nested more than"), "depth {depth}: {msg}");
    }
}

#[test]
fn deep_option_blocks_are_rejected() {
    let src = format!(
        "{BASE}, simulate: {}1{}",
        "{ a: ".repeat(10_000),
        " }".repeat(10_000)
    );
    let msg = rejected_quickly(&src, Duration::from_secs(5));
    assert!(msg.contains("nested more than"), "{msg}");
}

#[test]
fn deep_operator_chains_are_rejected() {
    for (op, n) in [("+", 100_000), ("^", 10_000), ("*", 1_000)] {
        let e = vec!["t"; n].join(op);
        let msg = rejected_quickly(&with_reference(&e), Duration::from_secs(10));
        assert!(msg.contains("nested more than"), "{op} x {n}: {msg}");
    }
    let e = format!("{}t", "-".repeat(50_000));
    let msg = rejected_quickly(&with_reference(&e), Duration::from_secs(10));
    assert!(msg.contains("nested more than"), "unary minus: {msg}");
    let e = format!("{}t{}", "|".repeat(1_001), "|".repeat(1_001));
    let _ = no_panic_str(&with_reference(&e)).expect("no panic");
}

/// Found by the `parse` fuzz target: the leading attributes were parsed with `syn::Attribute`,
/// whose value is a Rust expression, and syn's expression parser recursed once per `||` of
/// `#[a = || || || …]` without a limit: a stack overflow (an abort, not even a panic) on any
/// stack. Attributes are now read token by token; only `#[doc = "…"]` is accepted.
#[test]
fn a_hostile_attribute_is_an_error_not_a_stack_overflow() {
    for bars in ["|| ".repeat(20_000), "|x| ".repeat(20_000)] {
        let src = format!("#[a = {bars} 1] {}", with_reference("1 - sin(t)"));
        let msg = rejected_quickly(&src, Duration::from_secs(5));
        assert!(msg.contains("only doc comments"), "{msg}");
    }
    // doc comments still pass, and reach the generated type
    let src = format!(
        "/// A documented controller.\n{}",
        with_reference("1 - sin(t)")
    );
    assert_eq!(
        no_panic_str(&src).map(|e| e.map(|e| messages(&e))),
        Ok(None)
    );
}

#[test]
fn huge_numbers_are_rejected() {
    for n in ["1e400", "1e309", "99999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999"] {
        let msg = rejected_quickly(&with_reference(n), Duration::from_secs(5));
        assert!(msg.contains("not a finite f64"), "{n}: {msg}");
    }
}

#[test]
fn a_megabyte_of_input_is_rejected_quickly() {
    // 1 MB of names: one long list of unknown states
    let names: Vec<String> = (0..150_000).map(|i| format!("s{i}")).collect();
    let src = format!("name: Ctl, states: [{}]", names.join(", "));
    assert!(src.len() > 1_000_000);
    let _ = rejected_quickly(&src, Duration::from_secs(20));
    // 1 MB of entries
    let src = "sample_time: 0.02, ".repeat(55_000);
    let msg = rejected_quickly(&src, Duration::from_secs(20));
    assert!(
        msg.contains("duplicate entry") || msg.contains("missing `name"),
        "{}",
        &msg[..msg.len().min(500)]
    );
    // 1 MB of garbage bytes that still lex
    let src = "x1 ; ".repeat(210_000);
    let _ = rejected_quickly(&src, Duration::from_secs(20));
}

#[test]
fn expression_blow_up_hits_the_node_limit() {
    // a balanced sum of 2^16 distinct terms sin(i*t)·t^i creates more than 200 000 nodes while
    // staying far below the nesting limit
    let mut terms: Vec<String> = (1..=65_536).map(|i| format!("sin({i}*t)*t^{i}")).collect();
    while terms.len() > 1 {
        terms = terms
            .chunks(2)
            .map(|c| format!("({})", c.join(" + ")))
            .collect();
    }
    let src = with_reference(&terms[0]);
    let msg = rejected_quickly(&src, Duration::from_secs(30));
    assert!(msg.contains("limit of 200000 nodes"), "{msg}");
}

/// Found by `random_entry_lists_never_panic`: a keyword as the controller name made the error
/// fallback emit `struct self;`, which does not parse.
#[test]
fn a_keyword_as_the_name_gives_an_error_not_unparsable_tokens() {
    for kw in ["self", "fn", "struct", "Self"] {
        let ts: TokenStream = format!("name: {kw}").parse().unwrap();
        assert_eq!(no_panic_tokens(ts), Ok(()), "name: {kw}");
    }
}

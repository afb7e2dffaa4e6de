//! Hygiene of the generated code: a generated local can never shadow a user's name.
//!
//! Generated `step()`, `reference()`, `sim_plant()`, … bind the user's state, parameter and input
//! names as locals, next to temporaries of their own. Were a temporary called `t0` and a user state
//! too, the later `let t0 = …` would silently replace the measurement in every expression after it
//! (a wrong controller that compiles). The rule that makes this impossible: every local the
//! generator binds is either `_`, carries the `__` prefix (which the DSL rejects in user names),
//! or is one of the description's own names (unique by construction). This test checks the rule
//! on the code of every shipped description, and checks that renaming user names to the spelling
//! of the temporaries and back leaves the generated code unchanged.

use std::collections::BTreeSet;
use syn::visit::Visit;

use smc_dsl::{CodegenOptions, Compiled};

/// Every identifier bound by a pattern inside function bodies (`let`, closure parameters, `for`,
/// `match` arms), not the function parameters themselves.
#[derive(Default)]
struct Bindings {
    names: BTreeSet<String>,
    depth: usize,
}

impl<'ast> Visit<'ast> for Bindings {
    fn visit_block(&mut self, b: &'ast syn::Block) {
        self.depth += 1;
        syn::visit::visit_block(self, b);
        self.depth -= 1;
    }
    fn visit_pat_ident(&mut self, p: &'ast syn::PatIdent) {
        if self.depth > 0 {
            self.names.insert(p.ident.to_string());
        }
        syn::visit::visit_pat_ident(self, p);
    }
}

fn compiled(src: &str) -> Compiled {
    match smc_dsl::compile_str(src, CodegenOptions::default()) {
        Ok(c) => c,
        Err(e) => panic!("a shipped description failed to compile: {e}"),
    }
}

fn symbol_names(c: &Compiled) -> BTreeSet<String> {
    c.model.arena.symbol_names().map(str::to_owned).collect()
}

fn all_sources() -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = Vec::new();
    for set in [
        smc_examples::ch2::SOURCES,
        smc_examples::ch3::SOURCES,
        smc_examples::ch4::SOURCES,
        smc_examples::ch4::mimo::SOURCES,
        smc_examples::ch4::nonlinear::SOURCES,
        smc_examples::ch4::general::SOURCES,
        smc_examples::ch5::SOURCES,
        smc_examples::ch6::SOURCES,
        smc_examples::ch7::SOURCES,
    ] {
        v.extend(set.iter().map(|&(n, s)| (n.to_owned(), s.to_owned())));
    }
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cli_fixtures");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(Result::ok).map(|e| e.path()).collect())
        .unwrap_or_default();
    files.sort();
    for p in files {
        if p.extension().is_some_and(|e| e == "smc") {
            let text = std::fs::read_to_string(&p).unwrap_or_default();
            v.push((p.display().to_string(), text));
        }
    }
    v
}

/// Names the generator may bind without the prefix: reserved in the DSL (a user cannot declare
/// them), so they cannot shadow a user's name.
const RESERVED: &[&str] = &["sigma", "u_c", "u_s", "t", "x", "_t"];

#[test]
fn every_generated_local_is_prefixed_or_a_description_name() {
    let sources = all_sources();
    assert!(
        sources.len() >= 30,
        "found only {} descriptions",
        sources.len()
    );
    let mut bad = Vec::new();
    for (name, src) in &sources {
        let c = compiled(src);
        let file: syn::File = match syn::parse2(c.code.clone()) {
            Ok(f) => f,
            Err(e) => panic!("{name}: generated code does not parse: {e}"),
        };
        let mut b = Bindings::default();
        b.visit_file(&file);
        let own = symbol_names(&c);
        for n in &b.names {
            let ok = n == "_"
                || n.starts_with("__")
                || RESERVED.contains(&n.as_str())
                || own.contains(n);
            if !ok {
                bad.push(format!("{name}: `{n}`"));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "generated locals that could shadow a user's name:\n{}",
        bad.join("\n")
    );
}

/// `src` with every identifier in `map` renamed (whole identifiers only).
fn rename_idents(src: &str, map: &[(&str, &str)]) -> String {
    let mut out = String::with_capacity(src.len());
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        let w = map
            .iter()
            .find(|(a, _)| *a == word.as_str())
            .map_or(word.as_str(), |(_, b)| b);
        out.push_str(w);
        word.clear();
    };
    for ch in src.chars() {
        if ch.is_alphanumeric() || ch == '_' {
            word.push(ch);
        } else {
            flush(&mut word, &mut out);
            out.push(ch);
        }
    }
    flush(&mut word, &mut out);
    out
}

fn formatted(src: &str) -> String {
    match smc_dsl::format_code(&compiled(src).code) {
        Ok(s) => s,
        Err(e) => panic!("generated code does not format: {e}"),
    }
}

/// States named like the old temporaries (`t0`, `t1`, …) once compiled into a controller whose
/// `let t0 = sin(t)` replaced the measured state in σ. Renaming must commute with codegen.
#[test]
fn user_names_spelled_like_temporaries_generate_the_same_code() {
    // first give the fixture's names a spelling that occurs nowhere else in the generated code
    let src = rename_idents(
        include_str!("../cli_fixtures/chain3.smc"),
        &[
            ("p", "pp"),
            ("v", "vv"),
            ("a", "aa"),
            ("b", "bb"),
            ("w", "ww"),
        ],
    );
    let src = src.as_str();
    let map = [
        ("pp", "t0"),
        ("vv", "t1"),
        ("aa", "w0"),
        ("bb", "dx0"),
        ("ww", "q"),
        ("ppd", "t0d"),
        ("vvd", "t1d"),
        ("aad", "w0d"),
    ];
    let renamed = rename_idents(src, &map);
    assert_ne!(renamed, src);
    // back from the temporaries' spelling: a generated temporary that shared a user's name would
    // be renamed with it and differ from the original code
    let back: Vec<(&str, &str)> = map.iter().map(|&(a, b)| (b, a)).collect();
    assert_eq!(
        rename_idents(&formatted(&renamed), &back),
        formatted(src),
        "renaming the user's names changed the generated code beyond the renaming"
    );
}

//! The compile-fail cases of `tests/ui/<category>/<case>.rs`, checked in-process: each case's
//! `controller!` invocation goes through `smc_dsl::expand` — the macro's own entry point — and
//! every `compile_error!` it emits must match the case's committed `.stderr` (the message, and
//! the line and column rustc reports it at), in order. The expansion must also parse as items
//! and define the stub type the description names, so that a user's other code does not
//! cascade into secondary errors.
//!
//! The `.stderr` files are trybuild's (what rustc prints). The full trybuild run, which compiles
//! every case with rustc, is `compile_fail.rs` (ignored by default: it rebuilds the compiler's
//! dependency tree in its own target and takes minutes; run it after changing a diagnostic with
//! `cargo test -p smc-tests --test suite compile_fail -- --ignored`). This test catches every
//! change of a message or a span in a second, so the rustc run is only needed to confirm
//! rustc's rendering.

use proc_macro2::{TokenStream, TokenTree};
use std::path::{Path, PathBuf};
use syn::visit::Visit;

/// `(message, line, column)` of one error, column 1-based as rustc prints it.
type Diag = (String, usize, usize);

fn ui_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ui")
}

/// Every case with a committed `.stderr`.
fn cases() -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut cats: Vec<_> = std::fs::read_dir(ui_dir())
        .expect("tests/ui")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    cats.sort();
    for cat in cats {
        let mut files: Vec<_> = std::fs::read_dir(&cat)
            .expect("category")
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| {
                p.extension().is_some_and(|x| x == "rs") && p.with_extension("stderr").exists()
            })
            .collect();
        files.sort();
        out.extend(files);
    }
    out
}

/// The errors a `.stderr` file lists: `error: <message>` followed by ` --> file:line:col`.
fn expected(stderr: &str) -> Vec<Diag> {
    let lines: Vec<&str> = stderr.lines().collect();
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let Some(msg) = l.strip_prefix("error: ") else {
            continue;
        };
        let Some(loc) = lines
            .get(i + 1)
            .and_then(|x| x.trim_start().strip_prefix("--> "))
        else {
            continue;
        };
        let mut parts = loc.rsplitn(3, ':');
        let col = parts.next().and_then(|c| c.parse().ok()).unwrap_or(0);
        let line = parts.next().and_then(|c| c.parse().ok()).unwrap_or(0);
        out.push((msg.to_string(), line, col));
    }
    out
}

/// Collects the `controller!` invocations of a file.
#[derive(Default)]
struct Invocations(Vec<TokenStream>);

impl<'a> Visit<'a> for Invocations {
    fn visit_macro(&mut self, m: &'a syn::Macro) {
        if m.path
            .segments
            .last()
            .is_some_and(|s| s.ident == "controller")
        {
            self.0.push(m.tokens.clone());
        }
        syn::visit::visit_macro(self, m);
    }
}

/// The `compile_error!`s of an expansion, with the position of their first token.
fn compile_errors(ts: TokenStream, out: &mut Vec<Diag>) {
    let toks: Vec<TokenTree> = ts.into_iter().collect();
    for (i, t) in toks.iter().enumerate() {
        match t {
            TokenTree::Ident(id) if id == "compile_error" => {
                // `::core::compile_error! { "message" }`: the path's first `:` carries the start
                let start = toks
                    .get(i.saturating_sub(3))
                    .filter(|_| i >= 3)
                    .map_or(id.span(), TokenTree::span);
                let msg = toks.iter().skip(i + 1).find_map(|x| match x {
                    TokenTree::Group(g) => g.stream().into_iter().find_map(|y| match y {
                        TokenTree::Literal(l) => {
                            syn::parse2::<syn::LitStr>(TokenTree::Literal(l).into())
                                .ok()
                                .map(|s| s.value())
                        }
                        _ => None,
                    }),
                    _ => None,
                });
                let lc = start.start();
                out.push((msg.unwrap_or_default(), lc.line, lc.column + 1));
            }
            TokenTree::Group(g) => compile_errors(g.stream(), out),
            _ => {}
        }
    }
}

/// The type name a description declares (`name: Ctl`), if it is an identifier.
fn declared_name(ts: &TokenStream) -> Option<String> {
    let toks: Vec<TokenTree> = ts.clone().into_iter().collect();
    toks.windows(3).find_map(|w| match w {
        [TokenTree::Ident(k), TokenTree::Punct(p), TokenTree::Ident(n)]
            if k == "name" && p.as_char() == ':' =>
        {
            Some(n.to_string())
        }
        _ => None,
    })
}

#[test]
fn every_compile_fail_case_reports_its_committed_errors() {
    let cases = cases();
    assert!(
        cases.len() >= 80,
        "the compile-fail cases were found ({})",
        cases.len()
    );
    let mut failures = Vec::new();
    for case in &cases {
        let src = std::fs::read_to_string(case).expect("read case");
        let want =
            expected(&std::fs::read_to_string(case.with_extension("stderr")).expect("read stderr"));
        let file: syn::File = match syn::parse_str(&src) {
            Ok(f) => f,
            Err(e) => {
                failures.push(format!("{}: does not parse: {e}", case.display()));
                continue;
            }
        };
        let mut inv = Invocations::default();
        inv.visit_file(&file);
        let mut got = Vec::new();
        for tokens in inv.0 {
            let name = declared_name(&tokens);
            let expansion = smc_dsl::expand(tokens);
            // the stub (or the controller) parses as items and declares the named type
            match syn::parse2::<syn::File>(expansion.clone()) {
                Ok(f) => {
                    if let Some(n) = name.filter(|n| syn::parse_str::<syn::Ident>(n).is_ok()) {
                        let declared = f
                            .items
                            .iter()
                            .any(|i| matches!(i, syn::Item::Struct(s) if s.ident == n));
                        if !declared {
                            failures.push(format!(
                                "{}: the expansion does not declare `{n}`",
                                case.display()
                            ));
                        }
                    }
                }
                Err(e) => failures.push(format!(
                    "{}: the expansion does not parse: {e}",
                    case.display()
                )),
            }
            compile_errors(expansion, &mut got);
        }
        if got != want {
            failures.push(format!(
                "{}:\n  expected {want:#?}\n  got      {got:#?}",
                case.display()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases differ:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// The controllers of the `no_std` consumer (`tests/embedded`, also run on QEMU) are only compiled
/// by those separate crates late in CI; expanding them here makes a design that stops compiling
/// (a check made stricter) fail `cargo test` instead.
#[test]
fn the_embedded_controllers_expand_without_errors() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("embedded/src/controllers.rs");
    let src = std::fs::read_to_string(&path).expect("tests/embedded/src/controllers.rs");
    let file: syn::File = syn::parse_str(&src).expect("parses");
    let mut inv = Invocations::default();
    inv.visit_file(&file);
    assert!(inv.0.len() >= 5, "found {} controllers", inv.0.len());
    for tokens in inv.0 {
        let name = declared_name(&tokens);
        let mut errors = Vec::new();
        compile_errors(smc_dsl::expand(tokens), &mut errors);
        assert!(errors.is_empty(), "{name:?}: {errors:#?}");
    }
}

//! Lowering and the Rust printer.
use crate::sym_common;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use smc_dsl::sym::emit::{literal, lower, to_tokens, Scalar};
use smc_dsl::sym::{Arena, Id, SymError};
use sym_common::parse;

fn leaf(ar: &Arena) -> impl Fn(Id) -> Option<TokenStream> + '_ {
    move |id| {
        let name = ar.sym_name(id)?;
        let f = format_ident!("{}", name);
        Some(quote!(self.#f))
    }
}

/// Emits `outputs` and formats them inside a function body.
fn emit(ar: &Arena, outputs: &[(&str, Id)], scalar: Scalar) -> String {
    let outs: Vec<(String, Id)> = outputs.iter().map(|(n, i)| (n.to_string(), *i)).collect();
    let block = lower(ar, &outs);
    let ts = to_tokens(ar, &block, scalar, &leaf(ar)).unwrap();
    let file: syn::File = syn::parse2(quote!(fn f() { #ts })).unwrap();
    let text = prettyplease::unparse(&file);
    text.lines()
        .filter(|l| l.starts_with("    "))
        .map(|l| l.trim())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn shared_subexpressions_are_computed_once() {
    let mut ar = Arena::new();
    let e = parse(&mut ar, "sin(x)*y + sin(x)^3 / z");
    let code = emit(&ar, &[("u", e)], Scalar::F32);
    assert_eq!(code.matches("::sin(").count(), 1, "{code}");
    assert_eq!(
        code,
        "let __t0: f32 = <f32 as ::smc_runtime::Real>::sin(self.x);\n\
         let u: f32 = __t0 * self.y + __t0 * __t0 * __t0 / self.z;"
    );
}

#[test]
fn outputs_share_temporaries() {
    let mut ar = Arena::new();
    let a = parse(&mut ar, "exp(x) + 1");
    let b = parse(&mut ar, "2*exp(x)");
    let code = emit(&ar, &[("a", a), ("b", b)], Scalar::F64);
    assert_eq!(
        code,
        "let __t0: f64 = <f64 as ::smc_runtime::Real>::exp(self.x);\n\
         let a: f64 = __t0 + 1.0_f64;\n\
         let b: f64 = 2.0_f64 * __t0;"
    );
}

#[test]
fn operators_print_as_plain_rust() {
    for (src, rust) in [
        ("x - 2*y", "self.x - 2.0_f32 * self.y"),
        ("-x", "-self.x"),
        ("x^2", "self.x * self.x"),
        ("(x + y)^2", "__t0 * __t0"),
        ("x^5", "<f32 as ::smc_runtime::Real>::powi(self.x, 5)"),
        ("1/x", "1.0_f32 / self.x"),
        ("x/(y*z)", "self.x / (self.y * self.z)"),
        ("x/y^2", "self.x / (self.y * self.y)"),
        ("sqrt(x)", "<f32 as ::smc_runtime::Real>::sqrt(self.x)"),
        ("x^-0.5", "1.0_f32 / <f32 as ::smc_runtime::Real>::sqrt(self.x)"),
        ("x^1.5", "<f32 as ::smc_runtime::Real>::powf(self.x, 1.5_f32)"),
        ("x^y", "<f32 as ::smc_runtime::Real>::powf(self.x, self.y)"),
        ("abs(x) + sign(y)", "<f32 as ::smc_runtime::Real>::abs(self.x)\n+ <f32 as ::smc_runtime::Real>::signum(self.y)"),
        ("sat(x, 0.1)", "::smc_runtime::switching::sat(self.x, 0.1_f32)"),
        ("min(x, y)", "<f32 as ::smc_runtime::Real>::min(self.x, self.y)"),
        ("-(x*y)", "-self.x * self.y"),
        ("-x^2", "-(self.x * self.x)"),
        ("a - (b + c)*d", "self.a - (self.b + self.c) * self.d"),
        ("x*3.14159", "f32::from_bits(1_078_530_000_u32) * self.x"),
    ] {
        let mut ar = Arena::new();
        let e = parse(&mut ar, src);
        let code = emit(&ar, &[("u", e)], Scalar::F32);
        let last = code.lines().skip_while(|l| !l.starts_with("let u")).collect::<Vec<_>>().join("\n");
        assert_eq!(last, format!("let u: f32 = {rust};"), "for {src}:\n{code}");
    }
}

#[test]
fn step_becomes_an_if_in_its_own_statement() {
    let mut ar = Arena::new();
    let x = ar.sym("x");
    let a = ar.sym("a");
    let s = ar.sat(x, a);
    let d = ar.diff(s, x).unwrap();
    let code = emit(&ar, &[("d", d)], Scalar::F64);
    assert!(
        code.contains("if self.a - <f64 as ::smc_runtime::Real>::abs(self.x) > 0.0_f64 {"),
        "{code}"
    );
}

#[test]
fn literals_round_trip_and_avoid_clippy() {
    let lit = |v: f64, s: Scalar| literal(v, s).unwrap().to_string();
    assert_eq!(lit(1.5, Scalar::F32), "1.5_f32");
    assert_eq!(lit(0.1, Scalar::F64), "0.1_f64");
    assert_eq!(lit(0.1, Scalar::F32), "0.1_f32");
    assert_eq!(lit(-2.0, Scalar::F64), "- 2.0_f64");
    assert_eq!(lit(1e-7, Scalar::F64), "1e-7_f64");
    assert_eq!(
        lit(std::f64::consts::PI, Scalar::F64),
        ":: core :: f64 :: consts :: PI"
    );
    assert_eq!(
        lit(std::f64::consts::PI, Scalar::F32),
        ":: core :: f32 :: consts :: PI"
    );
    // 3.14 is spelled through a string so that this test itself does not trip the lint.
    let approx_pi: f64 = "3.14".parse().unwrap();
    assert!(lit(approx_pi, Scalar::F64).contains("from_bits"));
    assert_eq!(lit(3.0, Scalar::F64), "3.0_f64");
    // Every value the f64 literal denotes is the value itself.
    for v in [0.1, 1.0 / 3.0, 123456.789, 2.5e-300, 6.02e23] {
        let text = lit(v, Scalar::F64);
        let back: f64 = text.trim_end_matches("_f64").parse().unwrap();
        assert_eq!(back, v);
    }
    assert!(matches!(
        literal(f64::INFINITY, Scalar::F32),
        Err(SymError::NonFinite(_))
    ));
    assert!(matches!(
        literal(1e300, Scalar::F32),
        Err(SymError::NonFinite(_))
    ));
}

#[test]
fn problems_are_collected_not_panicked() {
    let mut ar = Arena::new();
    let e = parse(&mut ar, "x + y/0 + 1e300*q");
    let block = lower(&ar, &[("fn".to_string(), e), ("2bad".to_string(), e)]);
    let leaf = |id: Id| (ar.sym_name(id) == Some("x")).then(|| quote!(x));
    let errs = to_tokens(&ar, &block, Scalar::F32, &leaf).unwrap_err();
    assert!(errs.contains(&SymError::Unbound("y".into())), "{errs:?}");
    assert!(errs.contains(&SymError::Unbound("q".into())), "{errs:?}");
    assert!(errs.contains(&SymError::BadName("2bad".into())), "{errs:?}");
    assert!(
        errs.iter().any(|e| matches!(e, SymError::NonFinite(_))),
        "{errs:?}"
    );
    // Keywords that can be raw identifiers are escaped.
    let ok = lower(&ar, &[("fn".to_string(), ar.lookup_sym("x").unwrap())]);
    let ts = to_tokens(&ar, &ok, Scalar::F32, &leaf).unwrap();
    assert_eq!(ts.to_string(), "let r#fn : f32 = x ;");
}

#[test]
fn deep_expressions_are_split_into_statements() {
    let mut ar = Arena::new();
    let mut e = ar.sym("x");
    for _ in 0..10_000 {
        e = ar.sin(e);
    }
    let block = lower(&ar, &[("u".to_string(), e)]);
    assert!(
        block.assigns.len() >= 10_000 / 32,
        "{}",
        block.assigns.len()
    );
    let leaf = |_: Id| Some(quote!(x));
    let ts = to_tokens(&ar, &block, Scalar::F64, &leaf).unwrap();
    let n = ts.to_string().matches("let ").count();
    assert_eq!(n, block.assigns.len() + 1);
}

//! The smc compiler: a controller description (the `controller!` body or a `.smc` file) →
//! syntax → IR → symbolic derivation → scheme design and checks → Rust code.
//!
//! The proc macro, the CLI and build scripts all call this crate; the grammar is in `GRAMMAR.md`.
#![deny(missing_docs)]

// The public facade: the compiler's entry points below, the build-script API, the CLI, the
// controller program (the one interface between a scheme and codegen/interpretation: a program
// built by hand prints and runs like a designed one), its interpreter, and the symbolic core
// the program's expressions live in. Syntax, lowering, the schemes and the printer are
// implementation details behind them.
pub mod build;
#[cfg(feature = "cli")]
pub mod cli;
pub(crate) mod codegen;
pub(crate) mod design;
pub(crate) mod diag;
pub mod interp;
pub(crate) mod ir;
pub mod program;
pub mod sym;
pub(crate) mod syntax;
#[cfg(test)]
mod test_support;

use proc_macro2::TokenStream;

pub use codegen::print::print as print_program;
pub use codegen::CodegenOptions;
/// The thesis' Riccati inequalities (3.25)/(4.15) as CARE and LMI problems (what the `hinf` and
/// `integral` designs solve), for reproducing a printed P by hand.
pub use design::common::riccati;
/// The limit-cycle analysis of chapter 9 (the loop family, for Nyquist plots of a design).
pub use design::limit_cycle;
pub use design::{Check, CheckKind, Design, DesignReport, Designed, Relation, Severity};
pub use ir::{Model, Scalar};

/// A compiled description: the resolved model, the design with its report, and the code.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The resolved model.
    pub model: Model,
    /// The designed controller.
    pub design: Designed,
    /// The generated code.
    pub code: TokenStream,
}

/// Compile a description given as tokens. All errors are collected into one `syn::Error`.
pub fn compile(tokens: TokenStream, opts: CodegenOptions) -> syn::Result<Compiled> {
    compile_desc(&syntax::parse_description(tokens)?, opts)
}

/// Whether a description is in the robot form (has a `robot:` entry).
fn is_robot(desc: &syntax::ast::Description) -> bool {
    desc.entries
        .iter()
        .any(|e| matches!(e.item, syntax::ast::Item::Robot(_)))
}

/// The one model of a description: a `robot:` entry lowers to the robot form (7.1), anything
/// else to the state-space form.
fn lower(desc: &syntax::ast::Description) -> syn::Result<Model> {
    if is_robot(desc) {
        ir::lower_robot(desc)
    } else {
        ir::lower(desc)
    }
}

fn compile_desc(desc: &syntax::ast::Description, opts: CodegenOptions) -> syn::Result<Compiled> {
    let mut model = lower(desc)?;
    let mut diags = diag::Diagnostics::new();
    let design = design::design(&mut model, &mut diags);
    diags.finish()?;
    let design =
        design.ok_or_else(|| model.span.error("the design failed without a diagnostic"))?;
    let code = codegen::generate(&model, &design, opts).map_err(|e| model.scheme.span.error(e))?;
    Ok(Compiled {
        model,
        design,
        code,
    })
}

/// Compile a description given as text (a `.smc` file: the same grammar as the macro body),
/// in any plant form.
pub fn compile_str(src: &str, opts: CodegenOptions) -> syn::Result<Compiled> {
    compile(tokenize(src)?, opts)
}

/// The tokens of a description given as text; a lexer error names itself.
fn tokenize(src: &str) -> syn::Result<TokenStream> {
    src.parse().map_err(|e: proc_macro2::LexError| {
        syn::Error::new(e.span(), format!("cannot tokenize the description: {e}"))
    })
}

/// The front end alone: tokenize, parse and lower a description (in any plant form) into its
/// [`Model`], with every syntax and name error, but no design and no code. For tools that need
/// the resolved description without the design's cost (the `parse` fuzz target, editors).
pub fn lower_str(src: &str) -> syn::Result<Model> {
    lower(&syntax::parse_description(tokenize(src)?)?)
}

/// The design report as far as lowering and the design get, for a description whose hard
/// conditions fail (so `smc check` can show every check, not only the failure); `None` when the
/// description does not get that far.
pub fn partial_report(src: &str) -> Option<DesignReport> {
    let tokens = tokenize(src).ok()?;
    let desc = syntax::parse_description(tokens).ok()?;
    let mut diags = diag::Diagnostics::new();
    let mut model = lower(&desc).ok()?;
    design::design(&mut model, &mut diags).map(|d| d.report)
}

/// The proc-macro entry: the controller, or `compile_error!`s plus a stub of the type so the
/// user's other code does not cascade into secondary errors.
///
/// The tokens are parsed once; the stub takes the controller's name from the parsed
/// description, and only when the description does not even parse does it look for
/// `name: Ident` in the raw tokens.
pub fn expand(tokens: TokenStream) -> TokenStream {
    let desc = match syntax::parse_description(tokens.clone()) {
        Ok(desc) => desc,
        Err(e) => {
            let mut out = e.to_compile_error();
            out.extend(codegen::stub::stub_from_tokens(&tokens));
            return out;
        }
    };
    match compile_desc(&desc, CodegenOptions::default()) {
        Ok(c) => {
            let mut out = c.code;
            out.extend(soft_findings(&c.design.report));
            out
        }
        Err(e) => {
            let mut out = e.to_compile_error();
            let name = desc.entries.iter().find_map(|e| match &e.item {
                syntax::ast::Item::Name(n) => Some(n),
                _ => None,
            });
            out.extend(name.map(codegen::stub::stub).unwrap_or_default());
            out
        }
    }
}

/// Soft findings made visible to a macro user on stable Rust (a proc macro cannot emit
/// warnings): per failed soft check a `#[deprecated(note = "smc: <id>: <message>")]` constant,
/// spanned at the construct the check is about, that the expansion itself uses — rustc prints
/// the note as a `deprecated` warning (an error under `#![deny(warnings)]`). `#[allow(deprecated)]`
/// on the enclosing module silences them; `Name::REPORT` keeps listing them.
fn soft_findings(report: &DesignReport) -> TokenStream {
    let mut out = TokenStream::new();
    for c in report
        .checks
        .iter()
        .filter(|c| !c.pass && c.severity == design::Severity::Soft)
    {
        let note = format!(
            "smc: {}: {} (lhs = {}, rhs = {}; {})",
            c.id, c.statement, c.lhs, c.rhs, c.reference
        );
        let span = c.span.start;
        out.extend(quote::quote_spanned! {span=>
            const _: () = {
                #[deprecated(note = #note)]
                const SMC_SOFT_FINDING: () = ();
                SMC_SOFT_FINDING
            };
        });
    }
    out
}

/// Format generated tokens as a Rust file (prettyplease).
pub fn format_code(tokens: &TokenStream) -> Result<String, syn::Error> {
    let file: syn::File = syn::parse2(tokens.clone())?;
    Ok(prettyplease::unparse(&file))
}

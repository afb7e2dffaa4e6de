//! The smc compiler: a controller description (the `controller!` body or a `.smc` file) →
//! syntax → IR → symbolic derivation → scheme design and checks → Rust code.
//!
//! The proc macro, the CLI and build scripts all call this crate; the grammar is in `GRAMMAR.md`.
#![deny(missing_docs)]

pub mod build;
#[cfg(feature = "cli")]
pub mod cli;
pub mod codegen;
pub mod design;
pub mod diag;
pub mod interp;
pub mod ir;
pub mod program;
pub mod sym;
pub mod syntax;

use proc_macro2::TokenStream;

pub use codegen::CodegenOptions;
pub use design::{Design, DesignReport};
pub use ir::{Model, Scalar};

/// A compiled description: the resolved model, the design with its report, and the code.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The resolved model.
    pub model: Model,
    /// The designed controller.
    pub design: Design,
    /// The generated code.
    pub code: TokenStream,
}

/// Compile a description given as tokens. All errors are collected into one `syn::Error`.
pub fn compile(tokens: TokenStream, opts: CodegenOptions) -> syn::Result<Compiled> {
    compile_desc(&syntax::parse_description(tokens)?, opts)
}

fn compile_desc(desc: &syntax::ast::Description, opts: CodegenOptions) -> syn::Result<Compiled> {
    let mut model = ir::lower(desc)?;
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

/// Compile a description given as text (a `.smc` file: the same grammar as the macro body).
pub fn compile_str(src: &str, opts: CodegenOptions) -> syn::Result<Compiled> {
    let tokens: TokenStream = src.parse().map_err(|e: proc_macro2::LexError| {
        syn::Error::new(e.span(), format!("cannot tokenize the description: {e}"))
    })?;
    compile(tokens, opts)
}

/// A compiled robot-form description (chapter 7).
#[derive(Clone, Debug)]
pub struct CompiledRobot {
    /// The resolved robot model.
    pub model: ir::robot::RobotModel,
    /// The design with its report.
    pub design: design::robot::RobotDesign,
    /// The generated code.
    pub code: TokenStream,
}

/// Whether a description is in the robot form (has a `robot:` entry).
fn is_robot(desc: &syntax::ast::Description) -> bool {
    desc.entries
        .iter()
        .any(|e| matches!(e.item, syntax::ast::Item::Robot(_)))
}

/// Compile a robot-form description (thesis (7.1)): lowering, derivation of E, E_d, r̄, the
/// model and theorem checks, and the MIMO controller.
pub fn compile_robot(tokens: TokenStream, opts: CodegenOptions) -> syn::Result<CompiledRobot> {
    let desc = syntax::parse_description(tokens)?;
    compile_robot_desc(&desc, opts)
}

/// [`compile_robot`] from text.
pub fn compile_robot_str(src: &str, opts: CodegenOptions) -> syn::Result<CompiledRobot> {
    let tokens: TokenStream = src.parse().map_err(|e: proc_macro2::LexError| {
        syn::Error::new(e.span(), format!("cannot tokenize the description: {e}"))
    })?;
    compile_robot(tokens, opts)
}

fn compile_robot_desc(
    desc: &syntax::ast::Description,
    opts: CodegenOptions,
) -> syn::Result<CompiledRobot> {
    let mut model = ir::lower_robot(desc)?;
    let mut diags = diag::Diagnostics::new();
    let design = design::robot::design_robot(&mut model, &mut diags);
    diags.finish()?;
    let design = design.ok_or_else(|| {
        model
            .span
            .error("the robot design failed without a diagnostic")
    })?;
    let mut diags = diag::Diagnostics::new();
    for c in design.report.hard_failures() {
        diags.error(
            c.span,
            format!(
                "design condition `{}` ({}) violated: {} — lhs = {}, rhs = {}, margin = {}; {}",
                c.id,
                c.reference,
                c.statement,
                c.lhs,
                c.rhs,
                c.margin,
                design::robot::remedy(&c.id)
            ),
        );
    }
    diags.finish()?;
    let scalar = opts.scalar.unwrap_or(model.scalar);
    let code = codegen::robot::controller(&model, &design, scalar)
        .map_err(|e| model.scheme.span.error(e))?;
    Ok(CompiledRobot {
        model,
        design,
        code,
    })
}

/// Either form of compiled description: what the CLI and the build-script path work with, so
/// every command accepts any `.smc` file (the SISO forms and the chapter-7 robot form).
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // one per command run, never stored in bulk
pub enum AnyCompiled {
    /// A single-input description (chapters 2, 3, 4, 6).
    Siso(Compiled),
    /// A robot-form description (chapter 7).
    Robot(CompiledRobot),
}

impl AnyCompiled {
    /// The design report.
    pub fn report(&self) -> &DesignReport {
        match self {
            AnyCompiled::Siso(c) => c.design.report(),
            AnyCompiled::Robot(c) => &c.design.report,
        }
    }

    /// The generated code.
    pub fn code(&self) -> &TokenStream {
        match self {
            AnyCompiled::Siso(c) => &c.code,
            AnyCompiled::Robot(c) => &c.code,
        }
    }
}

/// Compile description text of either form: a `robot:` entry selects the robot form, exactly as
/// the macro does ([`expand`]).
pub fn compile_any_str(src: &str, opts: CodegenOptions) -> syn::Result<AnyCompiled> {
    let tokens: TokenStream = src.parse().map_err(|e: proc_macro2::LexError| {
        syn::Error::new(e.span(), format!("cannot tokenize the description: {e}"))
    })?;
    let desc = syntax::parse_description(tokens)?;
    if is_robot(&desc) {
        compile_robot_desc(&desc, opts).map(AnyCompiled::Robot)
    } else {
        compile_desc(&desc, opts).map(AnyCompiled::Siso)
    }
}

/// The design report as far as lowering and the design get, for a description whose hard
/// conditions fail (so `smc check` can show every check, not only the failure); `None` when the
/// description does not get that far.
pub fn partial_report(src: &str) -> Option<DesignReport> {
    let tokens: TokenStream = src.parse().ok()?;
    let desc = syntax::parse_description(tokens).ok()?;
    let mut diags = diag::Diagnostics::new();
    if is_robot(&desc) {
        let mut model = ir::lower_robot(&desc).ok()?;
        design::robot::design_robot(&mut model, &mut diags).map(|d| d.report)
    } else {
        let mut model = ir::lower(&desc).ok()?;
        design::design(&mut model, &mut diags).map(|d| d.report().clone())
    }
}

/// The proc-macro entry: the controller, or `compile_error!`s plus a stub of the type so the
/// user's other code does not cascade into secondary errors.
pub fn expand(tokens: TokenStream) -> TokenStream {
    if let Ok(desc) = syntax::parse_description(tokens.clone()) {
        if is_robot(&desc) {
            return match compile_robot_desc(&desc, CodegenOptions::default()) {
                Ok(c) => c.code,
                Err(e) => {
                    let mut out = e.to_compile_error();
                    out.extend(codegen::stub(&tokens));
                    out
                }
            };
        }
    }
    match compile(tokens.clone(), CodegenOptions::default()) {
        Ok(c) => c.code,
        Err(e) => {
            let mut out = e.to_compile_error();
            out.extend(codegen::stub(&tokens));
            out
        }
    }
}

/// Format generated tokens as a Rust file (prettyplease).
pub fn format_code(tokens: &TokenStream) -> Result<String, syn::Error> {
    let file: syn::File = syn::parse2(tokens.clone())?;
    Ok(prettyplease::unparse(&file))
}

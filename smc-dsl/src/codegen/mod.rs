//! Code generation: a designed controller → Rust tokens (a struct with `new`, `reset`, `step`).
//!
//! Generated code names everything by absolute path (`::smc_runtime::…`), needs no imports, is
//! `#![no_std]`-compatible, allocates nothing and has no panic path: no indexing, no unwrap, no
//! division the optimiser cannot see through, non-finite results turn into a fault output.

pub mod print;
pub mod report;
pub mod robot;
pub(crate) mod sim;
pub(crate) mod stub;

use crate::design::Designed;
use crate::ir::{Model, Scalar};
use crate::sym::emit;
use proc_macro2::TokenStream;
use quote::quote;

/// Options of a code-generation run.
#[derive(Clone, Copy, Debug, Default)]
pub struct CodegenOptions {
    /// Override the scalar type declared in the description.
    pub scalar: Option<Scalar>,
}

/// Generate the controller (and, when the description has `simulate:`, its simulation truth).
pub fn generate(m: &Model, d: &Designed, opts: CodegenOptions) -> Result<TokenStream, String> {
    let scalar = opts.scalar.unwrap_or(m.scalar);
    let mut out = print::print(&d.program, &m.arena, &d.report, scalar)?;
    if m.robot().is_some() {
        out.extend(robot::model_impl(m)?);
    }
    if let (Some(spec), Some(_)) = (&m.simulate, m.ode()) {
        out.extend(sim::simulation_truth(m, spec)?);
    }
    Ok(out)
}

/// The emit backend's scalar for the IR's.
pub(crate) fn emit_scalar(s: Scalar) -> emit::Scalar {
    match s {
        Scalar::F32 => emit::Scalar::F32,
        Scalar::F64 => emit::Scalar::F64,
    }
}

/// The scalar type as tokens.
pub(crate) fn scalar_ty(s: Scalar) -> TokenStream {
    match s {
        Scalar::F32 => quote!(f32),
        Scalar::F64 => quote!(f64),
    }
}

/// A typed numeric literal of the scalar type, or an error when `v` is not finite in that type
/// (NaN, ±∞, or beyond `f32::MAX` for an `f32` controller): `proc_macro2::Literal` panics on
/// those, and generated code must never carry them (SPEC §7).
pub(crate) fn lit(v: f64, s: Scalar) -> Result<TokenStream, String> {
    let in_type = match s {
        Scalar::F32 => f64::from(v as f32),
        Scalar::F64 => v,
    };
    if !in_type.is_finite() {
        return Err(format!(
            "a constant of the law is {v}, not a finite {} (check the option values and parameters it is computed from)",
            s.rust_name()
        ));
    }
    if emit::looks_like_known_constant(v, emit_scalar(s)) {
        if let Ok(t) = emit::literal(v, emit_scalar(s)) {
            return Ok(t);
        }
    }
    let mag = match s {
        Scalar::F32 => proc_macro2::Literal::f32_suffixed(v.abs() as f32),
        Scalar::F64 => proc_macro2::Literal::f64_suffixed(v.abs()),
    };
    Ok(if v.is_sign_negative() && v != 0.0 {
        quote!(-#mag)
    } else {
        quote!(#mag)
    })
}

/// `let [x1, x2, …] = *x;` (unused states bound to `_`) and the leaf mapping for the states and
/// `t`. `used` are the expressions the bound names must cover.
pub(crate) fn state_bindings(
    m: &Model,
    used: &[crate::sym::Id],
) -> (TokenStream, Vec<(crate::sym::Id, TokenStream)>) {
    let is_used = |s: crate::sym::Id| used.iter().any(|&e| m.arena.depends_on(e, s));
    let pats = m.states.iter().map(|s| {
        if is_used(s.id) {
            let n = crate::codegen::print::name_ident(&s.name);
            quote!(#n)
        } else {
            quote!(_)
        }
    });
    let mut leaves: Vec<_> = m
        .states
        .iter()
        .map(|s| {
            let n = crate::codegen::print::name_ident(&s.name);
            (s.id, quote!(#n))
        })
        .collect();
    leaves.push((m.t, quote!(t)));
    (quote!(let [#(#pats),*] = *x;), leaves)
}

/// `t` or `_t` for a function parameter, depending on whether `used` mention time.
pub(crate) fn time_param(m: &Model, used: &[crate::sym::Id]) -> TokenStream {
    if used.iter().any(|&e| m.arena.depends_on(e, m.t)) {
        quote!(t)
    } else {
        quote!(_t)
    }
}

/// Emit `let` statements computing `outputs` from the arena, with shared subexpressions once.
pub(crate) fn emit_block(
    m: &Model,
    outputs: &[(String, crate::sym::Id)],
    scalar: Scalar,
    leaves: &[(crate::sym::Id, TokenStream)],
) -> Result<TokenStream, String> {
    let block = emit::lower(&m.arena, outputs);
    let leaf = |id: crate::sym::Id| {
        leaves
            .iter()
            .find(|(l, _)| *l == id)
            .map(|(_, t)| t.clone())
    };
    emit::to_tokens(&m.arena, &block, emit_scalar(scalar), &leaf).map_err(|errs| {
        errs.iter()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join("; ")
    })
}

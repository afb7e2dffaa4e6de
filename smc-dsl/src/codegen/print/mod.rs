//! Printing a [`Program`] as Rust: the one controller shell of every scheme.
//!
//! The struct holds the fault counter and the registers; `step` unpacks the measured arguments,
//! rejects non-finite measurements, runs the tasks and returns the output struct. Everything is
//! named by absolute path (`::smc_runtime::…`, `::core::…`), every generated local carries the
//! `__` prefix the DSL reserves (or is a reserved word such as `sigma`), and no statement can
//! panic: arrays are destructured whole or accessed with `get`, casts saturate.

mod expr;
mod items;
mod shell;
mod stmt;
mod visit;

use super::{lit, scalar_ty};
use crate::design::DesignReport;
use crate::ir::Scalar;
use crate::program::{Elem, Len, Program, Ty, Var};
use crate::sym::Arena;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// A doc attribute as `///` writes it (with the leading space).
fn doc(text: &str) -> TokenStream {
    let t = format!(" {text}");
    quote!(#[doc = #t])
}

/// A Rust identifier, or an error naming the string (never a panic on a bad name). A keyword
/// the user declared as a raw identifier (`r#type`, stored unraw as `type`) prints raw again.
pub(crate) fn ident(name: &str) -> Result<Ident, String> {
    let name = crate::ir::names::unraw(name);
    syn::parse_str::<Ident>(name)
        .or_else(|_| syn::parse_str::<Ident>(&format!("r#{name}")))
        .map_err(|_| format!("`{name}` is not usable as a Rust identifier in generated code"))
}

/// [`ident`] for names the parser already accepted as identifiers (states, inputs,
/// parameters): never fails, a name that cannot be printed becomes `__unprintable` and the
/// generated code fails to compile instead of the macro panicking.
pub(crate) fn name_ident(name: &str) -> Ident {
    ident(name).unwrap_or_else(|_| Ident::new("__unprintable", Span::call_site()))
}

struct Printer<'a> {
    p: &'a Program,
    arena: &'a Arena,
    s: Scalar,
    ty: TokenStream,
    /// Number of `Eval` blocks printed so far (each names its temporaries apart).
    blocks: std::cell::Cell<usize>,
}

/// Print the controller: struct, output type, `impl` with `new`, `reset`, `faults`, `step`, the
/// associated constants, functions and accessors.
pub fn print(
    p: &Program,
    arena: &Arena,
    report: &DesignReport,
    s: Scalar,
) -> Result<TokenStream, String> {
    p.validate().map_err(|e| e.to_string())?;
    let pr = Printer {
        p,
        arena,
        s,
        ty: scalar_ty(s),
        blocks: std::cell::Cell::new(0),
    };
    pr.controller(report)
}

impl Printer<'_> {
    pub(super) fn real(&self) -> TokenStream {
        let ty = &self.ty;
        quote!(<#ty as ::smc_runtime::Real>)
    }

    pub(super) fn lit(&self, v: f64) -> Result<TokenStream, String> {
        lit(v, self.s)
    }

    pub(super) fn ty_tokens(&self, ty: Ty) -> Result<TokenStream, String> {
        let t = &self.ty;
        Ok(match ty {
            Ty::Real => quote!(#t),
            Ty::Bool => quote!(bool),
            Ty::Index => quote!(usize),
            Ty::Count => quote!(u32),
            Ty::Array(e, len) => {
                let e = match e {
                    Elem::Real => quote!(#t),
                    Elem::Bool => quote!(bool),
                };
                let n = self.len_tokens(len)?;
                quote!([#e; #n])
            }
        })
    }

    pub(super) fn len_tokens(&self, len: Len) -> Result<TokenStream, String> {
        Ok(match len {
            Len::Fixed(n) => {
                let n = Literal::usize_unsuffixed(n);
                quote!(#n)
            }
            Len::Generic(g) => {
                let name = self
                    .p
                    .generics
                    .get(g)
                    .ok_or("a const generic that does not exist")?;
                let i = ident(&name.name)?;
                quote!(#i)
            }
        })
    }

    pub(super) fn local_name(&self, l: crate::program::LocalId) -> Result<Ident, String> {
        ident(&self.p.local(l).ok_or("a local that does not exist")?.name)
    }

    pub(super) fn reg_name(&self, r: crate::program::RegId) -> Result<Ident, String> {
        ident(&self.p.reg(r).ok_or("a register that does not exist")?.name)
    }

    pub(super) fn var(&self, v: Var) -> Result<TokenStream, String> {
        Ok(match v {
            Var::Time => quote!(t),
            Var::Arg { arg, elem } => {
                let name = self
                    .p
                    .args
                    .get(arg)
                    .and_then(|a| a.elems.get(elem))
                    .ok_or("an argument element that does not exist")?;
                let i = ident(name)?;
                quote!(#i)
            }
            Var::Local(l) => {
                let i = self.local_name(l)?;
                quote!(#i)
            }
            Var::Reg(r) => {
                let i = self.reg_name(r)?;
                quote!(self.#i)
            }
        })
    }
}

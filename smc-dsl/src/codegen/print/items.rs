//! Register initial values, associated constants and the unpacking of the measured arguments.

use super::visit::visit_program;
use super::{doc, ident, Printer};
use crate::codegen::report::f64_tokens;
use crate::program::{Binding, ConstValue, Init, Ty, Var};
use crate::sym::Id;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

impl Printer<'_> {
    pub(super) fn init(&self, ty: Ty, init: &Init) -> Result<TokenStream, String> {
        Ok(match init {
            Init::Real(v) => self.lit(*v)?,
            Init::Bool(b) => quote!(#b),
            Init::Index(i) => {
                let l = Literal::usize_suffixed(*i);
                quote!(#l)
            }
            Init::Count(c) => {
                let l = Literal::u32_suffixed(*c);
                quote!(#l)
            }
            Init::Reals(v) => {
                let v = v
                    .iter()
                    .map(|x| self.lit(*x))
                    .collect::<Result<Vec<_>, _>>()?;
                quote!([#(#v),*])
            }
            Init::Bools(v) => quote!([#(#v),*]),
            Init::FillReal(_) | Init::FillBool(_) => {
                let Ty::Array(_, len) = ty else {
                    return Err(format!("a filled initial value for a {ty:?} register"));
                };
                let n = self.len_tokens(len)?;
                let v = match init {
                    Init::FillReal(v) => self.lit(*v)?,
                    _ => quote!(false),
                };
                let v = if let Init::FillBool(b) = init {
                    quote!(#b)
                } else {
                    v
                };
                quote!([#v; #n])
            }
        })
    }

    pub(super) fn constant(&self, c: &crate::program::Const) -> Result<TokenStream, String> {
        let ty = &self.ty;
        let name = ident(&c.name)?;
        let vis = if c.doc.is_empty() {
            quote!()
        } else {
            let d = doc(&c.doc);
            quote!(#d pub)
        };
        Ok(match &c.value {
            ConstValue::Real(v) => {
                let v = self.lit(*v)?;
                quote!(#vis const #name: #ty = #v;)
            }
            ConstValue::F64(v) => {
                let v = f64_tokens(*v);
                quote!(#vis const #name: f64 = #v;)
            }
            ConstValue::Usize(v) => {
                let v = Literal::usize_unsuffixed(*v);
                quote!(#vis const #name: usize = #v;)
            }
            ConstValue::F64s(v) => {
                let n = Literal::usize_unsuffixed(v.len());
                let v = v.iter().map(|x| f64_tokens(*x));
                quote!(#vis const #name: [f64; #n] = [#(#v),*];)
            }
            ConstValue::Strs(v) => {
                let n = Literal::usize_unsuffixed(v.len());
                quote!(#vis const #name: [&'static str; #n] = [#(#v),*];)
            }
            ConstValue::LowPass { a, b } => {
                let (a, b) = (self.lit(*a)?, self.lit(*b)?);
                quote! {
                    #vis const #name: ::smc_runtime::filter::LowPass<#ty> =
                        ::smc_runtime::filter::LowPass::from_coefficients(#a, #b);
                }
            }
            ConstValue::Rk4 { h } => {
                let (h2, h6, h) = (self.lit(0.5 * h)?, self.lit(h / 6.0)?, self.lit(*h)?);
                quote! {
                    #vis const #name: ::smc_runtime::integrator::Rk4<#ty> =
                        ::smc_runtime::integrator::Rk4::from_coefficients(#h, #h2, #h6);
                }
            }
            ConstValue::Table(t) => {
                let k = Literal::usize_unsuffixed(t.cells.first().map_or(0, |c| c.0.len()));
                let nc = Literal::usize_unsuffixed(t.cells.len());
                let cells = t
                    .cells
                    .iter()
                    .map(|(a, b)| {
                        let a = a
                            .iter()
                            .map(|v| self.lit(*v))
                            .collect::<Result<Vec<_>, _>>()?;
                        let b = b
                            .iter()
                            .map(|v| self.lit(*v))
                            .collect::<Result<Vec<_>, _>>()?;
                        Ok(quote!(([#(#a),*], [#(#b),*])))
                    })
                    .collect::<Result<Vec<_>, String>>()?;
                let inv_h = self.lit(1.0 / t.h)?;
                let offset = self.lit(-t.lo / t.h)?;
                quote! {
                    #vis const #name: ::smc_runtime::table::UniformTable<#ty, #k, #nc> =
                        ::smc_runtime::table::UniformTable::new([#(#cells),*], #inv_h, #offset);
                }
            }
        })
    }

    /// The names of an argument's elements that the program reads (others are `_`).
    pub(super) fn arg_pattern(&self, arg: usize) -> Result<TokenStream, String> {
        let Some(a) = self.p.args.get(arg) else {
            return Err("an argument that does not exist".into());
        };
        let used: Vec<std::cell::Cell<bool>> = vec![std::cell::Cell::new(false); a.elems.len()];
        let mark = |elem: usize| {
            if let Some(u) = used.get(elem) {
                u.set(true);
            }
        };
        let bound_syms: Vec<(Id, usize)> = self
            .p
            .bindings
            .iter()
            .filter_map(|(s, b)| match b {
                Binding::Var(Var::Arg { arg: g, elem }) if *g == arg => Some((*s, *elem)),
                _ => None,
            })
            .collect();
        visit_program(
            self.p,
            &mut |e| {
                e.for_each_var(&mut |v| {
                    if let Var::Arg { arg: g, elem } = v {
                        if g == arg {
                            mark(elem);
                        }
                    }
                })
            },
            &mut |ids| {
                for &id in ids {
                    for &(s, elem) in &bound_syms {
                        if self.arena.depends_on(id, s) {
                            mark(elem);
                        }
                    }
                }
            },
        );
        let used: Vec<bool> = used.iter().map(std::cell::Cell::get).collect();
        let pats = a
            .elems
            .iter()
            .zip(&used)
            .map(|(n, &u)| {
                if u {
                    ident(n).map(|i| quote!(#i))
                } else {
                    Ok(quote!(_))
                }
            })
            .collect::<Result<Vec<_>, String>>()?;
        let name = ident(&a.name)?;
        Ok(quote!(let [#(#pats),*] = *#name;))
    }
}

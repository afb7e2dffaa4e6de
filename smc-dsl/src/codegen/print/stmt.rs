//! Statements: evaluated blocks of the symbolic core, assignments, branches, ODE steps.

use super::visit::visit_program;
use super::{ident, Printer};
use crate::codegen::emit_scalar;
use crate::program::{Binding, Stmt, Var};
use crate::sym::{emit, Id};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

impl Printer<'_> {
    pub(super) fn eval_block(
        &self,
        outs: &[(String, Id)],
        leaf: &dyn Fn(Id) -> Option<TokenStream>,
    ) -> Result<TokenStream, String> {
        let k = self.blocks.get();
        self.blocks.set(k + 1);
        let prefix = if k == 0 {
            "__t".to_string()
        } else {
            format!("__t{k}_")
        };
        let block = emit::lower_with_prefix(self.arena, outs, &prefix);
        emit::to_tokens(self.arena, &block, emit_scalar(self.s), leaf).map_err(|errs| {
            errs.iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join("; ")
        })
    }

    pub(super) fn stmts(&self, body: &[Stmt]) -> Result<TokenStream, String> {
        let mut out = TokenStream::new();
        for s in body {
            out.extend(self.stmt(s)?);
        }
        Ok(out)
    }

    pub(super) fn stmt(&self, s: &Stmt) -> Result<TokenStream, String> {
        Ok(match s {
            Stmt::Eval(outs) => {
                let named = outs
                    .iter()
                    .map(|(l, id)| Ok((self.local_name(*l)?.to_string(), *id)))
                    .collect::<Result<Vec<_>, String>>()?;
                self.eval_block(&named, &|id| self.leaf(id))?
            }
            Stmt::Let(l, e) => {
                let (n, e) = (self.local_name(*l)?, self.expr(e)?);
                quote!(let #n = #e;)
            }
            Stmt::Unpack(ls, e) => {
                let pats = ls
                    .iter()
                    .map(|l| match l {
                        Some(l) if self.local_is_read(*l) => {
                            self.local_name(*l).map(|n| quote!(#n))
                        }
                        _ => Ok(quote!(_)),
                    })
                    .collect::<Result<Vec<_>, String>>()?;
                let e = self.expr(e)?;
                quote!(let [#(#pats),*] = #e;)
            }
            Stmt::Set(r, e) => {
                let (r, e) = (self.reg_name(*r)?, self.expr(e)?);
                quote!(self.#r = #e;)
            }
            Stmt::Store { reg, index, value } => {
                let (r, i, v) = (self.reg_name(*reg)?, self.expr(index)?, self.expr(value)?);
                quote! {
                    if let ::core::option::Option::Some(__elem) = self.#r.get_mut(#i) {
                        *__elem = #v;
                    }
                }
            }
            Stmt::If(c, a, b) => {
                let (c, a) = (self.expr(c)?, self.stmts(a)?);
                match b.as_slice() {
                    [] => quote!(if #c { #a }),
                    [nested @ Stmt::If(..)] => {
                        let b = self.stmt(nested)?;
                        quote!(if #c { #a } else #b)
                    }
                    _ => {
                        let b = self.stmts(b)?;
                        quote!(if #c { #a } else { #b })
                    }
                }
            }
            Stmt::FaultUnless(c) => {
                let c = self.operand(c, 7)?;
                quote!(if !#c { return self.fault(); })
            }
            Stmt::Ode {
                rk4,
                state,
                syms,
                rhs,
            } => self.ode(*rk4, *state, syms, rhs)?,
            Stmt::Lookup {
                table,
                x,
                values,
                slopes,
            } => {
                let f = self.const_name(*table)?;
                let x = self.expr(x)?;
                let v = values
                    .iter()
                    .map(|l| self.local_name(*l))
                    .collect::<Result<Vec<_>, _>>()?;
                let d = slopes
                    .iter()
                    .map(|l| self.local_name(*l))
                    .collect::<Result<Vec<_>, _>>()?;
                quote! {
                    let ::core::option::Option::Some(([#(#v),*], [#(#d),*])) = Self::#f.lookup(#x) else {
                        return self.fault();
                    };
                }
            }
        })
    }

    /// Whether any expression or evaluated arena id of the program reads the local.
    pub(super) fn local_is_read(&self, l: crate::program::LocalId) -> bool {
        let syms: Vec<Id> = self
            .p
            .bindings
            .iter()
            .filter(|(_, b)| *b == Binding::Var(Var::Local(l)))
            .map(|(s, _)| *s)
            .collect();
        let read = std::cell::Cell::new(false);
        visit_program(
            self.p,
            &mut |e| {
                e.for_each_var(&mut |v| {
                    if v == Var::Local(l) {
                        read.set(true);
                    }
                })
            },
            &mut |ids| {
                if ids
                    .iter()
                    .any(|&e| syms.iter().any(|&s| self.arena.depends_on(e, s)))
                {
                    read.set(true);
                }
            },
        );
        read.get()
    }

    pub(super) fn const_name(&self, c: crate::program::ConstId) -> Result<Ident, String> {
        ident(
            &self
                .p
                .constant(c)
                .ok_or("a constant that does not exist")?
                .name,
        )
    }

    /// `self.x = Self::RK4.step(&self.x, t, |t, __x| { … })`.
    pub(super) fn ode(
        &self,
        rk4: crate::program::ConstId,
        state: crate::program::RegId,
        syms: &[Id],
        rhs: &[Id],
    ) -> Result<TokenStream, String> {
        let ty = &self.ty;
        let f = self.const_name(rk4)?;
        let r = self.reg_name(state)?;
        let n = Literal::usize_unsuffixed(syms.len());
        let names: Vec<String> = (0..syms.len()).map(|i| format!("__x{i}")).collect();
        let outs: Vec<(String, Id)> = rhs
            .iter()
            .enumerate()
            .map(|(i, &e)| (format!("__d{i}"), e))
            .collect();
        let t_sym = self
            .p
            .bindings
            .iter()
            .find(|(_, b)| *b == Binding::Var(Var::Time))
            .map(|(s, _)| *s);
        let leaf = |id: Id| -> Option<TokenStream> {
            if Some(id) == t_sym {
                return Some(quote!(t));
            }
            let i = syms.iter().position(|s| *s == id)?;
            let n = ident(names.get(i)?).ok()?;
            Some(quote!(#n))
        };
        let body = self.eval_block(&outs, &leaf)?;
        let uses = |s: Id| rhs.iter().any(|&e| self.arena.depends_on(e, s));
        let pats = syms
            .iter()
            .zip(&names)
            .map(|(&s, n)| {
                if uses(s) {
                    ident(n).map(|i| quote!(#i))
                } else {
                    Ok(quote!(_))
                }
            })
            .collect::<Result<Vec<_>, String>>()?;
        let tpat = if t_sym.is_some_and(uses) {
            quote!(t)
        } else {
            quote!(_t)
        };
        let ds = (0..syms.len())
            .map(|i| ident(&format!("__d{i}")))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(quote! {
            self.#r = Self::#f.step(&self.#r, t, |#tpat: #ty, __x: &[#ty; #n]| -> [#ty; #n] {
                let [#(#pats),*] = *__x;
                #body
                [#(#ds),*]
            });
        })
    }
}

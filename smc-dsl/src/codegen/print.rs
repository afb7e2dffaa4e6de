//! Printing a [`Program`] as Rust: the one controller shell of every scheme.
//!
//! The struct holds the fault counter and the registers; `step` unpacks the measured arguments,
//! rejects non-finite measurements, runs the tasks and returns the output struct. Everything is
//! named by absolute path (`::smc_runtime::…`, `::core::…`), every generated local carries the
//! `__` prefix the DSL reserves (or is a reserved word such as `sigma`), and no statement can
//! panic: arrays are destructured whole or accessed with `get`, casts saturate.

use super::report::report_tokens;
use super::{emit_scalar, lit, scalar_ty};
use crate::design::DesignReport;
use crate::ir::Scalar;
use crate::program::{
    AccessorTy, Bin, Binding, Call, ConstValue, Elem, Expr, Init, Len, Program, Stmt, Ty, Un, Var,
};
use crate::sym::{emit, Arena, Id};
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
    fn real(&self) -> TokenStream {
        let ty = &self.ty;
        quote!(<#ty as ::smc_runtime::Real>)
    }

    fn lit(&self, v: f64) -> Result<TokenStream, String> {
        lit(v, self.s)
    }

    fn ty_tokens(&self, ty: Ty) -> Result<TokenStream, String> {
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

    fn len_tokens(&self, len: Len) -> Result<TokenStream, String> {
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

    fn local_name(&self, l: crate::program::LocalId) -> Result<Ident, String> {
        ident(&self.p.local(l).ok_or("a local that does not exist")?.name)
    }

    fn reg_name(&self, r: crate::program::RegId) -> Result<Ident, String> {
        ident(&self.p.reg(r).ok_or("a register that does not exist")?.name)
    }

    fn var(&self, v: Var) -> Result<TokenStream, String> {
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

    /// Precedence of an expression's outermost operator (higher binds tighter).
    fn prec(e: &Expr) -> u8 {
        match e {
            Expr::Bin(op, ..) => match op {
                Bin::Or => 1,
                Bin::And => 2,
                Bin::Lt | Bin::Le | Bin::Gt | Bin::Ge | Bin::Eq => 3,
                Bin::Add | Bin::Sub => 4,
                Bin::Mul | Bin::Div | Bin::Rem => 5,
                Bin::Min | Bin::Max | Bin::Powf => 9,
            },
            Expr::Un(Un::Neg | Un::Not, _) => 6,
            Expr::Un(Un::ToIndex, _) => 5,
            Expr::If(..) => 0,
            Expr::Real(v) if *v < 0.0 => 6,
            _ => 9,
        }
    }

    /// `e` as an operand that must bind at least as tightly as `min`.
    fn operand(&self, e: &Expr, min: u8) -> Result<TokenStream, String> {
        let t = self.expr(e)?;
        // wrapping index arithmetic prints as a method call, which binds like a primary
        let method = matches!(e, Expr::Bin(Bin::Add | Bin::Sub | Bin::Mul | Bin::Rem, a, _)
            if matches!(self.p.expr_ty(a), Ok(Ty::Index | Ty::Count)));
        if !method && Self::prec(e) < min {
            Ok(quote!((#t)))
        } else {
            Ok(t)
        }
    }

    fn expr(&self, e: &Expr) -> Result<TokenStream, String> {
        let real = self.real();
        Ok(match e {
            Expr::Real(v) => self.lit(*v)?,
            Expr::Bool(b) => quote!(#b),
            Expr::Index(i) => {
                let l = Literal::usize_suffixed(*i);
                quote!(#l)
            }
            Expr::Count(c) => {
                let l = Literal::u32_suffixed(*c);
                quote!(#l)
            }
            Expr::Len(Len::Fixed(n)) => {
                let l = Literal::usize_suffixed(*n);
                quote!(#l)
            }
            Expr::Len(l) => self.len_tokens(*l)?,
            Expr::Filter(c, y, u) => {
                let (c, y, u) = (self.const_name(*c)?, self.expr(y)?, self.expr(u)?);
                quote!(Self::#c.next(#y, #u))
            }
            Expr::Var(v) => self.var(*v)?,
            Expr::Un(op, a) => match op {
                Un::Neg => {
                    let a = self.operand(a, 7)?;
                    quote!(-#a)
                }
                Un::Not => {
                    let a = self.operand(a, 7)?;
                    quote!(!#a)
                }
                Un::Abs => {
                    let a = self.expr(a)?;
                    quote!(#real::abs(#a))
                }
                Un::Sqrt => {
                    let a = self.expr(a)?;
                    quote!(#real::sqrt(#a))
                }
                Un::IsFinite => {
                    let a = self.expr(a)?;
                    quote!(#real::is_finite(#a))
                }
                Un::ToIndex => {
                    let a = self.operand(a, 7)?;
                    quote!(#a as usize)
                }
            },
            Expr::Bin(op, a, b) => self.binary(*op, a, b)?,
            Expr::Call(block, args) => self.call(*block, args)?,
            Expr::If(c, a, b) => {
                let c = self.expr(c)?;
                let a = self.expr(a)?;
                let tail = self.expr(b)?;
                if matches!(**b, Expr::If(..)) {
                    // `else if`, not `else { if … }` (clippy's `collapsible_else_if`)
                    quote!(if #c { #a } else #tail)
                } else {
                    quote!(if #c { #a } else { #tail })
                }
            }
            Expr::Array(items) => {
                let items = items
                    .iter()
                    .map(|i| self.expr(i))
                    .collect::<Result<Vec<_>, _>>()?;
                quote!([#(#items),*])
            }
            Expr::Load(reg, i) => {
                let r = self.reg_name(*reg)?;
                let i = self.expr(i)?;
                let zero = match self.p.reg(*reg).map(|x| x.ty) {
                    Some(Ty::Array(Elem::Bool, _)) => quote!(false),
                    _ => self.lit(0.0)?,
                };
                quote!(self.#r.get(#i).copied().unwrap_or(#zero))
            }
        })
    }

    fn binary(&self, op: Bin, a: &Expr, b: &Expr) -> Result<TokenStream, String> {
        let real = self.real();
        let p = Self::prec(&Expr::Bin(op, Box::new(a.clone()), Box::new(b.clone())));
        let call = |m: &str| -> Result<TokenStream, String> {
            let m = Ident::new(m, Span::call_site());
            let (a, b) = (self.expr(a)?, self.expr(b)?);
            Ok(quote!(#real::#m(#a, #b)))
        };
        match op {
            Bin::Min => return call("min"),
            Bin::Max => return call("max"),
            Bin::Powf => return call("powf"),
            Bin::Rem => {
                // `checked_rem` so that a zero divisor is 0, not a panic
                let (a, b) = (self.operand(a, 9)?, self.expr(b)?);
                return Ok(quote!(#a.checked_rem(#b).unwrap_or(0)));
            }
            _ => {}
        }
        let counter = matches!(self.p.expr_ty(a), Ok(Ty::Index | Ty::Count));
        if counter && matches!(op, Bin::Add | Bin::Sub | Bin::Mul) {
            // indices and counters wrap: no overflow panic path in a debug build
            let m = Ident::new(
                match op {
                    Bin::Add => "wrapping_add",
                    Bin::Sub => "wrapping_sub",
                    _ => "wrapping_mul",
                },
                Span::call_site(),
            );
            let (a, b) = (self.operand(a, 9)?, self.expr(b)?);
            return Ok(quote!(#a.#m(#b)));
        }
        // left-associative: the left operand may share the precedence, the right must bind tighter
        // (comparisons do not chain: both sides tighter)
        let (lmin, rmin) = match op {
            Bin::Lt | Bin::Le | Bin::Gt | Bin::Ge | Bin::Eq => (p + 1, p + 1),
            // `&&` and `||` are associative (short-circuit included): no parentheses for a
            // right operand of the same operator; an `&&` inside `||` is parenthesised to read
            // unambiguously (floating `+` and `*` are not associative: they keep theirs)
            Bin::And => (p, p),
            Bin::Or => (p + 1, p + 1),
            _ => (p, p + 1),
        };
        let (lmin, rmin) = match (op, a, b) {
            (Bin::Or, Expr::Bin(Bin::Or, ..), _) => (p, rmin),
            (Bin::Or, _, Expr::Bin(Bin::Or, ..)) => (lmin, p),
            _ => (lmin, rmin),
        };
        let (l, r) = (self.operand(a, lmin)?, self.operand(b, rmin)?);
        let sym = match op {
            Bin::Add => quote!(+),
            Bin::Sub => quote!(-),
            Bin::Mul => quote!(*),
            Bin::Div => quote!(/),
            Bin::Lt => quote!(<),
            Bin::Le => quote!(<=),
            Bin::Gt => quote!(>),
            Bin::Ge => quote!(>=),
            Bin::Eq => quote!(==),
            Bin::And => quote!(&&),
            Bin::Or => quote!(||),
            Bin::Min | Bin::Max | Bin::Powf | Bin::Rem => quote!(),
        };
        Ok(quote!(#l #sym #r))
    }

    fn call(&self, block: Call, args: &[Expr]) -> Result<TokenStream, String> {
        let a = args
            .iter()
            .map(|x| self.expr(x))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(match block {
            Call::Sign => quote!(::smc_runtime::switching::sign(#(#a),*)),
            Call::Sat => quote!(::smc_runtime::switching::sat(#(#a),*)),
            Call::Zinober => quote!(::smc_runtime::switching::zinober(#(#a),*)),
            Call::NewFractionalUnit => {
                quote!(::smc_runtime::switching::new_fractional_unit(#(#a),*))
            }
            Call::Unit => quote!(::smc_runtime::vector::unit(&#(#a),*)),
            Call::Norm => quote!(::smc_runtime::vector::norm(&#(#a),*)),
        })
    }

    /// The leaf of an arena symbol in a block.
    fn leaf(&self, id: Id) -> Option<TokenStream> {
        match self.p.binding(id)? {
            Binding::Var(v) => self.var(v).ok(),
            Binding::Value(v) => self.lit(v).ok(),
        }
    }

    fn eval_block(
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

    fn stmts(&self, body: &[Stmt]) -> Result<TokenStream, String> {
        let mut out = TokenStream::new();
        for s in body {
            out.extend(self.stmt(s)?);
        }
        Ok(out)
    }

    fn stmt(&self, s: &Stmt) -> Result<TokenStream, String> {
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
    fn local_is_read(&self, l: crate::program::LocalId) -> bool {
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

    fn const_name(&self, c: crate::program::ConstId) -> Result<Ident, String> {
        ident(
            &self
                .p
                .constant(c)
                .ok_or("a constant that does not exist")?
                .name,
        )
    }

    /// `self.x = Self::RK4.step(&self.x, t, |t, __x| { … })`.
    fn ode(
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

    fn init(&self, ty: Ty, init: &Init) -> Result<TokenStream, String> {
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

    fn constant(&self, c: &crate::program::Const) -> Result<TokenStream, String> {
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
                let v = super::report::f64_tokens(*v);
                quote!(#vis const #name: f64 = #v;)
            }
            ConstValue::Usize(v) => {
                let v = Literal::usize_unsuffixed(*v);
                quote!(#vis const #name: usize = #v;)
            }
            ConstValue::F64s(v) => {
                let n = Literal::usize_unsuffixed(v.len());
                let v = v.iter().map(|x| super::report::f64_tokens(*x));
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
    fn arg_pattern(&self, arg: usize) -> Result<TokenStream, String> {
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

    fn controller(&self, report: &DesignReport) -> Result<TokenStream, String> {
        let p = self.p;
        let ty = &self.ty;
        let real = self.real();
        let name = ident(&p.name)?;
        let out_name = ident(&format!("{}Output", p.name))?;
        let generics_decl = p
            .generics
            .iter()
            .map(|g| {
                let (n, d) = (ident(&g.name)?, Literal::usize_unsuffixed(g.default));
                Ok(quote!(const #n: usize = #d))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let generics_use = p
            .generics
            .iter()
            .map(|g| ident(&g.name).map(|n| quote!(#n)))
            .collect::<Result<Vec<_>, String>>()?;
        let (gdecl, guse, gimpl) = if p.generics.is_empty() {
            (quote!(), quote!(), quote!())
        } else {
            let bare = p
                .generics
                .iter()
                .map(|g| ident(&g.name).map(|n| quote!(const #n: usize)))
                .collect::<Result<Vec<_>, String>>()?;
            (
                quote!(<#(#generics_decl),*>),
                quote!(<#(#generics_use),*>),
                quote!(<#(#bare),*>),
            )
        };
        let multi = p.is_multi_rate();
        let mut fields = Vec::new();
        let mut inits = Vec::new();
        for r in &p.regs {
            let (n, t) = (ident(&r.name)?, self.ty_tokens(r.ty)?);
            let v = self.init(r.ty, &r.init)?;
            fields.push(quote!(#n: #t,));
            inits.push(quote!(#n: #v,));
        }
        let (tick_field, tick_init) = if multi {
            (quote!(__tick: u32,), quote!(__tick: 0,))
        } else {
            (quote!(), quote!())
        };
        let docs = p.docs.iter().map(|l| quote!(#[doc = #l]));
        let scheme_doc = format!("Generated by smc ({}). Control law:", p.scheme_doc);
        let law_doc = p.law_doc.iter().map(|l| quote!(#[doc = #l]));
        let out_doc = format!("Output of one sample of [`{}`].", p.name);
        let out_fields = p
            .outputs
            .iter()
            .map(|o| {
                let (n, t, d) = (ident(&o.name)?, self.ty_tokens(o.ty)?, doc(&o.doc));
                Ok(quote!(#d pub #n: #t,))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let out_values = p
            .outputs
            .iter()
            .map(|o| {
                let n = ident(&o.name)?;
                if let Expr::Var(Var::Local(l)) = &o.value {
                    if p.local(*l).is_some_and(|x| x.name == o.name) {
                        return Ok(quote!(#n,));
                    }
                }
                let v = self.expr(&o.value)?;
                Ok(quote!(#n: #v,))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let ts = self.lit(p.sample_time)?;
        let report = report_tokens(report);
        let mut arg_consts = Vec::new();
        for a in &p.args {
            if let Some(c) = &a.names_const {
                let (c, d) = (ident(c)?, doc(&a.names_doc));
                let n = Literal::usize_unsuffixed(a.elems.len());
                let names = &a.elems;
                arg_consts.push(quote!(#d pub const #c: [&'static str; #n] = [#(#names),*];));
            }
        }
        let ni = Literal::usize_unsuffixed(p.inputs.len());
        let inputs = &p.inputs;
        let consts = p
            .consts
            .iter()
            .map(|c| self.constant(c))
            .collect::<Result<Vec<_>, String>>()?;
        let params = p
            .args
            .iter()
            .map(|a| {
                let n = ident(&a.name)?;
                let len = Literal::usize_unsuffixed(a.elems.len());
                Ok(quote!(#n: &[#ty; #len]))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let binds = (0..p.args.len())
            .map(|i| self.arg_pattern(i))
            .collect::<Result<Vec<_>, String>>()?;
        let arg_names = p
            .args
            .iter()
            .map(|a| ident(&a.name))
            .collect::<Result<Vec<_>, String>>()?;
        let tick = if multi {
            let period = Literal::u32_suffixed(p.tick_period());
            quote! {
                let __tick = self.__tick;
                self.__tick = if __tick.wrapping_add(1) >= #period { 0 } else { __tick.wrapping_add(1) };
            }
        } else {
            quote!()
        };
        let mut tasks = TokenStream::new();
        for t in &p.tasks {
            let body = self.stmts(&t.body)?;
            if t.divisor > 1 {
                let d = Literal::u32_suffixed(t.divisor);
                // `checked_rem`: no `%` a user's clippy would rewrite, and no panic path
                tasks.extend(
                    quote!(if __tick.checked_rem(#d) == ::core::option::Option::Some(0) { #body }),
                );
            } else {
                tasks.extend(body);
            }
        }
        let functions = p
            .functions
            .iter()
            .map(|f| self.function(f))
            .collect::<Result<Vec<_>, String>>()?;
        let accessors = p
            .accessors
            .iter()
            .map(|a| {
                let (n, d) = (ident(&a.name)?, doc(&a.doc));
                let v = self.expr(&a.value)?;
                Ok(match a.ty {
                    AccessorTy::Plain(t) => {
                        let t = self.ty_tokens(t)?;
                        quote!(#d pub fn #n(&self) -> #t { #v })
                    }
                    AccessorTy::OptionReal => {
                        let w = self.expr(a.when.as_ref().ok_or("an optional accessor without a condition")?)?;
                        quote! {
                            #d
                            pub fn #n(&self) -> ::core::option::Option<#ty> {
                                if #w { ::core::option::Option::Some(#v) } else { ::core::option::Option::None }
                            }
                        }
                    }
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        let step_doc = doc(&match p.args.as_slice() {
            [a] if a.name == "x" => {
                "One control sample at time `t` for the measured state `x`.".to_string()
            }
            args => format!(
                "One control sample at time `t` for the measured signals {}.",
                args.iter()
                    .map(|a| format!("`{}`", a.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        });
        Ok(quote! {
            #(#docs)*
            #[doc = ""]
            #[doc = #scheme_doc]
            #(#law_doc)*
            #[derive(Clone, Debug)]
            #[allow(non_snake_case)]
            pub struct #name #gdecl {
                faults: u32,
                #tick_field
                #(#fields)*
            }

            #[automatically_derived]
            impl #gimpl ::core::default::Default for #name #guse {
                fn default() -> Self {
                    Self::new()
                }
            }

            #[doc = #out_doc]
            #[derive(Clone, Copy, Debug, Default, PartialEq)]
            #[allow(non_snake_case)]
            pub struct #out_name {
                #(#out_fields)*
                /// Set when a measurement or the result was not finite; `u` is then 0.
                pub fault: bool,
            }

            // the user's names (states, parameters, estimates) become bindings and accessors
            #[allow(non_snake_case)]
            impl #gimpl #name #guse {
                /// Sample time T_s in seconds.
                pub const SAMPLE_TIME: #ty = #ts;
                #(#arg_consts)*
                /// Names of the inputs, in the order of `u`.
                pub const INPUTS: [&'static str; #ni] = [#(#inputs),*];
                /// The design report: every checked condition with its numbers.
                pub const REPORT: ::smc_runtime::report::DesignReport = #report;
                #(#consts)*

                /// A controller in its initial state.
                pub const fn new() -> Self {
                    Self { faults: 0, #tick_init #(#inits)* }
                }

                /// Return to the initial state.
                pub fn reset(&mut self) {
                    *self = Self::new();
                }

                /// Number of samples that produced a fault output since the last reset.
                pub fn faults(&self) -> u32 {
                    self.faults
                }

                #step_doc
                #[inline]
                pub fn step(&mut self, t: #ty, #(#params),*) -> #out_name {
                    #(#binds)*
                    #tick
                    if !(#real::is_finite(t) #(&& #arg_names.iter().all(|__v| #real::is_finite(*__v)))*) {
                        return self.fault();
                    }
                    #tasks
                    #out_name { #(#out_values)* fault: false }
                }

                #(#functions)*
                #(#accessors)*

                #[cold]
                fn fault(&mut self) -> #out_name {
                    self.faults = self.faults.saturating_add(1);
                    #out_name { fault: true, ..#out_name::default() }
                }
            }
        })
    }

    fn function(&self, f: &crate::program::Function) -> Result<TokenStream, String> {
        let ty = &self.ty;
        let n = ident(&f.name)?;
        let d = doc(&f.doc);
        let len = Literal::usize_unsuffixed(f.values.len());
        let t_sym = self
            .p
            .bindings
            .iter()
            .find(|(_, b)| *b == Binding::Var(Var::Time))
            .map(|(s, _)| *s);
        let leaf = |id: Id| -> Option<TokenStream> { (Some(id) == t_sym).then(|| quote!(t)) };
        // a function is a scope of its own: its temporaries start again at `__t0`
        let outer = self.blocks.replace(0);
        let body = self.eval_block(&f.values, &leaf);
        self.blocks.set(outer);
        let body = body?;
        let names = f
            .values
            .iter()
            .map(|(n, _)| ident(n))
            .collect::<Result<Vec<_>, _>>()?;
        let uses_t =
            t_sym.is_some_and(|t| f.values.iter().any(|(_, e)| self.arena.depends_on(*e, t)));
        let tp = if uses_t { quote!(t) } else { quote!(_t) };
        Ok(quote! {
            #d
            pub fn #n(#tp: #ty) -> [#ty; #len] {
                #body
                [#(#names),*]
            }
        })
    }
}

/// Visit every expression and every evaluated arena id of the program's statements and outputs.
///
/// The right-hand sides of [`Stmt::Ode`] are not visited: they are evaluated in a closure over
/// the ODE's own state, not over the sample's variables.
pub(crate) fn visit_program(p: &Program, expr: &mut dyn FnMut(&Expr), ids: &mut dyn FnMut(&[Id])) {
    fn stmts(body: &[Stmt], expr: &mut dyn FnMut(&Expr), ids: &mut dyn FnMut(&[Id])) {
        for s in body {
            match s {
                Stmt::Eval(outs) => {
                    let v: Vec<Id> = outs.iter().map(|o| o.1).collect();
                    ids(&v);
                }
                Stmt::Let(_, e) | Stmt::Unpack(_, e) | Stmt::Set(_, e) | Stmt::FaultUnless(e) => {
                    expr(e)
                }
                Stmt::Store { index, value, .. } => {
                    expr(index);
                    expr(value);
                }
                Stmt::If(c, a, b) => {
                    expr(c);
                    stmts(a, expr, ids);
                    stmts(b, expr, ids);
                }
                Stmt::Ode { .. } => {}
                Stmt::Lookup { x, .. } => expr(x),
            }
        }
    }
    for t in &p.tasks {
        stmts(&t.body, expr, ids);
    }
    for o in &p.outputs {
        expr(&o.value);
    }
}

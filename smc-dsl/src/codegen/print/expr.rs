//! Expressions: operators with Rust precedence, runtime-block calls, arena leaves.

use super::Printer;
use crate::program::{Bin, Binding, Call, Elem, Expr, Len, Ty, Un};
use crate::sym::Id;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

impl Printer<'_> {
    /// Precedence of an expression's outermost operator (higher binds tighter).
    pub(super) fn prec(e: &Expr) -> u8 {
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
    pub(super) fn operand(&self, e: &Expr, min: u8) -> Result<TokenStream, String> {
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

    pub(super) fn expr(&self, e: &Expr) -> Result<TokenStream, String> {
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

    pub(super) fn binary(&self, op: Bin, a: &Expr, b: &Expr) -> Result<TokenStream, String> {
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

    pub(super) fn call(&self, block: Call, args: &[Expr]) -> Result<TokenStream, String> {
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
            Call::Onset => quote!(::smc_runtime::time::onset(#(#a),*)),
        })
    }

    /// The leaf of an arena symbol in a block.
    pub(super) fn leaf(&self, id: Id) -> Option<TokenStream> {
        match self.p.binding(id)? {
            Binding::Var(v) => self.var(v).ok(),
            Binding::Value(v) => self.lit(v).ok(),
        }
    }
}

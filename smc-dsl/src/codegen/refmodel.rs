//! A reference model ODE inside the controller (thesis (2.2), (2.40)): its state, its bindings and
//! one RK4 step per sample (the reference is then exact to O(T_s⁴) and needs no measurement).

use super::{emit_block, lit, scalar_ty};
use crate::ir::{Model, Scalar};
use crate::sym::Id;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// Code pieces for a reference model; all empty when the reference is explicit in `t`.
#[derive(Default)]
pub struct RefModelCode {
    /// `xd: [T; N],` field.
    pub field: TokenStream,
    /// `xd: [x1d(0), …],` initialiser.
    pub init: TokenStream,
    /// `let [x1d, x2d] = self.xd;`
    pub bind: TokenStream,
    /// Leaves mapping the reference symbols to the bound names.
    pub leaves: Vec<(Id, TokenStream)>,
    /// `self.xd = rk4(…)` at the end of `step`.
    pub update: TokenStream,
    /// `pub fn reference_state(&self) -> [T; N]`.
    pub accessor: TokenStream,
}

/// Generate the pieces, or empty ones for an explicit reference.
pub fn reference_model(m: &Model, s: Scalar) -> Result<RefModelCode, String> {
    let Some(r) = &m.reference else {
        return Ok(RefModelCode::default());
    };
    let Some(model) = &r.model else {
        return Ok(RefModelCode::default());
    };
    let ty = scalar_ty(s);
    let n = proc_macro2::Literal::usize_unsuffixed(r.syms.len());
    let names: Vec<_> = r.syms.iter().map(|x| format_ident!("{}", x.name)).collect();
    let init = model.init.iter().map(|v| lit(*v, s));
    let leaves: Vec<(Id, TokenStream)> = r
        .syms
        .iter()
        .zip(&names)
        .map(|(x, n)| (x.id, quote!(#n)))
        .collect();
    let mut fleaves = leaves.clone();
    fleaves.push((m.t, quote!(t)));
    let outs: Vec<(String, Id)> = model
        .rhs
        .iter()
        .enumerate()
        .map(|(i, &e)| (format!("__d{i}"), e))
        .collect();
    let body = emit_block(m, &outs, s, &fleaves)?;
    let ds: Vec<_> = (0..r.syms.len()).map(|i| format_ident!("__d{i}")).collect();
    let used_t = model.rhs.iter().any(|&e| m.arena.depends_on(e, m.t));
    let tpat = if used_t { quote!(t) } else { quote!(_t) };
    let pats = r.syms.iter().zip(&names).map(|(x, n)| {
        if model.rhs.iter().any(|&e| m.arena.depends_on(e, x.id)) {
            quote!(#n)
        } else {
            quote!(_)
        }
    });
    let h = lit(m.sample_time, s);
    let half = lit(0.5 * m.sample_time, s);
    let sixth = lit(m.sample_time / 6.0, s);
    let two = lit(2.0, s);
    Ok(RefModelCode {
        field: quote!(xd: [#ty; #n],),
        init: quote!(xd: [#(#init),*],),
        bind: quote!(let [#(#names),*] = self.xd;),
        leaves,
        update: quote! {
            // one RK4 step of the reference model over [t, t + T_s]
            let __psi = |#tpat: #ty, __xd: &[#ty; #n]| -> [#ty; #n] {
                let [#(#pats),*] = *__xd;
                #body
                [#(#ds),*]
            };
            let __axpy = |__a: &[#ty; #n], __c: #ty, __b: &[#ty; #n]| -> [#ty; #n] {
                let mut __out = *__a;
                for (__o, __bi) in __out.iter_mut().zip(__b.iter()) {
                    *__o += __c * *__bi;
                }
                __out
            };
            let __x0 = self.xd;
            let __k1 = __psi(t, &__x0);
            let __k2 = __psi(t + #half, &__axpy(&__x0, #half, &__k1));
            let __k3 = __psi(t + #half, &__axpy(&__x0, #half, &__k2));
            let __k4 = __psi(t + #h, &__axpy(&__x0, #h, &__k3));
            let mut __next = __x0;
            for (((__xn, __a), (__b, __c)), __d) in __next.iter_mut().zip(__k1.iter()).zip(__k2.iter().zip(__k3.iter())).zip(__k4.iter()) {
                *__xn += #sixth * (*__a + #two * *__b + #two * *__c + *__d);
            }
            self.xd = __next;
        },
        accessor: quote! {
            /// The reference model's current state x_d (advanced one sample per `step`).
            pub fn reference_state(&self) -> [#ty; #n] {
                self.xd
            }
        },
    })
}

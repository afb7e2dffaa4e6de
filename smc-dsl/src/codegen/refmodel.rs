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
        .map(|(i, &e)| (format!("d{i}"), e))
        .collect();
    let body = emit_block(m, &outs, s, &fleaves)?;
    let ds: Vec<_> = (0..r.syms.len()).map(|i| format_ident!("d{i}")).collect();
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
            let psi = |#tpat: #ty, xd: &[#ty; #n]| -> [#ty; #n] {
                let [#(#pats),*] = *xd;
                #body
                [#(#ds),*]
            };
            let axpy = |a: &[#ty; #n], c: #ty, b: &[#ty; #n]| -> [#ty; #n] {
                let mut out = *a;
                for (o, bi) in out.iter_mut().zip(b.iter()) {
                    *o += c * *bi;
                }
                out
            };
            let x0 = self.xd;
            let k1 = psi(t, &x0);
            let k2 = psi(t + #half, &axpy(&x0, #half, &k1));
            let k3 = psi(t + #half, &axpy(&x0, #half, &k2));
            let k4 = psi(t + #h, &axpy(&x0, #h, &k3));
            let mut next = x0;
            for (((xn, a), (b, c)), d) in next.iter_mut().zip(k1.iter()).zip(k2.iter().zip(k3.iter())).zip(k4.iter()) {
                *xn += #sixth * (*a + #two * *b + #two * *c + *d);
            }
            self.xd = next;
        },
        accessor: quote! {
            /// The reference model's current state x_d (advanced one sample per `step`).
            pub fn reference_state(&self) -> [#ty; #n] {
                self.xd
            }
        },
    })
}

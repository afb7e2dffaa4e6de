//! Code for the Nussbaum-gain adaptive VSC (chapter 5): u = v(k)·z with
//! z = (σ + θ)/a + (β_η|c_η/a| + ε)·sign(aσ), and k ← k + T_s·a·σ·z (forward Euler of
//! k̇ = aσz, see [`crate::design::nussbaum`] for why). Nothing depends on the sign of b.

use super::shell::{shell, Shell};
use super::{lit, scalar_ty};
use crate::design::nussbaum::NussbaumDesign;
use crate::ir::{Model, Scalar};
use proc_macro2::TokenStream;
use quote::quote;

/// The controller.
pub fn controller(m: &Model, d: &NussbaumDesign, s: Scalar) -> Result<TokenStream, String> {
    let ty = scalar_ty(s);
    // sign(a·σ); a = ±1 (σ = ±e for n = 1) without the multiplication
    let a_sigma = if d.a == 1.0 {
        quote!(sigma)
    } else if d.a == -1.0 {
        quote!(-sigma)
    } else {
        let a = lit(d.a, s);
        quote!(#a * sigma)
    };
    let step = lit(m.sample_time * d.a, s);
    let k0 = lit(d.k0, s);
    shell(Shell {
        m,
        s,
        report: &d.report,
        scheme_doc: "Nussbaum-gain adaptive VSC for an unknown control direction, thesis (5.2)–(5.3), Remark 5.1",
        u_c_doc: "The part v(k)·z_c of u that does not switch (z = z_c + z_gain·sign(aσ), u = v(k)·z).",
        fields: quote! { k: #ty, },
        init: quote! { k: #k0, },
        outputs: vec![
            ("sigma".into(), d.sigma),
            ("__z_c".into(), d.z_c),
            ("__z_gain".into(), d.z_gain),
            ("__v".into(), d.v),
        ],
        law: quote! {
            let __sw = ::smc_runtime::switching::sign(#a_sigma);
            let __z = __z_c + __z_gain * __sw;
            let u_c = __v * __z_c;
            let u_s = __v * __z_gain * __sw;
            let __u = __v * __z;
        },
        post: quote! {
            // k̇ = a·σ·z, forward Euler with this sample's σ and z; a step that overflows
            // (hostile measurements) keeps the last finite k instead of poisoning every later sample
            let __k_next = __k + #step * sigma * __z;
            if <#ty as ::smc_runtime::Real>::is_finite(__k_next) {
                self.k = __k_next;
            }
        },
        out_fields: quote! {
            /// The adaptive gain k used in this sample.
            pub k: #ty,
            /// The Nussbaum function value v(k).
            pub v: #ty,
            /// z of (5.3): u = v(k)·z.
            pub z: #ty,
        },
        out_values: quote!(k: __k, v: __v, z: __z,),
        items: quote! {
            /// The adaptive gain k the next sample will use.
            pub fn gain(&self) -> #ty {
                self.k
            }
        },
        inputs: 1,
        pre: quote! { let __k = self.k; },
        extra_leaves: vec![(d.k, quote!(__k))],
    })
}

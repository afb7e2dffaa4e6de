//! Code for the chapter-3 `hinf` scheme: σ, u_c (3.16) and the smoothed unit vector u_s (3.34)
//! are expressions derived at design time; the law is u = u_c + u_s (3.15).

use super::shell::{shell, Shell};
use crate::design::hinf::HinfDesign;
use crate::ir::{Model, Scalar};
use proc_macro2::TokenStream;
use quote::quote;

/// The controller struct, its output type and its `impl`.
pub fn controller(m: &Model, d: &HinfDesign, s: Scalar) -> Result<TokenStream, String> {
    let ([sigma], [u_c], [u_s]) = (&d.sigma[..], &d.u_c[..], &d.u_s[..]) else {
        return Err("the generated `hinf` controller is single-input for now (x2 and u scalars); the multi-input law is designed but not emitted".into());
    };
    shell(Shell {
        m,
        s,
        report: &d.report,
        scheme_doc: "nonlinear H∞ sliding surface for a cascaded system, thesis chapter 3",
        fields: TokenStream::new(),
        init: TokenStream::new(),
        outputs: vec![
            ("sigma".into(), *sigma),
            ("u_c".into(), *u_c),
            ("u_s".into(), *u_s),
        ],
        law: quote! {
            let u = u_c + u_s;
        },
        post: TokenStream::new(),
        out_fields: TokenStream::new(),
        out_values: TokenStream::new(),
        items: TokenStream::new(),
    })
}

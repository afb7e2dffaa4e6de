//! Code for the classic scheme: u = u_c − k·s(σ).

use super::shell::{shell, Shell};
use super::{emit_block, lit, scalar_ty};
use crate::design::classic::ClassicDesign;
use crate::design::smoothing::Switching;
use crate::ir::{Model, Scalar};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The call of the switching function with its folded constants.
fn switching_call(sw: &Switching, s: Scalar) -> TokenStream {
    match *sw {
        Switching::Sign => quote!(::smc_runtime::switching::sign(sigma)),
        Switching::Sat { alpha } => {
            let a = lit(alpha, s);
            quote!(::smc_runtime::switching::sat(sigma, #a))
        }
        Switching::Zinober { delta, .. } => {
            let d = lit(delta, s);
            quote!(::smc_runtime::switching::zinober(sigma, #d))
        }
        Switching::NewFractional { delta, delta1, .. } => {
            let (d, d1) = (lit(delta, s), lit(delta1, s));
            quote!(::smc_runtime::switching::new_fractional_unit(sigma, #d, #d1))
        }
    }
}

/// The controller struct, its output type and its `impl`.
pub fn controller(m: &Model, d: &ClassicDesign, s: Scalar) -> Result<TokenStream, String> {
    let k = match m.arena.as_const(d.gain) {
        Some(k) => lit(-k, s),
        None => {
            return Err(
                "a state-dependent switching gain is not supported by the classic scheme".into(),
            )
        }
    };
    let sw = switching_call(&d.switching, s);
    shell(Shell {
        m,
        s,
        report: &d.report,
        scheme_doc: "classic sliding-mode control",
        u_c_doc: "Compensation (equivalent) control u_c = −θ/ρ.",
        fields: TokenStream::new(),
        init: TokenStream::new(),
        outputs: vec![("sigma".into(), d.sigma), ("u_c".into(), d.u_c)],
        law: quote! {
            let u_s = #k * #sw;
            let __u = u_c + u_s;
        },
        post: TokenStream::new(),
        out_fields: TokenStream::new(),
        out_values: TokenStream::new(),
        items: TokenStream::new(),
        inputs: 1,
        pre: TokenStream::new(),
        extra_leaves: Vec::new(),
    })
}

/// `pub fn reference(t) -> [T; N]`: the reference trajectory x_d(t) the law tracks (for plots,
/// metrics and users who log the tracking error).
pub(crate) fn reference_fn(
    m: &Model,
    s: Scalar,
    leaves: &[(crate::sym::Id, TokenStream)],
) -> Result<TokenStream, String> {
    let ty = scalar_ty(s);
    let Some(r) = &m.reference else {
        return Ok(TokenStream::new());
    };
    if r.model.is_some() {
        return Ok(TokenStream::new());
    }
    let n = proc_macro2::Literal::usize_unsuffixed(r.signals.len());
    let outs: Vec<(String, crate::sym::Id)> = r
        .signals
        .iter()
        .zip(&r.syms)
        .map(|(&id, sym)| (sym.name.clone(), id))
        .collect();
    let body = emit_block(m, &outs, s, leaves)?;
    let names = r.syms.iter().map(|sym| format_ident!("{}", sym.name));
    let t = super::time_param(m, &r.signals);
    Ok(quote! {
        /// The reference trajectory x_d(t) (states in declaration order).
        pub fn reference(#t: #ty) -> [#ty; #n] {
            #body
            [#(#names),*]
        }
    })
}

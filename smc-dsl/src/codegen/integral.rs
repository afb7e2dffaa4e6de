//! Code for integral sliding-mode control (chapter 4): the integral surface (4.4) with its
//! integrator state, κ (4.10), the per-sample gain β (4.5) and the unit vector or its saturation.
//!
//! Discretisation of (4.4): σ_k = H e_k − H e_0 − z_k with z_{k+1} = z_k + T_s·H(f + Bκ)(e_k),
//! the left rectangle rule (forward Euler). The controller knows only e_k at sample k and holds
//! u_k over the interval (ZOH), so the integrand at e_k is what it can use without predicting
//! e_{k+1}; σ_0 = 0 exactly, and the O(T_s) drift per step is a bounded perturbation of σ̇ that
//! the switching term absorbs (α > 0 covers it when β's margin does).

use super::shell::{shell, Shell};
use super::{lit, scalar_ty};
use crate::design::integral::{IntegralDesign, SurfaceForm};
use crate::ir::{Model, Scalar};
use proc_macro2::TokenStream;
use quote::quote;

/// The controller.
pub fn controller(m: &Model, d: &IntegralDesign, s: Scalar) -> Result<TokenStream, String> {
    if d.kappa.len() != 1 {
        return super::integral_mimo::controller(m, d, s);
    }
    let ty = scalar_ty(s);
    let zero = lit(0.0, s);
    let one = lit(1.0, s);
    let ts = lit(m.sample_time, s);
    // u_s = −β·ν/|ν| with ν = (HB)ᵀσ (m = 1), 0 at σ = 0; or −β·sign(HB)·sat(σ/φ)
    let switch = match d.phi {
        None => quote! {
            let __nu = __hb * sigma;
            let __unit = if __nu > #zero { #one } else if __nu < #zero { -#one } else { #zero };
        },
        Some(phi) => {
            let inv = lit(1.0 / phi, s);
            quote! {
                let __q = sigma * #inv;
                let __q = if __q > #one { #one } else if __q < -#one { -#one } else { __q };
                let __sg = if __hb > #zero { #one } else if __hb < #zero { -#one } else { #zero };
                let __unit = __sg * __q;
            }
        }
    };
    let (sigma_stmt, fields, init, post, outputs) = match d.form {
        SurfaceForm::Integral => (
            quote! {
                if !self.started {
                    // σ(0) = 0: remember H e(0) at the first sample (4.4)
                    self.started = true;
                    self.s0 = __s_lin;
                }
                let sigma = __s_lin - self.s0 - self.z;
            },
            quote!(started: bool, s0: #ty, z: #ty,),
            quote!(started: false, s0: #zero, z: #zero,),
            // a non-finite integrand (states far outside the domain) leaves z as it was, so one
            // bad sample does not latch every later sample into a fault
            quote! {
                let __z = self.z + #ts * __drift;
                if <#ty as ::smc_runtime::Real>::is_finite(__z) {
                    self.z = __z;
                }
            },
            vec![
                ("__s_lin".to_string(), d.s_lin[0]),
                ("__drift".to_string(), d.drift[0]),
                ("u_c".to_string(), d.kappa[0]),
                ("__hb".to_string(), d.hb[0]),
                ("__beta".to_string(), d.beta),
            ],
        ),
        SurfaceForm::Linear => (
            TokenStream::new(),
            TokenStream::new(),
            TokenStream::new(),
            TokenStream::new(),
            vec![
                ("sigma".to_string(), d.s_lin[0]),
                ("u_c".to_string(), d.kappa[0]),
                ("__hb".to_string(), d.hb[0]),
                ("__beta".to_string(), d.beta),
            ],
        ),
    };
    let doc = match d.form {
        SurfaceForm::Integral => "integral sliding-mode control, thesis (4.4), (4.5), (4.10)",
        SurfaceForm::Linear => {
            "conventional linear surface σ = He with κ = −(HB)⁻¹Hf (§4.4 baseline)"
        }
    };
    let items = match d.form {
        SurfaceForm::Integral => quote! {
            /// The integrator state z = ∫H(f + Bκ) of (4.4).
            pub fn integral_state(&self) -> #ty {
                self.z
            }
        },
        SurfaceForm::Linear => TokenStream::new(),
    };
    shell(Shell {
        m,
        s,
        report: &d.report,
        scheme_doc: doc,
        u_c_doc: match d.form {
            SurfaceForm::Integral => "Nominal control κ = −(1/r)BᵀPe of (4.10).",
            SurfaceForm::Linear => "Nominal control κ = −(HB)⁻¹Hf of the linear surface.",
        },
        fields,
        init,
        outputs,
        law: quote! {
            #sigma_stmt
            #switch
            let u_s = -__beta * __unit;
            let __u = u_c + u_s;
        },
        post,
        out_fields: quote! {
            /// The gain β(e, t) of (4.5) at this sample.
            pub beta: #ty,
        },
        out_values: quote!(beta: __beta,),
        items,
        inputs: 1,
        pre: TokenStream::new(),
        extra_leaves: Vec::new(),
    })
}

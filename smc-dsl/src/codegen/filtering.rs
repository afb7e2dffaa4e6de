//! Code for SMC with closed-loop filtering (chapter 2): the reaching phase with k_s = β0 + βk,
//! then LPF1 and LPF2 discretised exactly under ZOH: y ← a·y + (1 − a)·γ·input, a = e^(−T_s/τ).

use super::shell::{shell, Shell};
use super::{lit, scalar_ty};
use crate::design::filtering::{FilteringDesign, Reaching};
use crate::ir::{Model, Scalar};
use proc_macro2::TokenStream;
use quote::quote;

/// `(a, b)` of the exact ZOH discretisation of τẏ + y = γ·input: y ← a·y + b·input.
fn zoh(tau: f64, gamma: f64, ts: f64) -> (f64, f64) {
    let a = (-ts / tau).exp();
    (a, -(-ts / tau).exp_m1() * gamma)
}

/// The controller.
pub fn controller(m: &Model, d: &FilteringDesign, s: Scalar) -> Result<TokenStream, String> {
    let ty = scalar_ty(s);
    let real = quote!(<#ty as ::smc_runtime::Real>);
    let zero = lit(0.0, s);
    let k0 = lit(d.k0, s);
    let (a1, b1) = zoh(d.tau1, d.gamma1, m.sample_time);
    let (a1, b1) = (lit(a1, s), lit(b1, s));
    let start_rule = match d.reaching {
        Reaching::WorstCaseBound => {
            let inv = lit(1.0 / (d.beta_k * d.rho_min), s);
            quote! {
                if !self.started {
                    // §2.3 A: t_r = |σ(0)|/(βk|ρ|min) from the first sample
                    self.started = true;
                    self.t_r = t + #real::abs(sigma) * #inv;
                }
                let __reached = t >= self.t_r;
            }
        }
        Reaching::Detect { eps } => {
            let eps = lit(eps, s);
            quote! {
                let __reached = #real::abs(sigma) <= #eps;
                if __reached && !self.sliding {
                    self.t_r = t;
                }
            }
        }
    };
    let lpf2 = match d.lpf2 {
        Some(g) => {
            let (a2, b2) = zoh(g.tau, g.gamma * g.kg, m.sample_time);
            let (a2, b2) = (lit(a2, s), lit(b2, s));
            let g_sigma = if g.q == 1.0 {
                quote!(#real::abs(sigma))
            } else if g.q == 0.5 {
                quote!(#real::sqrt(#real::abs(sigma)))
            } else {
                let q = lit(g.q, s);
                quote!(#real::powf(#real::abs(sigma), #q))
            };
            quote!(self.k = #a2 * self.k + #b2 * #g_sigma;)
        }
        None => TokenStream::new(),
    };
    let (started_field, started_init) = match d.reaching {
        Reaching::WorstCaseBound => (quote!(started: bool,), quote!(started: false,)),
        Reaching::Detect { .. } => (TokenStream::new(), TokenStream::new()),
    };
    let scheme_doc = if d.lpf2.is_some() {
        "SMC with closed-loop filtering, thesis (2.5)–(2.9)"
    } else {
        "SMC with LPF1 only, no gain shaping"
    };
    shell(Shell {
        m,
        s,
        report: &d.report,
        scheme_doc,
        u_c_doc: "Compensation (equivalent) control u_c = −θ/ρ.",
        fields: quote! {
            #started_field
            t_r: #ty,
            sliding: bool,
            u_v: #ty,
            k: #ty,
        },
        init: quote! { #started_init t_r: #zero, sliding: false, u_v: #zero, k: #k0, },
        outputs: vec![
            ("sigma".into(), d.sigma),
            ("u_c".into(), d.u_c),
            ("__rho".into(), d.rho),
        ],
        law: quote! {
            #start_rule
            if !self.sliding && __reached {
                // LPF1 starts from u_v(t_r) = 0, LPF2 from k(t_r) = β0 + βk (2.6)–(2.8)
                self.sliding = true;
                self.u_v = #zero;
                self.k = #k0;
            }
            let __u_sw = -::smc_runtime::switching::sign(sigma * __rho);
            let (__k_s, __u_v) = if self.sliding { (self.k, self.u_v) } else { (#k0, #zero) };
            let u_s = __k_s * __u_sw;
            let __u = u_c + u_s + __u_v;
        },
        post: quote! {
            if self.sliding {
                self.u_v = #a1 * self.u_v + #b1 * __u_sw;
                #lpf2
            }
        },
        out_fields: quote! {
            /// LPF1 output u_v (the equivalent-control estimate, ≈ −η in sliding).
            pub u_v: #ty,
            /// Switching gain k_s in force.
            pub k: #ty,
            /// Whether the reaching phase is over.
            pub sliding: bool,
        },
        out_values: quote!(u_v: __u_v, k: __k_s, sliding: self.sliding,),
        items: quote! {
            /// The reaching time t_r in force (the worst-case bound from the first sample, or the
            /// detection time); 0 before the first sample.
            pub fn reaching_time(&self) -> #ty {
                self.t_r
            }
        },
        inputs: 1,
        pre: TokenStream::new(),
        extra_leaves: Vec::new(),
    })
}

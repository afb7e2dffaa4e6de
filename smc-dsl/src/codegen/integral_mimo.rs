//! Code for the multi-input (m > 1) integral sliding-mode controller of chapter 4: the integral
//! surface (4.4) with m integrator states, κ (4.10), β (4.5) and the unit vector
//! u_s = −β·ν/‖ν‖ with ν = (HB)ᵀσ, 0 at ν = 0; with a boundary layer φ its magnitude is scaled by
//! min(1, ‖σ‖/φ) (for m = 1 this is −β·sign(HB)·sat(σ/φ), the single-input code).
//!
//! Everything is unrolled into scalars (`sigma_0`, `nu_1`, …) and arrays are built or
//! destructured whole, so there is no indexing and no panic path. ‖ν‖ is computed as
//! μ·√Σ(ν_c/μ)² with μ = max|ν_c|, so a large σ cannot overflow ν² into ∞ and silently zero the
//! switching term. The integrator uses the left rectangle rule as the single-input code
//! (see `integral.rs`); a non-finite update leaves every z_r as it was.

use super::report::report_tokens;
use super::{emit_block, lit, scalar_ty, state_bindings};
use crate::design::integral::{IntegralDesign, SurfaceForm};
use crate::ir::{Model, Scalar};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// `__{p}_0`, `__{p}_1`, …: generated locals carry the `__` prefix the DSL reserves, so they
/// never shadow a user's state.
fn names(p: &str, k: usize) -> Vec<Ident> {
    (0..k).map(|i| format_ident!("__{}_{}", p, i)).collect()
}

/// The controller.
pub fn controller(m: &Model, d: &IntegralDesign, s: Scalar) -> Result<TokenStream, String> {
    let mi = d.kappa.len();
    let ty = scalar_ty(s);
    let real = quote!(<#ty as ::smc_runtime::Real>);
    let (zero, one, ts) = (lit(0.0, s), lit(1.0, s), lit(m.sample_time, s));
    let name = format_ident!("{}", m.name);
    let out_name = format_ident!("{}Output", m.name);
    let n = proc_macro2::Literal::usize_unsuffixed(m.states.len());
    let ml = proc_macro2::Literal::usize_unsuffixed(mi);
    let (s_lin, drift, u_c, sigma, nu, a, u_s, u, z, s0) = (
        names("s_lin", mi),
        names("drift", mi),
        names("u_c", mi),
        names("sigma", mi),
        names("nu", mi),
        names("a", mi),
        names("u_s", mi),
        names("u", mi),
        names("z", mi),
        names("s0", mi),
    );
    let integral = d.form == SurfaceForm::Integral;
    let mut outputs: Vec<(String, crate::sym::Id)> = Vec::new();
    for k in 0..mi {
        outputs.push((s_lin[k].to_string(), d.s_lin[k]));
        if integral {
            outputs.push((drift[k].to_string(), d.drift[k]));
        }
        outputs.push((u_c[k].to_string(), d.kappa[k]));
    }
    // a constant HB (constant B) is folded into ν below; only state-dependent entries are computed
    for r in 0..mi {
        for c in 0..mi {
            let e = d.hb[r * mi + c];
            if m.arena.as_const(e).is_none() {
                outputs.push((format!("__hb_{r}_{c}"), e));
            }
        }
    }
    outputs.push(("__beta".into(), d.beta));
    let used: Vec<_> = outputs.iter().map(|o| o.1).collect();
    let (bind, leaves) = state_bindings(m, &used);
    let body = emit_block(m, &outputs, s, &leaves)?;
    // σ
    let sigma_stmt = if integral {
        quote! {
            if !self.started {
                // σ(0) = 0: remember H e(0) at the first sample (4.4)
                self.started = true;
                self.s0 = [#(#s_lin),*];
            }
            let [#(#s0),*] = self.s0;
            let [#(#z),*] = self.z;
            #(let #sigma = #s_lin - #s0 - #z;)*
        }
    } else {
        quote! { #(let #sigma = #s_lin;)* }
    };
    // ν = (HB)ᵀσ: ν_c = Σ_r HB_rc σ_r
    let nu_stmts = (0..mi).map(|c| {
        let terms: Vec<TokenStream> = (0..mi)
            .filter_map(|r| {
                let sg = &sigma[r];
                match m.arena.as_const(d.hb[r * mi + c]) {
                    Some(0.0) => None,
                    Some(1.0) => Some(quote!(#sg)),
                    Some(v) => {
                        let l = lit(v, s);
                        Some(quote!(#l * #sg))
                    }
                    None => {
                        let h = format_ident!("__hb_{}_{}", r, c);
                        Some(quote!(#h * #sg))
                    }
                }
            })
            .collect();
        let v = &nu[c];
        if terms.is_empty() {
            quote!(let #v = #zero;)
        } else {
            quote!(let #v = #(#terms)+*;)
        }
    });
    let scale = match d.phi {
        None => quote!(#one),
        Some(phi) => {
            let inv = lit(1.0 / phi, s);
            quote! {{
                let __sn = #real::sqrt(#(#sigma * #sigma)+*) * #inv;
                if __sn < #one { __sn } else { #one }
            }}
        }
    };
    let zeros: Vec<TokenStream> = (0..mi).map(|_| zero.clone()).collect();
    let law = quote! {
        #sigma_stmt
        #(#nu_stmts)*
        let __mu = {
            let mut __mu = #zero;
            #(let __q = #real::abs(#nu); if __q > __mu { __mu = __q; })*
            __mu
        };
        let (#(#a),*) = if __mu > #zero && #real::is_finite(__mu) {
            #(let #a = #nu / __mu;)*
            let __norm = #real::sqrt(#(#a * #a)+*);
            let __k = #scale / __norm;
            (#(#a * __k),*)
        } else {
            (#(#zeros),*)
        };
        #(let #u_s = -__beta * #a;)*
        #(let #u = #u_c + #u_s;)*
    };
    let post = if integral {
        let zn = names("zn", mi);
        quote! {
            #(let #zn = #z + #ts * #drift;)*
            if #(#real::is_finite(#zn))&&* {
                self.z = [#(#zn),*];
            }
        }
    } else {
        TokenStream::new()
    };
    let (fields, init, accessor) = if integral {
        (
            quote!(started: bool, s0: [#ty; #ml], z: [#ty; #ml],),
            quote!(started: false, s0: [#zero; #ml], z: [#zero; #ml],),
            quote! {
                /// The integrator states z = ∫H(f + Bκ) of (4.4), one per input.
                pub fn integral_state(&self) -> [#ty; #ml] {
                    self.z
                }
            },
        )
    } else {
        (TokenStream::new(), TokenStream::new(), TokenStream::new())
    };
    let report = report_tokens(&d.report);
    let state_names: Vec<&str> = m.states.iter().map(|x| x.name.as_str()).collect();
    let input_names: Vec<&str> = m.inputs.iter().map(|x| x.name.as_str()).collect();
    let docs = m.docs.iter().map(|l| quote!(#[doc = #l]));
    let law_doc = d
        .report
        .laws
        .iter()
        .map(|(k, v)| format!("- `{k} = {v}`"))
        .map(|l| quote!(#[doc = #l]));
    let scheme_doc = if integral {
        "Generated by smc (multi-input integral sliding-mode control, thesis (4.4), (4.5), (4.10)). Control law:"
    } else {
        "Generated by smc (multi-input conventional linear surface σ = He with κ = −(HB)⁻¹Hf, §4.4 baseline). Control law:"
    };
    let out_doc = format!("Output of one sample of [`{}`].", m.name);
    Ok(quote! {
        #(#docs)*
        #[doc = ""]
        #[doc = #scheme_doc]
        #(#law_doc)*
        #[derive(Clone, Debug)]
        pub struct #name {
            faults: u32,
            #fields
        }

        #[automatically_derived]
        impl ::core::default::Default for #name {
            fn default() -> Self {
                Self::new()
            }
        }

        #[doc = #out_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct #out_name {
            /// Control inputs u, in the order of `INPUTS`.
            pub u: [#ty; #ml],
            /// Sliding variables σ (one per input).
            pub sigma: [#ty; #ml],
            /// Nominal control κ (4.10) (or −(HB)⁻¹Hf for the linear surface).
            pub u_c: [#ty; #ml],
            /// Switching control u_s (4.5).
            pub u_s: [#ty; #ml],
            /// The gain β(e, t) of (4.5) at this sample.
            pub beta: #ty,
            /// Set when a measurement or the result was not finite; `u` is then 0.
            pub fault: bool,
        }

        impl #name {
            /// Sample time T_s in seconds.
            pub const SAMPLE_TIME: #ty = #ts;
            /// Names of the measured states, in the order `step` takes them.
            pub const STATES: [&'static str; #n] = [#(#state_names),*];
            /// Names of the inputs, in the order of `u`.
            pub const INPUTS: [&'static str; #ml] = [#(#input_names),*];
            /// The design report: every checked condition with its numbers.
            pub const REPORT: ::smc_runtime::report::DesignReport = #report;

            /// A controller in its initial state.
            pub const fn new() -> Self {
                Self { faults: 0, #init }
            }

            /// Return to the initial state.
            pub fn reset(&mut self) {
                *self = Self::new();
            }

            /// Number of samples that produced a fault output since the last reset.
            pub fn faults(&self) -> u32 {
                self.faults
            }

            /// One control sample at time `t` for the measured state `x`.
            #[inline]
            pub fn step(&mut self, t: #ty, x: &[#ty; #n]) -> #out_name {
                #bind
                if !(#real::is_finite(t) && x.iter().all(|__v| #real::is_finite(*__v))) {
                    return self.fault();
                }
                #body
                #law
                if !(#(#real::is_finite(#u) && #real::is_finite(#sigma) && #real::is_finite(#u_c))&&*) {
                    return self.fault();
                }
                #post
                #out_name {
                    u: [#(#u),*],
                    sigma: [#(#sigma),*],
                    u_c: [#(#u_c),*],
                    u_s: [#(#u_s),*],
                    beta: __beta,
                    fault: false,
                }
            }

            #accessor

            #[cold]
            fn fault(&mut self) -> #out_name {
                self.faults = self.faults.saturating_add(1);
                #out_name { fault: true, ..#out_name::default() }
            }
        }
    })
}

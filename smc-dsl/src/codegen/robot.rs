//! Code generation for the robot form (chapter 7): a MIMO controller over `[T; N]` arrays.
//!
//! `step(t, &q, &dq)` evaluates q_d and its derivatives, σ = ė + Λe, u_c = E r0 (7.6), the bounds
//! [|E| r̄]_i and [|E_d| r̄]_i, then the phase logic: reaching (k_i = [|E|r̄]_i + ε_i, (7.9)) until
//! every σ_i has crossed zero, then LPF1/LPF2 (exact zero-order-hold discretisation) with Γ1 from
//! (7.20) per sample. The output is ψ(u). No heap, no indexing, no panic path; a non-finite input
//! or result gives u = 0 and a fault flag, and leaves the state untouched. The associated
//! functions `mass_matrix`, `bias` and `saturate` expose the declared model for simulation.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::report::{f64_tokens, report_tokens};
use super::{emit_scalar, lit, scalar_ty};
use crate::design::robot::{RobotDesign, RobotLaw, Switching};
use crate::ir::robot::RobotModel;
use crate::ir::Scalar;
use crate::sym::{emit, Arena, Id};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

fn block(
    a: &Arena,
    outs: &[(String, Id)],
    scalar: Scalar,
    leaves: &[(Id, TokenStream)],
) -> Result<TokenStream, String> {
    let b = emit::lower(a, outs);
    let leaf = |id: Id| {
        leaves
            .iter()
            .find(|(l, _)| *l == id)
            .map(|(_, t)| t.clone())
    };
    emit::to_tokens(a, &b, emit_scalar(scalar), &leaf).map_err(|errs| {
        errs.iter()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join("; ")
    })
}

/// `__{p}1`, `__{p}2`, …: generated locals carry the `__` prefix the DSL reserves, so they never
/// shadow a user's joint or parameter name.
fn idents(p: &str, n: usize) -> Vec<proc_macro2::Ident> {
    (1..=n).map(|i| format_ident!("__{}{}", p, i)).collect()
}

/// The controller tokens.
pub fn controller(m: &RobotModel, d: &RobotDesign, scalar: Scalar) -> Result<TokenStream, String> {
    let n = m.n();
    let mut a = m.arena.clone();
    let ty = scalar_ty(scalar);
    let l = |v: f64| lit(v, scalar);
    let outs = step_exprs(m, d, &mut a)?.outputs();
    let gain_shaped = matches!(d.law, RobotLaw::GainShaped { .. });
    let mut leaves: Vec<(Id, TokenStream)> = vec![(m.t, quote!(t))];
    for s in m.q.iter().chain(m.dq.iter()) {
        let id = format_ident!("{}", s.name);
        leaves.push((s.id, quote!(#id)));
    }
    let body = block(&a, &outs, scalar, &leaves)?;
    let uses = |syms: &[crate::ir::Symbol]| -> Vec<TokenStream> {
        syms.iter()
            .map(|s| {
                let id = format_ident!("{}", s.name);
                if outs.iter().any(|o| a.depends_on(o.1, s.id)) {
                    quote!(#id)
                } else {
                    quote!(_)
                }
            })
            .collect()
    };
    let qpat = uses(&m.q);
    let dqpat = uses(&m.dq);
    let qall: Vec<_> =
        m.q.iter()
            .map(|s| format_ident!("__in_{}", s.name))
            .collect();
    let dqall: Vec<_> =
        m.dq.iter()
            .map(|s| format_ident!("__in_{}", s.name))
            .collect();
    let sig = idents("sigma", n);
    let uc = idents("uc", n);
    let eb = idents("eb", n);
    let edb = idents("edb", n);
    let us = idents("us", n);
    let u = idents("u", n);
    let kk = idents("k", n);
    let uv = idents("uv", n);
    let g1 = idents("gamma1_", n);
    let rr = idents("reached", n);
    let ps = idents("prev", n);
    let eps: Vec<_> = d.eps.iter().map(|&v| l(v)).collect();
    let umax: Vec<_> = m
        .saturation
        .iter()
        .map(|&v| {
            if v.is_finite() {
                l(v)
            } else {
                match scalar {
                    Scalar::F32 => quote!(f32::MAX),
                    Scalar::F64 => quote!(f64::MAX),
                }
            }
        })
        .collect();
    let name = format_ident!("{}", m.name);
    let out_name = format_ident!("{}Output", m.name);
    let zero = l(0.0);
    let one = l(1.0);
    // the law after σ, u_c and the bounds are known
    let law = match &d.law {
        RobotLaw::Classic(sw) => {
            let sw_terms: Vec<TokenStream> = (0..n)
                .map(|i| {
                    let (s, k) = (&sig[i], &kk[i]);
                    match sw {
                        Switching::Sign => quote!(-#k * (if #s > #zero { #one } else if #s < #zero { -#one } else { #zero })),
                        Switching::Sat(phi) => {
                            let inv = l(1.0 / phi[i]);
                            quote!(-#k * <#ty as ::smc_runtime::Real>::min(<#ty as ::smc_runtime::Real>::max(#s * #inv, -#one), #one))
                        }
                    }
                })
                .collect();
            quote! {
                #( let #kk = #eb + #eps; )*
                #( let #g1 = #zero; )*
                #( let #u = #uc + #sw_terms; )*
                let [#(#uv),*] = [#zero; #n];
                let __sliding = false;
                let __k_now = [#(#kk),*];
            }
        }
        RobotLaw::GainShaped {
            t1,
            t2,
            gamma2,
            kg,
            alpha,
            rho,
        } => {
            let a1: Vec<_> = t1.iter().map(|&t| l((-m.sample_time / t).exp())).collect();
            let b1: Vec<_> = t1
                .iter()
                .map(|&t| l(1.0 - (-m.sample_time / t).exp()))
                .collect();
            let a2: Vec<_> = t2.iter().map(|&t| l((-m.sample_time / t).exp())).collect();
            let b2: Vec<_> = t2
                .iter()
                .enumerate()
                .map(|(i, &t)| l((1.0 - (-m.sample_time / t).exp()) * gamma2[i] * kg[i]))
                .collect();
            let al = l(*alpha);
            let t1l: Vec<_> = t1.iter().map(|&v| l(v)).collect();
            let rhol: Vec<_> = rho.iter().map(|&v| l(v)).collect();
            quote! {
                let [#(#kk),*] = self.k;
                let [#(#uv),*] = self.uv;
                let [#(#rr),*] = self.reached;
                let [#(#ps),*] = self.prev_sigma;
                // a joint has reached its surface once σ_i changed sign (thesis §7.5: the scheme
                // stays conventional SMC until every σ_i has reached zero)
                #( let #rr = #rr || (self.started && #sig * #ps <= #zero); )*
                let __entering = !self.sliding && #(#rr)&&*;
                #( let #kk = if self.sliding { #kk } else { #eb + #eps }; )*
                let [#(#uv),*] = if self.sliding { [#(#uv),*] } else { [#zero; #n] };
                #( let #us = if #sig > #zero { -#one } else if #sig < #zero { #one } else { #zero }; )*
                #( let #g1 = #al * #eb + #t1l * #edb + #rhol; )*
                #( let #u = #uc + #kk * #us + #uv; )*
                let __sliding = self.sliding || __entering;
                let __k_now = [#(#kk),*];
                let __next_k = if __sliding { [#(#a2 * #kk + #b2 * <#ty as ::smc_runtime::Real>::abs(#sig)),*] } else { __k_now };
                let __next_uv = if __sliding { [#(#a1 * #uv + #b1 * #g1 * #us),*] } else { [#zero; #n] };
            }
        }
    };
    let commit = if gain_shaped {
        quote! {
            if __entering { self.t_r = t; }
            self.sliding = __sliding;
            self.started = true;
            self.reached = [#(#rr),*];
            self.prev_sigma = [#(#sig),*];
            self.k = __next_k;
            self.uv = __next_uv;
        }
    } else {
        quote!()
    };
    let psat: Vec<TokenStream> = (0..n)
        .map(|i| {
            let (x, mx) = (&u[i], &umax[i]);
            quote!(<#ty as ::smc_runtime::Real>::min(<#ty as ::smc_runtime::Real>::max(#x, -#mx), #mx))
        })
        .collect();
    let report = report_tokens(&d.report);
    let pnames: Vec<&str> = m.params.iter().map(|p| p.sym.name.as_str()).collect();
    let pnom: Vec<_> = m.params.iter().map(|p| f64_tokens(p.nominal)).collect();
    let np = m.params.len();
    let lam_max = f64_tokens(d.lambda_max);
    let eps_min = f64_tokens(d.eps.iter().copied().fold(f64::INFINITY, f64::min));
    let ts = f64_tokens(m.sample_time);
    let model_fns = model_functions(m, n)?;
    Ok(quote! {
        /// Generated robot controller (chapter 7 robot form).
        #[derive(Clone, Copy, Debug)]
        pub struct #name {
            sliding: bool,
            started: bool,
            reached: [bool; #n],
            prev_sigma: [#ty; #n],
            k: [#ty; #n],
            uv: [#ty; #n],
            t_r: #ty,
            faults: u32,
        }

        impl ::core::default::Default for #name {
            fn default() -> Self { Self::new() }
        }

        /// One sample of the robot controller's output.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct #out_name {
            /// ψ(u): the joint torques after the actuator limits.
            pub u: [#ty; #n],
            /// σ = ė + Λe.
            pub sigma: [#ty; #n],
            /// The switching gains K(t) applied this sample.
            pub k: [#ty; #n],
            /// The LPF1 output u_v applied this sample.
            pub uv: [#ty; #n],
            /// Γ1 of (7.20) this sample (zero for the conventional law).
            pub gamma1: [#ty; #n],
            /// Whether the sliding phase (t > t_r) is active.
            pub sliding: bool,
            /// A non-finite input or result: u = 0 was output.
            pub fault: bool,
        }

        impl #name {
            /// Joints.
            pub const N: usize = #n;
            /// Sample time.
            pub const TS: f64 = #ts;
            /// The design report.
            pub const REPORT: ::smc_runtime::report::DesignReport = #report;
            /// The physical parameters in declaration order.
            pub const PARAM_NAMES: [&'static str; #np] = [#(#pnames),*];
            /// Their nominal values.
            pub const PARAMS_NOMINAL: [f64; #np] = [#(#pnom),*];
            /// Upper bound of λ_max(M) over the domain (7.17).
            pub const LAMBDA_MAX_BOUND: f64 = #lam_max;
            /// ε_min of (7.18).
            pub const EPS_MIN: f64 = #eps_min;

            /// A controller at rest.
            pub const fn new() -> Self {
                Self { sliding: false, started: false, reached: [false; #n], prev_sigma: [#zero; #n], k: [#zero; #n], uv: [#zero; #n], t_r: #zero, faults: 0 }
            }

            /// Back to rest.
            pub fn reset(&mut self) { *self = Self::new(); }

            /// The reaching time t_r, once the sliding phase started.
            pub fn reaching_time(&self) -> Option<#ty> { if self.sliding { Some(self.t_r) } else { None } }

            /// Number of fault samples since the last reset.
            pub fn faults(&self) -> u32 { self.faults }

            /// One sample: time, joint positions and velocities → torques.
            pub fn step(&mut self, t: #ty, q: &[#ty; #n], dq: &[#ty; #n]) -> #out_name {
                let [#(#qall),*] = *q;
                let [#(#dqall),*] = *dq;
                if !(<#ty as ::smc_runtime::Real>::is_finite(t) #(&& <#ty as ::smc_runtime::Real>::is_finite(#qall))* #(&& <#ty as ::smc_runtime::Real>::is_finite(#dqall))*) {
                    return self.fault();
                }
                let [#(#qpat),*] = *q;
                let [#(#dqpat),*] = *dq;
                #body
                #law
                let __u = [#(#psat),*];
                let sigma = [#(#sig),*];
                let __uv_now = [#(#uv),*];
                let __gamma1 = [#(#g1),*];
                if !(__u.iter().chain(sigma.iter()).chain(__k_now.iter()).chain(__gamma1.iter()).all(|__v| <#ty as ::smc_runtime::Real>::is_finite(*__v))) {
                    return self.fault();
                }
                #commit
                #out_name { u: __u, sigma, k: __k_now, uv: __uv_now, gamma1: __gamma1, sliding: __sliding, fault: false }
            }

            fn fault(&mut self) -> #out_name {
                self.faults = self.faults.saturating_add(1);
                #out_name { fault: true, ..#out_name::default() }
            }

            #model_fns
        }
    })
}

/// `mass_matrix(p, q)`, `bias(p, q, dq)` = C q̇ + g and `saturate(u)` = ψ(u), in f64 with the
/// physical parameters as an argument (the simulation truth uses the true values).
fn model_functions(m: &RobotModel, n: usize) -> Result<TokenStream, String> {
    let mut a = m.arena.clone();
    let mut outs = Vec::new();
    for i in 0..n {
        for j in 0..n {
            outs.push((format!("__m{}_{}", i + 1, j + 1), m.mass[i][j]));
        }
    }
    let mut bias = Vec::new();
    for i in 0..n {
        let mut s = m.gravity[i];
        for k in 0..n {
            let t = a.mul(m.coriolis[i][k], m.dq[k].id);
            s = a.add(s, t);
        }
        bias.push((format!("__b{}", i + 1), s));
    }
    let mut leaves: Vec<(Id, TokenStream)> = Vec::new();
    for s in m.q.iter().chain(m.dq.iter()) {
        let id = format_ident!("{}", s.name);
        leaves.push((s.id, quote!(#id)));
    }
    for p in &m.params {
        let id = format_ident!("{}", p.sym.name);
        leaves.push((p.sym.id, quote!(#id)));
    }
    let mb = block(&a, &outs, Scalar::F64, &leaves)?;
    let bb = block(&a, &bias, Scalar::F64, &leaves)?;
    let pat = |used: &[(String, Id)],
               syms: &mut dyn Iterator<Item = &crate::ir::Symbol>|
     -> Vec<TokenStream> {
        syms.map(|s| {
            let id = format_ident!("{}", s.name);
            if used.iter().any(|o| a.depends_on(o.1, s.id)) {
                quote!(#id)
            } else {
                quote!(_)
            }
        })
        .collect()
    };
    let pm = pat(&outs, &mut m.params.iter().map(|p| &p.sym));
    let qm = pat(&outs, &mut m.q.iter());
    let pb = pat(&bias, &mut m.params.iter().map(|p| &p.sym));
    let qb = pat(&bias, &mut m.q.iter());
    let dqb = pat(&bias, &mut m.dq.iter());
    let rows: Vec<TokenStream> = (0..n)
        .map(|i| {
            let r: Vec<_> = (0..n)
                .map(|j| format_ident!("__m{}_{}", i + 1, j + 1))
                .collect();
            quote!([#(#r),*])
        })
        .collect();
    let bs = idents("b", n);
    let np = m.params.len();
    let sats: Vec<TokenStream> = m
        .saturation
        .iter()
        .zip(idents("u", n))
        .map(|(&s, x)| {
            if s.is_finite() {
                let v = f64_tokens(s);
                quote!(#x.max(-#v).min(#v))
            } else {
                quote!(#x)
            }
        })
        .collect();
    let un = idents("u", n);
    Ok(quote! {
        /// The declared inertia matrix M(q) with the parameters `p` (order of `PARAM_NAMES`).
        pub fn mass_matrix(p: &[f64; #np], q: &[f64; #n]) -> [[f64; #n]; #n] {
            let [#(#pm),*] = *p;
            let [#(#qm),*] = *q;
            #mb
            [#(#rows),*]
        }

        /// C(q, q̇) q̇ + g(q) of the declared model with the parameters `p`.
        pub fn bias(p: &[f64; #np], q: &[f64; #n], dq: &[f64; #n]) -> [f64; #n] {
            let [#(#pb),*] = *p;
            let [#(#qb),*] = *q;
            let [#(#dqb),*] = *dq;
            #bb
            [#(#bs),*]
        }

        /// The actuator limits ψ(u) of (7.1).
        pub fn saturate(u: &[f64; #n]) -> [f64; #n] {
            let [#(#un),*] = *u;
            [#(#sats),*]
        }
    })
}

/// The per-sample expressions of the robot law, per joint: σ_i, u_c,i, [|E| r̄]_i and (gain-shaped
/// only) [|E_d| r̄]_i, in q, q̇ and t. Shared by the code generator and the interpreter
/// (`smc sim`), so both evaluate the same expressions.
#[derive(Clone, Debug)]
pub struct StepExprs {
    /// σ = ė + Λe.
    pub sigma: Vec<Id>,
    /// u_c = E r0 (7.6).
    pub uc: Vec<Id>,
    /// [|E| r̄]_i.
    pub eb: Vec<Id>,
    /// [|E_d| r̄]_i (empty for the conventional law).
    pub edb: Vec<Id>,
}

impl StepExprs {
    /// The named outputs in the order the generated block computes them.
    fn outputs(&self) -> Vec<(String, Id)> {
        let mut outs = Vec::new();
        for i in 0..self.sigma.len() {
            outs.push((format!("__sigma{}", i + 1), self.sigma[i]));
            outs.push((format!("__uc{}", i + 1), self.uc[i]));
            outs.push((format!("__eb{}", i + 1), self.eb[i]));
            if let Some(&x) = self.edb.get(i) {
                outs.push((format!("__edb{}", i + 1), x));
            }
        }
        outs
    }
}

/// Build [`StepExprs`] in `a` (a clone of the model's arena): q_d and its derivatives by
/// differentiation in t, q̇_r, q̈_r, q⃛_r substituted into E, E_d and u_c.
pub fn step_exprs(m: &RobotModel, d: &RobotDesign, a: &mut Arena) -> Result<StepExprs, String> {
    let n = m.n();
    // reference derivatives
    let mut qd = Vec::new();
    for &r in &m.reference {
        let d1 = a.diff(r, m.t).map_err(|e| e.to_string())?;
        let d2 = a.diff(d1, m.t).map_err(|e| e.to_string())?;
        let d3 = a.diff(d2, m.t).map_err(|e| e.to_string())?;
        qd.push([r, d1, d2, d3]);
    }
    let mut subst = Vec::new();
    let mut sigma = Vec::new();
    for k in 0..n {
        let lam = a.num(d.lambda[k]);
        let e = a.sub(m.q[k].id, qd[k][0]);
        let de = a.sub(m.dq[k].id, qd[k][1]);
        let le = a.mul(lam, e);
        let lde = a.mul(lam, de);
        let dqr = a.sub(qd[k][1], le);
        let ddqr = a.sub(qd[k][2], lde);
        let lam2 = a.num(d.lambda[k] * d.lambda[k]);
        let l2de = a.mul(lam2, de);
        let dddqr = a.add(qd[k][3], l2de);
        subst.push((d.qr_syms[0][k], dqr));
        subst.push((d.qr_syms[1][k], ddqr));
        subst.push((d.qr_syms[2][k], dddqr));
        sigma.push(a.add(de, le));
    }
    let gain_shaped = matches!(d.law, RobotLaw::GainShaped { .. });
    let mut x = StepExprs {
        sigma,
        uc: Vec::new(),
        eb: Vec::new(),
        edb: Vec::new(),
    };
    for i in 0..n {
        let uc = a.substitute(d.uc[i], &subst).map_err(|e| e.to_string())?;
        x.uc.push(uc);
        let mut eb = a.num(0.0);
        let mut edb = a.num(0.0);
        for (j, lp) in d.lumped.iter().enumerate() {
            if lp.bound <= 0.0 {
                continue;
            }
            let rb = a.num(lp.bound);
            let xe = a.substitute(d.e[i][j], &subst).map_err(|e| e.to_string())?;
            let ax = a.abs(xe);
            let t = a.mul(ax, rb);
            eb = a.add(eb, t);
            if gain_shaped {
                let xd = a
                    .substitute(d.ed[i][j], &subst)
                    .map_err(|e| e.to_string())?;
                let ax = a.abs(xd);
                let t = a.mul(ax, rb);
                edb = a.add(edb, t);
            }
        }
        x.eb.push(eb);
        if gain_shaped {
            x.edb.push(edb);
        }
    }
    Ok(x)
}

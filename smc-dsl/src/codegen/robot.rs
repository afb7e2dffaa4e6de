//! Code generation for the robot form (chapter 7): the controller program printed by the one
//! shell, and the declared model as associated functions for simulation: `mass_matrix`, `bias`
//! and `saturate` (in f64, with the physical parameters as an argument, so the simulation truth
//! can use the true values).

use super::report::f64_tokens;
use super::{emit_scalar, print};
use crate::ir::Model;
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

/// `__{p}1`, `__{p}2`, …: generated locals carry the `__` prefix the DSL reserves.
fn idents(p: &str, n: usize) -> Vec<proc_macro2::Ident> {
    (1..=n).map(|i| format_ident!("__{}{}", p, i)).collect()
}

/// The declared model's functions in an `impl` of their own, beside the controller the one
/// shell prints from the program.
pub fn model_impl(m: &Model) -> Result<TokenStream, String> {
    let name = print::ident(&m.name)?;
    let model_fns = model_functions(m, m.joints())?;
    Ok(quote! {
        #[allow(non_snake_case)] // the user's parameter and state names are bound as locals
        impl #name {
            #model_fns
        }
    })
}

/// `mass_matrix(p, q)`, `bias(p, q, dq)` = C q̇ + g and `saturate(u)` = ψ(u), in f64 with the
/// physical parameters as an argument (the simulation truth uses the true values).
fn model_functions(m: &Model, n: usize) -> Result<TokenStream, String> {
    let rp = m.robot_plant();
    let mut a = m.arena.clone();
    let mut outs = Vec::new();
    for i in 0..n {
        for j in 0..n {
            outs.push((format!("__m{}_{}", i + 1, j + 1), rp.mass[i][j]));
        }
    }
    let mut bias = Vec::new();
    for i in 0..n {
        let mut s = rp.gravity[i];
        for k in 0..n {
            let t = a.mul(rp.coriolis[i][k], m.dq()[k].id);
            s = a.add(s, t);
        }
        bias.push((format!("__b{}", i + 1), s));
    }
    let mut leaves: Vec<(Id, TokenStream)> = Vec::new();
    for s in m.q().iter().chain(m.dq().iter()) {
        let id = crate::codegen::print::name_ident(&s.name);
        leaves.push((s.id, quote!(#id)));
    }
    for p in &m.params {
        let id = crate::codegen::print::name_ident(&p.sym.name);
        leaves.push((p.sym.id, quote!(#id)));
    }
    let mb = block(&a, &outs, Scalar::F64, &leaves)?;
    let bb = block(&a, &bias, Scalar::F64, &leaves)?;
    let pat = |used: &[(String, Id)],
               syms: &mut dyn Iterator<Item = &crate::ir::Symbol>|
     -> Vec<TokenStream> {
        syms.map(|s| {
            let id = crate::codegen::print::name_ident(&s.name);
            if used.iter().any(|o| a.depends_on(o.1, s.id)) {
                quote!(#id)
            } else {
                quote!(_)
            }
        })
        .collect()
    };
    let pm = pat(&outs, &mut m.params.iter().map(|p| &p.sym));
    let qm = pat(&outs, &mut m.q().iter());
    let pb = pat(&bias, &mut m.params.iter().map(|p| &p.sym));
    let qb = pat(&bias, &mut m.q().iter());
    let dqb = pat(&bias, &mut m.dq().iter());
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
    let sats: Vec<TokenStream> = rp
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
        // max/min rather than clamp: a NaN torque is held at a limit, as the controller's own
        // saturation does, instead of reaching the integrator
        #[allow(clippy::manual_clamp)]
        pub fn saturate(u: &[f64; #n]) -> [f64; #n] {
            let [#(#un),*] = *u;
            [#(#sats),*]
        }
    })
}

//! Code for the chapter-3 `hinf` scheme: σ, u_c (3.16) and the smoothed unit vector u_s (3.34)
//! are expressions derived at design time; the law is u = u_c + u_s (3.15), one per input
//! (`[T; m]` outputs when x2 ∈ Rᵐ, m > 1).
//!
//! A scheduled P̂(x_s) (Example 2) becomes a const table of cells `[P_a…, P_b…]` (upper
//! triangles of the two end nodes) and `p_schedule(x_s)`, which clamps x_s to the table range,
//! picks the cell with a saturating float → usize cast and `get` (no indexing, no panic path)
//! and returns P̂ and ∂P̂/∂x_s (zero outside the range, where P̂ is constant).

use super::shell::{shell, Shell};
use super::{lit, scalar_ty};
use crate::design::hinf::{HinfDesign, Scheduled};
use crate::ir::{Model, Scalar};
use crate::sym::Id;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// The table constant, `p_schedule`, the lookup statements of `step` and the leaves they bind.
fn schedule_tokens(
    m: &Model,
    sch: &Scheduled,
    s: Scalar,
) -> (TokenStream, TokenStream, Vec<(Id, TokenStream)>) {
    let ty = scalar_ty(s);
    let t = &sch.table;
    let k = sch.p.len();
    let cells = t.nodes.len() - 1;
    let rows = t.nodes.windows(2).map(|w| {
        let vals = sch
            .p
            .iter()
            .map(|&(i, j, _)| lit(w[0][(i, j)], s))
            .chain(sch.p.iter().map(|&(i, j, _)| lit(w[1][(i, j)], s)));
        quote!([#(#vals),*])
    });
    let (k_lit, k2, nc) = (
        Literal::usize_unsuffixed(k),
        Literal::usize_unsuffixed(2 * k),
        Literal::usize_unsuffixed(cells),
    );
    // u = (x − lo)/h in cells, written x·(1/h) ± |lo/h|
    let inv_h = lit(1.0 / t.h(), s);
    let off = -t.lo / t.h();
    let off_lit = lit(off.abs(), s);
    let cell_of = if off >= 0.0 {
        quote!(x * #inv_h + #off_lit)
    } else {
        quote!(x * #inv_h - #off_lit)
    };
    let last = Literal::usize_unsuffixed(cells - 1);
    let cells_f = lit(cells as f64, s);
    let zero = lit(0.0, s);
    let one = lit(1.0, s);
    let a: Vec<_> = (0..k).map(|i| format_ident!("__a{i}")).collect();
    let b: Vec<_> = (0..k).map(|i| format_ident!("__b{i}")).collect();
    // named before the arrays: a binary expression as an array element trips clippy's
    // `possible_missing_comma` in macro-generated code
    let pv: Vec<_> = (0..k).map(|i| format_ident!("__p{i}")).collect();
    let dv: Vec<_> = (0..k).map(|i| format_ident!("__d{i}")).collect();
    let var = &t.var_name;
    let doc_table = format!(
        "P̂({var}) of (3.25) on {} uniform nodes over [{}, {}], certified between the nodes (interval arithmetic): per cell the upper triangles of P at its two ends.",
        t.nodes.len(),
        t.lo,
        t.hi
    );
    let doc_fn = format!("P̂({var}) and ∂P̂/∂{var} (upper triangles, row by row): linear interpolation of the certified table, clamped to [{}, {}] (∂P̂ = 0 outside). `None` only for a non-finite argument.", t.lo, t.hi);
    let items = quote! {
        #[doc = #doc_table]
        pub const P_TABLE: [[#ty; #k2]; #nc] = [#(#rows),*];

        #[doc = #doc_fn]
        pub fn p_schedule(x: #ty) -> ::core::option::Option<([#ty; #k_lit], [#ty; #k_lit])> {
            let __u = #cell_of;
            if !<#ty as ::smc_runtime::Real>::is_finite(__u) {
                return ::core::option::Option::None;
            }
            let (__cell, __f, __slope) = if __u <= #zero {
                (0usize, #zero, #zero)
            } else if __u >= #cells_f {
                (#last, #one, #zero)
            } else {
                let __c = __u as usize;
                (__c, __u - __c as #ty, #inv_h)
            };
            let [#(#a,)* #(#b),*] = *Self::P_TABLE.get(__cell)?;
            #(let #pv = #a + __f * (#b - #a);)*
            #(let #dv = (#b - #a) * __slope;)*
            ::core::option::Option::Some(([#(#pv),*], [#(#dv),*]))
        }
    };
    let state = m
        .states
        .iter()
        .find(|x| x.id == t.var)
        .map(|x| format_ident!("{}", x.name));
    let pn: Vec<_> = sch
        .p
        .iter()
        .map(|&(i, j, _)| format_ident!("__p_{}_{}", i + 1, j + 1))
        .collect();
    let dpn: Vec<_> = sch
        .dp
        .iter()
        .map(|&(i, j, _)| format_ident!("__dp_{}_{}", i + 1, j + 1))
        .collect();
    let pre = quote! {
        let ::core::option::Option::Some(([#(#pn),*], [#(#dpn),*])) = Self::p_schedule(#state) else {
            return self.fault();
        };
    };
    let mut leaves: Vec<(Id, TokenStream)> = Vec::new();
    for (&(_, _, id), n) in sch.p.iter().zip(&pn) {
        leaves.push((id, quote!(#n)));
    }
    for (&(_, _, id), n) in sch.dp.iter().zip(&dpn) {
        leaves.push((id, quote!(#n)));
    }
    (items, pre, leaves)
}

/// The controller struct, its output type and its `impl`.
pub fn controller(m: &Model, d: &HinfDesign, s: Scalar) -> Result<TokenStream, String> {
    let mm = d.sigma.len();
    if mm == 0 || d.u_c.len() != mm || d.u_s.len() != mm {
        return Err("the `hinf` design has no input".into());
    }
    let (items, pre, extra_leaves) = match &d.scheduled {
        Some(sch) => schedule_tokens(m, sch, s),
        None => (TokenStream::new(), TokenStream::new(), Vec::new()),
    };
    let (outputs, law) = if mm == 1 {
        (
            vec![
                ("sigma".into(), d.sigma[0]),
                ("u_c".into(), d.u_c[0]),
                ("u_s".into(), d.u_s[0]),
            ],
            quote! {
                let __u = u_c + u_s;
            },
        )
    } else {
        let mut outs = Vec::new();
        let names = |p: &str| -> Vec<proc_macro2::Ident> {
            (1..=mm).map(|k| format_ident!("{p}{k}")).collect()
        };
        let (sg, uc, us) = (names("__sigma"), names("__u_c"), names("__u_s"));
        let uk = names("__u");
        for k in 0..mm {
            outs.push((sg[k].to_string(), d.sigma[k]));
            outs.push((uc[k].to_string(), d.u_c[k]));
            outs.push((us[k].to_string(), d.u_s[k]));
        }
        (
            outs,
            quote! {
                #(let #uk = #uc + #us;)*
                let __u = [#(#uk),*];
                let sigma = [#(#sg),*];
                let u_c = [#(#uc),*];
                let u_s = [#(#us),*];
            },
        )
    };
    shell(Shell {
        m,
        s,
        report: &d.report,
        scheme_doc: "nonlinear H∞ sliding surface for a cascaded system, thesis chapter 3",
        u_c_doc: "Compensation control u_c of (3.16).",
        fields: TokenStream::new(),
        init: TokenStream::new(),
        outputs,
        law,
        post: TokenStream::new(),
        out_fields: TokenStream::new(),
        out_values: TokenStream::new(),
        items,
        inputs: mm,
        pre,
        extra_leaves,
    })
}

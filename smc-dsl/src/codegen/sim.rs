//! The simulation truth of a description (`simulate:`): the true plant with the declared
//! disturbance and true parameter values, in f64, for `smc sim`, the examples and the tests.

use super::{emit_block, lit, report::f64_tokens, state_bindings};
use crate::ir::{Model, Scalar, SimSpec};
use crate::sym::Id;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The plant right-hand side with true parameters and the disturbance `dist` substituted; with
/// `unmodelled:` blocks, the augmented truth (the actuator between u and the plant, then every
/// block state's ż, [`Unmodelled::augment`](crate::ir::unmodelled::Unmodelled::augment)).
pub fn true_plant(m: &mut Model, spec: &SimSpec, dist: &[Id]) -> Result<Vec<Id>, String> {
    let rhs = truth_rhs(m).0;
    substitute_truth(m, spec, dist, &rhs)
}

/// What the controller measures of the truth, per plant state, true parameters substituted:
/// the sensor outputs of `unmodelled:` blocks, else the states themselves.
pub fn true_measure(m: &mut Model, spec: &SimSpec) -> Result<Vec<Id>, String> {
    let measured = truth_rhs(m).1;
    substitute_truth(m, spec, &spec.disturbance, &measured)
}

/// (augmented rhs, measured states) in the model's symbols.
fn truth_rhs(m: &mut Model) -> (Vec<Id>, Vec<Id>) {
    let rhs = m.rhs().to_vec();
    let states: Vec<Id> = m.states.iter().take(rhs.len()).map(|s| s.id).collect();
    match (&m.unmodelled, m.inputs.first()) {
        (Some(um), Some(u)) => um.augment(&mut m.arena, &rhs, &states, u.id),
        _ => (rhs, states),
    }
}

fn substitute_truth(
    m: &mut Model,
    spec: &SimSpec,
    dist: &[Id],
    rhs: &[Id],
) -> Result<Vec<Id>, String> {
    let a = &mut m.arena;
    let mut sub: Vec<(Id, Id)> = m
        .params
        .iter()
        .zip(&spec.params)
        .map(|(p, v)| (p.sym.id, a.num(*v)))
        .collect();
    sub.extend(
        m.uncertainties
            .iter()
            .zip(dist)
            .map(|(w, d)| (w.sym.id, *d)),
    );
    let mut out = Vec::new();
    for &r in rhs {
        // the disturbance itself may use parameters: substitute twice
        let once = a.substitute(r, &sub).map_err(|e| e.to_string())?;
        out.push(a.substitute(once, &sub).map_err(|e| e.to_string())?);
    }
    Ok(out)
}

/// The disturbance signals with the true parameter values substituted.
fn true_disturbance(m: &mut Model, spec: &SimSpec, dist: &[Id]) -> Result<Vec<Id>, String> {
    let a = &mut m.arena;
    let sub: Vec<(Id, Id)> = m
        .params
        .iter()
        .zip(&spec.params)
        .map(|(p, v)| (p.sym.id, a.num(*v)))
        .collect();
    dist.iter()
        .map(|&d| a.substitute(d, &sub).map_err(|e| e.to_string()))
        .collect()
}

/// `pub fn sim_disturbance(t, x) -> [f64; M]`: the true disturbance signals (surges applied), so
/// that estimates such as u_v ≈ −η can be compared with the truth.
fn disturbance_fn(
    m: &mut Model,
    spec: &SimSpec,
    surges: &[crate::ir::Surge],
) -> Result<TokenStream, String> {
    let nd = m.uncertainties.len();
    if nd == 0 {
        return Ok(TokenStream::new());
    }
    let mut variants = vec![true_disturbance(m, spec, &spec.disturbance)?];
    for sg in surges {
        let mut dist = spec.disturbance.clone();
        for (i, d) in &sg.disturbance {
            dist[*i] = *d;
        }
        variants.push(true_disturbance(m, spec, &dist)?);
    }
    let all: Vec<Id> = variants.iter().flatten().copied().collect();
    let (bind, leaves) = state_bindings(m, &all);
    let t_param = if surges.is_empty() {
        super::time_param(m, &all)
    } else {
        quote!(t)
    };
    let names: Vec<_> = (0..nd).map(|i| format_ident!("__w{i}")).collect();
    let block = |m: &Model, v: &[Id]| -> Result<TokenStream, String> {
        let outs: Vec<(String, Id)> = v
            .iter()
            .enumerate()
            .map(|(i, &e)| (format!("__w{i}"), e))
            .collect();
        let b = emit_block(m, &outs, Scalar::F64, &leaves)?;
        Ok(quote!({ #b [#(#names),*] }))
    };
    let mut chain = block(m, &variants[0])?;
    for (sg, v) in surges.iter().zip(&variants[1..]) {
        let b = block(m, v)?;
        let at = lit(smc_runtime::time::onset(sg.at, m.sample_time), Scalar::F64)?;
        chain = quote!(if t >= #at #b else #chain);
    }
    let n = proc_macro2::Literal::usize_unsuffixed(m.states.len());
    let nd = proc_macro2::Literal::usize_unsuffixed(nd);
    Ok(quote! {
        /// The true disturbance signals η(t, x) of the simulation (surges applied), one per uncertainty.
        pub fn sim_disturbance(#t_param: f64, x: &[f64; #n]) -> [f64; #nd] {
            #bind
            #chain
        }
    })
}

/// `SIM_X0`, `SIM_T_END`, `SIM_SUBSTEPS`, `sim_plant(t, x, u)`, `sim_disturbance(t, x)`.
pub fn simulation_truth(m: &Model, spec: &SimSpec) -> Result<TokenStream, String> {
    let mut m = m.clone();
    let name = crate::codegen::print::name_ident(&m.name);
    let n_plant = m.states.len();
    let measured = match m.unmodelled.is_some() {
        true => Some(true_measure(&mut m, spec)?),
        false => None,
    };
    // the truth's state: the plant's, then the blocks' of `unmodelled:` (initially at rest)
    if let Some(um) = m.unmodelled.clone() {
        m.states.extend(um.states().cloned());
    }
    let n = proc_macro2::Literal::usize_unsuffixed(m.states.len());
    let s = Scalar::F64;
    let input = m
        .inputs
        .first()
        .map(|u| (u.id, crate::codegen::print::name_ident(&u.name)));
    let Some((u_id, u_name)) = input else {
        return Ok(TokenStream::new());
    };
    // several inputs: `u: [f64; m]`, destructured into the input names
    let multi = m.inputs.len() > 1;
    let u_names: Vec<_> = m
        .inputs
        .iter()
        .map(|u| crate::codegen::print::name_ident(&u.name))
        .collect();
    let u_ids: Vec<Id> = m.inputs.iter().map(|u| u.id).collect();
    let m_inputs = proc_macro2::Literal::usize_unsuffixed(m.inputs.len());
    let before = true_plant(&mut m, spec, &spec.disturbance)?;
    let mut all = before.clone();
    let mut afters = Vec::new();
    let mut surges = spec.surges.clone();
    surges.sort_by(|a, b| a.at.total_cmp(&b.at));
    for sg in &surges {
        let mut dist = spec.disturbance.clone();
        for (i, d) in &sg.disturbance {
            dist[*i] = *d;
        }
        let after = true_plant(&mut m, spec, &dist)?;
        all.extend(after.iter().copied());
        afters.push(after);
    }
    let (bind, mut leaves) = state_bindings(&m, &all);
    let t_param = if surges.is_empty() {
        super::time_param(&m, &all)
    } else {
        quote!(t)
    };
    if multi {
        for (id, n) in u_ids.iter().zip(&u_names) {
            leaves.push((*id, quote!(#n)));
        }
    } else {
        leaves.push((u_id, quote!(#u_name)));
    }
    let outs: Vec<(String, Id)> = before
        .iter()
        .enumerate()
        .map(|(i, &r)| (format!("__dx{i}"), r))
        .collect();
    let mut body = emit_block(&m, &outs, s, &leaves)?;
    let dx: Vec<_> = (0..m.states.len())
        .map(|i| format_ident!("__dx{i}"))
        .collect();
    body = quote!({ #body [#(#dx),*] });
    // surges in time order: the latest one whose time has passed is in force, "passed" by the
    // one sample-boundary rule of `smc_runtime::time`
    let mut chain = body;
    for (sg, after) in surges.iter().zip(&afters) {
        let outs: Vec<(String, Id)> = after
            .iter()
            .enumerate()
            .map(|(i, &r)| (format!("__dx{i}"), r))
            .collect();
        let b = emit_block(&m, &outs, s, &leaves)?;
        let at = lit(smc_runtime::time::onset(sg.at, m.sample_time), s)?;
        chain = quote!(if t >= #at { #b [#(#dx),*] } else #chain);
    }
    let x0 = spec
        .x0
        .iter()
        .copied()
        .chain(std::iter::repeat(0.0))
        .take(m.states.len())
        .map(f64_tokens);
    let measure_fn = match &measured {
        Some(y) => measure_fn(&m, y, n_plant)?,
        None => TokenStream::new(),
    };
    let t_end = f64_tokens(spec.t_end);
    let sub = spec.substeps;
    let band = match spec.band {
        Some(b) => {
            let b = f64_tokens(b);
            quote!(::core::option::Option::Some(#b))
        }
        None => quote!(::core::option::Option::None),
    };
    let surge_times = surges.iter().map(|s| f64_tokens(s.at));
    let dist_fn = disturbance_fn(&mut m, spec, &surges)?;
    let (u_param, u_bind) = if multi {
        (
            quote!(__u: [f64; #m_inputs]),
            quote!(let [#(#u_names),*] = __u;),
        )
    } else {
        (quote!(#u_name: f64), TokenStream::new())
    };
    Ok(quote! {
        #[allow(non_snake_case)] // the user's parameter and state names are bound as locals
        impl #name {
            /// Initial state of the simulation truth.
            pub const SIM_X0: [f64; #n] = [#(#x0),*];
            /// Simulated horizon in seconds.
            pub const SIM_T_END: f64 = #t_end;
            /// RK4 sub-steps per sample.
            pub const SIM_SUBSTEPS: u32 = #sub;
            /// Precision band for the reaching-time metric, if declared.
            pub const SIM_BAND: ::core::option::Option<f64> = #band;
            /// Times of the disturbance surges.
            pub const SIM_SURGES: &'static [f64] = &[#(#surge_times),*];

            /// The true plant ẋ = f(t, x, u) with the declared disturbance and true parameters.
            pub fn sim_plant(#t_param: f64, x: &[f64; #n], #u_param) -> [f64; #n] {
                #bind
                #u_bind
                #chain
            }

            #dist_fn

            #measure_fn
        }
    })
}

/// `pub fn sim_measure(x) -> [f64; n]`: what the controller reads of the truth state (the
/// sensors of `unmodelled:`), so a runner feeds it instead of the plant state.
fn measure_fn(m: &Model, measured: &[Id], n_plant: usize) -> Result<TokenStream, String> {
    let (bind, leaves) = state_bindings(m, measured);
    let outs: Vec<(String, Id)> = measured
        .iter()
        .enumerate()
        .map(|(i, &e)| (format!("__y{i}"), e))
        .collect();
    let body = emit_block(m, &outs, Scalar::F64, &leaves)?;
    let ys: Vec<_> = (0..measured.len())
        .map(|i| format_ident!("__y{i}"))
        .collect();
    let na = proc_macro2::Literal::usize_unsuffixed(m.states.len());
    let np = proc_macro2::Literal::usize_unsuffixed(n_plant);
    Ok(quote! {
        /// What the controller measures of the truth state `[plant states, block states]`: the
        /// outputs of the declared sensors (unmodelled dynamics), the states themselves elsewhere.
        pub fn sim_measure(x: &[f64; #na]) -> [f64; #np] {
            #bind
            #body
            [#(#ys),*]
        }
    })
}

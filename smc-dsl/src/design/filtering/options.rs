//! The options of `scheme: closed_loop_filtering { lpf1, lpf2?, beta_k, alpha?, reaching? }`,
//! parsed in one place.

use super::{GainShaping, Reaching};
use crate::design::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{Model, OptionValue, SchemeOption};

/// LPF1 τ1 u̇_v + u_v = γ1 u_s (2.6).
#[derive(Clone, Copy, Debug)]
pub struct Lpf1 {
    /// τ1.
    pub tau: f64,
    /// γ1, when given (else the design takes the smallest admissible one).
    pub gamma: Option<f64>,
    /// Where the `lpf1` block was written.
    pub span: SpanRange,
    /// Where `gamma` was written (the block, when not given).
    pub gamma_span: SpanRange,
}

/// The typed options of `closed_loop_filtering`.
#[derive(Clone, Copy, Debug)]
pub struct FilteringOptions {
    /// LPF1.
    pub lpf1: Lpf1,
    /// LPF2 (gain shaping) and where its block was written; `None` for `lpf2: none` or absent.
    pub lpf2: Option<(GainShaping, SpanRange)>,
    /// βk.
    pub beta_k: f64,
    /// Where `beta_k` was written.
    pub beta_k_span: SpanRange,
    /// α of (2.10), when given.
    pub alpha: Option<f64>,
    /// Where `alpha` was written.
    pub alpha_span: SpanRange,
    /// How the reaching phase ends.
    pub reaching: Reaching,
}

fn block<'a>(
    o: &Options<'a>,
    key: &str,
    diags: &mut Diagnostics,
) -> Option<(&'a [SchemeOption], SpanRange)> {
    let opt = o.get(key)?;
    match &opt.value {
        OptionValue::Block(_, inner) => Some((inner.as_slice(), opt.span)),
        OptionValue::Name(n) if n == "none" => None,
        _ => {
            diags.error(
                opt.span,
                format!("`{key}` takes a block `{{ tau: …, … }}` (or `none`)"),
            );
            None
        }
    }
}

/// Parse `closed_loop_filtering`'s option block.
pub fn parse(o: &Options<'_>, m: &Model, diags: &mut Diagnostics) -> Option<FilteringOptions> {
    let lpf1 = block(o, "lpf1", diags);
    let lpf2 = block(o, "lpf2", diags);
    let beta_k = o.positive("beta_k", diags);
    let alpha = o.optional_positive("alpha", diags);
    let reaching = match o.get("reaching") {
        None => Some(Reaching::WorstCaseBound),
        Some(opt) => match &opt.value {
            OptionValue::Name(n) if n == "worst_case_bound" => Some(Reaching::WorstCaseBound),
            OptionValue::Block(n, inner) if n == "detect" => {
                let d = Options::new(inner, opt.span, "reaching rule `detect`");
                let eps = d.positive("eps", diags);
                d.finish(diags);
                eps.map(|eps| Reaching::Detect { eps })
            }
            _ => {
                diags.error(
                    opt.span,
                    "`reaching` is `worst_case_bound` or `detect { eps: … }`",
                );
                None
            }
        },
    };
    let Some((lpf1, lpf1_span)) = lpf1 else {
        diags.error(m.scheme.span, "scheme `closed_loop_filtering` needs `lpf1: { tau: τ1, gamma: γ1 }` (2.6); γ1 may be left out to get the smallest admissible value");
        return None;
    };
    let l1 = Options::new(lpf1, lpf1_span, "`lpf1`");
    let tau1 = l1.positive("tau", diags);
    let gamma1 = l1.optional_positive("gamma", diags);
    l1.finish(diags);
    let gamma_span = l1.span_of("gamma");
    let lpf2 = match lpf2 {
        None => None,
        Some((inner, span)) => {
            let l2 = Options::new(inner, span, "`lpf2`");
            let tau = l2.positive("tau", diags);
            let gamma = l2.positive("gamma", diags);
            let kg = l2.optional_positive("kg", diags).unwrap_or(1.0);
            let q = l2.optional_positive("q", diags).unwrap_or(1.0);
            l2.finish(diags);
            match (tau, gamma) {
                (Some(tau), Some(gamma)) => Some((GainShaping { tau, gamma, kg, q }, span)),
                _ => return None,
            }
        }
    };
    Some(FilteringOptions {
        lpf1: Lpf1 {
            tau: tau1?,
            gamma: gamma1,
            span: lpf1_span,
            gamma_span,
        },
        lpf2,
        beta_k: beta_k?,
        beta_k_span: o.span_of("beta_k"),
        alpha,
        alpha_span: o.span_of("alpha"),
        reaching: reaching?,
    })
}

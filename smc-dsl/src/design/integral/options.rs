//! The options of `scheme: integral { r, rho, gamma3?, alpha, boundary_layer?, matched?,
//! input_uncertainty?, H?, bound_conditions?, surface: integral | linear }`, parsed in one place
//! (`matched` and `input_uncertainty` name uncertainties of the model).

use super::bounds::Wanted;
use super::roles::{err, list, role, roles};
use super::SurfaceForm;
use crate::design::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{Model, OptionValue};

/// Where the options the design points at were written (the scheme, when not given).
#[derive(Clone, Copy, Debug)]
pub struct IntegralSpans {
    /// `H`.
    pub h: SpanRange,
    /// `rho`.
    pub rho: SpanRange,
    /// `input_uncertainty`.
    pub input_uncertainty: SpanRange,
}

/// The typed options of `integral`.
#[derive(Clone, Debug)]
pub struct IntegralOptions {
    /// The sliding surface.
    pub form: SurfaceForm,
    /// r of (4.10) (1 for `surface: linear` when not given).
    pub r: f64,
    /// ρ of (4.15) (1 for `surface: linear` when not given).
    pub rho: f64,
    /// γ3 (`gamma3`, default 1).
    pub q: f64,
    /// α of (4.5).
    pub alpha: f64,
    /// The boundary layer φ, when given.
    pub phi: Option<f64>,
    /// `matched`: the uncertainties η_m, one per input, and where written.
    pub matched: Option<(Vec<usize>, SpanRange)>,
    /// `input_uncertainty`: the uncertainties of ΔB, where written, and whether it is a full
    /// ΔB(e, δ) (a list) rather than δ·I.
    pub input_unc: Option<(Vec<usize>, SpanRange, bool)>,
    /// `H`, when given as a list.
    pub h: Option<Vec<f64>>,
    /// `bound_conditions`, when asked for, and where written.
    pub want: Option<(Wanted, SpanRange)>,
    /// Where the options were written.
    pub spans: IntegralSpans,
}

/// Parse `integral`'s option block.
pub fn parse(o: &Options<'_>, m: &Model, diags: &mut Diagnostics) -> Option<IntegralOptions> {
    let form = match o.get("surface") {
        None => Some(SurfaceForm::Integral),
        Some(opt) => match &opt.value {
            OptionValue::Name(n) if n == "integral" => Some(SurfaceForm::Integral),
            OptionValue::Name(n) if n == "linear" => Some(SurfaceForm::Linear),
            _ => err(
                diags,
                opt.span,
                "`surface` is `integral` ((4.4), the default) or `linear` (σ = He, κ = −(HB)⁻¹Hf)",
            ),
        },
    };
    let r = o.optional_positive("r", diags);
    let rho = o.optional_positive("rho", diags);
    let q = o.optional_positive("gamma3", diags).unwrap_or(1.0);
    let alpha = o.positive("alpha", diags);
    let phi = o.optional_positive("boundary_layer", diags);
    let matched = roles(o, "matched", m, diags);
    // one name: ΔB = δI; a list: the terms of a full ΔB(e, δ) (`delta_b`)
    let input_unc = match o.get("input_uncertainty").map(|v| &v.value) {
        Some(OptionValue::Names(_)) => {
            roles(o, "input_uncertainty", m, diags).map(|r| r.map(|(i, sp)| (i, sp, true)))
        }
        _ => role(o, "input_uncertainty", m, diags).map(|r| r.map(|(i, sp)| (vec![i], sp, false))),
    };
    let h_opt = list(o, "H", diags);
    let want = match o.get("bound_conditions") {
        None => Some(None),
        Some(opt) => match &opt.value {
            OptionValue::Name(nm) => match Wanted::parse(nm) {
                Some(w) => Some(Some((w, opt.span))),
                None => err(
                    diags,
                    opt.span,
                    "`bound_conditions` is `all`, `a`, `b` or `c` (the conditions after (4.8))",
                ),
            },
            _ => err(
                diags,
                opt.span,
                "`bound_conditions` is `all`, `a`, `b` or `c` (the conditions after (4.8))",
            ),
        },
    };
    let want = want?;
    let (form, alpha, matched, input_unc, h_opt) = (form?, alpha?, matched?, input_unc?, h_opt?);
    if let (SurfaceForm::Linear, Some((_, sp))) = (form, want) {
        return err(diags, sp, "`bound_conditions` ((4.8)(a)–(c)) are about V = ½eᵀPe of the integral surface: use them with `surface: integral`");
    }
    let (r, rho) = match (form, r, rho) {
        (SurfaceForm::Integral, Some(r), Some(rho)) => (r, rho),
        (SurfaceForm::Integral, _, _) => {
            return err(
                diags,
                m.scheme.span,
                "scheme `integral` needs `r: …` and `rho: …` of (4.10)/(4.15)",
            )
        }
        (SurfaceForm::Linear, r, rho) => (r.unwrap_or(1.0), rho.unwrap_or(1.0)),
    };
    Some(IntegralOptions {
        form,
        r,
        rho,
        q,
        alpha,
        phi,
        matched,
        input_unc,
        h: h_opt,
        want,
        spans: IntegralSpans {
            h: o.span_of("H"),
            rho: o.span_of("rho"),
            input_uncertainty: o.span_of("input_uncertainty"),
        },
    })
}

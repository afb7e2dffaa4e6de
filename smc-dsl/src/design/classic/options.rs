//! The options of `scheme: classic { k | eps, switching? }`, parsed in one place.

use crate::design::options::Options;
use crate::design::smoothing::{parse_switching, Switching};
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;

/// How the switching gain is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gain {
    /// `k: value`.
    K(f64),
    /// `eps: value`: k = β + ε (6.2), β derived by the design.
    Eps(f64),
}

/// The typed options of `classic`.
#[derive(Clone, Copy, Debug)]
pub struct ClassicOptions {
    /// The switching function (`sign` when not given).
    pub switching: Switching,
    /// Where the switching was written (the scheme, when not given).
    pub switching_span: SpanRange,
    /// The switching gain.
    pub gain: Gain,
    /// Where the gain (`k` or `eps`) was written.
    pub gain_span: SpanRange,
    /// Whether the law adds the compensation u_c = −θ/ρ (2.3) (`compensation: none` gives the
    /// pure switching law u = −k·s(σ) of (9.10), whose gain must then dominate θ/ρ too).
    pub compensation: bool,
}

/// Parse `classic`'s option block.
pub fn parse(o: &Options<'_>, m: &Model, diags: &mut Diagnostics) -> Option<ClassicOptions> {
    let at = m.scheme.span;
    let switching = parse_switching(o.get("switching"), at, diags);
    let k = o.optional_positive("k", diags);
    let eps = o.optional_positive("eps", diags);
    let compensation = match o.get("compensation").map(|c| &c.value) {
        None => true,
        Some(crate::ir::OptionValue::Name(n)) if n == "none" => false,
        Some(crate::ir::OptionValue::Name(n)) if n == "full" => true,
        Some(_) => {
            diags.error(
                o.span_of("compensation"),
                "`compensation` is `full` (u = u_c − k·s(σ), the default) or `none` (u = −k·s(σ), thesis (9.10))",
            );
            return None;
        }
    };
    let (switching, switching_span) = switching?;
    if switching.alpha_pending() && m.unmodelled.is_none() {
        diags.error(
            switching_span,
            "`alpha: auto` is chosen by the limit-cycle design helper (chapter 9) against the declared unmodelled dynamics; declare them in `unmodelled: { … }` or give `alpha` a value",
        );
        return None;
    }
    let (gain, gain_span) = match (k, eps) {
        (Some(k), None) => (Gain::K(k), o.span_of("k")),
        (None, Some(eps)) => (Gain::Eps(eps), o.span_of("eps")),
        (Some(_), Some(_)) => {
            diags.error(
                o.span_of("eps"),
                "give either `k` or `eps` (k = β + ε), not both",
            );
            return None;
        }
        (None, None) => {
            diags.error(at, "scheme `classic` needs the switching gain: `k: value`, or `eps: value` for k = β + ε (6.2)");
            return None;
        }
    };
    Some(ClassicOptions {
        switching,
        switching_span,
        gain,
        gain_span,
        compensation,
    })
}

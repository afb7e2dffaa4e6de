//! The options of `scheme: nussbaum { eps, v?, k0? }`, parsed in one place (`v` is an
//! expression in the adaptive gain `k`, which must not clash with a declared name).

use super::GAIN;
use crate::design::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{Model, OptionValue};
use crate::sym::Id;

/// The typed options of `nussbaum`.
#[derive(Clone, Copy, Debug)]
pub struct NussbaumOptions {
    /// ε of (5.3) (its sign is a design check, `thm5.1.eps`).
    pub eps: f64,
    /// Where `eps` was written.
    pub eps_span: SpanRange,
    /// k(0) (default 0).
    pub k0: f64,
    /// The Nussbaum function v(k) and where it was written, when given (else k²cos k).
    pub v: Option<(Id, SpanRange)>,
}

/// Whether the description declares a name `k` (the adaptive gain's name in `v`).
pub fn declares_gain(m: &Model) -> bool {
    m.states
        .iter()
        .chain(&m.inputs)
        .map(|s| &s.name)
        .chain(m.params.iter().map(|p| &p.sym.name))
        .chain(m.uncertainties.iter().map(|w| &w.sym.name))
        .any(|n| n == GAIN)
}

/// Parse `nussbaum`'s option block.
pub fn parse(o: &Options<'_>, m: &Model, diags: &mut Diagnostics) -> Option<NussbaumOptions> {
    let eps = o.optional_num("eps", diags);
    let k0 = o.optional_num("k0", diags).unwrap_or(0.0);
    let v_opt = o.get("v");
    let Some(eps) = eps else {
        if o.get("eps").is_none() {
            diags.error(
                m.scheme.span,
                "scheme `nussbaum` needs `eps: value` (ε > 0 of (5.3))",
            );
        }
        return None;
    };
    // `k` is the scheme's name for the gain: a description that declares its own `k` must
    // rename it to write `v` itself (the default v then uses the reserved `__k`)
    let v = match v_opt {
        None => None,
        Some(opt) => {
            if declares_gain(m) {
                diags.error(
                    opt.span,
                    "`v` is a function of the adaptive gain `k`, but `k` is a declared name of this description; rename that declaration",
                );
                return None;
            }
            match &opt.value {
                OptionValue::Expr(id) => Some((*id, opt.span)),
                OptionValue::Num(_) => {
                    diags.error(opt.span, "`v` is a function of the adaptive gain `k` (e.g. `k^2*cos(k)`), not a constant: a constant is not a Nussbaum function");
                    return None;
                }
                _ => {
                    diags.error(
                        opt.span,
                        "`v` is an expression in the adaptive gain `k`, e.g. `v: k^2*cos(k)`",
                    );
                    return None;
                }
            }
        }
    };
    Some(NussbaumOptions {
        eps,
        eps_span: o.span_of("eps"),
        k0,
        v,
    })
}

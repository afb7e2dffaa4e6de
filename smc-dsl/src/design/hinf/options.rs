//! The options of `scheme: hinf { r1, rho1, rho0, delta, eps, nu, eps_b2?, phi2?, schedule?,
//! margin?, phi? }`, parsed in one place (`schedule` and `phi` name states of the model).

use super::DEFAULT_MARGIN;
use crate::design::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{Model, OptionValue};
use crate::sym::Id;

/// The weight r1 of (3.9).
#[derive(Clone, Copy, Debug)]
pub enum R1 {
    /// A constant.
    Const(f64),
    /// An expression in the scheduling state.
    Expr(Id),
}

/// Where the options the checks point at were written (the scheme, when not given).
#[derive(Clone, Copy, Debug)]
pub struct HinfSpans {
    /// `r1`.
    pub r1: SpanRange,
    /// `rho1`.
    pub rho1: SpanRange,
    /// `rho0`.
    pub rho0: SpanRange,
    /// `eps_b2`.
    pub eps_b2: SpanRange,
    /// `phi2`.
    pub phi2: SpanRange,
}

/// The typed options of `hinf`.
#[derive(Clone, Debug)]
pub struct HinfOptions {
    /// r1 of (3.9).
    pub r1: R1,
    /// ρ1 of (3.25).
    pub rho1: f64,
    /// ρ0 of Theorem 3.2.
    pub rho0: f64,
    /// δ of (3.34).
    pub delta: f64,
    /// ε of (3.34).
    pub eps: f64,
    /// ν of (3.34).
    pub nu: f64,
    /// ε_b2 of Assumption 3.1, when given (else derived).
    pub eps_b2: Option<f64>,
    /// φ2 of Assumption 3.2, when given (else derived).
    pub phi2: Option<f64>,
    /// κ of a scheduled P (`margin`).
    pub kappa: f64,
    /// The scheduling state (symbol, name, where written), with `schedule:`.
    pub schedule: Option<(Id, String, SpanRange)>,
    /// φ(x2) of (3.8) and where written, with `phi:`.
    pub phi: Option<(Id, SpanRange)>,
    /// Where the options were written.
    pub spans: HinfSpans,
}

/// Parse `hinf`'s option block.
pub fn parse(o: &Options<'_>, m: &Model, diags: &mut Diagnostics) -> Option<HinfOptions> {
    let scheme_span = m.scheme.span;
    let r1_opt = o.get("r1");
    let rho1 = o.positive("rho1", diags);
    let rho0 = o.positive("rho0", diags);
    let delta = o.positive("delta", diags);
    let eps = o.positive("eps", diags);
    let nu = o.positive("nu", diags);
    let eps_b2_user = o.optional_num("eps_b2", diags);
    let phi2_user = o.optional_positive("phi2", diags);
    let schedule_opt = o.get("schedule");
    let kappa = o
        .optional_positive("margin", diags)
        .unwrap_or(DEFAULT_MARGIN);
    // r1: a constant, or (with `schedule: x`) an expression in the scheduling state (Example 2)
    let r1 = match r1_opt.map(|o| &o.value) {
        Some(OptionValue::Num(v)) if *v > 0.0 => Some(R1::Const(*v)),
        Some(OptionValue::Num(v)) => {
            diags.error(
                o.span_of("r1"),
                format!("`r1` of scheme `hinf` must be positive, found {v}"),
            );
            None
        }
        Some(OptionValue::Expr(e)) if schedule_opt.is_some() => Some(R1::Expr(*e)),
        Some(OptionValue::Expr(_)) => {
            diags.error(o.span_of("r1"), "a state-dependent `r1` needs a state-dependent P: add `schedule: x11` (the null-space state r1 and C1·C1ᵀ depend on; P(x11) is then solved on a grid and interpolated, thesis Example 2), or give a positive constant");
            None
        }
        Some(_) => {
            diags.error(
                o.span_of("r1"),
                "`r1` of scheme `hinf` must be a positive number or an expression in the scheduling state",
            );
            None
        }
        None => {
            diags.error(
                scheme_span,
                "scheme `hinf` needs `r1: value` (the weight r1 > 0 of (3.9))",
            );
            None
        }
    };
    let schedule = match schedule_opt.map(|s| (&s.value, s.span)) {
        None => Some(None),
        Some((OptionValue::Expr(e), sp)) => match m.states.iter().find(|s| s.id == *e) {
            Some(st) => Some(Some((st.id, st.name.clone(), sp))),
            None => {
                diags.error(sp, "`schedule` of scheme `hinf` must name one null-space state (e.g. `schedule: x11`)");
                None
            }
        },
        Some((OptionValue::Name(n), sp)) => match m.states.iter().find(|s| &s.name == n) {
            Some(st) => Some(Some((st.id, st.name.clone(), sp))),
            None => {
                diags.error(sp, format!("`schedule: {n}`: `{n}` is not a state; name the null-space state that r1 and C1·C1ᵀ depend on"));
                None
            }
        },
        Some((_, sp)) => {
            diags.error(
                sp,
                "`schedule` of scheme `hinf` must name one null-space state (e.g. `schedule: x11`)",
            );
            None
        }
    };
    // φ(x2) of (3.8): x2 unless declared ([`phi`])
    let phi_opt = match o.get("phi").map(|p| (&p.value, p.span)) {
        None => Some(None),
        Some((OptionValue::Expr(e), sp)) => Some(Some((*e, sp))),
        Some((OptionValue::Name(n), sp)) => match m.states.iter().find(|s| &s.name == n) {
            Some(st) => Some(Some((st.id, sp))),
            None => {
                diags.error(sp, format!("`phi: {n}`: `{n}` is not a state; φ is a function of the range-space state x2, e.g. `phi: x2 + x2^3/3`"));
                None
            }
        },
        Some((_, sp)) => {
            diags.error(sp, "`phi` of scheme `hinf` must be an expression in the range-space state, e.g. `phi: x2 + x2^3/3` (φ(x2) of (3.8)); a constant φ makes Γ = (D_x2φ)B2 singular");
            None
        }
    };
    Some(HinfOptions {
        r1: r1?,
        rho1: rho1?,
        rho0: rho0?,
        delta: delta?,
        eps: eps?,
        nu: nu?,
        eps_b2: eps_b2_user,
        phi2: phi2_user,
        kappa,
        schedule: schedule?,
        phi: phi_opt?,
        spans: HinfSpans {
            r1: o.span_of("r1"),
            rho1: o.span_of("rho1"),
            rho0: o.span_of("rho0"),
            eps_b2: o.span_of("eps_b2"),
            phi2: o.span_of("phi2"),
        },
    })
}

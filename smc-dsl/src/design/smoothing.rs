//! Switching functions and their design checks (thesis chapter 6).
//!
//! `sign`, `sat` (6.6), Zinober's fractional interpolation (6.3) and the new fractional
//! interpolation (6.7) with δ1 from (6.9). Proposition 6.1's properties P1–P3 are checked for the
//! new one; for Zinober's the precision bound βδ/ε of §6.4 case 1 is reported.

use super::checks::{Check, CheckKind, Derived};
use super::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{OptionValue, SchemeOption};

/// The remedy of a failed gain condition of the switching (`reaching.gain`, `sat.outside_gain`, `reaching.outside_alpha`).
pub(crate) const GAIN_REMEDY: &str =
    "raise the switching gain `k` above the bound β (or give `eps: value` for k = β + ε)";
/// The remedy of a failed condition on the boundary layer δ1 of Proposition 6.1 / (6.9).
const DELTA1_REMEDY: &str =
    "remove `delta1` to have it derived from (6.9), or change `delta`/`alpha`";

/// A switching function with its constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Switching {
    /// sign(σ), sign(0) = 0.
    Sign,
    /// sat(σ, α) (6.6).
    Sat {
        /// Boundary layer α.
        alpha: f64,
    },
    /// σ/(|σ| + δ) (6.3).
    Zinober {
        /// δ.
        delta: f64,
        /// The precision target α the user wants (for the precision-bound check), if given.
        alpha: Option<f64>,
    },
    /// (|σ| + δ1)σ/(|σ| + δ)² (6.7).
    NewFractional {
        /// δ.
        delta: f64,
        /// δ1 (6.9).
        delta1: f64,
        /// Precision bound α.
        alpha: f64,
    },
}

impl Switching {
    /// Name as in the DSL.
    pub fn name(&self) -> &'static str {
        match self {
            Switching::Sign => "sign",
            Switching::Sat { .. } => "sat",
            Switching::Zinober { .. } => "zinober",
            Switching::NewFractional { .. } => "new_fractional",
        }
    }

    /// The call of the runtime's switching function on `sigma`, constants folded.
    pub fn call(&self, sigma: crate::program::Expr) -> crate::program::Expr {
        use crate::program::{Call, Expr};
        match *self {
            Switching::Sign => Expr::call(Call::Sign, vec![sigma]),
            Switching::Sat { alpha } => Expr::call(Call::Sat, vec![sigma, Expr::Real(alpha)]),
            Switching::Zinober { delta, .. } => {
                Expr::call(Call::Zinober, vec![sigma, Expr::Real(delta)])
            }
            Switching::NewFractional { delta, delta1, .. } => Expr::call(
                Call::NewFractionalUnit,
                vec![sigma, Expr::Real(delta), Expr::Real(delta1)],
            ),
        }
    }

    /// f64 value of the (unit-gain) switching function, the reference the generated code and the
    /// runtime are tested against.
    pub fn eval(&self, s: f64) -> f64 {
        match *self {
            Switching::Sign => {
                if s > 0.0 {
                    1.0
                } else if s < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            Switching::Sat { alpha } => (s / alpha).clamp(-1.0, 1.0),
            Switching::Zinober { delta, .. } => s / (s.abs() + delta),
            Switching::NewFractional { delta, delta1, .. } => {
                (s.abs() + delta1) * s / ((s.abs() + delta) * (s.abs() + delta))
            }
        }
    }
}

/// The span of `alpha: auto` in a switching function's options, if written so.
fn auto_alpha(o: &Options<'_>) -> Option<SpanRange> {
    let a = o.get("alpha")?;
    matches!(&a.value, OptionValue::Name(n) if n == "auto").then_some(a.span)
}

impl Switching {
    /// The new fractional interpolation with δ and α still to be chosen (`alpha: auto`).
    pub fn auto_alpha(delta: f64) -> Switching {
        Switching::NewFractional {
            delta,
            delta1: f64::NAN,
            alpha: f64::NAN,
        }
    }

    /// Whether α is still to be chosen (`alpha: auto`).
    pub fn alpha_pending(&self) -> bool {
        matches!(*self, Switching::NewFractional { alpha, .. } if alpha.is_nan())
    }

    /// This switching function with the precision bound α (δ1 from (6.9)).
    pub fn with_alpha(self, alpha: f64) -> Switching {
        match self {
            Switching::NewFractional { delta, .. } => Switching::NewFractional {
                delta,
                delta1: 2.0 * delta + delta * delta / alpha,
                alpha,
            },
            other => other,
        }
    }
}

/// The names `switching:` accepts.
pub const SWITCHING_NAMES: &[&str] = &["sign", "sat", "zinober", "new_fractional"];

/// Parse the `switching:` option.
pub fn parse_switching(
    opt: Option<&SchemeOption>,
    at: SpanRange,
    diags: &mut Diagnostics,
) -> Option<(Switching, SpanRange)> {
    let Some(opt) = opt else {
        return Some((Switching::Sign, at));
    };
    let (name, inner): (&str, &[SchemeOption]) = match &opt.value {
        OptionValue::Name(n) => (n.as_str(), &[]),
        OptionValue::Block(n, inner) => (n.as_str(), inner.as_slice()),
        _ => {
            diags.error(
                opt.span,
                format!("`switching` takes one of {}", SWITCHING_NAMES.join(", ")),
            );
            return None;
        }
    };
    let o = Options::new(inner, opt.span, &format!("switching function `{name}`"));
    let sw = match name {
        "sign" => Some(Switching::Sign),
        "sat" => o
            .positive("alpha", diags)
            .map(|alpha| Switching::Sat { alpha }),
        "zinober" => {
            let delta = o.positive("delta", diags);
            let alpha = o.optional_positive("alpha", diags);
            delta.map(|delta| Switching::Zinober { delta, alpha })
        }
        "new_fractional" => {
            let delta = o.positive("delta", diags);
            // `alpha: auto`: the limit-cycle design helper picks it (chapter 9); the caller
            // resolves the placeholder before anything reads α
            if let Some(at) = auto_alpha(&o) {
                if o.optional_positive("delta1", diags).is_some() {
                    diags.error(
                        o.span_of("delta1"),
                        "with `alpha: auto` δ1 follows from the chosen α by (6.9); remove `delta1`",
                    );
                }
                o.finish(diags);
                return delta.map(|delta| (Switching::auto_alpha(delta), at));
            }
            let alpha = o.positive("alpha", diags);
            let given = o.optional_positive("delta1", diags);
            match (delta, alpha) {
                (Some(delta), Some(alpha)) => {
                    let required = 2.0 * delta + delta * delta / alpha;
                    let delta1 = given.unwrap_or(required);
                    if let Some(g) = given {
                        let rel = (g - required).abs() / required;
                        if rel > 1e-9 {
                            let span = o.span_of("delta1");
                            diags.error(
                                span,
                                format!(
                                    "inconsistent delta1 = {g}: Proposition 6.1 (6.9) requires delta1 = 2*delta + delta^2/alpha = {required} \
                                     for delta = {delta}, alpha = {alpha}; remove `delta1` to have it derived"
                                ),
                            );
                            return None;
                        }
                    }
                    Some(Switching::NewFractional {
                        delta,
                        delta1,
                        alpha,
                    })
                }
                _ => None,
            }
        }
        other => {
            diags.error(
                opt.span,
                format!(
                    "unknown switching function `{other}`; expected one of {}",
                    SWITCHING_NAMES.join(", ")
                ),
            );
            // its options cannot be judged without knowing the function: no "unknown option" on top
            return None;
        }
    };
    o.finish(diags);
    sw.map(|s| (s, opt.span))
}

/// The largest slope |d s/dσ| of the unit-gain switching function (at σ = 0 for all of them);
/// `None` for `sign`, whose slope is unbounded.
pub fn max_slope(sw: &Switching) -> Option<f64> {
    match *sw {
        Switching::Sign => None,
        Switching::Sat { alpha } => Some(1.0 / alpha),
        Switching::Zinober { delta, .. } => Some(1.0 / delta),
        Switching::NewFractional { delta, delta1, .. } => Some(delta1 / (delta * delta)),
    }
}

/// The sampled-data check: around σ = 0 the loop σ̇ = ρ·u_s sampled at T_s behaves like
/// σ_{k+1} ≈ (1 − T_s·|ρ|·k·s′(0))·σ_k, which oscillates without decaying (chattering) once
/// T_s·|ρ|·k·s′(0) > 2. The thesis' claims of smoothness are continuous-time; this says whether
/// they survive the chosen sample time.
pub fn sampling_check(
    sw: &Switching,
    k: f64,
    rho_max: f64,
    rho_kind: CheckKind,
    ts: f64,
    span: SpanRange,
) -> Option<Check> {
    let slope = max_slope(sw)?;
    Some(Check::at_least(2.0, ts * rho_max * k * slope)
        .id("sampling.boundary_layer")
        .reference("Remark 2.4 (sampled-data limit of the smoothing)")
        .statement("2 ≥ T_s·|ρ|max·k·|s′(0)|: the smoothed law does not chatter at this sample time (linearised at σ = 0)")
        .kind(rho_kind)
        .soft()
        .span(span))
}

/// Checks and derived quantities of a switching function with gain `k` against a bound `beta`.
pub fn smoothing_checks(
    sw: &Switching,
    k: f64,
    beta: f64,
    beta_kind: CheckKind,
    span: SpanRange,
    checks: &mut Vec<Check>,
    derived: &mut Vec<Derived>,
) {
    match *sw {
        Switching::Sign => {}
        Switching::Sat { alpha } => {
            checks.push(Check::at_least(k, beta)
                .id("sat.outside_gain")
                .remedy(GAIN_REMEDY)
                .reference("(6.6)")
                .statement("the equivalent gain of k·sat(σ, α) outside |σ| ≥ α equals k ≥ β: |σ| ≤ α is reached")
                .kind(beta_kind)
                .hard()
                .span(span));
            derived.push(Derived {
                name: "precision_bound".into(),
                value: alpha,
                reference: "(6.6): |σ| ≤ α".into(),
            });
        }
        Switching::Zinober { delta, alpha } => {
            let eps = k - beta;
            let bound = if eps > 0.0 {
                beta * delta / eps
            } else {
                f64::INFINITY
            };
            derived.push(Derived {
                name: "zinober_precision_bound".into(),
                value: bound,
                reference: "§6.4 case 1: |σ| → βδ/ε".into(),
            });
            if let Some(alpha) = alpha {
                checks.push(
                    Check::at_least(alpha, bound)
                        .id("zinober.precision")
                        .reference("§6.4 case 1, (6.5)")
                        .statement(
                            "Zinober's precision bound βδ/ε is within the target α (α ≥ βδ/ε)",
                        )
                        .kind(beta_kind)
                        .soft()
                        .span(span),
                );
            }
        }
        Switching::NewFractional {
            delta,
            delta1,
            alpha,
        } => {
            checks.push(
                Check::at_least(alpha * (delta1 - 2.0 * delta), delta * delta)
                    .id("prop6.1.P1")
                    .remedy(DELTA1_REMEDY)
                    .reference("Proposition 6.1 P1")
                    .statement("k3 = k·g(σ) ≥ k for |σ| ≥ α, equivalently α(δ1 − 2δ) ≥ δ²")
                    .kind(CheckKind::Exact)
                    .hard()
                    .span(span),
            );
            let (left, right) = one_sided_slopes(sw, k);
            let expected = -k * delta1 / (delta * delta);
            checks.push(Check::equal(left, right, 1e-5)
                .id("prop6.1.P2")
                .remedy(DELTA1_REMEDY)
                .reference("Proposition 6.1 P2 (6.11)–(6.13)")
                .statement("u_s is C¹ at σ = 0: left slope = right slope = −kδ1/δ² (one-sided difference quotients at ±1e-7·δ)")
                .kind(CheckKind::Sampled)
                .hard()
                .span(span));
            checks.push(
                Check::equal(0.5 * (left + right), expected, 1e-5)
                    .id("prop6.1.P2.slope")
                    .remedy(DELTA1_REMEDY)
                    .reference("Proposition 6.1 (6.13)")
                    .statement("the slope at σ = 0 equals −kδ1/δ²")
                    .kind(CheckKind::Sampled)
                    .hard()
                    .span(span),
            );
            // P3: g(σ) = (σ² + δ1σ)/(σ² + 2δσ + δ²) for σ > 0, so g − 1 = ((δ1 − 2δ)σ − δ²)/(σ + δ)²
            // → 0: k3 = k·g → k. Checked on the function the generated code calls, far out.
            let (far, deviation, allowed) = p3_far_out(delta, delta1);
            checks.push(
                Check::at_least(allowed, deviation)
                    .id("prop6.1.P3")
                    .reference("Proposition 6.1 P3")
                    .statement(&format!("k3 → k as |σ| → ∞: |g(±S) ∓ 1| of the runtime function at S = {far:e} is within |(δ1 − 2δ)S − δ²|/(S + δ)² (which → 0) plus rounding"))
                    .kind(CheckKind::Sampled)
                    .hard()
                    .span(span),
            );
            checks.push(
                Check::equal(delta1, 2.0 * delta + delta * delta / alpha, 1e-9)
                    .id("eq6.9")
                    .remedy(DELTA1_REMEDY)
                    .reference("(6.9)")
                    .statement("δ1 = 2δ + δ²/α")
                    .kind(CheckKind::Exact)
                    .hard()
                    .span(span),
            );
            checks.push(
                Check::at_least(k, beta)
                    .id("reaching.outside_alpha")
                    .remedy(GAIN_REMEDY)
                    .reference("Proposition 6.1 P1, Assumption 6.1")
                    .statement("outside |σ| ≥ α the equivalent gain k3 ≥ k ≥ β: |σ| ≤ α is reached")
                    .kind(beta_kind)
                    .hard()
                    .span(span),
            );
            derived.push(Derived {
                name: "delta1".into(),
                value: delta1,
                reference: "(6.9)".into(),
            });
            derived.push(Derived {
                name: "slope_at_zero".into(),
                value: expected,
                reference: "(6.13): −kδ1/δ²".into(),
            });
            derived.push(Derived {
                name: "precision_bound".into(),
                value: alpha,
                reference: "Proposition 6.1: |σ| ≤ α".into(),
            });
        }
    }
}

/// One-sided difference quotients of −k·s(σ) at σ = 0 with step 1e-7·δ.
/// Proposition 6.1 P3 on the implementation: at S = 10⁶(δ + δ1) the deviation max |g(±S) ∓ 1|
/// of the runtime function, against the algebraic |(δ1 − 2δ)S − δ²|/(S + δ)² plus 8 ulps.
fn p3_far_out(delta: f64, delta1: f64) -> (f64, f64, f64) {
    let far = 1e6 * (delta + delta1);
    let g = |s: f64| smc_runtime::switching::new_fractional_unit(s, delta, delta1);
    let deviation = (g(far) - 1.0).abs().max((g(-far) + 1.0).abs());
    let exact =
        ((delta1 - 2.0 * delta) * far - delta * delta).abs() / ((far + delta) * (far + delta));
    (far, deviation, exact + 8.0 * f64::EPSILON)
}

fn one_sided_slopes(sw: &Switching, k: f64) -> (f64, f64) {
    let delta = match *sw {
        Switching::NewFractional { delta, .. } | Switching::Zinober { delta, .. } => delta,
        Switching::Sat { alpha } => alpha,
        Switching::Sign => 1.0,
    };
    let h = 1e-7 * delta;
    let u = |s: f64| -k * sw.eval(s);
    ((u(0.0) - u(-h)) / h, (u(h) - u(0.0)) / h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p3_measures_the_runtime_function_far_out() {
        // §6.4: δ = 0.01, α = 0.1, δ1 = 2δ + δ²/α
        let (delta, alpha) = (0.01, 0.1);
        let delta1 = 2.0 * delta + delta * delta / alpha;
        let (far, deviation, allowed) = p3_far_out(delta, delta1);
        assert!(far > 1e3);
        // the deviation is the algebraic remainder (δ1 − 2δ)/S, not a constant 1 against 1
        assert!(
            deviation > 0.0 && deviation <= allowed,
            "{deviation} {allowed}"
        );
        assert!((deviation - (delta1 - 2.0 * delta) / far).abs() < 1e-12);
        // a δ1 far from (6.9) still converges: P3 holds for every δ1 ≥ 0
        let (_, dev, ok) = p3_far_out(delta, 0.0);
        assert!(dev <= ok);
    }
}

//! The options of the robot-form schemes, parsed in one place: `gain_shaped { lambda, eps, T1,
//! T2, Gamma2?, Kg?, rho, alpha }` and `robot_classic { lambda, eps, switching? }`. Every list
//! has one entry per joint (or is one number for all of them), so parsing needs the model's
//! number of joints.

use super::{RobotLaw, Switching};
use crate::design::options::{self, Options};
use crate::diag::Diagnostics;
use crate::ir::{Model, OptionValue};

/// The options both robot laws share.
#[derive(Clone, Debug)]
pub struct RobotCommon {
    /// Λ of (7.3), one λ_i per joint.
    pub lambda: Vec<f64>,
    /// ε of (7.9), one per joint.
    pub eps: Vec<f64>,
}

/// The typed options of `gain_shaped` (7.7)–(7.11).
#[derive(Clone, Debug)]
pub struct GainShapedOptions {
    /// Λ and ε.
    pub common: RobotCommon,
    /// LPF1 time constants T1.
    pub t1: Vec<f64>,
    /// LPF2 time constants T2.
    pub t2: Vec<f64>,
    /// LPF2 gains Γ2 (default 1).
    pub gamma2: Vec<f64>,
    /// F(σ) = K_g|S| gains (default 1).
    pub kg: Vec<f64>,
    /// ρ of (7.20).
    pub rho: Vec<f64>,
    /// α > 1 of (7.20).
    pub alpha: f64,
}

impl GainShapedOptions {
    /// The law the design builds.
    pub fn law(self) -> (RobotCommon, RobotLaw) {
        let law = RobotLaw::GainShaped {
            t1: self.t1,
            t2: self.t2,
            gamma2: self.gamma2,
            kg: self.kg,
            alpha: self.alpha,
            rho: self.rho,
        };
        (self.common, law)
    }
}

/// The typed options of `robot_classic` (7.34)–(7.36).
#[derive(Clone, Debug)]
pub struct RobotClassicOptions {
    /// Λ and ε.
    pub common: RobotCommon,
    /// The switching (`sign` when not given).
    pub switching: Switching,
}

/// A per-joint list option: a list of `n` numbers, or one number for every joint.
fn list(
    opts: &Options,
    key: &str,
    n: usize,
    default: Option<f64>,
    diags: &mut Diagnostics,
) -> Option<Vec<f64>> {
    match opts.get(key).map(|o| &o.value) {
        Some(OptionValue::List(v)) if v.len() == n => Some(v.clone()),
        Some(OptionValue::Num(x)) => Some(vec![*x; n]),
        Some(OptionValue::List(v)) => {
            diags.error(
                opts.span_of(key),
                format!(
                    "`{key}` has {} entries; give one per joint ({n}) or a single number",
                    v.len()
                ),
            );
            None
        }
        Some(_) => {
            diags.error(
                opts.span_of(key),
                format!("`{key}` is a number or a list of {n} numbers"),
            );
            None
        }
        None => match default {
            Some(d) => Some(vec![d; n]),
            None => {
                diags.error(
                    opts.span_of(key),
                    format!("missing `{key}: [..]` ({n} numbers, one per joint)"),
                );
                None
            }
        },
    }
}

/// Λ and ε, read first (in this order) by both laws.
fn common(o: &Options<'_>, n: usize, diags: &mut Diagnostics) -> Option<RobotCommon> {
    let lambda = list(o, "lambda", n, None, diags);
    let eps = list(o, "eps", n, None, diags);
    Some(RobotCommon {
        lambda: lambda?,
        eps: eps?,
    })
}

/// Parse `gain_shaped`'s option block.
pub fn parse_gain_shaped(
    o: &Options<'_>,
    m: &Model,
    diags: &mut Diagnostics,
) -> Option<GainShapedOptions> {
    let n = m.joints();
    let common = common(o, n, diags);
    let t1 = list(o, "T1", n, None, diags);
    let t2 = list(o, "T2", n, None, diags);
    let gamma2 = list(o, "Gamma2", n, Some(1.0), diags);
    let kg = list(o, "Kg", n, Some(1.0), diags);
    let rho = list(o, "rho", n, None, diags);
    let alpha = o.positive("alpha", diags);
    Some(GainShapedOptions {
        common: common?,
        t1: t1?,
        t2: t2?,
        gamma2: gamma2?,
        kg: kg?,
        rho: rho?,
        alpha: alpha?,
    })
}

/// Parse `robot_classic`'s option block.
pub fn parse_robot_classic(
    o: &Options<'_>,
    m: &Model,
    diags: &mut Diagnostics,
) -> Option<RobotClassicOptions> {
    let n = m.joints();
    let common = common(o, n, diags);
    let switching = match o.get("switching").map(|o| &o.value) {
        None => Some(Switching::Sign),
        Some(OptionValue::Name(s)) if s == "sign" => Some(Switching::Sign),
        Some(OptionValue::Block(s, inner)) if s == "sat" => {
            let io = Options::new(inner, o.span_of("switching"), "`sat`");
            list(&io, "phi", n, None, diags).and_then(|phi| {
                let bad = phi
                    .iter()
                    .find_map(|&p| options::positive_range_error("boundary layer φ", p));
                match bad {
                    Some(msg) => {
                        diags.error(o.span_of("switching"), msg);
                        None
                    }
                    None => Some(Switching::Sat(phi)),
                }
            })
        }
        Some(_) => {
            diags.error(
                o.span_of("switching"),
                "`switching` is `sign` or `sat { phi: [..] }`",
            );
            None
        }
    };
    Some(RobotClassicOptions {
        common: common?,
        switching: switching?,
    })
}

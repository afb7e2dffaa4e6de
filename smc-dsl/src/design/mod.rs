//! Scheme design: from the IR to a designed controller with its checked conditions.

pub mod checks;
pub mod classic;
pub mod common;
pub mod filtering;
pub mod hinf;
pub mod hurwitz;
pub mod integral;
mod integral_b_state;
pub mod integral_bounds;
mod integral_delta_b;
pub mod integral_hb;
mod integral_lmi;
mod integral_nn;
pub mod integral_nonlinear;
mod integral_plant;
mod integral_program;
mod integral_roles;
mod integral_structure;
pub mod jacobian_hull;
pub mod nussbaum;
pub mod options;
pub mod robot;
pub mod smoothing;

use crate::diag::Diagnostics;
use crate::ir::Model;
pub use checks::{Check, CheckKind, DesignReport, Severity};

/// The schemes the toolkit knows.
pub const SCHEMES: &[&str] = &[
    "classic",
    "closed_loop_filtering",
    "hinf",
    "integral",
    "nussbaum",
];

/// A designed controller of any scheme.
#[derive(Clone, Debug)]
pub enum Design {
    /// Classic SMC with a switching function (chapter 6).
    Classic(classic::ClassicDesign),
    /// SMC with closed-loop filtering (chapter 2).
    Filtering(filtering::FilteringDesign),
    /// Integral sliding-mode control (chapter 4).
    Integral(integral::IntegralDesign),
    /// Nonlinear H∞ sliding surface for cascaded systems (chapter 3).
    Hinf(Box<hinf::HinfDesign>),
    /// Nussbaum-gain adaptive VSC for an unknown control direction (chapter 5).
    Nussbaum(nussbaum::NussbaumDesign),
    /// Gain-shaped (or conventional) SMC of the robot form (chapter 7).
    Robot(Box<robot::RobotDesign>),
}

impl Design {
    /// The design report.
    pub fn report(&self) -> &DesignReport {
        match self {
            Design::Classic(d) => &d.report,
            Design::Filtering(d) => &d.report,
            Design::Integral(d) => &d.report,
            Design::Hinf(d) => &d.report,
            Design::Nussbaum(d) => &d.report,
            Design::Robot(d) => &d.report,
        }
    }

    /// The design report, to add the checks every scheme shares.
    fn report_mut(&mut self) -> &mut DesignReport {
        match self {
            Design::Classic(d) => &mut d.report,
            Design::Filtering(d) => &mut d.report,
            Design::Integral(d) => &mut d.report,
            Design::Hinf(d) => &mut d.report,
            Design::Nussbaum(d) => &mut d.report,
            Design::Robot(d) => &mut d.report,
        }
    }

    /// The controller program.
    pub fn program(&self) -> &crate::program::Program {
        match self {
            Design::Classic(d) => &d.program,
            Design::Filtering(d) => &d.program,
            Design::Integral(d) => &d.program,
            Design::Hinf(d) => &d.program,
            Design::Nussbaum(d) => &d.program,
            Design::Robot(d) => &d.program,
        }
    }
}

/// Design the scheme the model names. Hard check failures are errors at the construct's span.
pub fn design(m: &mut Model, diags: &mut Diagnostics) -> Option<Design> {
    let robot_scheme = robot::ROBOT_SCHEMES.contains(&m.scheme.name.as_str());
    if m.robot().is_some() != robot_scheme && !m.scheme.name.is_empty() {
        let msg = if robot_scheme {
            format!(
                "scheme `{}` designs for the robot form; declare the plant with `robot: {{ … }}` (or choose one of: {})",
                m.scheme.name,
                SCHEMES.join(", ")
            )
        } else if SCHEMES.contains(&m.scheme.name.as_str()) {
            format!(
                "scheme `{}` designs for a plant declared with `plant: {{ dot(x) = … }}`; the robot form takes one of: {}",
                m.scheme.name,
                robot::ROBOT_SCHEMES.join(", ")
            )
        } else {
            format!(
                "unknown robot scheme `{}`; expected one of: {}",
                m.scheme.name,
                robot::ROBOT_SCHEMES.join(", ")
            )
        };
        diags.error(m.scheme.span, msg);
        return None;
    }
    let mut d = match m.scheme.name.as_str() {
        _ if robot_scheme => robot::design_robot(m, diags).map(|d| Design::Robot(Box::new(d))),
        "classic" => classic::design_classic(m, diags).map(Design::Classic),
        "closed_loop_filtering" => filtering::design_filtering(m, diags).map(Design::Filtering),
        "integral" => integral::design_integral(m, diags).map(Design::Integral),
        "hinf" => hinf::design_hinf(m, diags).map(|d| Design::Hinf(Box::new(d))),
        "nussbaum" => nussbaum::design_nussbaum(m, diags).map(Design::Nussbaum),
        "" => None,
        other => {
            diags.error(
                m.scheme.span,
                format!(
                    "unknown scheme `{other}`; expected one of: {}",
                    SCHEMES.join(", ")
                ),
            );
            None
        }
    }?;
    if let Err(e) = m.arena.check() {
        diags.error(m.span, format!("deriving the control law: {e}"));
        return None;
    }
    // Shared by every scheme: the law the program evaluates is defined over the domain.
    let defined = common::defined::check(m, d.program());
    d.report_mut().checks.push(defined);
    for c in d.report().hard_failures() {
        diags.error(
            c.span,
            format!(
                "design condition `{}` ({}) violated: {} — lhs = {}, rhs = {}, margin = {}; {}",
                c.id,
                c.reference,
                c.statement,
                c.lhs,
                c.rhs,
                c.margin,
                if robot_scheme && c.id != common::defined::ID {
                    robot::remedy(&c.id)
                } else {
                    remedy(&c.id)
                }
            ),
        );
    }
    Some(d)
}

/// What would satisfy a failed hard check, for its error message.
fn remedy(id: &str) -> &'static str {
    match id {
        "reaching.gain" | "sat.outside_gain" | "reaching.outside_alpha" => {
            "raise the switching gain `k` above the bound β (or give `eps: value` for k = β + ε)"
        }
        common::defined::ID => "keep every divisor away from 0 and every sqrt/ln argument positive over the declared `domain` (declare or narrow `domain: { x1 in [lo, hi] }` to exclude the singular sub-box), or rewrite the plant/surface so the law has no singularity there",
        "surface.hurwitz" => "choose surface coefficients that make the polynomial Hurwitz (for σ = e2 + c·e1: c > 0)",
        "control.rho" => "the input must act on σ̇ with one sign over the whole domain × parameter box: an input gain whose interval contains 0 or both signs needs `scheme: nussbaum` (unknown control direction, chapter 5); for `classic` a ρ < 0 everywhere needs σ written with the opposite sign",
        "prop6.1.P1" | "prop6.1.P2" | "prop6.1.P2.slope" | "eq6.9" => {
            "remove `delta1` to have it derived from (6.9), or change `delta`/`alpha`"
        }
        "thm3.2.rho0" => "raise `rho0` above `rho1` (Theorem 3.2 needs ρm = √(ρ0² − ρ1²) > 0)",
        "plant.matched" => "write each matched uncertainty as entering through its input's column of B (`… + b*(u + eta)`), or leave it out of `matched` so it becomes a component of w in η_u = E(e)w",
        "plant.delta_b" => "write the input uncertainty as `(1 + db)*u` wherever u enters (ΔB = δ·I), or leave it out of `input_uncertainty`",
        "plant.unmatched" => "each unmatched uncertainty w_j must enter linearly, multiplied by a function of the states only (η_u = E(e)w)",
        "plant.affine" => "the plant must be affine in the inputs (ė = f + B(e)u + …)",
        "hb.invertible" => "choose H so that H·B is invertible over the whole domain (or shrink the domain where HB(e) vanishes)",
        "ass3.4.zeta" => "make the reference compatible with the x1 equations: ẋ1d − f1(x1d, t) (= ẋ1d − f1(0) − G1·x1d for an f1 linear in x1) must lie in the range of B1 (for a reference model, its x1 rows without x2 must equal the plant's, e.g. `dot(x11d) = x12d` for `dot(x11) = x12 + …`)",
        "phi.invertible" => "choose a φ that is strictly monotone over the domain of x2 (φ'(x2) ≠ 0 there, e.g. `phi: x2 + x2^3/3`), or narrow the domain of x2 to where it is",
        "ass3.3.gamma" => "Γ = (D_x2φ)B2 must be invertible over the whole domain (Assumption 3.3): make B2 and φ' nonzero there, or narrow `domain` to where they are",
        "ass3.4.reference_in_domain" => "widen `domain` for the x1 states ∂f1/∂x1 depends on until it contains the reference x1d over the whole time range (declare `t in [0, T]` in `domain` to shorten the range checked), or keep the reference inside the box",
        "reference.in_domain" => "widen `domain` of the named state until it contains its reference (and the reference's derivatives for the higher states) over the whole time range (declare `t in [0, T]` in `domain` to shorten the range checked), or keep the reference inside the box",
        "thm5.1.eps" => "give `eps` a positive value (ε > 0 in (5.3); any small ε works, the thesis uses 0.5)",
        "remark5.1.alpha" => "make the surface contain the highest error e_n with a nonzero constant coefficient ((5.8): ∂σ/∂e_n ≠ 0)",
        "ass5.b.unknown_sign" => "the `nussbaum` scheme is for an input gain of unknown sign: declare it by an interval containing both signs (`b in [-2, 2]`); for a known sign use `classic`",
        "sim.b_nonzero" => "simulate with a nonzero true `b` ((5.1) needs b ≠ 0)",
        "def5.1.even" => "choose an even Nussbaum function, v(−k) = v(k), e.g. `v: k^2*cos(k)` (Definition 5.1)",
        "def5.1.smooth" => "build `v` from smooth functions only (Definition 5.1), e.g. `v: k^2*cos(k)`",
        "def5.1.limsup" | "def5.1.liminf" => "choose a Nussbaum function whose running mean (1/s)∫₀ˢv swings to ±∞, e.g. `v: k^2*cos(k)` or `v: exp(k^2)*cos(pi*k/2)` (Definition 5.1)",
        _ => "change the design constants the condition depends on",
    }
}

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
                c.remedy
            ),
        );
    }
    Some(d)
}


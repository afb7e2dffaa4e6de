//! The [`Scheme`] trait and its registry: the pipeline knows no scheme by name (the way
//! Clarabel's solver loop knows no cone by name). A scheme is one `impl Scheme` in its own
//! module, listed once in [`schemes`]; the "unknown scheme" and wrong-plant-form messages are
//! built from that list.
//!
//! A scheme has two steps, and the pipeline ([`super::design`]) runs them in order: `parse`
//! turns the whole option block into the scheme's typed options (every "missing", "unknown",
//! range and type error of an option is reported there, with the option's span), then `design`
//! works from those typed options and never looks at the option tree again. The option block's
//! [`options::Options::finish`] ("unknown option …") is called once, by the pipeline, between
//! the two.

use super::checks::DesignReport;
use super::options;
use super::{classic, filtering, hinf, integral, nussbaum, robot, super_twisting};
use crate::diag::Diagnostics;
use crate::ir::Model;
use crate::program::Program;

/// The plant declaration a scheme designs for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantForm {
    /// A state-space plant, `plant: { dot(x) = … }`.
    StateSpace,
    /// The robot form (7.1), `robot: { … }`.
    Robot,
}

impl PlantForm {
    /// The form of a lowered model.
    pub fn of(m: &Model) -> PlantForm {
        if m.robot().is_some() {
            PlantForm::Robot
        } else {
            PlantForm::StateSpace
        }
    }
}

/// A sliding-mode design scheme: its typed options parsed from the option block, and from the
/// model and those options a designed controller with its checks.
///
/// Not object-safe (the associated `Options`); the registry stores it through [`Registered`],
/// which every `Scheme` implements.
pub trait Scheme: Sync {
    /// The scheme's options, parsed and checked: what [`Scheme::design`] reads.
    type Options;
    /// The name a description gives in `scheme: name`.
    fn name(&self) -> &'static str;
    /// The plant form it designs for.
    fn form(&self) -> PlantForm;
    /// Parse the whole option block `o` (`m` for what the options refer to: the number of
    /// joints, the states an option names). Every key the scheme knows is read even after an
    /// error, so that the pipeline's one [`options::Options::finish`] reports exactly the
    /// unknown ones; `None` only after an error was reported.
    fn parse(
        &self,
        o: &options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<Self::Options>;
    /// Design the controller from the parsed options; hard check failures are left in the
    /// report for the pipeline to turn into errors, other failures are diagnostics at their
    /// span. A condition that compares an option with a derived number is checked here.
    fn design(
        &self,
        m: &mut Model,
        opts: Self::Options,
        diags: &mut Diagnostics,
    ) -> Option<Designed>;
}

/// The object-safe face of a [`Scheme`], what the registry stores (blanket-implemented for
/// every scheme): parsing yields a [`Parsed`] that holds the typed options and designs from
/// them, so the options' type never has to be named outside the scheme.
pub trait Registered: Sync {
    /// [`Scheme::name`].
    fn name(&self) -> &'static str;
    /// [`Scheme::form`].
    fn form(&self) -> PlantForm;
    /// [`Scheme::parse`], the typed options kept inside the result.
    fn parse_options<'s>(
        &'s self,
        o: &options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<Box<dyn Parsed + 's>>;
}

/// A scheme with its parsed options, ready to design.
pub trait Parsed {
    /// [`Scheme::design`] with the options parsed before.
    fn design(self: Box<Self>, m: &mut Model, diags: &mut Diagnostics) -> Option<Designed>;
}

/// A scheme and its typed options.
struct WithOptions<'s, S: Scheme> {
    scheme: &'s S,
    opts: S::Options,
}

impl<S: Scheme> Parsed for WithOptions<'_, S> {
    fn design(self: Box<Self>, m: &mut Model, diags: &mut Diagnostics) -> Option<Designed> {
        self.scheme.design(m, self.opts, diags)
    }
}

impl<S: Scheme> Registered for S {
    fn name(&self) -> &'static str {
        Scheme::name(self)
    }
    fn form(&self) -> PlantForm {
        Scheme::form(self)
    }
    fn parse_options<'s>(
        &'s self,
        o: &options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<Box<dyn Parsed + 's>> {
        let opts = self.parse(o, m, diags)?;
        Some(Box::new(WithOptions { scheme: self, opts }))
    }
}

/// A designed controller of any scheme: what every consumer reads (the report, the program),
/// and the scheme's own design for the few that need more (the robot code generator, the
/// expansion-time examples).
#[derive(Clone, Debug)]
pub struct Designed {
    /// The design report.
    pub report: DesignReport,
    /// The controller program: codegen prints it, `smc sim` interprets it.
    pub program: Program,
    /// The scheme-specific part.
    pub detail: Design,
}

/// The scheme-specific part of a designed controller.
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
    /// Super-twisting SMC (Levant's second-order sliding algorithm; not in the thesis).
    SuperTwisting(super_twisting::SuperTwistingDesign),
}

/// Every scheme the toolkit knows, state-space ones first, each group in the order the error
/// messages list them.
static SCHEMES: &[&dyn Registered] = &[
    &classic::Classic,
    &filtering::Filtering,
    &hinf::Hinf,
    &integral::Integral,
    &nussbaum::Nussbaum,
    &super_twisting::SuperTwisting,
    &robot::GainShaped,
    &robot::RobotClassic,
];

/// The registry.
pub fn schemes() -> &'static [&'static dyn Registered] {
    SCHEMES
}

/// The scheme of a name.
pub fn find(name: &str) -> Option<&'static dyn Registered> {
    schemes().iter().copied().find(|s| s.name() == name)
}

/// The names of the schemes of a form, comma-separated, for error messages.
pub fn names(form: PlantForm) -> String {
    schemes()
        .iter()
        .filter(|s| s.form() == form)
        .map(|s| s.name())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_is_registered_once_and_grouped_by_form() {
        let all: Vec<&str> = schemes().iter().map(|s| s.name()).collect();
        for n in &all {
            assert_eq!(all.iter().filter(|m| *m == n).count(), 1, "{n}");
            assert_eq!(find(n).map(|s| s.name()), Some(*n));
        }
        assert!(find("sliding").is_none());
        // the error messages list these, in this order (tests/ui compares them)
        assert_eq!(
            names(PlantForm::StateSpace),
            "classic, closed_loop_filtering, hinf, integral, nussbaum, super_twisting"
        );
        assert_eq!(names(PlantForm::Robot), "gain_shaped, robot_classic");
    }
}

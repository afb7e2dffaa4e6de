//! Scheme design: from the IR to a designed controller with its checked conditions.

pub mod checks;
pub mod classic;
pub mod common;
pub mod filtering;
pub mod hinf;
pub mod hurwitz;
pub mod integral;
pub mod jacobian_hull;
pub mod nussbaum;
pub mod options;
pub mod robot;
pub mod scheme;
pub mod smoothing;
pub mod super_twisting;

use crate::diag::Diagnostics;
use crate::ir::Model;
pub use checks::{Check, CheckKind, DesignReport, Relation, Severity};
pub use scheme::{Design, Designed, Parsed, PlantForm, Registered, Scheme};

/// Design the scheme the model names: find it in the registry, parse its option block into the
/// scheme's typed options (the one place options are read; "unknown option" is reported here,
/// once), design. Hard check failures are errors at the construct's span.
pub fn design(m: &mut Model, diags: &mut Diagnostics) -> Option<Designed> {
    let name = m.scheme.name.clone();
    let name = name.as_str();
    if name.is_empty() {
        return None;
    }
    let form = PlantForm::of(m);
    let Some(s) = scheme::find(name) else {
        let msg = match form {
            PlantForm::Robot => format!(
                "unknown robot scheme `{name}`; expected one of: {}",
                scheme::names(PlantForm::Robot)
            ),
            PlantForm::StateSpace => format!(
                "unknown scheme `{name}`; expected one of: {}",
                scheme::names(PlantForm::StateSpace)
            ),
        };
        diags.error(m.scheme.span, msg);
        return None;
    };
    if s.form() != form {
        let msg = match s.form() {
            PlantForm::Robot => format!(
                "scheme `{name}` designs for the robot form; declare the plant with `robot: {{ … }}` (or choose one of: {})",
                scheme::names(PlantForm::StateSpace)
            ),
            PlantForm::StateSpace => format!(
                "scheme `{name}` designs for a plant declared with `plant: {{ dot(x) = … }}`; the robot form takes one of: {}",
                scheme::names(PlantForm::Robot)
            ),
        };
        diags.error(m.scheme.span, msg);
        return None;
    }
    let tree = m.scheme.options.clone();
    let opts = options::Options::new(&tree, m.scheme.span, &format!("scheme `{name}`"));
    let parsed = s.parse_options(&opts, m, diags);
    opts.finish(diags);
    let mut d = parsed?.design(m, diags)?;
    if let Err(e) = m.arena.check() {
        diags.error(m.span, format!("deriving the control law: {e}"));
        return None;
    }
    // Shared by every scheme: the law the program evaluates is defined over the domain.
    let defined = common::defined::check(m, &d.program);
    d.report.checks.push(defined);
    for c in d.report.hard_failures() {
        diags.error(
            c.span,
            format!(
                "design condition `{}` ({}) violated: {} — lhs = {}, rhs = {}, margin = {}; {}",
                c.id, c.reference, c.statement, c.lhs, c.rhs, c.margin, c.remedy
            ),
        );
    }
    Some(d)
}

//! Scheme design: from the IR to a designed controller with its checked conditions.

pub mod checks;
pub mod classic;
pub mod common;
pub mod filtering;
pub mod hinf;
pub mod hurwitz;
pub mod integral;
pub mod jacobian_hull;
pub mod limit_cycle;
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
    if m.unmodelled.is_some() {
        unmodelled_analysis(m, &mut d, diags)?;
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

/// The limit-cycle analysis of chapter 9 for a design whose model declares `unmodelled:`: the
/// scheme contributes its switching loop, the shared service its checks.
fn unmodelled_analysis(m: &mut Model, d: &mut Designed, diags: &mut Diagnostics) -> Option<()> {
    let span = m.unmodelled.as_ref().map_or(m.span, |u| u.span);
    let lp = match &d.detail {
        Design::Classic(c) => c.switching_loop.clone(),
        _ => None,
    };
    let Some(lp) = lp else {
        diags.error(
            span,
            format!(
                "`unmodelled` dynamics are analysed for a law that is one switching function on a linear surface (`scheme: classic` with σ linear in the errors); scheme `{}` is not",
                m.scheme.name
            ),
        );
        return None;
    };
    match limit_cycle::analyse(m, &lp) {
        Ok(a) => {
            d.report.chapter = 9;
            d.report.checks.extend(a.checks);
            d.report.derived.extend(a.derived);
            d.report.laws.extend(a.laws);
            Some(())
        }
        Err(e) => {
            diags.error(
                span,
                format!("the limit-cycle analysis of `unmodelled`: {e}"),
            );
            None
        }
    }
}

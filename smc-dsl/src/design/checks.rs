//! Design checks as data: every condition of a theorem is one [`Check`] with its numbers.

use crate::diag::SpanRange;
use serde::Serialize;

/// How a check was established.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CheckKind {
    /// Closed form in the design constants (floating-point rounding aside).
    Exact,
    /// Interval arithmetic over the declared domain: sound.
    Interval,
    /// Evaluated at sample points only: not a proof.
    Sampled,
}

/// What a failure means.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// A theorem hypothesis: failing it is a compile error.
    Hard,
    /// A recommendation or a property the thesis shows failing on purpose: a warning.
    Soft,
}

/// The relation a check's verdict decides, so that a reader of `report.json` (or of a generated
/// `REPORT`) can recompute `pass` from `lhs`, `rhs`, `margin` and `tolerance`: the runtime's
/// type, whose [`Relation::holds`] is the one rule (an `AtLeast` tolerance is the rounding slack
/// of `ROUNDING_SLACK` (1e-12) relative to the larger side).
pub use smc_runtime::report::Relation;

/// `relation` in JSON: `at_least`, `greater`, `equal` or `decided`.
fn relation_name<S: serde::Serializer>(r: &Relation, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match r {
        Relation::AtLeast => "at_least",
        Relation::Greater => "greater",
        Relation::Equal => "equal",
        Relation::Decided => "decided",
    })
}

/// One checked condition.
///
/// Built by a constructor that fixes the numbers and the verdict ([`Check::at_least`],
/// [`Check::greater`], [`Check::equal`], [`Check::decided`]) followed by setters for the
/// words around them, so a call site names every part instead of passing nine positional
/// arguments.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// Stable identifier, e.g. `prop6.1.P1`.
    pub id: String,
    /// Where in the thesis, e.g. `Proposition 6.1 (6.9)`.
    pub reference: String,
    /// The condition in words, as `lhs ≥ rhs`.
    pub statement: String,
    /// Left side.
    pub lhs: f64,
    /// Right side.
    pub rhs: f64,
    /// `lhs − rhs` (positive or zero is a pass unless the statement says otherwise).
    pub margin: f64,
    /// Verdict.
    pub pass: bool,
    /// The relation `pass` decides.
    #[serde(serialize_with = "relation_name")]
    pub relation: Relation,
    /// The absolute tolerance of that relation (see [`Relation`]); `null` in JSON when
    /// undefined.
    pub tolerance: f64,
    /// How it was established.
    pub kind: CheckKind,
    /// Whether a failure stops compilation.
    pub severity: Severity,
    /// The construct the check is about.
    #[serde(skip)]
    pub span: SpanRange,
    /// What would satisfy the condition: the end of the compile error when a hard check fails.
    /// Set where the check is built, so the condition and its fix stay together.
    /// A fixed text, or one that names the number that would pass (why a `Cow`).
    #[serde(skip)]
    pub remedy: std::borrow::Cow<'static, str>,
}

/// Relative rounding slack for conditions that hold with equality in exact arithmetic.
pub const ROUNDING_SLACK: f64 = 1e-12;

/// The remedy of a check that names no specific one.
pub const DEFAULT_REMEDY: &str = "change the design constants the condition depends on";

impl Check {
    /// A check with the given numbers and verdict, the words still empty (exact, hard, at the
    /// call site's span, the default remedy) until the setters fill them in.
    pub fn decided(lhs: f64, rhs: f64, margin: f64, pass: bool) -> Check {
        Check {
            id: String::new(),
            reference: String::new(),
            statement: String::new(),
            lhs,
            rhs,
            margin,
            pass,
            relation: Relation::Decided,
            tolerance: f64::NAN,
            kind: CheckKind::Exact,
            severity: Severity::Hard,
            span: SpanRange::default(),
            remedy: std::borrow::Cow::Borrowed(DEFAULT_REMEDY),
        }
    }
    /// A `lhs ≥ rhs` condition (pass when the margin is non-negative up to rounding slack).
    pub fn at_least(lhs: f64, rhs: f64) -> Check {
        let slack = ROUNDING_SLACK * lhs.abs().max(rhs.abs()).max(1.0);
        Check::related(lhs, rhs, lhs - rhs, Relation::AtLeast, slack)
    }
    /// A strict `lhs > rhs` condition.
    pub fn greater(lhs: f64, rhs: f64) -> Check {
        Check::related(lhs, rhs, lhs - rhs, Relation::Greater, 0.0)
    }
    /// An equality `lhs = rhs` up to a relative tolerance; the margin is `−|lhs − rhs|`.
    pub fn equal(lhs: f64, rhs: f64, rel_tol: f64) -> Check {
        let tolerance = rel_tol * lhs.abs().max(rhs.abs()).max(f64::MIN_POSITIVE);
        Check::related(lhs, rhs, -(lhs - rhs).abs(), Relation::Equal, tolerance)
    }
    /// A check whose verdict is `relation` applied to `margin` and `tolerance`.
    fn related(lhs: f64, rhs: f64, margin: f64, relation: Relation, tolerance: f64) -> Check {
        let pass = relation.holds(margin, tolerance).unwrap_or(false);
        let mut c = Check::decided(lhs, rhs, margin, pass);
        c.relation = relation;
        c.tolerance = tolerance;
        c
    }
    /// Whether `pass` follows from the numbers by the relation (always for [`Relation::Decided`]).
    pub fn verdict_follows_from_numbers(&self) -> bool {
        self.relation
            .holds(self.margin, self.tolerance)
            .is_none_or(|p| p == self.pass)
    }
    /// The stable identifier.
    pub fn id(mut self, id: &str) -> Check {
        self.id = id.into();
        self
    }
    /// Where in the thesis.
    pub fn reference(mut self, reference: &str) -> Check {
        self.reference = reference.into();
        self
    }
    /// The condition in words.
    pub fn statement(mut self, statement: &str) -> Check {
        self.statement = statement.into();
        self
    }
    /// How the check was established.
    pub fn kind(mut self, kind: CheckKind) -> Check {
        self.kind = kind;
        self
    }
    /// Whether a failure stops compilation.
    pub fn severity(mut self, severity: Severity) -> Check {
        self.severity = severity;
        self
    }
    /// A theorem hypothesis: a failure is a compile error.
    pub fn hard(self) -> Check {
        self.severity(Severity::Hard)
    }
    /// A recommendation: a failure is a warning.
    pub fn soft(self) -> Check {
        self.severity(Severity::Soft)
    }
    /// The construct the check is about.
    pub fn span(mut self, span: SpanRange) -> Check {
        self.span = span;
        self
    }
    /// What would satisfy the condition when it fails.
    pub fn remedy(mut self, remedy: impl Into<std::borrow::Cow<'static, str>>) -> Check {
        self.remedy = remedy.into();
        self
    }
    /// The verdict as a word.
    pub fn verdict(&self) -> &'static str {
        match (self.pass, self.severity) {
            (true, _) => "pass",
            (false, Severity::Hard) => "FAIL",
            (false, Severity::Soft) => "warn",
        }
    }
}

/// A named derived quantity (e.g. δ1, a precision bound) reported beside the checks.
#[derive(Clone, Debug, Serialize)]
pub struct Derived {
    /// Name, e.g. `delta1`.
    pub name: String,
    /// Value.
    pub value: f64,
    /// Where it comes from.
    pub reference: String,
}

/// The design report of one controller.
#[derive(Clone, Debug, Serialize)]
pub struct DesignReport {
    /// Controller type name.
    pub name: String,
    /// Thesis chapter of the scheme.
    pub chapter: u32,
    /// Scheme name.
    pub scheme: String,
    /// Every checked condition.
    pub checks: Vec<Check>,
    /// Derived quantities.
    pub derived: Vec<Derived>,
    /// The derived control law, readable (σ, u_c …).
    pub laws: Vec<(String, String)>,
}

impl DesignReport {
    /// The hard checks that failed.
    pub fn hard_failures(&self) -> impl Iterator<Item = &Check> {
        self.checks
            .iter()
            .filter(|c| !c.pass && c.severity == Severity::Hard)
    }
    /// A plain-text table of the checks.
    pub fn table(&self) -> String {
        let mut s = format!(
            "design report: {} (chapter {}, scheme {})\n",
            self.name, self.chapter, self.scheme
        );
        for c in &self.checks {
            s.push_str(&format!(
                "  [{:4}] {:<22} {:<30} lhs={:<12.6} rhs={:<12.6} margin={:<12.4e} {:?}\n         {}\n",
                c.verdict(),
                c.id,
                c.reference,
                c.lhs,
                c.rhs,
                c.margin,
                c.kind,
                c.statement
            ));
        }
        for d in &self.derived {
            s.push_str(&format!("  {} = {} ({})\n", d.name, d.value, d.reference));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constructors_fix_the_verdict_and_setters_only_the_words() {
        // ≥ passes within the relative rounding slack, > does not
        let c = Check::at_least(1.0 - 1e-13, 1.0);
        assert!(c.pass && c.margin < 0.0);
        assert!(!Check::greater(1.0, 1.0).pass);
        assert!(!Check::at_least(f64::NAN, 0.0).pass);
        let e = Check::equal(2.0, 2.0 + 1e-10, 1e-9);
        assert!(e.pass && e.margin < 0.0);
        let w = Check::greater(0.0, 1.0)
            .id("x")
            .reference("r")
            .statement("s")
            .kind(CheckKind::Interval)
            .soft();
        assert_eq!((w.pass, w.margin, w.verdict()), (false, -1.0, "warn"));
        assert_eq!(w.remedy, DEFAULT_REMEDY);
        assert_eq!(w.clone().remedy("fix").remedy, "fix");
    }
}

//! Design reports as static data: each generated controller carries `REPORT`, so a user's
//! `cargo test` can assert its design conditions without depending on the toolkit.

/// How a check was established.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckKind {
    /// Closed form in the design constants.
    Exact,
    /// Interval arithmetic over the declared domain (sound).
    Interval,
    /// Evaluated at sample points only (not a proof).
    Sampled,
}

/// What a failure means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// A theorem hypothesis: the toolkit refuses to generate code when it fails.
    Hard,
    /// A recommendation, or a property the thesis shows failing on purpose.
    Soft,
}

/// The relation a check's verdict decides: with it, `pass` follows from `lhs`, `rhs`, `margin`
/// and `tolerance` ([`Check::verdict_follows`]), for the toolkit and for any reader of a report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// `lhs ≥ rhs`: pass ⇔ `margin ≥ −tolerance` (a rounding slack relative to the larger side,
    /// for conditions that hold with equality in exact arithmetic).
    AtLeast,
    /// `lhs > rhs`: pass ⇔ `margin > 0` (tolerance 0).
    Greater,
    /// `lhs = rhs`: pass ⇔ `|lhs − rhs| = −margin ≤ tolerance`.
    Equal,
    /// Decided from more than the two numbers (a solver status, a search): the verdict is
    /// `pass` itself, and the tolerance is NaN.
    Decided,
}

impl Relation {
    /// Whether a check with this margin and tolerance passes (`None` for
    /// [`Relation::Decided`]): the one rule the toolkit's checks are built with. A non-finite
    /// margin never passes.
    pub fn holds(self, margin: f64, tolerance: f64) -> Option<bool> {
        let finite = margin.is_finite();
        match self {
            Relation::AtLeast => Some(finite && margin >= -tolerance),
            Relation::Greater => Some(finite && margin > 0.0),
            Relation::Equal => Some(finite && -margin <= tolerance),
            Relation::Decided => None,
        }
    }
}

/// One checked condition with its numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Check {
    /// Stable identifier, e.g. `prop6.1.P1`.
    pub id: &'static str,
    /// Where in the thesis.
    pub reference: &'static str,
    /// The condition in words.
    pub statement: &'static str,
    /// Left side.
    pub lhs: f64,
    /// Right side.
    pub rhs: f64,
    /// Margin (`lhs − rhs`, or `−|lhs − rhs|` for equalities).
    pub margin: f64,
    /// Verdict.
    pub pass: bool,
    /// The relation `pass` decides.
    pub relation: Relation,
    /// The absolute tolerance of that relation (NaN for [`Relation::Decided`]).
    pub tolerance: f64,
    /// How it was established.
    pub kind: CheckKind,
    /// Whether failing it is fatal.
    pub severity: Severity,
}

impl Check {
    /// Whether `pass` is what the relation gives for the numbers (always for a
    /// [`Relation::Decided`] check): a report whose checks all satisfy this is self-consistent.
    pub fn verdict_follows(&self) -> bool {
        self.relation
            .holds(self.margin, self.tolerance)
            .is_none_or(|p| p == self.pass)
    }
}

/// A derived design quantity (δ1, a precision bound, …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derived {
    /// Name.
    pub name: &'static str,
    /// Value.
    pub value: f64,
    /// Where it comes from.
    pub reference: &'static str,
}

/// The design report of one generated controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignReport {
    /// Controller name.
    pub name: &'static str,
    /// Thesis chapter.
    pub chapter: u32,
    /// Scheme.
    pub scheme: &'static str,
    /// Checked conditions.
    pub checks: &'static [Check],
    /// Derived quantities.
    pub derived: &'static [Derived],
}

impl DesignReport {
    /// Whether every hard condition holds.
    pub fn hard_checks_pass(&self) -> bool {
        self.checks
            .iter()
            .all(|c| c.pass || c.severity == Severity::Soft)
    }
    /// A check by id.
    pub fn check(&self, id: &str) -> Option<&'static Check> {
        self.checks.iter().find(|c| c.id == id)
    }
    /// A derived quantity by name.
    pub fn derived(&self, name: &str) -> Option<f64> {
        self.derived
            .iter()
            .find(|d| d.name == name)
            .map(|d| d.value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(relation: Relation, margin: f64, tolerance: f64, pass: bool) -> Check {
        Check {
            id: "t",
            reference: "",
            statement: "",
            lhs: 0.0,
            rhs: 0.0,
            margin,
            pass,
            relation,
            tolerance,
            kind: CheckKind::Exact,
            severity: Severity::Hard,
        }
    }

    #[test]
    fn a_verdict_follows_from_relation_margin_and_tolerance() {
        assert!(check(Relation::AtLeast, -1e-13, 1e-12, true).verdict_follows());
        assert!(!check(Relation::AtLeast, -1e-11, 1e-12, true).verdict_follows());
        assert!(!check(Relation::Greater, 0.0, 0.0, true).verdict_follows());
        assert!(check(Relation::Equal, -1e-10, 1e-9, true).verdict_follows());
        // a non-finite margin never passes, whatever the tolerance
        assert!(!check(Relation::AtLeast, f64::NAN, f64::INFINITY, true).verdict_follows());
        assert!(check(Relation::AtLeast, f64::INFINITY, 0.0, false).verdict_follows());
        // a decided check's verdict is its own
        assert!(check(Relation::Decided, f64::NAN, f64::NAN, true).verdict_follows());
    }
}

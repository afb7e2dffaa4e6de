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
    /// How it was established.
    pub kind: CheckKind,
    /// Whether failing it is fatal.
    pub severity: Severity,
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

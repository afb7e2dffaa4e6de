//! The name table: what each identifier of a description stands for.
//!
//! A raw identifier is the same name as its plain form: `r#x1` is `x1` (Rust's `r#` only lifts
//! the keyword restriction), so `states: [r#x1, x1]` declares one name twice, and generated
//! identifiers are built from the unraw name (`__in_r#q1` is no identifier). The parser hands
//! the AST unraw identifiers ([`syn::ext::IdentExt::unraw`]); the table normalises its keys
//! with [`unraw`] as well, for names that reach it as text.

use crate::sym::Id;
use std::collections::HashMap;

/// What a name stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameKind {
    /// A plant state.
    State,
    /// A control input.
    Input,
    /// A parameter.
    Param,
    /// A bounded uncertainty signal.
    Uncertainty,
    /// Time `t`.
    Time,
    /// A tracking error `e_i`.
    Error,
    /// A reference signal `x_id`.
    Reference,
    /// The sliding variable `sigma`.
    Sigma,
}

impl NameKind {
    /// A word for messages.
    pub fn describe(self) -> &'static str {
        match self {
            NameKind::State => "state",
            NameKind::Input => "input",
            NameKind::Param => "parameter",
            NameKind::Uncertainty => "uncertainty",
            NameKind::Time => "time",
            NameKind::Error => "tracking error",
            NameKind::Reference => "reference signal",
            NameKind::Sigma => "sliding variable",
        }
    }
}

/// One declared name.
#[derive(Clone, Copy, Debug)]
pub struct NameEntry {
    /// What it is.
    pub kind: NameKind,
    /// Its symbol.
    pub id: Id,
}

/// The name `text` stands for: without a leading `r#`.
pub fn unraw(text: &str) -> &str {
    text.strip_prefix("r#").unwrap_or(text)
}

/// Names in declaration order, with lookup.
#[derive(Default)]
pub struct Names {
    map: HashMap<String, NameEntry>,
    order: Vec<String>,
}

impl Names {
    /// Declare a name; returns the earlier declaration when the name is taken.
    pub fn declare(&mut self, name: &str, entry: NameEntry) -> Result<(), NameEntry> {
        let name = unraw(name);
        if let Some(prev) = self.map.get(name) {
            return Err(*prev);
        }
        self.map.insert(name.to_string(), entry);
        self.order.push(name.to_string());
        Ok(())
    }
    /// Look a name up.
    pub fn get(&self, name: &str) -> Option<&NameEntry> {
        self.map.get(unraw(name))
    }
    /// Names of the given kinds, in declaration order, for "did you mean" lists.
    pub fn list(&self, kinds: &[NameKind]) -> Vec<&str> {
        self.order
            .iter()
            .filter(|n| {
                self.map
                    .get(n.as_str())
                    .is_some_and(|e| kinds.contains(&e.kind))
            })
            .map(|s| s.as_str())
            .collect()
    }
}

//! Typed access to a scheme's option tree, with "unknown option" detection.

use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{OptionValue, SchemeOption};
use std::cell::RefCell;

/// A view of one option block that remembers which keys were read.
pub struct Options<'a> {
    opts: &'a [SchemeOption],
    at: SpanRange,
    what: String,
    used: RefCell<Vec<&'a str>>,
}

impl<'a> Options<'a> {
    /// Wrap a block; `at` is where errors about missing options point, `what` names the block.
    pub fn new(opts: &'a [SchemeOption], at: SpanRange, what: &str) -> Self {
        Options {
            opts,
            at,
            what: what.to_string(),
            used: RefCell::new(Vec::new()),
        }
    }

    /// The raw option.
    pub fn get(&self, key: &str) -> Option<&'a SchemeOption> {
        let o = self.opts.iter().find(|o| o.key == key)?;
        self.used.borrow_mut().push(&o.key);
        Some(o)
    }

    /// Where an option was written (or the block, if absent).
    pub fn span_of(&self, key: &str) -> SpanRange {
        self.opts
            .iter()
            .find(|o| o.key == key)
            .map_or(self.at, |o| o.span)
    }

    /// An optional number.
    pub fn optional_num(&self, key: &str, diags: &mut Diagnostics) -> Option<f64> {
        let o = self.get(key)?;
        match &o.value {
            OptionValue::Num(v) => Some(*v),
            _ => {
                diags.error(
                    o.span,
                    format!("`{key}` of {} must be a constant number", self.what),
                );
                None
            }
        }
    }

    /// An optional number that must be > 0.
    pub fn optional_positive(&self, key: &str, diags: &mut Diagnostics) -> Option<f64> {
        let v = self.optional_num(key, diags)?;
        if v > 0.0 {
            Some(v)
        } else {
            diags.error(
                self.span_of(key),
                format!("`{key}` of {} must be positive, found {v}", self.what),
            );
            None
        }
    }

    /// A required number that must be > 0.
    pub fn positive(&self, key: &str, diags: &mut Diagnostics) -> Option<f64> {
        if self.opts.iter().all(|o| o.key != key) {
            diags.error(
                self.at,
                format!("{} needs `{key}: value` (a positive number)", self.what),
            );
            return None;
        }
        self.optional_positive(key, diags)
    }

    /// Report options that were never read.
    pub fn finish(&self, diags: &mut Diagnostics) {
        let used = self.used.borrow();
        let known: Vec<&str> = used.clone();
        for o in self.opts {
            if !used.contains(&o.key.as_str()) {
                diags.error(
                    o.span,
                    format!(
                        "unknown option `{}` for {}{}",
                        o.key,
                        self.what,
                        if known.is_empty() {
                            String::new()
                        } else {
                            format!("; known here: {}", known.join(", "))
                        }
                    ),
                );
            }
        }
    }
}

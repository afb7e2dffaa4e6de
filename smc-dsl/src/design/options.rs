//! Typed access to a scheme's option tree, with "unknown option" detection.

use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{OptionValue, SchemeOption};
use std::cell::RefCell;

/// The range every positive design constant must lie in. Why: options enter the law as
/// reciprocals and squares (1/φ, 1/φ², γ·k …), and a subnormal `5e-324` or a `1e300` makes those
/// ±∞ in the generated code (issue 13); within this range 1/v² and v² stay finite in `f32` too.
pub const POSITIVE_RANGE: (f64, f64) = (1e-12, 1e12);

/// Why `v` is not an admissible positive constant named `what`, or `None` when it is.
pub fn positive_range_error(what: &str, v: f64) -> Option<String> {
    let (lo, hi) = POSITIVE_RANGE;
    if !v.is_finite() || v <= 0.0 {
        Some(format!("{what} must be positive, found {v}"))
    } else if !(lo..=hi).contains(&v) {
        Some(format!(
            "{what} must lie in [{lo:e}, {hi:e}] (its reciprocal and square enter the law and must stay finite in f32 and f64), found {v:e}"
        ))
    } else {
        None
    }
}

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
            OptionValue::Num(v) if v.is_finite() => Some(*v),
            OptionValue::Num(v) => {
                diags.error(
                    o.span,
                    format!(
                        "`{key}` of {} must be a finite number, found {v}",
                        self.what
                    ),
                );
                None
            }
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
        match positive_range_error(&format!("`{key}` of {}", self.what), v) {
            None => Some(v),
            Some(msg) => {
                diags.error(self.span_of(key), msg);
                None
            }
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

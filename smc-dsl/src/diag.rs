//! Diagnostics: every user-visible error carries a span, names the construct and says what would fix
//! it. Errors are collected (serde's `Ctxt` style) so a user sees all mistakes at once.

use proc_macro2::{Span, TokenStream};
use quote::quote_spanned;

/// A source range: the first and last token of a construct.
///
/// `proc_macro2::Span::join` is unavailable on stable inside proc macros, so we keep both ends and
/// let `syn::Error::new_spanned` join them (it uses the first and last token of what it is given).
#[derive(Clone, Copy, Debug)]
pub struct SpanRange {
    /// First token.
    pub start: Span,
    /// Last token.
    pub end: Span,
}

impl SpanRange {
    /// A range of one token.
    pub fn single(span: Span) -> Self {
        SpanRange {
            start: span,
            end: span,
        }
    }
    /// From `self.start` to `other.end`.
    pub fn to(self, other: SpanRange) -> Self {
        SpanRange {
            start: self.start,
            end: other.end,
        }
    }
    /// A token stream whose first and last token carry the two ends, for `new_spanned`.
    fn tokens(&self) -> TokenStream {
        let (a, b) = (self.start, self.end);
        let mut ts = quote_spanned!(a=> __smc_start);
        ts.extend(quote_spanned!(b=> __smc_end));
        ts
    }
    /// An error over this range.
    pub fn error(&self, msg: impl std::fmt::Display) -> syn::Error {
        syn::Error::new_spanned(self.tokens(), msg)
    }
}

impl Default for SpanRange {
    fn default() -> Self {
        SpanRange::single(Span::call_site())
    }
}

/// A collector of errors; `finish` combines them into one `syn::Error`.
#[derive(Default)]
pub struct Diagnostics {
    errors: Vec<syn::Error>,
}

impl Diagnostics {
    /// Empty collector.
    pub fn new() -> Self {
        Self::default()
    }
    /// Record an error at a range.
    pub fn error(&mut self, at: SpanRange, msg: impl std::fmt::Display) {
        self.errors.push(at.error(msg));
    }
    /// Record an already-built error.
    pub fn push(&mut self, e: syn::Error) {
        self.errors.push(e);
    }
    /// Whether anything was recorded.
    pub fn has_errors(&self) -> bool {
        !self.errors.is_empty()
    }
    /// `Ok(())` if nothing was recorded, else all errors combined.
    pub fn finish(self) -> syn::Result<()> {
        let mut it = self.errors.into_iter();
        match it.next() {
            None => Ok(()),
            Some(mut first) => {
                for e in it {
                    first.combine(e);
                }
                Err(first)
            }
        }
    }
}

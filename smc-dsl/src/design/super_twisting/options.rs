//! The options of `scheme: super_twisting { k1, k2 }`, parsed in one place.

use crate::design::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;

/// The typed options of `super_twisting`.
#[derive(Clone, Copy, Debug)]
pub struct SuperTwistingOptions {
    /// k1, the gain of −k1|σ|^{1/2} sign σ.
    pub k1: f64,
    /// Where `k1` was written.
    pub k1_span: SpanRange,
    /// k2, the gain of v̇ = −k2 sign σ.
    pub k2: f64,
    /// Where `k2` was written.
    pub k2_span: SpanRange,
}

/// Parse `super_twisting`'s option block: both gains are required and positive (the condition
/// `st.k2` then says whether they are large enough for the declared uncertainty).
pub fn parse(o: &Options<'_>, _m: &Model, diags: &mut Diagnostics) -> Option<SuperTwistingOptions> {
    let k1 = o.positive("k1", diags);
    let k2 = o.positive("k2", diags);
    Some(SuperTwistingOptions {
        k1: k1?,
        k1_span: o.span_of("k1"),
        k2: k2?,
        k2_span: o.span_of("k2"),
    })
}

// The generated code compiles warning-free under the strictest lint levels a user may set.
#![deny(warnings, unused_qualifications)]
#![deny(clippy::all)]

include!("../shared/controllers.rs");

fn main() {
    assert!(exercise().is_finite());
}

//! `controller! { … }`: a thin front end over [`smc_dsl`]. All analysis lives in the library so
//! the CLI and build scripts share it; this crate only converts between token types.
#![deny(missing_docs)]

use proc_macro::TokenStream;

/// Declare a sliding-mode controller; expands to a struct with `new()`, `reset()`, `step()` and
/// its design report `REPORT`. A violated design condition is a compile error naming the theorem
/// and the numbers. The grammar is documented in `smc-dsl/GRAMMAR.md`.
#[proc_macro]
pub fn controller(input: TokenStream) -> TokenStream {
    smc_dsl::expand(input.into()).into()
}

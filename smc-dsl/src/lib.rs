//! The smc compiler.
#![deny(missing_docs)]

pub mod sym;

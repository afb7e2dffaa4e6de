//! Examples.
pub mod ch6;

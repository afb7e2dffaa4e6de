//! Examples.
pub mod ch6;
pub mod run;

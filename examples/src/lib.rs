//! Examples.
pub mod ch6;
pub mod run;
pub mod report;
pub mod ch2;

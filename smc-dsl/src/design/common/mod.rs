//! Services every scheme shares: the controller-program skeleton of a state-space model, bounds
//! over the domain × parameter box × time, the reference-in-domain check.

pub mod bounds;
pub mod program;
pub mod reference;

#[cfg(test)]
mod bounds_tests;

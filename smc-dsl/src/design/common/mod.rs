//! Services every scheme shares: the controller-program skeleton of a state-space model, bounds
//! over the domain × parameter box × time, the reference-in-domain check, and the proof that the
//! generated law is defined over the domain (`program.defined`).

pub mod bounds;
pub mod defined;
#[cfg(test)]
mod defined_tests;
#[cfg(test)]
mod hostile_tests;
pub mod program;
pub mod reference;

#[cfg(test)]
mod bounds_tests;

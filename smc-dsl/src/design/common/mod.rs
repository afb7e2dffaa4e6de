//! Services every scheme shares: the controller-program skeleton of a state-space model, the
//! proof that the generated law is defined over the domain (`program.defined`), …

pub mod defined;
#[cfg(test)]
mod defined_tests;
#[cfg(test)]
mod hostile_tests;
pub mod program;

//! Services every scheme shares: the controller-program skeleton of a state-space model, bounds
//! over the domain × parameter box × time, the reference-in-domain check, the proof that the
//! generated law is defined over the domain (`program.defined`), and the thesis' Riccati
//! inequalities (3.25)/(4.15) as CARE and LMI problems for `solvers` ([`riccati`]).

pub mod bounds;
pub mod defined;
#[cfg(test)]
mod defined_tests;
#[cfg(test)]
mod hostile_tests;
pub mod loewner;
pub mod params;
pub mod program;
pub mod reference;
pub mod riccati;
pub mod surface;

#[cfg(test)]
mod bounds_tests;

//! Numerics for the smc toolkit.
//!
//! One module per algorithm family. Public boundaries use nalgebra matrices;
//! faer is used inside.
#![deny(missing_docs)]

pub mod describing;
pub mod freq;
pub mod interval;
pub mod lapack;
pub mod lmi;
pub mod lyapunov;
pub mod riccati;

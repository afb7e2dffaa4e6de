//! IR: the resolved model of a description.

pub mod lower;
pub mod model;
pub mod names;
pub mod unmodelled;

pub use lower::lower;
pub use lower::lower_robot;
pub use model::*;

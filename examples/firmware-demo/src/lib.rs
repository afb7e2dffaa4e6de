//! A firmware-style crate: the chapter 6 controller (thesis §6.4 case 1, new fractional
//! interpolation) generated from `controllers/case1_new.smc` by `build.rs` with
//! `smc_dsl::build::Builder`. The crate is `#![no_std]` and depends only on `smc-runtime`.
#![no_std]
#![deny(missing_docs)]

/// The generated controller `Case1New` (with `Case1NewOutput` and its design report).
#[allow(unused_attributes)]
pub mod case1_new {
    include!(concat!(env!("OUT_DIR"), "/case1_new.rs"));
}

/// A robot-form controller whose parameter and joint names are upper case (`I1`, `Q`): the
/// generated file compiles warning-free.
#[allow(unused_attributes)]
#[deny(warnings)]
pub mod upper_names {
    include!(concat!(env!("OUT_DIR"), "/upper_names.rs"));
}

pub use case1_new::{Case1New, Case1NewOutput};

/// One control period as a firmware main loop would call it: read the state, compute u, and
/// fall back to 0 (and count the fault) when the measurement is not finite.
pub fn control_period(ctrl: &mut Case1New, t: f64, x1: f64, x2: f64) -> f64 {
    let out = ctrl.step(t, &[x1, x2]);
    if out.fault {
        0.0
    } else {
        out.u
    }
}

//! Examples.
pub mod ch2;
// §3.5 Example 2 reports its ½Ṗ gap as a soft finding on purpose (the thesis takes Ṗ = 0): its
// `deprecated` warning is acknowledged here; `HinfEx2::REPORT` lists it.
#[allow(deprecated)]
pub mod ch3;
pub mod ch4;
pub mod ch5;
// §6.4 shows Zinober's precision and the sampled boundary layer failing on purpose: the soft
// findings' `deprecated` warnings are acknowledged here; each `REPORT` lists them.
#[allow(deprecated)]
pub mod ch6;
pub mod ch7;
// §9.4 shows designs with predicted limit cycles on purpose (`limit_cycles: report`): their soft
// findings' `deprecated` warnings are acknowledged here; each `REPORT` lists them.
#[allow(deprecated)]
pub mod ch9;
pub mod report;
pub mod run;

//! The cross-crate tests as one binary: thesis reproduction per chapter, generated-code
//! snapshots, the interpreter against the generated code, the CLI, compile-fail diagnostics,
//! no-alloc / lint hygiene. One binary links the compiler, faer and clarabel once (31 test
//! targets linked them 31 times) and runs every module's tests in one parallel pool.
//!
//! Run one chapter with a filter: `cargo test -p smc-tests --test suite ch4_`.

mod ch2_thesis;
mod ch3_no_alloc;
mod ch3_nonlinear;
mod ch3_refmodel;
mod ch3_thesis;
mod ch4_general;
mod ch4_mimo;
mod ch4_nonlinear;
mod ch4_thesis;
mod ch5_thesis;
mod ch6_thesis;
mod ch7_codegen;
mod ch7_thesis;
mod ch9_thesis;
mod cli_commands;
mod cli_common;
mod cli_hostile;
mod cli_interp;
mod cli_schemes;
mod compile_fail;
mod counting_alloc;
mod fuzz_corpus;
mod fuzz_parser;
mod hygiene;
mod interp_filtering;
mod interp_hinf;
mod interp_integral;
mod interp_mimo;
mod interp_robot;
mod lint_expansion;
mod no_alloc;
mod plus_minus_wrapper;
mod program_toy;
mod report;
mod robot_disturbance;
mod snapshots;
mod soundness;
mod super_twisting;
mod ui_errors;

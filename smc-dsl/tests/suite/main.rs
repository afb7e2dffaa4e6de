//! The symbolic core's integration tests as one binary: rules, properties, proptests, emission
//! and limits of the expression arena.

mod sym_common;
mod sym_emit;
mod sym_limits;
mod sym_props;
mod sym_proptest;
mod sym_rules;

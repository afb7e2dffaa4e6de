//! Syntax: tokens → [`ast::Description`], spans kept everywhere.

pub mod ast;
pub mod expr;
pub mod parse;

pub use parse::parse_description;

//! The `controller!` macro.

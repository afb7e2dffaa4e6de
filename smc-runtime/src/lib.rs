//! `no_std`, allocation-free blocks that generated sliding-mode controllers call.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

//! The numerics' integration tests as one binary (Riccati, Lyapunov, LMI, intervals, frequency
//! response, CAREX). `lapack_link` and `lapack_calls` stay separate binaries: one proves a
//! binary that only links `solvers` resolves clarabel's LAPACK symbols, the other counts calls
//! and would be perturbed by tests running beside it.

mod carex;
mod describing;
mod freq;
mod interval;
mod lapack;
mod lmi;
mod lyapunov;
mod riccati_fixtures;
mod riccati_status;
mod worst_brute;

//! A pure-Rust provider of the BLAS/LAPACK symbols clarabel's SDP support links.
//!
//! Clarabel 0.11.1 with the features `sdp`, `blas-src`, `lapack-src` (and no
//! backend feature of `blas-src`/`lapack-src`) declares Fortran-ABI externs and
//! leaves them undefined; whoever links the final binary must define them. This
//! module defines them, so a machine with only the Rust toolchain builds and runs
//! the SDP solver: no system library, no Fortran compiler, no download.
//!
//! # The routines
//!
//! Checked by linking clarabel's SDP path into a test binary and listing its
//! undefined symbols (`nm -u`: no other BLAS/LAPACK name remains), clarabel
//! 0.11.1 references exactly these; `tests/lapack_calls.rs` counts the calls
//! ([`call_counts`]) of a dense and a chordal SDP solve:
//!
//! | symbol     | how clarabel calls it                          | implementation |
//! |------------|-------------------------------------------------|----------------|
//! | `dgemm_`   | all four transpose combinations                | faer `matmul`  |
//! | `dsyrk_`   | `UPLO = U`, `TRANS = N`                         | faer `matmul`, triangle written |
//! | `dsyr2k_`  | `UPLO = U`, `TRANS = N`                         | faer `matmul`, triangle written |
//! | `dsyevr_`  | `JOBZ = N`, `RANGE = A`, workspace query first  | faer self-adjoint EVD |
//! | `dpotrf_`  | `UPLO = L`; `INFO > 0` is used as control flow  | by hand (left-looking) |
//! | `dpotrs_`  | chordal completion only                         | by hand (two triangular solves) |
//! | `dgesdd_`  | `JOBZ = S`, workspace query first               | faer SVD |
//! | `dgesvd_`  | linked, never called by the default settings    | faer SVD |
//!
//! All flags of each routine are implemented (not only the ones clarabel uses),
//! so the functions are ordinary reference-semantics BLAS/LAPACK routines:
//! column-major storage, every argument by pointer, `c_int` integers, single
//! `c_char` flags (case-insensitive) and *no* hidden Fortran string-length
//! arguments (clarabel's `lapack-sys` bindings pass none).
//!
//! Deviations from reference LAPACK, all deliberate:
//! * `WORK`/`IWORK` are not used as scratch (faer allocates its own); workspace
//!   queries (`LWORK = -1`) answer the *documented LAPACK minimum* (always
//!   ≥ 1, never 0: clarabel resizes its buffer to the answer and would write
//!   through an empty slice), and a too-small `LWORK` is rejected with the same
//!   negative `INFO` LAPACK returns.
//! * Invalid arguments never print or abort (reference `XERBLA` stops the
//!   program): LAPACK routines return `INFO = -i`, BLAS routines return without
//!   touching their output.
//! * `dsyevr_` ignores `ABSTOL` (faer's accuracy is that of a backward-stable
//!   solver); on non-finite input it returns NaN eigenvalues (and vectors) with
//!   `INFO = 0`, because clarabel panics on `INFO ≠ 0` from this routine, while it
//!   detects NaN iterates and stops with a numerical-error status.
//! * `dgesdd_`/`dgesvd_` return `INFO = -4`/`-5` for NaN input (as LAPACK ≥ 3.7
//!   does for `dgesdd`), `INFO = 1` when faer's iteration does not converge.
//! * A panic inside faer cannot unwind through `extern "C"`; it is caught and
//!   reported as `INFO = 1` (LAPACK) or a no-op (BLAS).
//!
//! # Why the symbols are always linked (the rlib order problem)
//!
//! `solvers` depends on clarabel, so rustc puts `libsolvers.rlib` *before*
//! `libclarabel.rlib` on the linker command line. A traditional linker (GNU
//! `ld`) scans archives once, left to right: when it reaches `libsolvers.rlib`
//! nothing asks for `dgemm_` yet, so the object defining it would not be pulled
//! in, and `libclarabel.rlib` later leaves `dgemm_` undefined.
//!
//! What makes this work is a rustc mechanism, not luck of the linker: when it
//! links an executable (binaries, tests, benches), rustc writes a synthetic
//! object `symbols.o`, placed first on the command line, that holds an undefined
//! reference to every exported (`#[no_mangle] pub extern`) symbol of every
//! upstream rlib that is linked (rust-lang/rust PR #95604, Rust ≥ 1.62). The
//! definitions in this module are therefore already requested before any
//! archive is scanned, whatever the archive order and whichever linker is used.
//! Verified with both linkers on `tests/lapack_link.rs`, a clarabel SDP solve
//! in a test binary that only says `use solvers as _;` and calls nothing of
//! this crate: `rust-lld` (the default on x86_64 Linux since Rust 1.90) and GNU
//! `ld` (`cargo rustc -p solvers --test lapack_link -- -Clinker-features=-lld`;
//! the binary's `.comment` then names no LLD). Both link and solve.
//!
//! The one requirement is that `solvers` is linked at all: a crate that calls
//! clarabel's SDP solver without using anything from `solvers` must still name
//! it (`use solvers as _;`), otherwise rustc drops the unused dependency. As a
//! second, independent guarantee, the LMI layer calls [`ensure_linked`], which
//! takes the address of every routine, so any binary that solves an LMI through
//! [`crate::lmi`] references the symbols directly.
#![allow(unsafe_code)]

mod blas3;
mod chol;
mod eig;
mod svd;

pub use blas3::{dgemm_, dsyr2k_, dsyrk_};
pub use chol::{dpotrf_, dpotrs_};
pub use eig::dsyevr_;
pub use svd::{dgesdd_, dgesvd_};

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The Fortran symbol names this module defines, in the order of [`ensure_linked`].
pub const PROVIDED_SYMBOLS: [&str; 8] = [
    "dgemm_", "dsyrk_", "dsyr2k_", "dsyevr_", "dpotrf_", "dpotrs_", "dgesdd_", "dgesvd_",
];

/// Takes the address of every provided routine so the object file defining
/// them is referenced from the caller's code (a second guarantee next to
/// rustc's `symbols.o`, see the module docs). Returns the addresses, which are
/// never null; callers normally ignore them.
pub fn ensure_linked() -> [usize; 8] {
    let addrs = [
        dgemm_ as *const () as usize,
        dsyrk_ as *const () as usize,
        dsyr2k_ as *const () as usize,
        dsyevr_ as *const () as usize,
        dpotrf_ as *const () as usize,
        dpotrs_ as *const () as usize,
        dgesdd_ as *const () as usize,
        dgesvd_ as *const () as usize,
    ];
    std::hint::black_box(addrs)
}

static CALLS: [AtomicUsize; 8] = [const { AtomicUsize::new(0) }; 8];

/// How many times each routine has been entered since the process started, in
/// the order of [`PROVIDED_SYMBOLS`]. Lets tests prove that clarabel really
/// calls *these* definitions (and which of them a given problem exercises).
pub fn call_counts() -> [usize; 8] {
    std::array::from_fn(|i| CALLS[i].load(Ordering::Relaxed))
}

/// Records one call of routine `i` (index into [`PROVIDED_SYMBOLS`]).
fn count(i: usize) {
    CALLS[i].fetch_add(1, Ordering::Relaxed);
}

/// Reads a single-character Fortran flag, upper-cased.
///
/// # Safety
/// `p` must point to a readable `c_char`.
unsafe fn flag(p: *const c_char) -> u8 {
    // SAFETY: the caller guarantees `p` is readable (BLAS/LAPACK contract).
    (unsafe { *p } as u8).to_ascii_uppercase()
}

/// Reads an integer argument passed by pointer.
///
/// # Safety
/// `p` must point to a readable `c_int`.
unsafe fn int(p: *const std::ffi::c_int) -> i64 {
    // SAFETY: the caller guarantees `p` is readable (BLAS/LAPACK contract).
    i64::from(unsafe { *p })
}

/// Runs `f`, turning a panic (which must not unwind through `extern "C"`) into `on_panic`.
fn no_unwind<R>(on_panic: R, f: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(on_panic)
}

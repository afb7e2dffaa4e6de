//! Firmware for QEMU's mps2-an386 (Cortex-M4F): runs the scenario, prints through semihosting,
//! exits QEMU with status 0 (or 1 after a fault exception or a panic).
//!
//! No runtime crate: the vector table, the reset handler and the semihosting calls are a few
//! lines each. Every `step()` is bracketed by volatile stores to two fixed RAM words
//! ([`MARK_BEGIN`], [`MARK_END`]); the TCG plugin counts the instructions executed between them,
//! so the count includes every routine the step calls and nothing of the printing.
#![no_std]
#![no_main]

use core::panic::PanicInfo;
use smc_qemu_run::{run, Line, Sink};

/// Marker words (below the RAM region of `link.x`); the plugin is told their addresses.
const MARK_BEGIN: *mut u32 = 0x2000_0000 as *mut u32;
const MARK_END: *mut u32 = 0x2000_0004 as *mut u32;
const MARK_GROUP: *mut u32 = 0x2000_0008 as *mut u32;

/// ARM semihosting call (`bkpt 0xab`, operation in r0, parameter in r1).
///
/// # Safety
/// `arg` must be what the operation expects (a pointer to a NUL-terminated string for
/// SYS_WRITE0, a reason code for SYS_EXIT).
unsafe fn semihost(op: u32, arg: usize) -> u32 {
    let r: u32;
    core::arch::asm!("bkpt 0xab", inout("r0") op => r, in("r1") arg, options(nostack));
    r
}

const SYS_WRITE0: u32 = 0x04;
const SYS_EXIT: u32 = 0x18;
/// ADP_Stopped_ApplicationExit: QEMU exits with status 0.
const EXIT_OK: usize = 0x2_0026;
/// ADP_Stopped_RunTimeErrorUnknown: QEMU exits with status 1.
const EXIT_FAIL: usize = 0x2_0023;

fn write(text: &str) {
    let mut l = Line::new();
    let _ = core::fmt::Write::write_str(&mut l, text);
    let _ = core::fmt::Write::write_str(&mut l, "\n");
    let bytes = l.as_c_bytes();
    // SAFETY: `bytes` is NUL-terminated and lives across the call.
    unsafe {
        semihost(SYS_WRITE0, bytes.as_ptr() as usize);
    }
}

fn exit(reason: usize) -> ! {
    loop {
        // SAFETY: SYS_EXIT takes the reason code itself on 32-bit targets.
        unsafe {
            semihost(SYS_EXIT, reason);
        }
    }
}

struct Semihosting;

impl Sink for Semihosting {
    fn group(&mut self, name: &str) {
        // SAFETY: a plain store to a RAM word reserved by `link.x`.
        unsafe { core::ptr::write_volatile(MARK_GROUP, 1) };
        let mut l = Line::new();
        let _ = core::fmt::Write::write_fmt(&mut l, format_args!("G {name}"));
        write(l.as_str());
    }
    #[inline(always)]
    fn begin(&mut self) {
        // SAFETY: as above.
        unsafe { core::ptr::write_volatile(MARK_BEGIN, 1) };
    }
    #[inline(always)]
    fn end(&mut self) {
        // SAFETY: as above.
        unsafe { core::ptr::write_volatile(MARK_END, 1) };
    }
    fn line(&mut self, text: &str) {
        write(text);
    }
}

#[inline(never)]
fn main() -> ! {
    run(&mut Semihosting);
    exit(EXIT_OK)
}

/// Reset: grant the FPU (CP10/CP11 full access in CPACR) before any floating-point instruction,
/// then run. `main` is not inlined, so no FP instruction can be scheduled before the enable.
///
/// # Safety
/// Only the reset vector calls it, once, with the core in its reset state.
#[no_mangle]
pub unsafe extern "C" fn smc_reset() -> ! {
    const CPACR: *mut u32 = 0xE000_ED88 as *mut u32;
    core::ptr::write_volatile(CPACR, core::ptr::read_volatile(CPACR) | (0xF << 20));
    core::arch::asm!("dsb", "isb");
    main()
}

/// Every exception (a HardFault from a bad access, a UsageFault …) ends the run as a failure.
unsafe extern "C" fn on_fault() -> ! {
    write("FAULT: exception");
    exit(EXIT_FAIL)
}

/// Reset vector and the 14 system exception vectors after the initial stack pointer.
#[link_section = ".vector_table.exceptions"]
#[no_mangle]
#[used]
pub static VECTORS: [unsafe extern "C" fn() -> !; 15] = [
    smc_reset, on_fault, on_fault, on_fault, on_fault, on_fault, on_fault, on_fault, on_fault,
    on_fault, on_fault, on_fault, on_fault, on_fault, on_fault,
];

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    write("FAULT: panic");
    exit(EXIT_FAIL)
}

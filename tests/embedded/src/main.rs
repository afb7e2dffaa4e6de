//! A `#![no_std]` consumer of generated f32 controllers (chapter 6, the chapter-3 H∞ surfaces of
//! Examples 1 and 2, the chapter-4 ISMC (linear and nonlinear f), the chapter-5 Nussbaum controller and the chapter-7
//! gain-shaped two-link arm), for a Cortex-M4F.
//!
//! Why it exists: building it proves the generated code needs only `core` + `smc-runtime`, and its
//! link proves `step()` has no panic path. The `#[panic_handler]` calls an `extern "C"` function
//! that is defined nowhere, so if the optimiser cannot remove every panic (an index check, an
//! overflow, an `unwrap`) from what the `#[no_mangle]` entry points reach, the link fails with an
//! undefined symbol naming the problem (the `no-panic` crate's technique).
#![no_std]
#![no_main]

use core::panic::PanicInfo;

mod controllers;

use controllers::{
    ArmGainShaped, Case1New, Case1Sat, Case1Sign, Case1Zinober, Case2bNew, Case2bSat, HinfEx1,
    HinfEx2, IsmcCase1, IsmcNonlinear, Nussbaum54, ServoHelper,
};

// RAM per controller: the generated state is only the fault counter (no filters in chapter 6).
const _: () = {
    assert!(core::mem::size_of::<Case1New>() == 4);
    assert!(core::mem::size_of::<Case1Sat>() == 4);
    assert!(core::mem::size_of::<Case1Zinober>() == 4);
    assert!(core::mem::size_of::<Case1Sign>() == 4);
    assert!(core::mem::size_of::<Case2bNew>() == 4);
    assert!(core::mem::size_of::<Case2bSat>() == 4);
    // chapter 3: σ, u_c, u_s are memoryless; the fault counter only
    assert!(core::mem::size_of::<HinfEx1>() == 4);
    // Example 2: memoryless too (the P(x11) table is const data in flash)
    assert!(core::mem::size_of::<HinfEx2>() == 4);
    // chapter 7, two joints: phase flags and reached[2] (4 bytes), σ_prev, K, u_v (2 f32 each),
    // t_r and the fault counter
    assert!(core::mem::size_of::<ArmGainShaped>() == 36);
    // chapter 5: the adaptive gain k and the fault counter
    assert!(core::mem::size_of::<Nussbaum54>() == 8);
    // chapter 9: the switching law is memoryless; the fault counter only
    assert!(core::mem::size_of::<ServoHelper>() == 4);
};

extern "C" {
    /// Defined nowhere: referencing it from the panic handler turns a surviving panic path into
    /// a link error.
    fn __smc_step_has_a_panic_path() -> !;
}

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    // SAFETY: never executed when the link succeeds, because the symbol does not exist.
    unsafe { __smc_step_has_a_panic_path() }
}

/// Exports one C entry point per controller. The caller owns the controller state and passes
/// raw inputs, so the optimiser cannot fold the step away and nothing needs `static mut`.
macro_rules! entry {
    ($fn:ident, $ty:ident) => {
        /// One sample: `state` is the controller, `x` the two measured states, `out` receives
        /// `[u, sigma, u_c, u_s]`; returns 1 on a fault sample.
        ///
        /// # Safety
        /// The pointers must be valid and aligned (the C caller's contract).
        #[no_mangle]
        pub unsafe extern "C" fn $fn(
            state: *mut $ty,
            t: f32,
            x1: f32,
            x2: f32,
            out: *mut [f32; 4],
        ) -> u32 {
            let c = &mut *state;
            let o = c.step(t, &[x1, x2]);
            *out = [o.u, o.sigma, o.u_c, o.u_s];
            o.fault as u32
        }
    };
}

entry!(smc_case1_new_step, Case1New);
entry!(smc_case1_sat_step, Case1Sat);
entry!(smc_case1_zinober_step, Case1Zinober);
entry!(smc_case1_sign_step, Case1Sign);
entry!(smc_case2b_new_step, Case2bNew);
entry!(smc_case2b_sat_step, Case2bSat);
entry!(smc_ismc_case1_step, IsmcCase1);
entry!(smc_ismc_nonlinear_step, IsmcNonlinear);
entry!(smc_servo_helper_step, ServoHelper);

/// One sample of the chapter-3 controller: `x` the three measured states (x11, x12, x2), `out`
/// receives `[u, sigma, u_c, u_s]`; returns 1 on a fault sample.
///
/// # Safety
/// The pointers must be valid and aligned (the C caller's contract).
#[no_mangle]
pub unsafe extern "C" fn smc_hinf_ex1_step(
    state: *mut HinfEx1,
    t: f32,
    x: *const [f32; 3],
    out: *mut [f32; 4],
) -> u32 {
    let c = &mut *state;
    let o = c.step(t, &*x);
    *out = [o.u, o.sigma, o.u_c, o.u_s];
    o.fault as u32
}

/// One sample of the chapter-3 Example-2 controller: `x` the four measured states
/// (x11, x12, x21, x22), `out` receives `[u1, u2, sigma1, sigma2]`; returns 1 on a fault sample.
///
/// # Safety
/// The pointers must be valid and aligned (the C caller's contract).
#[no_mangle]
pub unsafe extern "C" fn smc_hinf_ex2_step(
    state: *mut HinfEx2,
    t: f32,
    x: *const [f32; 4],
    out: *mut [f32; 4],
) -> u32 {
    let c = &mut *state;
    let o = c.step(t, &*x);
    *out = [o.u[0], o.u[1], o.sigma[0], o.sigma[1]];
    o.fault as u32
}

/// One sample of the chapter-7 two-link controller: joint positions `q` and velocities `dq`,
/// `out` receives `[u1, u2, sigma1, sigma2, k1, k2]` (ψ(u), σ, K); returns 1 on a fault sample,
/// 2 in the sliding phase.
///
/// # Safety
/// The pointers must be valid and aligned (the C caller's contract).
#[no_mangle]
pub unsafe extern "C" fn smc_arm_gain_shaped_step(
    state: *mut ArmGainShaped,
    t: f32,
    q: *const [f32; 2],
    dq: *const [f32; 2],
    out: *mut [f32; 6],
) -> u32 {
    let c = &mut *state;
    let o = c.step(t, &*q, &*dq);
    *out = [o.u[0], o.u[1], o.sigma[0], o.sigma[1], o.k[0], o.k[1]];
    o.fault as u32 | (o.sliding as u32) << 1
}

/// One sample of the chapter-5 controller: `x1` the measured state, `out` receives
/// `[u, sigma, k, v]`; returns 1 on a fault sample.
///
/// # Safety
/// The pointers must be valid and aligned (the C caller's contract).
#[no_mangle]
pub unsafe extern "C" fn smc_nussbaum54_step(
    state: *mut Nussbaum54,
    t: f32,
    x1: f32,
    out: *mut [f32; 4],
) -> u32 {
    let c = &mut *state;
    let o = c.step(t, &[x1]);
    *out = [o.u, o.sigma, o.k, o.v];
    o.fault as u32
}

/// The ELF entry symbol: references every step entry point so `--gc-sections` keeps them all.
#[no_mangle]
pub extern "C" fn smc_entry() -> usize {
    let fns: [usize; 12] = [
        smc_case1_new_step as *const () as usize,
        smc_case1_sat_step as *const () as usize,
        smc_case1_zinober_step as *const () as usize,
        smc_case1_sign_step as *const () as usize,
        smc_case2b_new_step as *const () as usize,
        smc_case2b_sat_step as *const () as usize,
        smc_ismc_case1_step as *const () as usize,
        smc_ismc_nonlinear_step as *const () as usize,
        smc_hinf_ex1_step as *const () as usize,
        smc_hinf_ex2_step as *const () as usize,
        smc_arm_gain_shaped_step as *const () as usize,
        smc_nussbaum54_step as *const () as usize,
    ];
    fns.iter().fold(0, |a, &f| a ^ core::hint::black_box(f))
}

//! Exported `extern "C"` wrappers around every `f32` function of smc-runtime, so that the
//! Cortex-M4F assembly of each can be checked for double-precision or libm-`f64` calls.
#![no_std]

use smc_runtime::filter::LowPass;
use smc_runtime::integrator::{Integrator, IntegratorState, Method};
use smc_runtime::switching::{delta1, new_fractional, sat, sign, zinober, Switching};
use smc_runtime::vector::{unit, unit_smooth_decaying};
use smc_runtime::Real;

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

macro_rules! export {
    ($($name:ident ($($a:ident: $t:ty),*) -> $r:ty $body:block)*) => {
        $(#[no_mangle] pub extern "C" fn $name($($a: $t),*) -> $r $body)*
    };
}

export! {
    p_sin(x: f32) -> f32 { Real::sin(x) }
    p_cos(x: f32) -> f32 { Real::cos(x) }
    p_tan(x: f32) -> f32 { Real::tan(x) }
    p_exp(x: f32) -> f32 { Real::exp(x) }
    p_exp_m1(x: f32) -> f32 { Real::exp_m1(x) }
    p_ln(x: f32) -> f32 { Real::ln(x) }
    p_powf(x: f32, y: f32) -> f32 { Real::powf(x, y) }
    p_powi(x: f32, n: i32) -> f32 { Real::powi(x, n) }
    p_sqrt(x: f32) -> f32 { Real::sqrt(x) }
    p_minmax(x: f32, y: f32) -> f32 { Real::mul_add(Real::signum(Real::abs(Real::max(Real::min(x, y), y))), x, y) }
    p_switching(s: f32) -> f32 {
        new_fractional(s, 10.1, 0.01, delta1(0.01, 0.1)) + sat(s, 0.1) + zinober(s, 0.2) + sign(s)
            + Switching::new_fractional_for_bound(0.2f32, 0.1).control(10.1, s)
    }
    p_vector(a: f32, b: f32) -> f32 { unit_smooth_decaying(&[a, b], 0.1, 2.0, a)[0] + unit(&[a, b])[1] }
    p_filter(tau: f32, y: f32, u: f32) -> f32 { let mut s = y; LowPass::new(tau, 1.0, 0.01).step(&mut s, u) }
    p_integrator(x: f32, u: f32) -> f32 {
        let mut s = IntegratorState::new(x);
        Integrator::new(0.01f32, Method::Trapezoidal).with_limits(-1.0, 1.0).step(&mut s, u)
    }
}

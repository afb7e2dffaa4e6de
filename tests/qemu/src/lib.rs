//! The scenario both sides run: every f32 controller of the embedded check, stepped along the
//! same deterministic input sequence, each output printed as the bits of its `f32`s.
//!
//! The firmware (`bin/firmware.rs`) runs it on QEMU's mps2-an386 board (Cortex-M4F, hardware
//! single-precision FPU) and brackets every `step()` with two marker stores that the
//! instruction-count plugin (`plugin/insn_count.c`) watches; the host binary (`bin/host.rs`) runs
//! it natively and compares. Same source, same `libm`-free f32 routines of `smc-runtime`: the two
//! must agree to f32 precision (in practice bit for bit). Two hand-written laws (`hand.rs`) run on
//! the same inputs as their generated counterparts: the instruction-count baseline of SPEC §6.
//!
//! Inside a bracket the inputs pass through `black_box` after the begin marker and the outputs
//! before the end marker, so the optimiser cannot move any of the step's work out of it.
#![no_std]

#[path = "../../embedded/src/controllers.rs"]
pub mod controllers;
pub mod hand;

use controllers::{
    ArmGainShaped, Case1New, Case1Sat, Case1Sign, Case1Zinober, Case2bNew, Case2bSat, HinfEx1,
    HinfEx2, IsmcCase1, IsmcNonlinear, Nussbaum54, ServoHelper,
};
use core::fmt::Write;
use core::hint::black_box;

/// Samples per controller.
pub const STEPS: u32 = 200;

/// Where the scenario's output goes and how a step is bracketed.
pub trait Sink {
    /// A controller's run starts (`name` as in the report).
    fn group(&mut self, name: &str);
    /// Immediately before `step()`.
    fn begin(&mut self);
    /// Immediately after `step()`.
    fn end(&mut self);
    /// One output line (no newline).
    fn line(&mut self, text: &str);
}

/// A fixed buffer for formatting a line without allocation.
pub struct Line {
    buf: [u8; 192],
    len: usize,
}

impl Line {
    /// An empty line.
    pub const fn new() -> Self {
        Self {
            buf: [0; 192],
            len: 0,
        }
    }
    /// The text written so far.
    pub fn as_str(&self) -> &str {
        core::str::from_utf8(self.buf.get(..self.len).unwrap_or(&[])).unwrap_or("")
    }
    /// The text with a terminating NUL (for semihosting SYS_WRITE0).
    pub fn as_c_bytes(&mut self) -> &[u8] {
        let end = self.len.min(self.buf.len() - 1);
        if let Some(b) = self.buf.get_mut(end) {
            *b = 0;
        }
        self.buf.get(..=end).unwrap_or(&[])
    }
}

impl Default for Line {
    fn default() -> Self {
        Self::new()
    }
}

impl Write for Line {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for &b in s.as_bytes() {
            // leave room for the NUL
            if self.len + 1 >= self.buf.len() {
                return Err(core::fmt::Error);
            }
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = b;
            }
            self.len += 1;
        }
        Ok(())
    }
}

/// A 32-bit LCG (Numerical Recipes constants): the same sequence on both sides.
struct Lcg(u32);

impl Lcg {
    /// Uniform in [lo, hi).
    fn next(&mut self, lo: f32, hi: f32) -> f32 {
        self.0 = self.0.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let u = (self.0 >> 8) as f32 / (1u32 << 24) as f32;
        lo + (hi - lo) * u
    }
}

fn emit(sink: &mut impl Sink, name: &str, k: u32, fault: u32, vals: &[f32]) {
    let mut l = Line::new();
    let _ = write!(l, "C {name} {k} {fault}");
    for v in vals {
        let _ = write!(l, " {:08x}", v.to_bits());
    }
    sink.line(l.as_str());
}

/// Runs one `step()` in a function of its own, never inlined into [`run`]: its instruction
/// count then depends on that controller alone, not on how LLVM allocates registers in the
/// 24 KB `run` that would otherwise inline every controller (there an unchanged hand-written
/// baseline moved by 2.4 % when other controllers changed). The count includes the call.
#[inline(never)]
fn isolated<O>(f: impl FnOnce() -> O) -> O {
    f()
}

/// A controller with two measured states and scalar outputs (chapters 4 and 6).
macro_rules! siso2 {
    ($sink:expr, $ty:ident, $name:literal, $ts:expr) => {{
        let sink = &mut *$sink;
        sink.group($name);
        let mut c = $ty::new();
        let mut r = Lcg(0x5eed_0001);
        for k in 0..STEPS {
            let t = k as f32 * $ts;
            let x = [r.next(-2.0, 2.0), r.next(-2.0, 2.0)];
            sink.begin();
            let o = black_box(isolated(|| c.step(t, &black_box(x))));
            sink.end();
            emit(
                sink,
                $name,
                k,
                o.fault as u32,
                &[o.u, o.sigma, o.u_c, o.u_s],
            );
        }
    }};
}

/// Run every controller.
pub fn run(sink: &mut impl Sink) {
    // calibration: an empty bracket (the marker stores themselves)
    sink.group("empty");
    for _ in 0..STEPS {
        sink.begin();
        sink.end();
    }
    siso2!(sink, Case1New, "Case1New", 1e-3);
    siso2!(sink, Case1Sat, "Case1Sat", 1e-3);
    siso2!(sink, Case1Zinober, "Case1Zinober", 1e-3);
    siso2!(sink, Case1Sign, "Case1Sign", 1e-3);
    siso2!(sink, Case2bNew, "Case2bNew", 1e-3);
    siso2!(sink, Case2bSat, "Case2bSat", 1e-3);
    siso2!(sink, IsmcCase1, "IsmcCase1", 1e-3);
    siso2!(sink, IsmcNonlinear, "IsmcNonlinear", 1e-3);
    siso2!(sink, ServoHelper, "ServoHelper", 1e-3);
    {
        sink.group("HinfEx1");
        let mut c = HinfEx1::new();
        let mut r = Lcg(0x5eed_0002);
        for k in 0..STEPS {
            let t = k as f32 * 1e-3;
            let x = [r.next(-1.0, 1.0), r.next(-1.0, 1.0), r.next(-2.0, 2.0)];
            sink.begin();
            let o = black_box(isolated(|| c.step(t, &black_box(x))));
            sink.end();
            emit(
                sink,
                "HinfEx1",
                k,
                o.fault as u32,
                &[o.u, o.sigma, o.u_c, o.u_s],
            );
        }
    }
    {
        sink.group("HinfEx2");
        let mut c = HinfEx2::new();
        let mut r = Lcg(0x5eed_0003);
        for k in 0..STEPS {
            let t = k as f32 * 1e-3;
            let x = [
                r.next(-2.5, 2.5),
                r.next(-1.0, 1.0),
                r.next(-1.0, 1.0),
                r.next(-1.0, 1.0),
            ];
            sink.begin();
            let o = black_box(isolated(|| c.step(t, &black_box(x))));
            sink.end();
            let v = [o.u[0], o.u[1], o.sigma[0], o.sigma[1], o.u_c[0], o.u_c[1]];
            emit(sink, "HinfEx2", k, o.fault as u32, &v);
        }
    }
    {
        sink.group("ArmGainShaped");
        let mut c = ArmGainShaped::new();
        let mut r = Lcg(0x5eed_0004);
        for k in 0..STEPS {
            let t = k as f32 * 1e-3;
            let q = [r.next(-0.5, 1.5), r.next(-0.5, 1.5)];
            let dq = [r.next(-3.0, 3.0), r.next(-3.0, 3.0)];
            sink.begin();
            let o = black_box(isolated(|| c.step(t, &black_box(q), &black_box(dq))));
            sink.end();
            let v = [
                o.u[0], o.u[1], o.sigma[0], o.sigma[1], o.k[0], o.k[1], o.uv[0], o.uv[1],
            ];
            emit(
                sink,
                "ArmGainShaped",
                k,
                o.fault as u32 | (o.sliding as u32) << 1,
                &v,
            );
        }
    }
    {
        sink.group("Nussbaum54");
        let mut c = Nussbaum54::new();
        let mut r = Lcg(0x5eed_0005);
        for k in 0..STEPS {
            let t = k as f32 * 1e-4;
            let x = [r.next(-0.5, 1.0)];
            sink.begin();
            let o = black_box(isolated(|| c.step(t, &black_box(x))));
            sink.end();
            emit(
                sink,
                "Nussbaum54",
                k,
                o.fault as u32,
                &[o.u, o.sigma, o.k, o.v],
            );
        }
    }
    // the hand-written baselines, on the same inputs as their generated counterparts
    {
        sink.group("HandCase1Sat");
        let c = hand::HandCase1Sat {
            k: 10.1,
            alpha: 0.1,
        };
        let mut r = Lcg(0x5eed_0001);
        for k in 0..STEPS {
            let t = k as f32 * 1e-3;
            let x = [r.next(-2.0, 2.0), r.next(-2.0, 2.0)];
            sink.begin();
            let o = black_box(isolated(|| c.step(t, &black_box(x))));
            sink.end();
            emit(
                sink,
                "HandCase1Sat",
                k,
                o.fault as u32,
                &[o.u, o.sigma, o.u_c, o.u_s],
            );
        }
    }
    {
        sink.group("HandHinfEx1");
        let c = hand::HandHinfEx1::from_report(&HinfEx1::REPORT, 0.1, 1.0, 0.1);
        let mut r = Lcg(0x5eed_0002);
        for k in 0..STEPS {
            let t = k as f32 * 1e-3;
            let x = [r.next(-1.0, 1.0), r.next(-1.0, 1.0), r.next(-2.0, 2.0)];
            sink.begin();
            let o = black_box(isolated(|| c.step(t, &black_box(x))));
            sink.end();
            emit(
                sink,
                "HandHinfEx1",
                k,
                o.fault as u32,
                &[o.u, o.sigma, o.u_c, o.u_s],
            );
        }
    }
    sink.group("done");
}

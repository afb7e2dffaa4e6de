//! `step()` of every chapter-6 controller never touches the heap, never returns a non-finite
//! output for finite input, and flags (not propagates) non-finite measurements.
//!
//! A counting global allocator wraps `System`; the test runs every controller over varied inputs
//! (ordinary, σ = 0 exactly, huge, NaN/±∞) and asserts the count did not move. Everything the
//! test itself needs (inputs) is prepared before the count is read, so a change in the count can
//! only come from `step()`.

use smc_examples::ch6::{self, single};

use crate::counting_alloc;
use counting_alloc::counted;

/// Deterministic xorshift64* stream: no allocation, no dependency.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [-1, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    /// A finite value over many magnitudes, up to ±1e30.
    fn finite(&mut self) -> f64 {
        let mag =
            [1e-30, 1e-6, 0.1, 1.0, 10.0, 1e3, 1e8, 1e15, 1e30][(self.next_u64() % 9) as usize];
        self.unit() * mag
    }
}

/// Inputs `(t, x1, x2, finite)`; `finite` says whether the sample must produce a normal output.
fn inputs() -> Vec<(f64, f64, f64, bool)> {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut v = Vec::with_capacity(20_000);
    for k in 0..10_000 {
        let t = 0.02 * f64::from(k);
        // Ordinary closed-loop-like states near the reference.
        v.push((
            t,
            1.0 - t.sin() + 0.5 * rng.unit(),
            -t.cos() + 0.5 * rng.unit(),
            true,
        ));
        // Wide random finite values, including huge ones.
        v.push((rng.finite().abs(), rng.finite(), rng.finite(), true));
    }
    // σ = e2 + 5e1 = 0 exactly: the states equal the reference (e = 0) at t = 0 and t = π/2…
    // at t = 0: x1d = 1, x2d = −1, so x = (1, −1) gives σ = 0 in exact arithmetic.
    v.push((0.0, 1.0, -1.0, true));
    // and off the reference on the surface: e1 = 0.1, e2 = −0.5.
    v.push((0.0, 1.1, -1.5, true));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        v.push((bad, 1.0, 0.0, false));
        v.push((0.3, bad, 0.0, false));
        v.push((0.3, 1.0, bad, false));
        v.push((bad, bad, bad, false));
    }
    v
}

/// What one pass over the inputs found: samples checked, faults flagged, and the first problem.
#[derive(Default)]
struct Tally {
    samples: usize,
    sigma_zero: usize,
    problem: Option<(&'static str, usize)>,
}

macro_rules! run {
    ($tally:expr, $inputs:expr, $T:ty, $($ctl:path),+ $(,)?) => {$({
        let mut c = <$ctl>::new();
        for (i, &(t, x1, x2, finite)) in $inputs.iter().enumerate() {
            let (t, x) = (t as $T, [x1 as $T, x2 as $T]);
            // Narrowing to f32 can overflow a finite f64 to ∞: that input is then not finite.
            let finite = finite && t.is_finite() && x.iter().all(|v| v.is_finite());
            let o = c.step(t, &x);
            $tally.samples += 1;
            if o.sigma == 0.0 && !o.fault {
                $tally.sigma_zero += 1;
            }
            let outputs_finite = o.u.is_finite() && o.sigma.is_finite()
                && o.u_c.is_finite() && o.u_s.is_finite();
            let bad = if !finite && !o.fault {
                Some("non-finite input without fault flag")
            } else if o.fault && o.u != 0.0 {
                Some("fault sample with non-zero u")
            } else if finite && !o.fault && !outputs_finite {
                Some("non-finite output")
            } else if !outputs_finite {
                Some("non-finite output on a fault sample")
            } else {
                None
            };
            if let (None, Some(b)) = ($tally.problem, bad) {
                $tally.problem = Some((b, i));
            }
        }
    })+};
}

#[test]
fn step_never_allocates_and_outputs_stay_finite() {
    let inputs = inputs();
    let mut tallies: [(&str, Tally); 2] = [("f64", Tally::default()), ("f32", Tally::default())];

    let (allocs, ()) = counted(|| {
        for _ in 0..5 {
            run!(
                tallies[0].1,
                inputs,
                f64,
                ch6::Case1Sign,
                ch6::Case1Sat,
                ch6::Case1Zinober,
                ch6::Case1New,
                ch6::Case2aSign,
                ch6::Case2aSat,
                ch6::Case2aZinober,
                ch6::Case2aNew,
                ch6::Case2bSign,
                ch6::Case2bSat,
                ch6::Case2bZinober,
                ch6::Case2bNew,
                smc_examples::ch4::IsmcCase1,
                smc_examples::ch4::LinearCase1,
                smc_examples::ch4::nonlinear::NlIsmcCase1,
                smc_examples::ch4::nonlinear::NlLinearCase1,
                smc_examples::ch4::general::IsmcStateDb,
                smc_examples::ch4::general::IsmcTimeVarying,
                smc_examples::ch4::general::IsmcStateB,
                smc_examples::ch4::general::LinearStateB,
                smc_examples::ch9::ServoSign,
                smc_examples::ch9::ServoNew03,
                smc_examples::ch9::ServoHelper,
            );
            run!(
                tallies[1].1,
                inputs,
                f32,
                single::Case1NewF32,
                single::Case2bSatF32,
                single::Case2bNewF32,
                smc_examples::ch4::nonlinear::NlIsmcCase1F32,
            );
        }
    });

    assert_eq!(allocs, 0, "step() allocated {allocs} times");
    for (name, t) in &tallies {
        assert!(
            t.samples > 100_000,
            "{name}: only {} samples ran",
            t.samples
        );
        assert!(t.sigma_zero > 0, "{name}: no sample hit σ = 0 exactly");
        if let Some((what, i)) = t.problem {
            panic!("{name}: {what} at input {i}: {:?}", inputs[i]);
        }
    }
}

#[test]
fn the_counter_sees_allocations() {
    // Guards against a test that cannot fail: a heap allocation must move the counter.
    let (allocs, b) = counted(|| std::hint::black_box(Box::new(7u64)));
    assert_eq!(*b, 7);
    assert_eq!(allocs, 1);
}

#[test]
fn fault_counter_counts_fault_samples() {
    let mut c = ch6::Case1New::new();
    let o = c.step(0.0, &[f64::NAN, 0.0]);
    assert!(o.fault && o.u == 0.0);
    let o = c.step(0.0, &[1.0, f64::INFINITY]);
    assert!(o.fault);
    assert_eq!(c.faults(), 2);
    let o = c.step(0.0, &[1.0, -1.0]);
    assert!(!o.fault);
    assert_eq!(
        o.sigma, 0.0,
        "x on the reference at t = 0 gives σ = 0 exactly"
    );
    assert_eq!(c.faults(), 2);
    c.reset();
    assert_eq!(c.faults(), 0);
}

/// σ can overflow to ∞ while u stays finite (f32 saturation, x1 = 3e38: 5·x1 overflows in σ and
/// u_s = −k·sat(∞) = −k): the generated code checks u, σ and u_c, so this is a fault.
#[test]
fn sigma_overflow_near_f32_max_is_a_fault() {
    let mut c = single::Case2bSatF32::new();
    for x in [[3e38f32, 0.0], [-3e38, 1.0]] {
        let o = c.step(0.0, &x);
        let finite =
            o.u.is_finite() && o.sigma.is_finite() && o.u_c.is_finite() && o.u_s.is_finite();
        assert!(
            o.fault || finite,
            "finite input {x:?} gave non-finite output {o:?}"
        );
    }
}

/// The two-input ISMC (m = 2, arrays in and out): no allocation, finite outputs for finite input
/// (including the first sample, where σ = 0 and ν = (HB)ᵀσ = 0 exactly), faults for non-finite.
#[test]
fn two_input_ismc_never_allocates() {
    use smc_examples::ch4::mimo::{IsmcTwoInput, LinearTwoInput};
    let mut rng = Rng(0x1234_5678_9ABC_DEF1);
    let mut v: Vec<(f64, [f64; 3], bool)> = Vec::with_capacity(20_016);
    for k in 0..10_000 {
        let t = 0.01 * f64::from(k);
        v.push((
            t,
            [0.5 * rng.unit(), 0.5 * rng.unit(), 0.5 * rng.unit()],
            true,
        ));
        v.push((
            rng.finite().abs(),
            [rng.finite(), rng.finite(), rng.finite()],
            true,
        ));
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        v.push((bad, [0.0; 3], false));
        v.push((0.3, [bad, 0.0, 0.0], false));
        v.push((0.3, [0.0, 0.0, bad], false));
    }
    macro_rules! go {
        ($ctl:ty) => {{
            let mut c = <$ctl>::new();
            let first = c.step(0.0, &[0.5, -0.5, 0.3]);
            let mut problem = None;
            for (i, &(t, x, finite)) in v.iter().enumerate() {
                let o = c.step(t, &x);
                let fin =
                    o.u.iter()
                        .chain(&o.sigma)
                        .chain(&o.u_c)
                        .chain(&o.u_s)
                        .all(|x| x.is_finite());
                if (finite && (o.fault || !fin))
                    || (!finite && !o.fault)
                    || (o.fault && o.u != [0.0; 2])
                {
                    problem.get_or_insert(i);
                }
            }
            (first, problem)
        }};
    }
    let (allocs, (a, b)) = counted(|| (go!(IsmcTwoInput), go!(LinearTwoInput)));
    assert_eq!(allocs, 0, "step() allocated {allocs} times");
    assert_eq!(a.0.sigma, [0.0, 0.0], "σ(0) = 0");
    assert_eq!(a.0.u_s, [0.0, 0.0], "u_s = 0 at ν = 0");
    assert!(!a.0.fault);
    assert_eq!(a.1, None, "ISMC: first bad sample");
    assert_eq!(b.1, None, "linear: first bad sample");
}

/// The chapter-5 Nussbaum controller (one state, an adaptive gain k in the struct): no
/// allocation; finite outputs without a fault for measurements in the operating range; a fault
/// (u = 0) for non-finite ones; after hostile huge measurements k stays finite, so the
/// controller recovers instead of faulting forever.
#[test]
fn nussbaum_never_allocates() {
    use smc_examples::ch5::{Ex54, Ex54F32};
    let mut rng = Rng(0x0BAD_5EED_1234_4321);
    let mut v: Vec<(f64, f64, bool)> = Vec::with_capacity(20_016);
    for k in 0..10_000 {
        v.push((0.01 * f64::from(k), 0.3 + 0.3 * rng.unit(), true));
        if k % 100 == 0 {
            v.push((rng.finite().abs(), rng.finite(), false));
        }
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        v.push((bad, 0.3, false));
        v.push((0.3, bad, false));
    }
    v.push((0.5, 0.3, true));
    macro_rules! go {
        ($ctl:ty, $T:ty) => {{
            let mut c = <$ctl>::new();
            let mut problem = None;
            for (i, &(t, x, in_range)) in v.iter().enumerate() {
                let (t, x) = (t as $T, [x as $T]);
                let finite_in = t.is_finite() && x[0].is_finite();
                let o = c.step(t, &x);
                let fin = [o.u, o.sigma, o.u_c, o.u_s, o.k, o.v, o.z]
                    .iter()
                    .all(|y| y.is_finite());
                if (in_range && (o.fault || !fin))
                    || (!finite_in && !o.fault)
                    || (o.fault && o.u != 0.0)
                    || !c.gain().is_finite()
                {
                    problem.get_or_insert(i);
                }
            }
            problem
        }};
    }
    let (allocs, (a, b)) = counted(|| (go!(Ex54, f64), go!(Ex54F32, f32)));
    assert_eq!(allocs, 0, "step() allocated {allocs} times");
    assert_eq!(a, None, "f64: first bad sample");
    assert_eq!(b, None, "f32: first bad sample");
}

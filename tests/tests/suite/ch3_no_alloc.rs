//! `step()` of the chapter-3 controllers never touches the heap, stays finite for finite input
//! (including σ = 0 after ε e^{−νt} has underflowed) and flags non-finite measurements.

use smc_examples::ch3::nonlinear::{HinfB1, HinfCubic, HinfPhi};
use smc_examples::ch3::{HinfEx1Model, HinfEx1Rho18, HinfEx1Rho3};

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

/// One controller over ordinary, huge, σ = 0 (also at t = 10⁴, where ε e^{−νt} underflows to 0)
/// and non-finite inputs: no allocation, finite outputs for finite input, fault flag otherwise.
macro_rules! check {
    ($ctl:ty) => {
        check!($ctl, |v: f64| v)
    };
    // `$phi_inv`: φ⁻¹ of the controller's φ(x2), to put the state on σ = σ1 + φ(x2) = 0
    ($ctl:ty, $phi_inv:expr) => {{
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        let mut inputs: Vec<(f64, [f64; 3], bool)> = Vec::new();
        for k in 0..5000 {
            let t = 0.01 * f64::from(k);
            inputs.push((t, [0.5 * rng.unit(), 0.5 * rng.unit(), rng.unit()], true));
            inputs.push((rng.finite().abs(), [rng.finite(), rng.finite(), rng.finite()], true));
        }
        // σ = 0: σ is φ(x2) plus terms in (x1, t) with φ(0) = 0, so x2 = φ⁻¹(−σ(x1, 0, t)) puts
        // the state on the surface
        let mut probe = <$ctl>::new();
        for &t in &[0.0, 1.0, 1.0e4] {
            let s = probe.step(t, &[0.1, -0.2, 0.0]).sigma;
            inputs.push((t, [0.1, -0.2, ($phi_inv)(-s)], true));
        }
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            inputs.push((bad, [0.0, 0.0, 0.0], false));
            inputs.push((0.3, [0.0, bad, 0.0], false));
            inputs.push((0.3, [0.0, 0.0, bad], false));
        }
        let mut c = <$ctl>::new();
        let mut problem = None;
        let mut tiny_sigma = 0;
        let (allocs, ()) = counted(|| {
            for (i, &(t, x, finite)) in inputs.iter().enumerate() {
                let o = c.step(t, &x);
                if o.sigma.abs() < 1e-12 && !o.fault {
                    tiny_sigma += 1;
                }
                let ok = o.u.is_finite() && o.sigma.is_finite() && o.u_c.is_finite() && o.u_s.is_finite();
                let bad = if !finite && !o.fault {
                    Some("non-finite input without fault flag")
                } else if finite && !o.fault && !ok {
                    Some("non-finite output")
                } else if o.fault && o.u != 0.0 {
                    Some("fault with non-zero u")
                } else {
                    None
                };
                if problem.is_none() {
                    problem = bad.map(|b| (b, i));
                }
            }
        });
        assert_eq!(allocs, 0, "step() allocated {allocs} times");
        assert!(tiny_sigma >= 3, "σ = 0 was not exercised ({tiny_sigma})");
        if let Some((what, i)) = problem {
            panic!("{what} at input {i}: {:?}", inputs[i]);
        }
    }};
}

/// φ⁻¹ for HinfPhi's φ(x) = x + x³/3 (strictly increasing): Newton from x = v, to rounding.
fn phi_inv(v: f64) -> f64 {
    let mut x = v.cbrt().abs().min(v.abs()).copysign(v);
    for _ in 0..100 {
        let f = x + x * x * x / 3.0 - v;
        let step = f / (1.0 + x * x);
        x -= step;
        if step.abs() <= 1e-17 * x.abs().max(1.0) {
            break;
        }
    }
    x
}

#[test]
fn hinf_step_never_allocates_and_is_defined_at_sigma_zero() {
    check!(HinfEx1Rho18);
    check!(HinfEx1Rho3);
    check!(HinfCubic);
    check!(HinfPhi, phi_inv);
    check!(HinfB1);
}

/// The two-input Example-2 controllers (scheduled P̂(x11) table): no allocation over ordinary,
/// huge and out-of-table inputs, finite output or a fault flag, σ = 0 defined.
macro_rules! check_ex2 {
    ($ctl:ty, $t:ty) => {{
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut inputs: Vec<($t, [$t; 4], bool)> = Vec::new();
        for k in 0..5000 {
            let t = 0.01 * k as $t;
            let x = [2.5 * rng.unit(), rng.unit(), rng.unit(), rng.unit()];
            inputs.push((t, x.map(|v| v as $t), true));
            let f = [rng.finite(), rng.finite(), rng.finite(), rng.finite()];
            inputs.push((rng.finite().abs() as $t, f.map(|v| v as $t), true));
        }
        let mut probe = <$ctl>::new();
        for &t in &[0.0, 1.0, 1.0e4] {
            let s = probe.step(t, &[0.1, -0.2, 0.0, 0.0]).sigma;
            inputs.push((t, [0.1, -0.2, -s[0], -s[1]], true));
        }
        for bad in [<$t>::NAN, <$t>::INFINITY, <$t>::NEG_INFINITY] {
            inputs.push((bad, [0.0; 4], false));
            inputs.push((0.3, [bad, 0.0, 0.0, 0.0], false));
            inputs.push((0.3, [0.0, 0.0, 0.0, bad], false));
        }
        let mut c = <$ctl>::new();
        let mut problem = None;
        let mut tiny_sigma = 0;
        let (allocs, ()) = counted(|| {
            for (i, &(t, x, finite)) in inputs.iter().enumerate() {
                let o = c.step(t, &x);
                if o.sigma.iter().all(|s| s.abs() < 1e-5) && !o.fault {
                    tiny_sigma += 1;
                }
                let ok =
                    o.u.iter()
                        .chain(&o.sigma)
                        .chain(&o.u_c)
                        .chain(&o.u_s)
                        .all(|v| v.is_finite());
                let bad = if !finite && !o.fault {
                    Some("non-finite input without fault flag")
                } else if finite && !o.fault && !ok {
                    Some("non-finite output")
                } else if o.fault && o.u != [0.0; 2] {
                    Some("fault with non-zero u")
                } else {
                    None
                };
                if problem.is_none() {
                    problem = bad.map(|b| (b, i));
                }
            }
        });
        assert_eq!(allocs, 0, "step() allocated {allocs} times");
        assert!(tiny_sigma >= 3, "σ = 0 was not exercised ({tiny_sigma})");
        if let Some((what, i)) = problem {
            panic!("{what} at input {i}: {:?}", inputs[i]);
        }
    }};
}

#[test]
fn hinf_ex2_step_never_allocates_and_stays_defined() {
    check_ex2!(smc_examples::ch3::HinfEx2, f64);
    check_ex2!(smc_examples::ch3::HinfEx2F32, f32);
}

/// The reference-model controller (3.2) carries x_d in its state, so a fresh probe does not know
/// the σ of the running controller: the σ = 0 inputs are computed on a copy of it, right before.
#[test]
fn hinf_reference_model_step_never_allocates_and_is_defined_at_sigma_zero() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let mut c = HinfEx1Model::new();
    let mut problem = None;
    let mut tiny_sigma = 0;
    let mut inputs: Vec<(f64, [f64; 3])> = Vec::new();
    for k in 0..5000 {
        let t = 0.01 * f64::from(k);
        inputs.push((t, [0.5 * rng.unit(), 0.5 * rng.unit(), rng.unit()]));
        inputs.push((
            rng.finite().abs(),
            [rng.finite(), rng.finite(), rng.finite()],
        ));
    }
    let (allocs, ()) = counted(|| {
        for (i, &(t, x)) in inputs.iter().enumerate() {
            let o = c.step(t, &x);
            let ok =
                o.u.is_finite() && o.sigma.is_finite() && o.u_c.is_finite() && o.u_s.is_finite();
            if problem.is_none() && ((!o.fault && !ok) || (o.fault && o.u != 0.0)) {
                problem = Some(i);
            }
        }
        for &t in &[0.0, 1.0, 1.0e4] {
            let s = c.clone().step(t, &[0.1, -0.2, 0.0]).sigma;
            let o = c.step(t, &[0.1, -0.2, -s]);
            if o.sigma.abs() < 1e-12 && !o.fault && o.u.is_finite() {
                tiny_sigma += 1;
            }
        }
        for bad in [f64::NAN, f64::INFINITY] {
            assert!(c.step(bad, &[0.0; 3]).fault && c.step(0.3, &[0.0, bad, 0.0]).fault);
        }
    });
    assert_eq!(allocs, 0, "step() allocated {allocs} times");
    assert_eq!(tiny_sigma, 3, "σ = 0 was not exercised");
    assert!(problem.is_none(), "bad output at input {problem:?}");
    assert!(c.reference_state().iter().all(|v| v.is_finite()));
}

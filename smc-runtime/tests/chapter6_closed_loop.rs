//! The runtime end to end on thesis §6.4 case 1: plant (6.1) with n = 2, η = 10, β = 10,
//! k = 10.1, σ = e2 + 5e1, Ts = 0.02 s, δ = 0.2, α = 0.1, through the simulator and the metrics.
//!
//! Claims checked (thesis §6.4 case 1): Zinober's interpolation (6.3) leaves σ far outside α (its
//! equilibrium is βδ/ε = 20), the new interpolation (6.7) with δ1 from (6.9) enters |σ| ≤ α and
//! stays. The controller runs in f64 and in f32 (the embedded precision) with the same outcome.

use smc_runtime::sim::{simulate, FnPlant, Metrics, MetricsConfig, MetricsReport, SimConfig};
use smc_runtime::switching::{delta1, new_fractional, zinober};
use smc_runtime::Real;

const K: f64 = 10.1;
const DELTA: f64 = 0.2;
const ALPHA: f64 = 0.1;

/// σ and e1 of the reference x1d = 1 − sin t, x2d = −cos t.
fn sigma_e<T: Real>(t: T, x: &[T; 2]) -> (T, T, T) {
    let e1 = x[0] - (T::ONE - t.sin());
    let e2 = x[1] + t.cos();
    (e2 + T::from_f64(5.0) * e1, e1, e2)
}

/// u = ẋ2d − 5e2 − k·sw(σ) (6.2), generic over the controller precision.
fn law<T: Real>(t: T, x: &[T; 2], new_scheme: bool) -> T {
    let (s, _, e2) = sigma_e(t, x);
    let (k, d) = (T::from_f64(K), T::from_f64(DELTA));
    let us = if new_scheme {
        new_fractional(s, k, d, delta1(d, T::from_f64(ALPHA)))
    } else {
        k * zinober(s, d)
    };
    t.sin() - T::from_f64(5.0) * e2 - us
}

fn run(new_scheme: bool, f32_controller: bool, t_end: f64) -> (MetricsReport, f64) {
    let plant = FnPlant(|_t: f64, x: &[f64; 2], u: &[f64; 1], dx: &mut [f64; 2]| {
        dx[0] = x[1];
        dx[1] = u[0];
    });
    let cfg = SimConfig::new(0.02, t_end).with_substeps(10);
    let mut m = Metrics::<1>::new(MetricsConfig::new(ALPHA));
    let mut max_sigma = 0.0f64;
    let controller = |t: f64, _k: u64, y: &[f64; 2]| {
        if f32_controller {
            [law(t as f32, &[y[0] as f32, y[1] as f32], new_scheme) as f64]
        } else {
            [law(t, y, new_scheme)]
        }
    };
    simulate(
        &plant,
        [1.5, 0.0],
        &cfg,
        |_, _| [10.0],
        controller,
        |r| {
            let (s, e1, _) = sigma_e(r.t, &r.x);
            max_sigma = max_sigma.max(s.abs());
            m.update(r.t, s, e1, &r.u);
        },
    );
    (m.report(), max_sigma)
}

#[test]
fn zinober_stays_far_outside_the_bound() {
    let (r, max_sigma) = run(false, false, 20.0);
    println!("zinober: {r:?}, max|σ| = {max_sigma}");
    assert_eq!(r.reaching_time, None, "never inside |σ| ≤ α");
    assert_eq!(r.share_inside_bound, 0.0);
    // σ(0) = 3.5 grows towards the equilibrium βδ/ε = 20 (slowly: time constant ≈ 200 s).
    assert!(max_sigma > 5.0 && max_sigma < 20.0, "{max_sigma}");
}

#[test]
fn new_scheme_enters_and_stays_in_the_bound() {
    for f32_controller in [false, true] {
        let (r, _) = run(true, f32_controller, 20.0);
        println!("new (f32 controller: {f32_controller}): {r:?}");
        let t_r = r.reaching_time.expect("reaches |σ| ≤ α");
        assert!(t_r < 5.0, "{t_r}");
        assert!(r.max_abs_sigma_after_reach.unwrap() <= ALPHA);
        assert!(r.share_inside_bound > 0.7);
    }
}

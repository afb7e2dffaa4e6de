//! Simulator behaviour: ZOH timing, exactness against a known discretisation, noise, saturation,
//! blow-up detection, and a closed loop feeding the metrics.

use super::*;
use crate::filter::LowPass;

/// ẋ = u with u = t_k held: x(t_k) = Σ_{j<k} Ts·t_j exactly, and the sink sees u constant per period.
#[test]
fn zoh_holds_the_control_between_samples() {
    let plant = FnPlant(|_t: f64, _x: &[f64; 1], u: &[f64; 1], out: &mut [f64; 1]| out[0] = u[0]);
    let cfg = SimConfig::new(0.1, 1.0).with_substeps(7);
    let mut xs = [0.0; 10];
    let mut us = [0.0; 10];
    let out = simulate(
        &plant,
        [0.0],
        &cfg,
        |_, _| [0.0],
        |t: f64, _k, _y: &[f64; 1]| [t],
        |r| {
            xs[r.k as usize] = r.x[0];
            us[r.k as usize] = r.u[0];
        },
    );
    assert_eq!(out.status, Status::Completed);
    assert_eq!(out.samples, 10);
    let mut exact = 0.0;
    for k in 0..10 {
        assert!((xs[k] - exact).abs() < 1e-14, "k={k}");
        assert!((us[k] - k as f64 * 0.1).abs() < 1e-15);
        exact += 0.1 * (k as f64 * 0.1);
    }
    assert!((out.x[0] - exact).abs() < 1e-14 && (out.t - 1.0).abs() < 1e-15);
}

/// τẏ = −y + γu under a held input equals the exact ZOH filter at the samples (RK4 error only).
#[test]
fn matches_exact_zoh_discretisation() {
    let (tau, gamma, ts) = (0.05, 2.0, 0.02);
    let plant = FnPlant(
        move |_t: f64, x: &[f64; 1], u: &[f64; 1], out: &mut [f64; 1]| {
            out[0] = (-x[0] + gamma * u[0]) / tau
        },
    );
    let f = LowPass::new(tau, gamma, ts);
    let mut y_ref = 0.0;
    let mut worst = 0.0f64;
    let cfg = SimConfig::new(ts, 2.0).with_substeps(20);
    simulate(
        &plant,
        [0.0],
        &cfg,
        |_, _| [0.0],
        |t: f64, _k, _y: &[f64; 1]| [libm::sin(3.0 * t)],
        |r| {
            worst = worst.max((r.x[0] - y_ref).abs());
            f.step(&mut y_ref, r.u[0]);
        },
    );
    assert!(worst < 1e-9, "{worst}");
}

/// The matched disturbance enters with the control, at the RK4 stage times.
#[test]
fn matched_disturbance_is_added_to_the_input() {
    let plant = FnPlant(|_t: f64, _x: &[f64; 1], u: &[f64; 1], out: &mut [f64; 1]| out[0] = u[0]);
    let cfg = SimConfig::new(0.5, 2.0).with_substeps(3);
    // ∫₀² (1 + 3t²) dt = 2 + 8 = 10, exact for RK4 (polynomial in t).
    let out = simulate(
        &plant,
        [0.0],
        &cfg,
        |t, _| [3.0 * t * t],
        |_t: f64, _k, _y: &[f64; 1]| [1.0],
        |_| {},
    );
    assert!((out.x[0] - 10.0).abs() < 1e-12, "{}", out.x[0]);
}

#[test]
fn saturation_and_nan_commands() {
    let plant = FnPlant(|_t: f64, _x: &[f64; 1], u: &[f64; 1], out: &mut [f64; 1]| out[0] = u[0]);
    let cfg = SimConfig::new(0.1, 1.0).with_saturation([-1.0], [2.0]);
    let mut seen = [(0.0, 0.0); 10];
    simulate(
        &plant,
        [0.0],
        &cfg,
        |_, _| [0.0],
        |_t: f64, k: u64, _y: &[f64; 1]| {
            [match k {
                0 => 5.0,
                1 => -7.0,
                2 => f64::NAN,
                _ => 0.5,
            }]
        },
        |r| seen[r.k as usize] = (r.u_cmd[0], r.u[0]),
    );
    assert_eq!(seen[0], (5.0, 2.0));
    assert_eq!(seen[1], (-7.0, -1.0));
    assert!(seen[2].0.is_nan() && seen[2].1 == 0.0);
    assert_eq!(seen[3], (0.5, 0.5));
}

#[test]
fn noise_is_seeded_and_only_in_measurements() {
    let plant =
        FnPlant(|_t: f64, _x: &[f64; 2], _u: &[f64; 1], out: &mut [f64; 2]| *out = [0.0; 2]);
    let cfg = SimConfig::new(0.01, 100.0).with_noise([0.1, 0.0], 99);
    let (mut s1, mut s2, mut n) = (0.0, 0.0, 0.0);
    let mut first = [0.0; 3];
    simulate(
        &plant,
        [1.0, 2.0],
        &cfg,
        |_, _| [0.0],
        |_t: f64, _k, _y: &[f64; 2]| [0.0],
        |r| {
            assert_eq!(r.x, [1.0, 2.0]);
            assert_eq!(r.y[1], 2.0, "zero std: no noise");
            let e = r.y[0] - 1.0;
            s1 += e;
            s2 += e * e;
            n += 1.0;
            if r.k < 3 {
                first[r.k as usize] = r.y[0];
            }
        },
    );
    assert!((s1 / n).abs() < 0.003 && (libm::sqrt(s2 / n) - 0.1).abs() < 0.003);
    let mut again = [0.0; 3];
    simulate(
        &plant,
        [1.0, 2.0],
        &cfg,
        |_, _| [0.0],
        |_t: f64, _k, _y: &[f64; 2]| [0.0],
        |r| {
            if r.k < 3 {
                again[r.k as usize] = r.y[0];
            }
        },
    );
    assert_eq!(first, again);
}

/// ẋ = x³ from x = 10 escapes at t = 1/200: the run stops there with the last finite state.
#[test]
fn blow_up_is_reported() {
    let plant = FnPlant(|_t: f64, x: &[f64; 1], _u: &[f64; 1], out: &mut [f64; 1]| {
        out[0] = x[0] * x[0] * x[0]
    });
    let cfg = SimConfig::new(0.05, 5.0).with_substeps(1);
    let mut records = 0;
    let out = simulate(
        &plant,
        [10.0],
        &cfg,
        |_, _| [0.0],
        |_t: f64, _k, _y: &[f64; 1]| [0.0],
        |r| {
            assert!(r.x[0].is_finite());
            records += 1;
        },
    );
    assert!(matches!(out.status, Status::NonFinite { .. }), "{out:?}");
    assert!(out.x[0].is_finite() && out.samples == records);
    assert_eq!(SimConfig::<1, 1>::new(0.0, 1.0).samples(), 0);
    assert_eq!(SimConfig::<1, 1>::new(0.1, -1.0).samples(), 0);
}

/// Multi-rate: a slow task every 5th sample holds its output in between.
#[test]
fn multi_rate_tasks_by_sample_index() {
    let plant = FnPlant(|_t: f64, _x: &[f64; 1], _u: &[f64; 1], out: &mut [f64; 1]| out[0] = 0.0);
    let cfg = SimConfig::new(0.01, 0.2);
    let mut slow = 0.0;
    let mut log = [0.0; 20];
    simulate(
        &plant,
        [0.0],
        &cfg,
        |_, _| [0.0],
        |t: f64, k: u64, _y: &[f64; 1]| {
            if k % 5 == 0 {
                slow = t;
            }
            [slow]
        },
        |r| log[r.k as usize] = r.u[0],
    );
    for (k, &v) in log.iter().enumerate() {
        assert!((v - (k / 5 * 5) as f64 * 0.01).abs() < 1e-15, "{k}: {v}");
    }
}

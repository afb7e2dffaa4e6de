//! Why σ of the gain-shaped scheme keeps oscillating after K has been shaped to ≈ 0 (§7.5 at
//! T_s = 1 ms: ≈ 15 Hz, amplitude ≈ 0.3), and what that does to the thesis' tracking comparison.
//!
//! Once K ≈ 0 the only switching action left is the relay Γ1 sign(σ) seen through LPF1. Per joint
//! j the loop is: σ_k sampled → u_s = −sign σ_k held → u_v,k+1 = a u_v,k + (1 − a) Γ1 u_s,k
//! (a = e^{−T_s/T1}; u_v,k is what is applied over [t_k, t_k+1)) → σ̇ ≈ [M⁻¹]_jj u_v (the other
//! terms of σ̇ are slow next to this loop). In z that is
//!
//! ```text
//! L(z) = Γ1 [M⁻¹]_jj · g(z),   g(z) = T_s (1 − a) / ((z − a)(z − 1)),
//! ```
//!
//! whose phase is −90° − atan(ωT1) − ωT_s to first order: the held LPF1 output and the held
//! integrator each add T_s/2, an effective delay d = T_s. A relay (describing function 4/(πA))
//! around L oscillates where arg L = −180° and at the amplitude A = 4 Γ1 [M⁻¹]_jj |g|/π, i.e.
//! ω ≈ 1/√(T1 T_s) and A ≈ 4 Γ1 [M⁻¹]_jj T_s/π: frequency ∝ T_s^{−1/2}, amplitude ∝ T_s Γ1, and
//! the frequency does not depend on Γ1 or M. [`predict`] solves the harmonic balance on the exact
//! g(e^{jωT_s}), [`analyse`] measures a run and evaluates the prediction along it (Γ1 and the true
//! M(q) change with the trajectory, so the predicted amplitude is the RMS of the per-sample one).
//! The test `ch7_thesis::sigma_oscillation_is_the_sampled_lpf1_relay_cycle` asserts the scaling on
//! runs at T_s = 1, 0.5, 0.25, 0.1 ms and with Γ1 raised by ρ = 31.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::sim::{simulate, RobotRun};
use super::{qd2, truth2, ArmGainShaped, DEV_BEFORE, Q0, SUBSTEPS};

crate::ch7!(/// The gain-shaped law of §7.5 sampled at 0.5 ms.
    ArmGainShapedTs05, sample_time: 5e-4,
    scheme: { gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1],
                            Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [1, 1] } });
crate::ch7!(/// The gain-shaped law of §7.5 sampled at 0.25 ms.
    ArmGainShapedTs025, sample_time: 2.5e-4,
    scheme: { gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1],
                            Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [1, 1] } });
crate::ch7!(/// The gain-shaped law of §7.5 sampled at 0.1 ms.
    ArmGainShapedTs01, sample_time: 1e-4,
    scheme: { gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1],
                            Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [1, 1] } });
crate::ch7!(/// The gain-shaped law of §7.5 with ρ = 31 (Γ1 raised by 30, still (7.20)), 1 ms.
    ArmGainShapedRho31,
    scheme: { gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1],
                            Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [31, 31] } });
crate::ch7!(/// Conventional SMC (7.34) sampled at 0.1 ms.
    ArmConventionalTs01, sample_time: 1e-4,
    scheme: { robot_classic { lambda: [5, 5], eps: [1, 1], switching: sign } });
crate::ch7!(/// Saturation smoothing (7.36), φ = 0.05, sampled at 0.1 ms.
    ArmSat005Ts01, sample_time: 1e-4,
    scheme: { robot_classic { lambda: [5, 5], eps: [1, 1], switching: sat { phi: [0.05, 0.05] } } });

crate::robot_controller!(ArmGainShapedTs05, 2, 8);
crate::robot_controller!(ArmGainShapedTs025, 2, 8);
crate::robot_controller!(ArmGainShapedTs01, 2, 8);
crate::robot_controller!(ArmGainShapedRho31, 2, 8);
crate::robot_controller!(ArmConventionalTs01, 2, 8);
crate::robot_controller!(ArmSat005Ts01, 2, 8);

/// LPF1 time constant of every §7.5 gain-shaped design here.
pub const T1: f64 = 0.1;
/// The measurement window (s): K has decayed (T2 = 0.1 s after t_r ≈ 0.48 s), before the surge.
pub const WINDOW: (f64, f64) = (1.5, 2.5);
/// The sample times of the study (s).
pub const SAMPLE_TIMES: [f64; 4] = [1e-3, 5e-4, 2.5e-4, 1e-4];

/// The harmonic balance of one joint's relay loop (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    /// Oscillation frequency ω/2π (Hz), independent of Γ1 and M.
    pub freq_hz: f64,
    /// |g(e^{jωT_s})|: the amplitude is 4 Γ1 [M⁻¹]_jj · this / π (≈ T_s).
    pub gain: f64,
}

/// Solve arg g(e^{jωT_s}) = −π for ω in (0, π/T_s) by bisection (the phase falls monotonically
/// from −π/2 to −2π there) and return the frequency and |g| at it.
pub fn predict(t1: f64, ts: f64) -> Prediction {
    let a = (-ts / t1).exp();
    // arg(z − 1) + arg(z − a) at z = e^{jωT_s}; the loop phase is its negative
    let lag = |w: f64| {
        let (s, c) = (w * ts).sin_cos();
        s.atan2(c - 1.0) + s.atan2(c - a)
    };
    let (mut lo, mut hi) = (1e-9 / ts, std::f64::consts::PI / ts);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if lag(mid) < std::f64::consts::PI {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let w = 0.5 * (lo + hi);
    let (s, c) = (w * ts).sin_cos();
    let gain = ts * (1.0 - a) / ((c - 1.0).hypot(s) * (c - a).hypot(s));
    Prediction {
        freq_hz: w / (2.0 * std::f64::consts::PI),
        gain,
    }
}

/// Measured and predicted oscillation of σ over a window, per joint.
#[derive(Clone, Copy, Debug, Default)]
pub struct Oscillation {
    /// Sample time of the run (s).
    pub ts: f64,
    /// Measured frequency (Hz): zero crossings of σ_j (interpolated), (n − 1)/(2 Δt).
    pub freq_hz: [f64; 2],
    /// Measured amplitude √2 · RMS(σ_j − mean).
    pub amp: [f64; 2],
    /// Predicted frequency (Hz), the same for both joints.
    pub pred_freq_hz: f64,
    /// Predicted amplitude: RMS over the window of 4 Γ1,j(t) [M⁻¹(q(t))]_jj |g|/π.
    pub pred_amp: [f64; 2],
    /// The same with the other joint's relay coupled in through [M⁻¹]_jl: both relays at one
    /// frequency, in the phase that makes the cross term add (anti-phase, since [M⁻¹]_12 < 0):
    /// 4 (Γ1,j [M⁻¹]_jj + Γ1,l |[M⁻¹]_jl|) |g|/π, the real eigenvector of the 2 × 2 balance.
    pub pred_amp_coupled: [f64; 2],
    /// Correlation coefficient of σ1 and σ2 over the window (−1: anti-phase).
    pub correlation: f64,
    /// RMS of Γ1,j over the window.
    pub gamma1: [f64; 2],
    /// RMS of the true [M⁻¹]_jj over the window.
    pub minv: [f64; 2],
    /// Mean K_j over the window (the relay the model neglects).
    pub k: [f64; 2],
}

/// Measure `run` over `window` and evaluate the prediction along it; `truth` gives the true
/// physical parameters the run was simulated with.
pub fn analyse(run: &RobotRun<2>, ts: f64, window: (f64, f64), truth: &[f64; 8]) -> Oscillation {
    let p = predict(T1, ts);
    let mut o = Oscillation {
        ts,
        pred_freq_hz: p.freq_hz,
        k: run.mean_k(window.0, window.1),
        ..Default::default()
    };
    let idx: Vec<usize> = (0..run.t.len())
        .filter(|&k| run.t[k] >= window.0 && run.t[k] < window.1)
        .collect();
    let n = idx.len().max(1) as f64;
    for j in 0..2 {
        let sig: Vec<f64> = idx.iter().map(|&k| run.steps[k].sigma[j]).collect();
        let mean = sig.iter().sum::<f64>() / n;
        let var = sig.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n;
        o.amp[j] = (2.0 * var).sqrt();
        let mut crossings = Vec::new();
        for w in idx.windows(2) {
            let (a, b) = (run.steps[w[0]].sigma[j], run.steps[w[1]].sigma[j]);
            if a * b < 0.0 || (a != 0.0 && b == 0.0) {
                crossings.push(run.t[w[0]] + (run.t[w[1]] - run.t[w[0]]) * a / (a - b));
            }
        }
        o.freq_hz[j] = match (crossings.first(), crossings.last()) {
            (Some(f), Some(l)) if crossings.len() > 2 => {
                (crossings.len() - 1) as f64 / (2.0 * (l - f))
            }
            _ => 0.0,
        };
        let (mut a2, mut c2, mut g2, mut m2) = (0.0, 0.0, 0.0, 0.0);
        for &k in &idx {
            let m = ArmGainShaped::mass_matrix(truth, &run.q[k]);
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            // M⁻¹ = [[m22, −m12], [−m21, m11]] / det
            let minv = [
                [m[1][1] / det, -m[0][1] / det],
                [-m[1][0] / det, m[0][0] / det],
            ];
            let g = run.steps[k].gamma1;
            let l = 1 - j;
            let own = minv[j][j] * g[j];
            let a = 4.0 / std::f64::consts::PI * own * p.gain;
            let c = 4.0 / std::f64::consts::PI * (own + minv[j][l].abs() * g[l]) * p.gain;
            a2 += a * a;
            c2 += c * c;
            g2 += g[j] * g[j];
            m2 += minv[j][j] * minv[j][j];
        }
        o.pred_amp[j] = (a2 / n).sqrt();
        o.pred_amp_coupled[j] = (c2 / n).sqrt();
        o.gamma1[j] = (g2 / n).sqrt();
        o.minv[j] = (m2 / n).sqrt();
    }
    let s: Vec<[f64; 2]> = idx.iter().map(|&k| run.steps[k].sigma).collect();
    let mean = |j: usize| s.iter().map(|x| x[j]).sum::<f64>() / n;
    let (m0, m1) = (mean(0), mean(1));
    let cov = |a: usize, b: usize, ma: f64, mb: f64| {
        s.iter().map(|x| (x[a] - ma) * (x[b] - mb)).sum::<f64>() / n
    };
    o.correlation = cov(0, 1, m0, m1) / (cov(0, 0, m0, m0) * cov(1, 1, m1, m1)).sqrt();
    o
}

/// The runs of the study (true link-2 mass properties +40 %, no surge, 2.5 s).
#[derive(Clone, Debug)]
pub struct Study {
    /// Gain-shaped at each of [`SAMPLE_TIMES`], in that order.
    pub by_ts: Vec<RobotRun<2>>,
    /// Gain-shaped with ρ = 31 at 1 ms.
    pub rho31: RobotRun<2>,
    /// Conventional SMC at 0.1 ms.
    pub conventional_fine: RobotRun<2>,
    /// sat φ = 0.05 at 0.1 ms.
    pub sat005_fine: RobotRun<2>,
}

impl Study {
    /// The oscillation at each sample time.
    pub fn by_ts(&self) -> Vec<Oscillation> {
        let p = truth2(DEV_BEFORE);
        self.by_ts
            .iter()
            .zip(SAMPLE_TIMES)
            .map(|(r, ts)| analyse(r, ts, WINDOW, &p))
            .collect()
    }
    /// The oscillation with ρ = 31.
    pub fn rho31(&self) -> Oscillation {
        analyse(&self.rho31, 1e-3, WINDOW, &truth2(DEV_BEFORE))
    }
}

/// Simulate the study.
pub fn run_study() -> Study {
    let t_end = WINDOW.1;
    let steady = |_t: f64| truth2(DEV_BEFORE);
    Study {
        by_ts: vec![
            simulate(
                &mut ArmGainShaped::new(),
                Q0,
                t_end,
                SUBSTEPS,
                &steady,
                &qd2,
            ),
            simulate(
                &mut ArmGainShapedTs05::new(),
                Q0,
                t_end,
                SUBSTEPS,
                &steady,
                &qd2,
            ),
            simulate(
                &mut ArmGainShapedTs025::new(),
                Q0,
                t_end,
                SUBSTEPS,
                &steady,
                &qd2,
            ),
            simulate(
                &mut ArmGainShapedTs01::new(),
                Q0,
                t_end,
                SUBSTEPS,
                &steady,
                &qd2,
            ),
        ],
        rho31: simulate(
            &mut ArmGainShapedRho31::new(),
            Q0,
            t_end,
            SUBSTEPS,
            &steady,
            &qd2,
        ),
        conventional_fine: simulate(
            &mut ArmConventionalTs01::new(),
            Q0,
            t_end,
            SUBSTEPS,
            &steady,
            &qd2,
        ),
        sat005_fine: simulate(
            &mut ArmSat005Ts01::new(),
            Q0,
            t_end,
            SUBSTEPS,
            &steady,
            &qd2,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prediction_matches_the_first_order_formulas() {
        // ω ≈ 1/√(T1 T_s), |g| ≈ T_s when T_s ≪ T1
        for ts in SAMPLE_TIMES {
            let p = predict(T1, ts);
            let w = 2.0 * std::f64::consts::PI * p.freq_hz;
            let w0 = 1.0 / (T1 * ts).sqrt();
            assert!((w / w0 - 1.0).abs() < 0.02, "ω = {w}, 1/√(T1 Ts) = {w0}");
            assert!(
                (p.gain / ts - 1.0).abs() < 0.05,
                "|g| = {}, Ts = {ts}",
                p.gain
            );
        }
    }
}

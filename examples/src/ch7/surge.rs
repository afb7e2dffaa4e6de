//! The parametric surge of §7.5 / Fig. 7.10 (t = 2.5 s, "from 40 % to 25 % of the nominal mass
//! properties") read two ways and sampled two ways. At T_s = 1 ms the σ excursion it causes is
//! smaller than the sampled LPF1 relay cycle (oscillation.rs), so nothing is observable; at
//! T_s = 0.1 ms the cycle is ten times smaller and the excursion and its recovery show.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::oscillation::ArmGainShapedTs01;
use super::sim::{simulate, RobotRun};
use super::{qd2, truth2, ArmGainShaped, DEV_AFTER, DEV_BEFORE, Q0, SUBSTEPS, SURGE_AT, T_END};

/// One surge run with its measurements.
#[derive(Clone, Debug)]
pub struct SurgeRun {
    /// What the run is.
    pub label: &'static str,
    /// True deviation of m2, I2 after the surge.
    pub dev_after: f64,
    /// Sample time (s).
    pub ts: f64,
    /// The run.
    pub run: RobotRun<2>,
}

impl SurgeRun {
    /// max |σ| over [2, 2.5): the pre-surge band.
    pub fn band(&self) -> f64 {
        self.run.max_abs_sigma(2.0, SURGE_AT)
    }
    /// max |σ| over [2.5, 5).
    pub fn peak_after(&self) -> f64 {
        self.run.max_abs_sigma(SURGE_AT, T_END)
    }
    /// Time after the surge until |σ| is back within 1.5 × the pre-surge band for good.
    pub fn recovery(&self) -> Option<f64> {
        self.run.recovery_after(SURGE_AT, 1.5 * self.band())
    }
    /// ‖σ‖ at the first sample at or after `t`.
    pub fn sigma_norm_at(&self, t: f64) -> f64 {
        self.run
            .t
            .iter()
            .zip(&self.run.steps)
            .find(|(x, _)| **x >= t - 1e-12)
            .map_or(f64::NAN, |(_, s)| s.sigma[0].hypot(s.sigma[1]))
    }
    /// Theorem 7.3's bound on the recovery time t3 − t1 with the design's derived t2 − t1 and
    /// factor and the measured ‖σ(t2)‖: (t2 − t1) + factor · ‖σ(t2)‖.
    pub fn theorem_bound(&self) -> f64 {
        let r = &ArmGainShaped::REPORT;
        let t21 = r.derived("recovery_t2").unwrap_or(f64::NAN);
        let factor = r.derived("recovery_factor").unwrap_or(f64::NAN);
        t21 + factor * self.sigma_norm_at(SURGE_AT + t21)
    }
}

/// The surge runs: the thesis' 40 % → 25 % at 1 ms and 0.1 ms, and 40 % → −25 % at both.
pub fn run_surges() -> Vec<SurgeRun> {
    let mut out = Vec::new();
    for (label, after) in [("+40 % → +25 %", DEV_AFTER), ("+40 % → −25 %", -DEV_AFTER)] {
        let truth = move |t: f64| truth2(if t < SURGE_AT { DEV_BEFORE } else { after });
        out.push(SurgeRun {
            label,
            dev_after: after,
            ts: 1e-3,
            run: simulate(&mut ArmGainShaped::new(), Q0, T_END, SUBSTEPS, &truth, &qd2),
        });
        out.push(SurgeRun {
            label,
            dev_after: after,
            ts: 1e-4,
            run: simulate(
                &mut ArmGainShapedTs01::new(),
                Q0,
                T_END,
                SUBSTEPS,
                &truth,
                &qd2,
            ),
        });
    }
    out
}

//! Did the thesis simulate the Coriolis matrix it prints? §7.5 prints C21 = −h q̇1; the
//! Christoffel value is +h q̇1 (Ṁ − 2C is skew only with it, which the compiler checks). Here the
//! hand-written law derived from the printed C (`HandGainShaped<true>`) runs against a plant with
//! the printed C, and its reaching phase (which σ_i reaches first, t_r, K_l(t_r)) is compared with
//! the thesis' ("σ2 reaches the sliding surface ahead of σ1", t_r = 0.475 s, K_l = [27.8, 25.9]).

use super::hand::HandGainShaped;
use super::sim::{simulate, RobotController, RobotRun, Step};
use super::{qd2, truth2, ArmGainShaped, DEV_BEFORE, Q0, SUBSTEPS};

impl RobotController<2, 8> for HandGainShaped<true> {
    const TS: f64 = 1e-3;
    const NOMINAL: [f64; 8] = ArmGainShaped::PARAMS_NOMINAL;
    fn sample(&mut self, t: f64, q: &[f64; 2], dq: &[f64; 2]) -> Step<2> {
        let (u, sigma, k, fault) = self.step(t, q, dq);
        Step {
            u,
            sigma,
            k,
            uv: [0.0; 2],
            gamma1: [0.0; 2],
            sliding: self.sliding(),
            fault,
        }
    }
    fn mass(p: &[f64; 8], q: &[f64; 2]) -> [[f64; 2]; 2] {
        ArmGainShaped::mass_matrix(p, q)
    }
    /// C q̇ + g with C21 = −h q̇1: the declared bias minus 2 h q̇1² on joint 2, h = m2 l1 lc2 sin q2.
    fn bias(p: &[f64; 8], q: &[f64; 2], dq: &[f64; 2]) -> [f64; 2] {
        let b = ArmGainShaped::bias(p, q, dq);
        let h = p[1] * p[2] * p[4] * q[1].sin();
        [b[0], b[1] - 2.0 * h * dq[0] * dq[0]]
    }
    fn saturate(u: &[f64; 2]) -> [f64; 2] {
        ArmGainShaped::saturate(u)
    }
}

/// The printed-C gain-shaped run (true m2, I2 at +40 %, 2.5 s).
pub fn run() -> RobotRun<2> {
    let steady = |_t: f64| truth2(DEV_BEFORE);
    simulate(
        &mut HandGainShaped::printed(),
        Q0,
        2.5,
        SUBSTEPS,
        &steady,
        &qd2,
    )
}

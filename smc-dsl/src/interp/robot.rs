//! The robot form (chapter 7) seen through the one [`Interpreter`]: the controller's robot
//! outputs per sample, the reaching time, the declared M, C, g with the true parameters.

use super::{InterpError, Interpreter};

/// One sample of the interpreted robot controller (the fields of the generated `NameOutput`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotOutput {
    /// ψ(u): the joint torques after the actuator limits.
    pub u: Vec<f64>,
    /// σ = ė + Λe.
    pub sigma: Vec<f64>,
    /// The switching gains K(t) applied this sample.
    pub k: Vec<f64>,
    /// The LPF1 output u_v applied this sample.
    pub uv: Vec<f64>,
    /// Γ1 of (7.20) (zero for the conventional law).
    pub gamma1: Vec<f64>,
    /// Sliding phase active.
    pub sliding: bool,
    /// A non-finite input or result: u = 0 was output and the memory left untouched.
    pub fault: bool,
}

impl Interpreter {
    /// Number of joints (0 for a model that is not in the robot form).
    pub fn joints(&self) -> usize {
        self.model.joints()
    }

    /// One robot controller sample at `t` for the measured q, q̇, advancing the memory exactly
    /// as the generated `step(t, &q, &dq)` does.
    pub fn step_robot(
        &mut self,
        t: f64,
        q: &[f64],
        dq: &[f64],
    ) -> Result<RobotOutput, InterpError> {
        let x: Vec<f64> = q.iter().chain(dq).copied().collect();
        let s = self.step_fields(t, &x)?;
        Ok(RobotOutput {
            u: s.reals("u"),
            sigma: s.reals("sigma"),
            k: s.reals("k"),
            uv: s.reals("uv"),
            gamma1: s.reals("gamma1"),
            sliding: s.get("sliding").and_then(|v| v.as_bool()).unwrap_or(false),
            fault: s.fault,
        })
    }

    /// The reaching time t_r, once the sliding phase started (controllers with a
    /// `reaching_time` accessor).
    pub fn reaching_time(&self) -> Option<f64> {
        self.machine
            .accessor("reaching_time")
            .ok()
            .flatten()
            .and_then(|v| v.as_real())
    }

    /// Fault samples since the start.
    pub fn faults(&self) -> u32 {
        self.machine.faults()
    }

    /// The true parameters in force at `t` (declaration order).
    pub fn true_params(&self, t: f64) -> Vec<f64> {
        self.truth.params(&self.model, t)
    }

    /// The declared M(q) (row-major) and C(q, q̇)q̇ + g(q) with the parameters `p`.
    pub fn mass_and_bias(
        &self,
        p: &[f64],
        q: &[f64],
        dq: &[f64],
    ) -> Result<(Vec<Vec<f64>>, Vec<f64>), InterpError> {
        self.truth.mass_and_bias(&self.model, p, q, dq)
    }
}

//! The robot form (chapter 7) interpreted: the controller the code generator emits for
//! `gain_shaped` / `robot_classic`, and the plant M(q)q̈ + C(q, q̇)q̇ + g(q) = ψ(u) with the true
//! parameters of `simulate:`, both evaluated in f64 from the IR.
//!
//! Why: `smc sim` must simulate a robot description without compiling Rust. The controller is
//! the design's program, evaluated by the [`Machine`]; the plant is the declared M, C, g.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::machine::Machine;
use super::InterpError;
use crate::ir::robot::{RobotModel, RobotSim};
use crate::sym::Id;
use crate::CompiledRobot;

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

/// An interpreted robot controller and its plant truth.
#[derive(Clone, Debug)]
pub struct RobotInterpreter {
    model: RobotModel,
    machine: Machine,
    /// C(q, q̇) q̇ + g(q) per joint, in the physical parameters.
    bias: Vec<Id>,
    /// True parameters from `at` on: the base truth first, then the surges in time order.
    phases: Vec<(f64, Vec<f64>)>,
}

impl RobotInterpreter {
    /// Build from a compiled robot description; the plant truth is the `simulate:` entry (the
    /// nominal parameters without one).
    pub fn new(c: &CompiledRobot) -> Result<Self, InterpError> {
        let mut model = c.model.clone();
        let n = model.n();
        let machine = Machine::new(c.design.program.clone(), model.arena.clone())
            .map_err(|e| InterpError::Eval(e.to_string()))?;
        let mut arena = model.arena.clone();
        let mut bias = Vec::new();
        for i in 0..n {
            let mut s = model.gravity[i];
            for k in 0..n {
                let t = arena.mul(model.coriolis[i][k], model.dq[k].id);
                s = arena.add(s, t);
            }
            bias.push(s);
        }
        model.arena = arena;
        let nominal: Vec<f64> = model.params.iter().map(|p| p.nominal).collect();
        let mut phases = vec![(
            f64::NEG_INFINITY,
            model
                .simulate
                .as_ref()
                .map_or(nominal.clone(), |s| s.params.clone()),
        )];
        if let Some(spec) = &model.simulate {
            let mut surges = spec.surges.clone();
            surges.sort_by(|a, b| a.at.total_cmp(&b.at));
            for s in &surges {
                let mut p = phases.last().map_or(nominal.clone(), |x| x.1.clone());
                for &(i, v) in &s.params {
                    if let Some(slot) = p.get_mut(i) {
                        *slot = v;
                    }
                }
                phases.push((s.at, p));
            }
        }
        Ok(RobotInterpreter {
            model,
            machine,
            bias,
            phases,
        })
    }

    /// The resolved robot model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The `simulate:` entry, if declared.
    pub fn spec(&self) -> Option<&RobotSim> {
        self.model.simulate.as_ref()
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.model.n()
    }

    /// The reaching time t_r, once the sliding phase started (gain-shaped law).
    pub fn reaching_time(&self) -> Option<f64> {
        self.machine
            .accessor("reaching_time")
            .ok()
            .flatten()
            .and_then(|v| v.as_real())
    }

    /// Fault samples so far.
    pub fn faults(&self) -> u32 {
        self.machine.faults()
    }

    /// Evaluate `ids` at (t, q, q̇) with the physical parameters `p`, in one pass.
    fn eval(
        &self,
        ids: &[Id],
        t: f64,
        q: &[f64],
        dq: &[f64],
        p: &[f64],
    ) -> Result<Vec<f64>, InterpError> {
        let m = &self.model;
        let env = |id: Id| -> Option<f64> {
            if id == m.t {
                return Some(t);
            }
            if let Some(i) = m.q.iter().position(|s| s.id == id) {
                return q.get(i).copied();
            }
            if let Some(i) = m.dq.iter().position(|s| s.id == id) {
                return dq.get(i).copied();
            }
            m.params
                .iter()
                .position(|x| x.sym.id == id)
                .and_then(|i| p.get(i).copied())
        };
        m.arena
            .eval_many(ids, &env)
            .map_err(|e| InterpError::Eval(e.to_string()))
    }

    fn check_len(&self, v: &[f64]) -> Result<(), InterpError> {
        if v.len() == self.joints() {
            Ok(())
        } else {
            Err(InterpError::Dimension {
                expected: self.joints(),
                got: v.len(),
            })
        }
    }

    /// One controller sample at `t` for the measured q, q̇, advancing the memory exactly as the
    /// generated `step` does (phase logic, LPF1/LPF2, fault rule).
    pub fn step(&mut self, t: f64, q: &[f64], dq: &[f64]) -> Result<RobotOutput, InterpError> {
        self.check_len(q)?;
        self.check_len(dq)?;
        let s = self
            .machine
            .step(t, &[q, dq])
            .map_err(|e| InterpError::Eval(e.to_string()))?;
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

    /// The actuator limit u*_i of ψ (infinite when not declared).
    fn limit(&self, i: usize) -> f64 {
        self.model
            .saturation
            .get(i)
            .copied()
            .unwrap_or(f64::INFINITY)
    }

    /// The desired joint positions q_d(t).
    pub fn reference(&self, t: f64) -> Result<Vec<f64>, InterpError> {
        let z = vec![0.0; self.joints()];
        let nominal: Vec<f64> = self.model.params.iter().map(|p| p.nominal).collect();
        self.eval(&self.model.reference, t, &z, &z, &nominal)
    }

    /// The true parameters in force at `t`.
    pub fn true_params(&self, t: f64) -> &[f64] {
        self.phases
            .iter()
            .rev()
            .find(|p| t >= p.0)
            .or(self.phases.first())
            .map_or(&[][..], |p| &p.1[..])
    }

    /// The declared M(q) (row-major) and C(q, q̇)q̇ + g(q) with the parameters `p`.
    pub fn mass_and_bias(
        &self,
        p: &[f64],
        q: &[f64],
        dq: &[f64],
    ) -> Result<(Vec<Vec<f64>>, Vec<f64>), InterpError> {
        let n = self.joints();
        let ids: Vec<Id> = self
            .model
            .mass
            .iter()
            .flatten()
            .chain(&self.bias)
            .copied()
            .collect();
        let v = self.eval(&ids, 0.0, q, dq, p)?;
        let mass = v.chunks(n.max(1)).take(n).map(<[f64]>::to_vec).collect();
        Ok((mass, v.get(n * n..).unwrap_or(&[]).to_vec()))
    }

    /// The joint accelerations q̈ = M(q)⁻¹ (ψ(u) − C q̇ − g) of the true plant at `t`, written
    /// into `ddq`. A singular M gives NaN (the simulation then stops as non-finite).
    pub fn plant(
        &self,
        t: f64,
        q: &[f64],
        dq: &[f64],
        u: &[f64],
        ddq: &mut [f64],
    ) -> Result<(), InterpError> {
        self.check_len(q)?;
        self.check_len(dq)?;
        self.check_len(u)?;
        self.check_len(ddq)?;
        let p = self.true_params(t);
        let (mass, b) = self.mass_and_bias(p, q, dq)?;
        let rhs: Vec<f64> = (0..q.len())
            .map(|i| {
                let s = self.limit(i);
                u[i].max(-s).min(s) - b[i]
            })
            .collect();
        let x = solve(mass, rhs);
        ddq.copy_from_slice(&x);
        Ok(())
    }
}

/// Solve A x = b by Gaussian elimination with partial pivoting (A = M(q) ≻ 0 here; a zero pivot
/// gives non-finite entries, never a panic).
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

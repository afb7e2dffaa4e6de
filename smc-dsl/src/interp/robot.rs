//! The robot form (chapter 7) interpreted: the controller the code generator emits for
//! `gain_shaped` / `robot_classic`, and the plant M(q)q̈ + C(q, q̇)q̇ + g(q) = ψ(u) with the true
//! parameters of `simulate:`, both evaluated in f64 from the IR.
//!
//! Why: `smc sim` must simulate a robot description without compiling Rust. The per-sample
//! expressions (σ, u_c, [|E| r̄], [|E_d| r̄]) come from [`step_exprs`], the function the code
//! generator builds its block from, and the phase logic below mirrors the emitted one line by
//! line, so the two agree to rounding (tests/tests/interp_robot.rs holds them to 1e-9).
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::InterpError;
use crate::codegen::robot::{step_exprs, StepExprs};
use crate::design::robot::{RobotLaw, Switching};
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

/// The constants of the law after the per-sample expressions, as the generated code folds them.
#[derive(Clone, Debug)]
enum Law {
    Classic {
        switching: Switching,
    },
    GainShaped {
        /// e^{−T_s/T1}, 1 − e^{−T_s/T1} (LPF1, exact ZOH).
        a1: Vec<f64>,
        b1: Vec<f64>,
        /// e^{−T_s/T2}, (1 − e^{−T_s/T2}) Γ2 K_g (LPF2).
        a2: Vec<f64>,
        b2: Vec<f64>,
        alpha: f64,
        t1: Vec<f64>,
        rho: Vec<f64>,
    },
}

/// The controller's memory (the fields of the generated struct).
#[derive(Clone, Debug)]
struct Memory {
    sliding: bool,
    started: bool,
    reached: Vec<bool>,
    prev_sigma: Vec<f64>,
    k: Vec<f64>,
    uv: Vec<f64>,
    t_r: f64,
    faults: u32,
}

/// An interpreted robot controller and its plant truth.
#[derive(Clone, Debug)]
pub struct RobotInterpreter {
    model: RobotModel,
    exprs: StepExprs,
    /// C(q, q̇) q̇ + g(q) per joint, in the physical parameters.
    bias: Vec<Id>,
    law: Law,
    eps: Vec<f64>,
    memory: Memory,
    /// True parameters from `at` on: the base truth first, then the surges in time order.
    phases: Vec<(f64, Vec<f64>)>,
}

impl RobotInterpreter {
    /// Build from a compiled robot description; the plant truth is the `simulate:` entry (the
    /// nominal parameters without one).
    pub fn new(c: &CompiledRobot) -> Result<Self, InterpError> {
        let mut model = c.model.clone();
        let d = &c.design;
        let n = model.n();
        let mut arena = model.arena.clone();
        let exprs = step_exprs(&model, d, &mut arena).map_err(InterpError::Eval)?;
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
        let ts = model.sample_time;
        let law = match &d.law {
            RobotLaw::Classic(sw) => Law::Classic {
                switching: sw.clone(),
            },
            RobotLaw::GainShaped {
                t1,
                t2,
                gamma2,
                kg,
                alpha,
                rho,
            } => Law::GainShaped {
                a1: t1.iter().map(|&t| (-ts / t).exp()).collect(),
                b1: t1.iter().map(|&t| 1.0 - (-ts / t).exp()).collect(),
                a2: t2.iter().map(|&t| (-ts / t).exp()).collect(),
                b2: (0..n)
                    .map(|i| (1.0 - (-ts / t2[i]).exp()) * gamma2[i] * kg[i])
                    .collect(),
                alpha: *alpha,
                t1: t1.clone(),
                rho: rho.clone(),
            },
        };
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
            memory: Memory {
                sliding: false,
                started: false,
                reached: vec![false; n],
                prev_sigma: vec![0.0; n],
                k: vec![0.0; n],
                uv: vec![0.0; n],
                t_r: 0.0,
                faults: 0,
            },
            model,
            exprs,
            bias,
            law,
            eps: d.eps.clone(),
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
        self.memory.sliding.then_some(self.memory.t_r)
    }

    /// Fault samples so far.
    pub fn faults(&self) -> u32 {
        self.memory.faults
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

    fn fault(&mut self) -> RobotOutput {
        self.memory.faults = self.memory.faults.saturating_add(1);
        let n = self.joints();
        RobotOutput {
            u: vec![0.0; n],
            sigma: vec![0.0; n],
            k: vec![0.0; n],
            uv: vec![0.0; n],
            gamma1: vec![0.0; n],
            sliding: false,
            fault: true,
        }
    }

    /// One controller sample at `t` for the measured q, q̇, advancing the memory exactly as the
    /// generated `step` does (phase logic, LPF1/LPF2, fault rule).
    pub fn step(&mut self, t: f64, q: &[f64], dq: &[f64]) -> Result<RobotOutput, InterpError> {
        self.check_len(q)?;
        self.check_len(dq)?;
        if !(t.is_finite() && q.iter().chain(dq).all(|v| v.is_finite())) {
            return Ok(self.fault());
        }
        let n = self.joints();
        let nominal: Vec<f64> = self.model.params.iter().map(|p| p.nominal).collect();
        let x = &self.exprs;
        let ids: Vec<Id> = [&x.sigma, &x.uc, &x.eb, &x.edb]
            .into_iter()
            .flatten()
            .copied()
            .collect();
        let v = self.eval(&ids, t, q, dq, &nominal)?;
        let (sigma, rest) = v.split_at(n.min(v.len()));
        let (uc, rest) = rest.split_at(n.min(rest.len()));
        let (eb, edb) = rest.split_at(n.min(rest.len()));
        let (sigma, uc, eb, edb) = (sigma.to_vec(), uc.to_vec(), eb.to_vec(), edb.to_vec());
        let sign = |s: f64| {
            if s > 0.0 {
                1.0
            } else if s < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        let mem = &self.memory;
        let mut u = vec![0.0; n];
        let mut gamma1 = vec![0.0; n];
        let (k_now, uv_now, sliding, entering, reached, next_k, next_uv) = match &self.law {
            Law::Classic { switching } => {
                let k: Vec<f64> = (0..n).map(|i| eb[i] + self.eps[i]).collect();
                for i in 0..n {
                    let s = match switching {
                        Switching::Sign => sign(sigma[i]),
                        Switching::Sat(phi) => (sigma[i] * (1.0 / phi[i])).clamp(-1.0, 1.0),
                    };
                    u[i] = uc[i] + -k[i] * s;
                }
                let z = vec![0.0; n];
                (
                    k,
                    z.clone(),
                    false,
                    false,
                    mem.reached.clone(),
                    z.clone(),
                    z,
                )
            }
            Law::GainShaped {
                a1,
                b1,
                a2,
                b2,
                alpha,
                t1,
                rho,
            } => {
                let reached: Vec<bool> = (0..n)
                    .map(|i| mem.reached[i] || (mem.started && sigma[i] * mem.prev_sigma[i] <= 0.0))
                    .collect();
                let entering = !mem.sliding && reached.iter().all(|r| *r);
                let k: Vec<f64> = (0..n)
                    .map(|i| {
                        if mem.sliding {
                            mem.k[i]
                        } else {
                            eb[i] + self.eps[i]
                        }
                    })
                    .collect();
                let uv: Vec<f64> = if mem.sliding {
                    mem.uv.clone()
                } else {
                    vec![0.0; n]
                };
                let us: Vec<f64> = sigma.iter().map(|&s| -sign(s)).collect();
                for i in 0..n {
                    gamma1[i] = alpha * eb[i] + t1[i] * edb[i] + rho[i];
                    u[i] = uc[i] + k[i] * us[i] + uv[i];
                }
                let sliding = mem.sliding || entering;
                let (next_k, next_uv) = if sliding {
                    (
                        (0..n)
                            .map(|i| a2[i] * k[i] + b2[i] * sigma[i].abs())
                            .collect(),
                        (0..n)
                            .map(|i| a1[i] * uv[i] + b1[i] * gamma1[i] * us[i])
                            .collect(),
                    )
                } else {
                    (k.clone(), vec![0.0; n])
                };
                (k, uv, sliding, entering, reached, next_k, next_uv)
            }
        };
        for (i, x) in u.iter_mut().enumerate() {
            let s = self.limit(i);
            let mx = if s.is_finite() { s } else { f64::MAX };
            *x = x.max(-mx).min(mx);
        }
        let finite = u
            .iter()
            .chain(&sigma)
            .chain(&k_now)
            .chain(&gamma1)
            .all(|v| v.is_finite());
        if !finite {
            return Ok(self.fault());
        }
        if let Law::GainShaped { .. } = self.law {
            let mem = &mut self.memory;
            if entering {
                mem.t_r = t;
            }
            mem.sliding = sliding;
            mem.started = true;
            mem.reached = reached;
            mem.prev_sigma = sigma.clone();
            mem.k = next_k;
            mem.uv = next_uv;
        }
        Ok(RobotOutput {
            u,
            sigma,
            k: k_now,
            uv: uv_now,
            gamma1,
            sliding,
            fault: false,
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

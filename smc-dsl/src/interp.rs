//! An interpreted controller and plant: the same IR the code generator emits, evaluated in f64
//! with [`Arena::eval`](crate::sym::Arena::eval).
//!
//! Why it exists: `smc sim` must work on any `.smc` file without compiling Rust, and the generated
//! code needs a reference to be tested and benchmarked against. Both read the designed σ(x, t),
//! u_c(x, t), the gain and the switching function from the same [`Compiled`]; the plant truth is
//! the one `codegen::sim` emits (true parameters, declared disturbance, surges).
//!
//! Multi-input `integral` and `hinf` designs (m > 1) are stepped with [`Interpreter::step_vec`]
//! (one entry per input); [`Interpreter::step`] is the single-input view of the same sample.

pub mod robot;
mod schedule;
mod vector;

use crate::codegen::sim::true_plant;
use crate::design::filtering::Reaching;
use crate::design::smoothing::Switching;
use crate::design::Design;
use crate::ir::Model;
use crate::sym::Id;
use crate::Compiled;

/// Why an interpreter could not be built or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InterpError {
    /// The scheme's switching gain is not a constant (the classic scheme needs one).
    #[error("the switching gain is not constant: {0}")]
    NonConstantGain(String),
    /// A scheme (or a form of one) the interpreter does not evaluate yet.
    #[error("the interpreter does not evaluate {0} yet")]
    Unsupported(String),
    /// The description has no `simulate:` entry, so there is no plant truth.
    #[error("the description has no `simulate: {{ … }}` entry: declare x0, the disturbance and t_end to simulate")]
    NoSimulation,
    /// A state vector of the wrong length.
    #[error("expected {expected} states, got {got}")]
    Dimension {
        /// Number of declared states.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// Building or evaluating an expression failed (an unbound symbol, a size limit).
    #[error("evaluating the model: {0}")]
    Eval(String),
}

/// One controller sample, the fields of the generated `NameOutput`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Output {
    /// u = u_c + u_s (0 on a fault).
    pub u: f64,
    /// σ.
    pub sigma: f64,
    /// Compensation control u_c.
    pub u_c: f64,
    /// Switching control u_s = −k·s(σ) (k_s·u_s for closed-loop filtering).
    pub u_s: f64,
    /// LPF1 output u_v (closed-loop filtering; 0 otherwise).
    pub u_v: f64,
    /// A measurement or the result was not finite.
    pub fault: bool,
}

/// One controller sample of an m-input controller, the fields of the generated `NameOutput`
/// with `[T; m]` arrays (one entry per input, in the order of `inputs:`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MimoOutput {
    /// u = u_c + u_s (0 on a fault).
    pub u: Vec<f64>,
    /// σ.
    pub sigma: Vec<f64>,
    /// Compensation control u_c.
    pub u_c: Vec<f64>,
    /// Switching control u_s.
    pub u_s: Vec<f64>,
    /// A measurement or the result was not finite.
    pub fault: bool,
}

/// A sample with the chapter-2 LPF1 output u_v (single input only).
struct Sample {
    out: MimoOutput,
    u_v: f64,
}

/// The law after σ and u_c: what differs between the schemes.
#[derive(Debug, Clone)]
enum Law {
    /// u = u_c − k·s(σ).
    Classic { gain: f64, switching: Switching },
    /// Chapter 2: u = u_c + k_s·u_s + u_v with the two filters (exact ZOH coefficients).
    Filtering {
        rho: Id,
        k0: f64,
        tr_factor: f64,
        reaching: Reaching,
        lpf1: (f64, f64),
        lpf2: Option<(f64, f64, f64)>,
    },
    /// Chapter 3: u = u_c + u_s with the smoothed unit vector u_s (3.34) an expression of its own
    /// (one per input), P̂(x_s) looked up from the certified table when scheduled.
    Hinf {
        u_s: Vec<Id>,
        schedule: Option<Box<schedule::Lookup>>,
    },
    /// Chapter 5: u = v(k)·z, z = z_c + z_gain·sign(aσ), k ← k + T_s·a·σ·z (`u_c` holds z_c).
    Nussbaum { z_gain: Id, v: Id, k: Id, a: f64 },
    /// Chapter 4: σ = He − He(0) − z (integral) or He (linear), u = κ − β·unit; m > 1: the unit
    /// vector ν/‖ν‖, ν = (HB)ᵀσ, of `codegen::integral_mimo`.
    Integral {
        drift: Vec<Id>,
        /// HB, row-major m×m.
        hb: Vec<Id>,
        beta: Id,
        phi: Option<f64>,
        integral: bool,
    },
}

/// The controller's memory (what the generated struct holds).
#[derive(Debug, Clone, Default)]
struct Memory {
    xd: Vec<f64>,
    started: bool,
    t_r: f64,
    sliding: bool,
    u_v: f64,
    k: f64,
    s0: Vec<f64>,
    z: Vec<f64>,
    /// Leaves bound per sample (the scheduled P̂ᵢⱼ, ∂P̂ᵢⱼ).
    leaves: Vec<(Id, f64)>,
}

/// The plant truth in force from `at` on.
#[derive(Debug, Clone)]
struct Phase {
    at: f64,
    rhs: Vec<Id>,
}

/// An interpreted controller (and, with `simulate:`, its plant truth).
#[derive(Debug, Clone)]
pub struct Interpreter {
    model: Model,
    sigma: Vec<Id>,
    u_c: Vec<Id>,
    law: Law,
    memory: Memory,
    inputs: Vec<Id>,
    /// Base truth first, then the surges in time order.
    phases: Vec<Phase>,
}

impl Interpreter {
    /// Build from a compiled description. The plant truth is built when `simulate:` is present.
    pub fn new(c: &Compiled) -> Result<Self, InterpError> {
        let mut model = c.model.clone();
        let zoh =
            |tau: f64, gamma: f64, ts: f64| ((-ts / tau).exp(), -(-ts / tau).exp_m1() * gamma);
        let (sigma, u_c, law) = match &c.design {
            Design::Classic(d) => {
                let gain = model.arena.as_const(d.gain).ok_or_else(|| {
                    InterpError::NonConstantGain(model.arena.display(d.gain).to_string())
                })?;
                (
                    vec![d.sigma],
                    vec![d.u_c],
                    Law::Classic {
                        gain,
                        switching: d.switching,
                    },
                )
            }
            Design::Filtering(d) => {
                let ts = model.sample_time;
                let law = Law::Filtering {
                    rho: d.rho,
                    k0: d.k0,
                    tr_factor: 1.0 / (d.beta_k * d.rho_min),
                    reaching: d.reaching,
                    lpf1: zoh(d.tau1, d.gamma1, ts),
                    lpf2: d.lpf2.map(|g| {
                        let (a, b) = zoh(g.tau, g.gamma * g.kg, ts);
                        (a, b, g.q)
                    }),
                };
                (vec![d.sigma], vec![d.u_c], law)
            }
            Design::Integral(d) => {
                let mi = d.kappa.len();
                if mi == 0 || d.s_lin.len() != mi || d.drift.len() != mi || d.hb.len() != mi * mi {
                    return Err(InterpError::Unsupported(format!(
                        "an `integral` design with {mi} inputs and {} surface rows",
                        d.s_lin.len()
                    )));
                }
                (
                    d.s_lin.clone(),
                    d.kappa.clone(),
                    Law::Integral {
                        drift: d.drift.clone(),
                        hb: d.hb.clone(),
                        beta: d.beta,
                        phi: d.phi,
                        integral: d.form == crate::design::integral::SurfaceForm::Integral,
                    },
                )
            }
            Design::Nussbaum(d) => (
                vec![d.sigma],
                vec![d.z_c],
                Law::Nussbaum {
                    z_gain: d.z_gain,
                    v: d.v,
                    k: d.k,
                    a: d.a,
                },
            ),
            Design::Hinf(d) => {
                let mi = d.sigma.len();
                if mi == 0 || d.u_c.len() != mi || d.u_s.len() != mi {
                    return Err(InterpError::Unsupported(
                        "a `hinf` design without an input".into(),
                    ));
                }
                let states: Vec<Id> = model.states.iter().map(|s| s.id).collect();
                let schedule = match &d.scheduled {
                    None => None,
                    Some(sch) => Some(Box::new(schedule::Lookup::new(sch, &states).ok_or_else(
                        || InterpError::Unsupported("a P̂ scheduled on a non-state".into()),
                    )?)),
                };
                (
                    d.sigma.clone(),
                    d.u_c.clone(),
                    Law::Hinf {
                        u_s: d.u_s.clone(),
                        schedule,
                    },
                )
            }
        };
        let mi = u_c.len();
        let memory = Memory {
            xd: model
                .reference
                .as_ref()
                .and_then(|r| r.model.as_ref())
                .map(|m| m.init.clone())
                .unwrap_or_default(),
            k: match &law {
                Law::Filtering { k0, .. } => *k0,
                Law::Nussbaum { .. } => match &c.design {
                    Design::Nussbaum(d) => d.k0,
                    _ => 0.0,
                },
                Law::Classic { .. } | Law::Integral { .. } | Law::Hinf { .. } => 0.0,
            },
            s0: vec![0.0; mi],
            z: vec![0.0; mi],
            ..Memory::default()
        };
        let inputs = model.inputs.iter().map(|u| u.id).collect();
        let mut phases = Vec::new();
        if let Some(spec) = model.simulate.clone() {
            let base =
                true_plant(&mut model, &spec, &spec.disturbance).map_err(InterpError::Eval)?;
            phases.push(Phase {
                at: f64::NEG_INFINITY,
                rhs: base,
            });
            let mut surges = spec.surges.clone();
            surges.sort_by(|a, b| a.at.total_cmp(&b.at));
            for sg in &surges {
                let mut dist = spec.disturbance.clone();
                for (i, e) in &sg.disturbance {
                    if let Some(slot) = dist.get_mut(*i) {
                        *slot = *e;
                    }
                }
                let rhs = true_plant(&mut model, &spec, &dist).map_err(InterpError::Eval)?;
                phases.push(Phase { at: sg.at, rhs });
            }
        }
        Ok(Interpreter {
            model,
            sigma,
            u_c,
            law,
            memory,
            inputs,
            phases,
        })
    }

    /// The resolved model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Number of states.
    pub fn states(&self) -> usize {
        self.model.states.len()
    }

    /// Sample time T_s.
    pub fn sample_time(&self) -> f64 {
        self.model.sample_time
    }

    /// Number of inputs m (the length of every [`MimoOutput`] field).
    pub fn inputs(&self) -> usize {
        self.u_c.len()
    }

    /// Whether the description declared a plant truth (`simulate:`).
    pub fn has_plant(&self) -> bool {
        !self.phases.is_empty()
    }

    fn eval(&self, e: Id, t: f64, x: &[f64], u: &[f64]) -> Result<f64, InterpError> {
        let m = &self.model;
        let env = |id: Id| -> Option<f64> {
            if id == m.t {
                return Some(t);
            }
            if let Some(i) = self.inputs.iter().position(|s| *s == id) {
                // the controller's expressions never read u; `plant_vec` checks the length
                return Some(u.get(i).copied().unwrap_or(0.0));
            }
            if let Some(v) = self.memory.leaves.iter().find(|l| l.0 == id) {
                return Some(v.1);
            }
            if let Law::Nussbaum { k, .. } = &self.law {
                if id == *k {
                    return Some(self.memory.k);
                }
            }
            if let Some(i) = m.states.iter().position(|s| s.id == id) {
                return x.get(i).copied();
            }
            if let Some(r) = &m.reference {
                if let Some(i) = r.syms.iter().position(|s| s.id == id) {
                    return self.memory.xd.get(i).copied();
                }
            }
            m.param_value(id)
        };
        m.arena
            .eval(e, &env)
            .map_err(|e| InterpError::Eval(e.to_string()))
    }

    fn check_len(&self, x: &[f64]) -> Result<(), InterpError> {
        if x.len() == self.states() {
            Ok(())
        } else {
            Err(InterpError::Dimension {
                expected: self.states(),
                got: x.len(),
            })
        }
    }

    /// One controller sample at `t` for `x` evaluated on a copy of the controller's memory (the
    /// controller does not advance): for probing and for comparing with generated code.
    pub fn control(&self, t: f64, x: &[f64]) -> Result<Output, InterpError> {
        self.clone().step(t, x)
    }

    /// [`control`](Self::control) for any number of inputs.
    pub fn control_vec(&self, t: f64, x: &[f64]) -> Result<MimoOutput, InterpError> {
        self.clone().step_vec(t, x)
    }

    /// One controller sample at `t` for the measured state `x`, advancing the controller's memory
    /// (reference model, filters, phase) exactly as the generated `step` does, with its fault
    /// rule: a non-finite `t`, `x` or result gives `u = 0` and `fault = true`. Single-input
    /// controllers only (a multi-input one is an `Unsupported` error: use
    /// [`step_vec`](Self::step_vec)).
    pub fn step(&mut self, t: f64, x: &[f64]) -> Result<Output, InterpError> {
        if self.inputs() != 1 {
            return Err(InterpError::Unsupported(format!(
                "`step` on a controller with {} inputs (use `step_vec`)",
                self.inputs()
            )));
        }
        let s = self.sample(t, x)?;
        let first = |v: &[f64]| v.first().copied().unwrap_or(0.0);
        Ok(Output {
            u: first(&s.out.u),
            sigma: first(&s.out.sigma),
            u_c: first(&s.out.u_c),
            u_s: first(&s.out.u_s),
            u_v: s.u_v,
            fault: s.out.fault,
        })
    }

    /// One controller sample of an m-input controller (m ≥ 1), advancing its memory as
    /// [`step`](Self::step) does: the `[T; m]` fields of the generated output.
    pub fn step_vec(&mut self, t: f64, x: &[f64]) -> Result<MimoOutput, InterpError> {
        Ok(self.sample(t, x)?.out)
    }

    fn sample(&mut self, t: f64, x: &[f64]) -> Result<Sample, InterpError> {
        self.check_len(x)?;
        let mi = self.inputs();
        let fault = Sample {
            out: MimoOutput {
                u: vec![0.0; mi],
                sigma: vec![0.0; mi],
                u_c: vec![0.0; mi],
                u_s: vec![0.0; mi],
                fault: true,
            },
            u_v: 0.0,
        };
        if !t.is_finite() || !x.iter().all(|v| v.is_finite()) {
            return Ok(fault);
        }
        // the scheduled P̂(x_s) is looked up before anything else, as `p_schedule` in `step`
        self.memory.leaves = match &self.law {
            Law::Hinf {
                schedule: Some(s), ..
            } => match s.leaves(x) {
                Some(l) => l,
                None => return Ok(fault),
            },
            _ => Vec::new(),
        };
        let mut sigma = self
            .sigma
            .iter()
            .map(|&e| self.eval(e, t, x, &[]))
            .collect::<Result<Vec<_>, _>>()?;
        let mut u_c = self
            .u_c
            .iter()
            .map(|&e| self.eval(e, t, x, &[]))
            .collect::<Result<Vec<_>, _>>()?;
        let mut drift_now = Vec::new();
        let mut u_v = 0.0;
        let mut u_sw = 0.0;
        let u_s: Vec<f64> = match self.law.clone() {
            Law::Classic { gain, switching } => {
                vec![-gain * switching.eval(sigma.first().copied().unwrap_or(f64::NAN))]
            }
            Law::Filtering {
                rho,
                k0,
                tr_factor,
                reaching,
                ..
            } => {
                let s = sigma.first().copied().unwrap_or(f64::NAN);
                let rho = self.eval(rho, t, x, &[])?;
                let mem = &mut self.memory;
                let reached = match reaching {
                    Reaching::WorstCaseBound => {
                        if !mem.started {
                            mem.started = true;
                            mem.t_r = t + s.abs() * tr_factor;
                        }
                        t >= mem.t_r
                    }
                    Reaching::Detect { eps } => {
                        let r = s.abs() <= eps;
                        if r && !mem.sliding {
                            mem.t_r = t;
                        }
                        r
                    }
                };
                if !mem.sliding && reached {
                    mem.sliding = true;
                    mem.u_v = 0.0;
                    mem.k = k0;
                }
                u_sw = -Switching::Sign.eval(s * rho);
                let k_s = if mem.sliding {
                    u_v = mem.u_v;
                    mem.k
                } else {
                    k0
                };
                vec![k_s * u_sw]
            }
            Law::Nussbaum { z_gain, v, a, .. } => {
                let s = sigma.first().copied().unwrap_or(f64::NAN);
                let z_gain = self.eval(z_gain, t, x, &[])?;
                let v = self.eval(v, t, x, &[])?;
                let sw = Switching::Sign.eval(a * s);
                let z_c = u_c.first().copied().unwrap_or(f64::NAN);
                let z = z_c + z_gain * sw;
                drift_now = vec![a * s * z];
                // u = v·z = v·z_c + v·z_gain·sign(aσ): u_c reports v·z_c, as the generated code
                u_c = vec![v * z_c];
                vec![v * z_gain * sw]
            }
            Law::Hinf { u_s, .. } => u_s
                .iter()
                .map(|&e| self.eval(e, t, x, &[]))
                .collect::<Result<Vec<_>, _>>()?,
            Law::Integral {
                drift,
                hb,
                beta,
                phi,
                integral,
            } => {
                let hb = hb
                    .iter()
                    .map(|&e| self.eval(e, t, x, &[]))
                    .collect::<Result<Vec<_>, _>>()?;
                let beta = self.eval(beta, t, x, &[])?;
                if integral {
                    drift_now = drift
                        .iter()
                        .map(|&e| self.eval(e, t, x, &[]))
                        .collect::<Result<Vec<_>, _>>()?;
                    let mem = &mut self.memory;
                    if !mem.started {
                        mem.started = true;
                        mem.s0.clone_from(&sigma);
                    }
                    for ((s, s0), z) in sigma.iter_mut().zip(&mem.s0).zip(&mem.z) {
                        *s = *s - s0 - z;
                    }
                }
                let unit = match (&hb[..], &sigma[..]) {
                    ([hb], [s]) => vec![match phi {
                        None => Switching::Sign.eval(hb * s),
                        Some(p) => Switching::Sign.eval(*hb) * (s / p).clamp(-1.0, 1.0),
                    }],
                    _ => vector::unit(&hb, &sigma, phi),
                };
                unit.iter().map(|a| -beta * a).collect()
            }
        };
        let u: Vec<f64> = u_c.iter().zip(&u_s).map(|(c, s)| c + s + u_v).collect();
        if !(u.iter().chain(&sigma).chain(&u_c).all(|v| v.is_finite()) && u.len() == mi) {
            return Ok(fault);
        }
        if let Law::Filtering { lpf1, lpf2, .. } = &self.law {
            let mem = &mut self.memory;
            if mem.sliding {
                mem.u_v = lpf1.0 * mem.u_v + lpf1.1 * u_sw;
                if let Some((a, b, q)) = lpf2 {
                    let s = sigma.first().copied().unwrap_or(0.0);
                    mem.k = a * mem.k + b * s.abs().powf(*q);
                }
            }
        }
        if let Law::Nussbaum { .. } = &self.law {
            let k =
                self.memory.k + self.model.sample_time * drift_now.first().copied().unwrap_or(0.0);
            if k.is_finite() {
                self.memory.k = k;
            }
        }
        if let Law::Integral { integral: true, .. } = &self.law {
            let ts = self.model.sample_time;
            let z: Vec<f64> = self
                .memory
                .z
                .iter()
                .zip(&drift_now)
                .map(|(z, d)| z + ts * d)
                .collect();
            if z.iter().all(|v| v.is_finite()) {
                self.memory.z = z;
            }
        }
        self.advance_reference(t)?;
        Ok(Sample {
            out: MimoOutput {
                u,
                sigma,
                u_c,
                u_s,
                fault: false,
            },
            u_v,
        })
    }

    /// One RK4 step of the reference model over [t, t + T_s] (as the generated code does).
    fn advance_reference(&mut self, t: f64) -> Result<(), InterpError> {
        let Some(model) = self.model.reference.as_ref().and_then(|r| r.model.clone()) else {
            return Ok(());
        };
        let syms: Vec<Id> = self
            .model
            .reference
            .as_ref()
            .map(|r| r.syms.iter().map(|s| s.id).collect())
            .unwrap_or_default();
        let h = self.model.sample_time;
        let psi = |me: &Self, t: f64, xd: &[f64]| -> Result<Vec<f64>, InterpError> {
            let env = |id: Id| -> Option<f64> {
                if id == me.model.t {
                    return Some(t);
                }
                if let Some(i) = syms.iter().position(|s| *s == id) {
                    return xd.get(i).copied();
                }
                me.model.param_value(id)
            };
            model
                .rhs
                .iter()
                .map(|&e| {
                    me.model
                        .arena
                        .eval(e, &env)
                        .map_err(|e| InterpError::Eval(e.to_string()))
                })
                .collect()
        };
        let x0 = self.memory.xd.clone();
        let axpy =
            |c: f64, k: &[f64]| -> Vec<f64> { x0.iter().zip(k).map(|(a, b)| a + c * b).collect() };
        let k1 = psi(self, t, &x0)?;
        let k2 = psi(self, t + 0.5 * h, &axpy(0.5 * h, &k1))?;
        let k3 = psi(self, t + 0.5 * h, &axpy(0.5 * h, &k2))?;
        let k4 = psi(self, t + h, &axpy(h, &k3))?;
        let next: Vec<f64> = x0
            .iter()
            .zip(k1.iter().zip(&k2))
            .zip(k3.iter().zip(&k4))
            .map(|((x, (a, b)), (c, d))| x + h / 6.0 * (a + 2.0 * b + 2.0 * c + d))
            .collect();
        self.memory.xd = next;
        Ok(())
    }

    /// Whether the description declares a reference trajectory, i.e. whether
    /// [`tracking_error`](Self::tracking_error) measures anything: without one the plant is
    /// written in error coordinates (chapter 4) or regulated to the origin, and the error is 0.
    pub fn has_reference(&self) -> bool {
        self.model
            .reference
            .as_ref()
            .is_some_and(|r| !r.signals.is_empty())
    }

    /// The tracking error e1 = x1 − x1d(t) (0 when there is no reference).
    pub fn tracking_error(&self, t: f64, x: &[f64]) -> Result<f64, InterpError> {
        self.check_len(x)?;
        let Some(r) = self
            .model
            .reference
            .as_ref()
            .and_then(|r| r.signals.first().copied())
        else {
            return Ok(0.0);
        };
        Ok(x.first().copied().unwrap_or(0.0) - self.eval(r, t, x, &[])?)
    }

    /// The true plant ẋ = f(t, x, u) with the disturbance (and surge) in force at `t`, written
    /// into `out`.
    pub fn plant(&self, t: f64, x: &[f64], u: f64, out: &mut [f64]) -> Result<(), InterpError> {
        self.plant_vec(t, x, &[u], out)
    }

    /// [`plant`](Self::plant) with one entry of `u` per declared input.
    pub fn plant_vec(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        out: &mut [f64],
    ) -> Result<(), InterpError> {
        self.check_len(x)?;
        self.check_len(out)?;
        if u.len() != self.model.inputs.len() {
            return Err(InterpError::Eval(format!(
                "expected {} inputs, got {}",
                self.model.inputs.len(),
                u.len()
            )));
        }
        let phase = self
            .phases
            .iter()
            .rev()
            .find(|p| t >= p.at)
            .or(self.phases.first())
            .ok_or(InterpError::NoSimulation)?;
        for (o, &r) in out.iter_mut().zip(&phase.rhs) {
            *o = self.eval(r, t, x, u)?;
        }
        Ok(())
    }
}

//! An interpreted controller and plant: the design's controller program evaluated by the
//! [`machine`], and the plant truth of `simulate:` evaluated from the IR, in f64.
//!
//! Why it exists: `smc sim` must work on any `.smc` file without compiling Rust, and the
//! generated code needs a reference to be tested and benchmarked against. The controller is the
//! same [`Program`](crate::program::Program) the code generator prints, so there is no second
//! copy of any law here; the plant truth is the one `codegen::sim` emits (true parameters,
//! declared disturbance, surges).
//!
//! Multi-input designs (m > 1) are stepped with [`Interpreter::step_vec`] (one entry per input);
//! [`Interpreter::step`] is the single-input view of the same sample.

pub mod machine;
pub mod robot;

use crate::codegen::sim::true_plant;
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
    machine: machine::Machine,
    inputs: Vec<Id>,
    /// Base truth first, then the surges in time order.
    phases: Vec<Phase>,
}

impl Interpreter {
    /// Build from a compiled description. The plant truth is built when `simulate:` is present.
    pub fn new(c: &Compiled) -> Result<Self, InterpError> {
        let mut model = c.model.clone();
        let program = match &c.design {
            Design::Classic(d) => &d.program,
            Design::Filtering(d) => &d.program,
            Design::Integral(d) => &d.program,
            Design::Nussbaum(d) => &d.program,
            Design::Hinf(d) => &d.program,
        };
        let machine = machine::Machine::new(program.clone(), model.arena.clone())
            .map_err(|e| InterpError::Eval(e.to_string()))?;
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
            machine,
            inputs,
            phases,
        })
    }

    /// The resolved model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The controller program and its memory.
    pub fn machine(&self) -> &machine::Machine {
        &self.machine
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
        self.model.inputs.len()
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
                return Some(u.get(i).copied().unwrap_or(0.0));
            }
            if let Some(i) = m.states.iter().position(|s| s.id == id) {
                return x.get(i).copied();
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
        let s = self
            .machine
            .step(t, &[x])
            .map_err(|e| InterpError::Eval(e.to_string()))?;
        Ok(Sample {
            out: MimoOutput {
                u: s.reals("u"),
                sigma: s.reals("sigma"),
                u_c: s.reals("u_c"),
                u_s: s.reals("u_s"),
                fault: s.fault,
            },
            u_v: s.real("u_v").unwrap_or(0.0),
        })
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
        let Some(r) = self.model.reference.as_ref() else {
            return Ok(0.0);
        };
        let x1 = x.first().copied().unwrap_or(0.0);
        if r.model.is_some() {
            // a reference model lives in the controller: its state at this sample
            let xd = self
                .machine
                .register("xd")
                .map(|v| v.reals())
                .unwrap_or_default();
            return Ok(x1 - xd.first().copied().unwrap_or(f64::NAN));
        }
        let Some(&r) = r.signals.first() else {
            return Ok(0.0);
        };
        Ok(x1 - self.eval(r, t, x, &[])?)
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

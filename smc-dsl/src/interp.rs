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
//! [`Interpreter::step`] is the single-input view of the same sample. A robot-form model's state
//! is q then q̇; its controller takes them as two arguments, which the interpreter splits.

pub mod machine;
pub mod robot;
mod truth;

use crate::ir::Model;
use crate::Compiled;
pub use truth::solve;
use truth::Truth;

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

/// An interpreted controller (and, with `simulate:`, its plant truth).
#[derive(Debug, Clone)]
pub struct Interpreter {
    model: Model,
    machine: machine::Machine,
    truth: Truth,
    /// What the controller reads of the truth state when `unmodelled:` declares sensors.
    measured: Option<Vec<crate::sym::Id>>,
}

impl Interpreter {
    /// Build from a compiled description. The plant truth is built when `simulate:` is present.
    pub fn new(c: &Compiled) -> Result<Self, InterpError> {
        let mut model = c.model.clone();
        let machine = machine::Machine::new(c.design.program.clone(), model.arena.clone())
            .map_err(|e| InterpError::Eval(e.to_string()))?;
        let truth = Truth::new(&mut model)?;
        let measured = match (&model.unmodelled, model.simulate.clone()) {
            (Some(_), Some(spec)) => Some(
                crate::codegen::sim::true_measure(&mut model, &spec).map_err(InterpError::Eval)?,
            ),
            _ => None,
        };
        Ok(Interpreter {
            model,
            machine,
            truth,
            measured,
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

    /// Number of states (2n for a robot of n joints: q then q̇).
    pub fn states(&self) -> usize {
        self.model.states.len()
    }

    /// Number of states of the simulation truth: [`states`](Self::states) plus the states of
    /// the `unmodelled:` blocks (actuator, then sensors), which start at rest.
    pub fn truth_states(&self) -> usize {
        self.states()
            + self
                .model
                .unmodelled
                .as_ref()
                .map_or(0, |u| u.states().count())
    }

    /// What the controller measures of a truth state `x` ([`truth_states`](Self::truth_states)
    /// long): the sensor outputs of `unmodelled:`, the plant states themselves otherwise.
    pub fn measure(&self, t: f64, x: &[f64]) -> Result<Vec<f64>, InterpError> {
        match &self.measured {
            Some(ids) => truth::eval_at(&self.model, ids, t, x, &[], None),
            None => Ok(x.iter().take(self.states()).copied().collect()),
        }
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
        self.truth.is_some(&self.model)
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
    /// [`step`](Self::step) does: the `[T; m]` fields of the generated output (`u_c`, `u_s`
    /// are empty for a program that has no such output, e.g. the robot form).
    pub fn step_vec(&mut self, t: f64, x: &[f64]) -> Result<MimoOutput, InterpError> {
        Ok(self.sample(t, x)?.out)
    }

    /// One sample with every output field of the program.
    pub fn step_fields(&mut self, t: f64, x: &[f64]) -> Result<machine::Sample, InterpError> {
        self.check_len(x)?;
        let n = self.model.joints();
        let r = if n > 0 {
            let (q, dq) = x.split_at(n);
            self.machine.step(t, &[q, dq])
        } else {
            self.machine.step(t, &[x])
        };
        r.map_err(|e| InterpError::Eval(e.to_string()))
    }

    fn sample(&mut self, t: f64, x: &[f64]) -> Result<Sample, InterpError> {
        let s = self.step_fields(t, x)?;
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
        !self.model.reference_signals().is_empty()
    }

    /// The reference values at `t` (q_d(t) for the robot form; x_d(t) of an explicit reference;
    /// the reference model's current state).
    pub fn reference(&self, t: f64) -> Result<Vec<f64>, InterpError> {
        let Some(r) = self.model.reference.as_ref() else {
            return Ok(Vec::new());
        };
        if r.model.is_some() {
            return Ok(self
                .machine
                .register("xd")
                .map(|v| v.reals())
                .unwrap_or_default());
        }
        let z = vec![0.0; self.states()];
        truth::eval_at(&self.model, &r.signals, t, &z, &[], None)
    }

    /// The tracking error (0 when there is no reference): e1 = x1 − x1d(t) for a state-space
    /// plant, max_i |q_i − q_d,i(t)| over the joints for the robot form.
    pub fn tracking_error(&self, t: f64, x: &[f64]) -> Result<f64, InterpError> {
        self.check_len(x)?;
        if !self.has_reference() {
            return Ok(0.0);
        }
        let xd = self.reference(t)?;
        let n = self.model.joints();
        if n > 0 {
            return Ok(x.iter().zip(&xd).take(n).fold(0.0, |m: f64, (a, b)| {
                let e = (a - b).abs();
                if e.is_nan() || m.is_nan() {
                    f64::NAN
                } else {
                    m.max(e)
                }
            }));
        }
        Ok(x.first().copied().unwrap_or(0.0) - xd.first().copied().unwrap_or(f64::NAN))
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
        for v in [x, &*out] {
            if v.len() != self.truth_states() {
                return Err(InterpError::Dimension {
                    expected: self.truth_states(),
                    got: v.len(),
                });
            }
        }
        if u.len() != self.model.inputs.len() {
            return Err(InterpError::Eval(format!(
                "expected {} inputs, got {}",
                self.model.inputs.len(),
                u.len()
            )));
        }
        self.truth.derivative(&self.model, t, x, u, out)
    }
}

//! An interpreted controller and plant: the same IR the code generator emits, evaluated in f64
//! with [`Arena::eval`](crate::sym::Arena::eval).
//!
//! Why it exists: `smc sim` must work on any `.smc` file without compiling Rust, and the generated
//! code needs a reference to be tested and benchmarked against. Both read the designed σ(x, t),
//! u_c(x, t), the gain and the switching function from the same [`Compiled`]; the plant truth is
//! the one `codegen::sim` emits (true parameters, declared disturbance, surges).

use crate::codegen::sim::true_plant;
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
    /// A scheme the interpreter does not evaluate yet.
    #[error("the interpreter does not evaluate scheme `{0}` yet")]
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
    /// Switching control u_s = −k·s(σ).
    pub u_s: f64,
    /// A measurement or the result was not finite.
    pub fault: bool,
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
    sigma: Id,
    u_c: Id,
    gain: f64,
    switching: Switching,
    input: Option<Id>,
    /// Base truth first, then the surges in time order.
    phases: Vec<Phase>,
}

impl Interpreter {
    /// Build from a compiled description. The plant truth is built when `simulate:` is present.
    pub fn new(c: &Compiled) -> Result<Self, InterpError> {
        let mut model = c.model.clone();
        #[allow(irrefutable_let_patterns)]
        let Design::Classic(d) = &c.design
        else {
            return Err(InterpError::Unsupported(c.design.report().scheme.clone()));
        };
        let gain = model
            .arena
            .as_const(d.gain)
            .ok_or_else(|| InterpError::NonConstantGain(model.arena.display(d.gain).to_string()))?;
        let input = model.inputs.first().map(|u| u.id);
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
            sigma: d.sigma,
            u_c: d.u_c,
            gain,
            switching: d.switching,
            input,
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

    /// Whether the description declared a plant truth (`simulate:`).
    pub fn has_plant(&self) -> bool {
        !self.phases.is_empty()
    }

    fn eval(&self, e: Id, t: f64, x: &[f64], u: f64) -> Result<f64, InterpError> {
        let m = &self.model;
        let env = |id: Id| -> Option<f64> {
            if id == m.t {
                return Some(t);
            }
            if Some(id) == self.input {
                return Some(u);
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

    /// One controller sample at `t` for the measured state `x`, with the generated code's fault
    /// rule: a non-finite `t`, `x` or result gives `u = 0` and `fault = true`.
    pub fn control(&self, t: f64, x: &[f64]) -> Result<Output, InterpError> {
        self.check_len(x)?;
        if !t.is_finite() || !x.iter().all(|v| v.is_finite()) {
            return Ok(Output {
                fault: true,
                ..Output::default()
            });
        }
        let sigma = self.eval(self.sigma, t, x, 0.0)?;
        let u_c = self.eval(self.u_c, t, x, 0.0)?;
        let u_s = -self.gain * self.switching.eval(sigma);
        let u = u_c + u_s;
        if !u.is_finite() {
            return Ok(Output {
                fault: true,
                ..Output::default()
            });
        }
        Ok(Output {
            u,
            sigma,
            u_c,
            u_s,
            fault: false,
        })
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
        Ok(x.first().copied().unwrap_or(0.0) - self.eval(r, t, x, 0.0)?)
    }

    /// The true plant ẋ = f(t, x, u) with the disturbance (and surge) in force at `t`, written
    /// into `out`.
    pub fn plant(&self, t: f64, x: &[f64], u: f64, out: &mut [f64]) -> Result<(), InterpError> {
        self.check_len(x)?;
        self.check_len(out)?;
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

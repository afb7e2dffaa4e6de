//! The intermediate representation: names resolved to symbols of one expression arena, constants
//! evaluated, every construct still carrying its source range for later diagnostics.

use crate::diag::SpanRange;
use crate::sym::{Arena, Id};
use solvers::interval::Interval;

/// The scalar type of the generated controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Scalar {
    /// `f32` (single precision, what a Cortex-M4F FPU computes)
    F32,
    /// `f64`
    F64,
}

impl Scalar {
    /// The Rust type name.
    pub fn rust_name(self) -> &'static str {
        match self {
            Scalar::F32 => "f32",
            Scalar::F64 => "f64",
        }
    }
}

/// A named symbol with its source range.
#[derive(Clone, Debug)]
pub struct Symbol {
    /// The name as written.
    pub name: String,
    /// Its arena symbol.
    pub id: Id,
    /// Where it was declared.
    pub span: SpanRange,
}

/// A parameter: nominal value (used by the control law) and interval (used by the checks).
#[derive(Clone, Debug)]
pub struct Param {
    /// The symbol.
    pub sym: Symbol,
    /// Nominal value.
    pub nominal: f64,
    /// Interval of possible true values; a point interval when only a value was given.
    pub interval: Interval,
}

impl Param {
    /// Whether the parameter carries a proper interval (the checks range over it); a point
    /// interval is folded to its value everywhere.
    pub fn varies(&self) -> bool {
        self.interval.lo < self.interval.hi
    }
}

/// A bounded uncertainty `|η| ≤ β`, `|η̇| ≤ β_d`.
#[derive(Clone, Debug)]
pub struct Uncertainty {
    /// The symbol that stands for the unknown signal in the plant.
    pub sym: Symbol,
    /// The bound on |η| (an expression in states and `t`, usually constant).
    pub bound: Option<(Id, SpanRange)>,
    /// The bound on |η̇|.
    pub rate_bound: Option<(Id, SpanRange)>,
}

/// A reference trajectory.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Symbols `x1d…xnd` standing for the reference of each state.
    pub syms: Vec<Symbol>,
    /// Their values: explicit functions of `t`, or (for a reference model) the symbols themselves.
    pub signals: Vec<Id>,
    /// For a reference model (thesis (2.2), (2.40)): ẋ_d = ψ(x_d, t) per state, parameters folded,
    /// and the initial state. The controller integrates it (RK4, one step per sample).
    pub model: Option<ReferenceModel>,
    /// Where the reference was declared.
    pub span: SpanRange,
}

/// A reference model ODE integrated inside the controller.
#[derive(Clone, Debug)]
pub struct ReferenceModel {
    /// ψ_i(x_d, t) for each reference state.
    pub rhs: Vec<Id>,
    /// x_d(0).
    pub init: Vec<f64>,
}

/// The sliding surface.
#[derive(Clone, Debug)]
pub struct Surface {
    /// σ in terms of the error symbols `e1…en` (and possibly `t`).
    pub in_errors: Id,
    /// Where it was declared.
    pub span: SpanRange,
}

/// A value in a scheme's option tree, with constants already evaluated where they could be.
#[derive(Clone, Debug)]
pub enum OptionValue {
    /// A number.
    Num(f64),
    /// An expression that is not constant (e.g. in the states).
    Expr(Id),
    /// A name (e.g. `sign`, `worst_case_bound`).
    Name(String),
    /// A list of numbers; a list of equal-length rows `[[1, 2], [3, 4]]` is flattened row by row.
    List(Vec<f64>),
    /// A list of declared uncertainty names `[eta1, eta2]` (one role per input, chapter 4).
    Names(Vec<(String, Id)>),
    /// A named block `name { … }`.
    Block(String, Vec<SchemeOption>),
}

/// `key: value` of a scheme option tree.
#[derive(Clone, Debug)]
pub struct SchemeOption {
    /// Option name.
    pub key: String,
    /// Its value.
    pub value: OptionValue,
    /// Where it was written.
    pub span: SpanRange,
}

/// The chosen scheme and its options.
#[derive(Clone, Debug)]
pub struct SchemeDecl {
    /// Scheme name.
    pub name: String,
    /// Options.
    pub options: Vec<SchemeOption>,
    /// Where it was declared.
    pub span: SpanRange,
}

/// A change of the simulation truth at a given time: new disturbance signals and/or new true
/// parameter values (thesis §2.5's disturbance surge, §7.5's link-2 deviation at 2.5 s).
#[derive(Clone, Debug)]
pub struct Surge {
    /// When it happens.
    pub at: f64,
    /// New disturbance signals, one per uncertainty (by index).
    pub disturbance: Vec<(usize, Id)>,
    /// New true parameter values (parameter index, value), in force from `at` on.
    pub params: Vec<(usize, f64)>,
}

/// The simulation truth: what `smc sim` and the examples integrate.
#[derive(Clone, Debug)]
pub struct SimSpec {
    /// Initial state.
    pub x0: Vec<f64>,
    /// End time.
    pub t_end: f64,
    /// RK4 sub-steps per sample.
    pub substeps: u32,
    /// True parameter values (nominal unless overridden).
    pub params: Vec<f64>,
    /// Disturbance signal per uncertainty, in `t` and the states.
    pub disturbance: Vec<Id>,
    /// Disturbance surges.
    pub surges: Vec<Surge>,
    /// Precision band ε for the reaching-time metric.
    pub band: Option<f64>,
}

/// The plant, in the form it was declared: what a scheme designs for and what the simulation
/// integrates.
#[derive(Clone, Debug)]
pub enum Plant {
    /// ẋ_i = f_i(x, u, η, t), one right-hand side per state: a chain of integrators (2.1), the
    /// control-affine form (4.1), the cascaded form (3.1) — schemes read the structure they need.
    Ode(Vec<Id>),
    /// M(q)q̈ + C(q, q̇)q̇ + g(q) = ψ(u) (7.1). The model's states are q then q̇.
    Robot(RobotPlant),
}

/// The robot form (7.1): n joints, the matrices in q, q̇ and the physical parameters.
#[derive(Clone, Debug, Default)]
pub struct RobotPlant {
    /// Number of joints n (the first n states are q, the next n q̇).
    pub joints: usize,
    /// Inertia matrix M(q), row-major n×n.
    pub mass: Vec<Vec<Id>>,
    /// Coriolis/centripetal matrix C(q, q̇), n×n.
    pub coriolis: Vec<Vec<Id>>,
    /// Gravity torques g(q).
    pub gravity: Vec<Id>,
    /// Disturbance torques τ_d per joint, M q̈ + C q̇ + g = ψ(u) + τ_d, in the uncertainties (and
    /// parameters); zero when none is declared (empty only in a default-built plant).
    pub disturbance: Vec<Id>,
    /// Where each disturbance torque was written (the `robot:` entry for an implicit zero).
    pub disturbance_spans: Vec<SpanRange>,
    /// Actuator limits u*_i of ψ (infinite when not declared).
    pub saturation: Vec<f64>,
    /// Where `robot:` was written.
    pub span: SpanRange,
}

/// A whole resolved controller description.
#[derive(Clone, Debug)]
pub struct Model {
    /// Type name of the generated controller.
    pub name: String,
    /// Where the name was written.
    pub name_span: SpanRange,
    /// Doc comments.
    pub docs: Vec<String>,
    /// Scalar type.
    pub scalar: Scalar,
    /// Sample time T_s in seconds.
    pub sample_time: f64,
    /// Where the sample time was written.
    pub sample_time_span: SpanRange,
    /// The expression arena all expressions live in.
    pub arena: Arena,
    /// Time `t`.
    pub t: Id,
    /// States, in declaration order.
    pub states: Vec<Symbol>,
    /// Inputs.
    pub inputs: Vec<Symbol>,
    /// Parameters.
    pub params: Vec<Param>,
    /// Uncertainties.
    pub uncertainties: Vec<Uncertainty>,
    /// The plant.
    pub plant: Plant,
    /// Where the plant was declared.
    pub plant_span: SpanRange,
    /// Error symbols `e1…en`.
    pub errors: Vec<Symbol>,
    /// Reference trajectory.
    pub reference: Option<Reference>,
    /// Sliding surface.
    pub surface: Option<Surface>,
    /// Scheme.
    pub scheme: SchemeDecl,
    /// Operating domain: boxes on states (and `t`) for state-dependent conditions.
    pub domain: Vec<(Id, Interval)>,
    /// Simulation truth.
    pub simulate: Option<SimSpec>,
    /// Unmodelled dynamics around the design model (chapter 9), if declared.
    pub unmodelled: Option<super::unmodelled::Unmodelled>,
    /// The span of the whole description (for errors about missing entries).
    pub span: SpanRange,
}

impl Model {
    /// The right-hand sides ẋ_i = f_i of a plant declared as an ODE (`None` for the robot form).
    pub fn ode(&self) -> Option<&[Id]> {
        match &self.plant {
            Plant::Ode(rhs) => Some(rhs),
            Plant::Robot(_) => None,
        }
    }

    /// [`ode`](Self::ode) for the schemes that only design for that form (the design
    /// dispatcher refuses the other forms before they run): empty for the robot form.
    pub fn rhs(&self) -> &[Id] {
        self.ode().unwrap_or(&[])
    }

    /// The robot form, if the plant was declared as one.
    pub fn robot(&self) -> Option<&RobotPlant> {
        match &self.plant {
            Plant::Robot(r) => Some(r),
            Plant::Ode(_) => None,
        }
    }

    /// A copy of the robot form of a model the robot schemes design for (the dispatcher only
    /// hands them robot-form models; any other form reads as a robot with no joints).
    pub fn robot_plant(&self) -> RobotPlant {
        self.robot().cloned().unwrap_or_default()
    }

    /// The number of joints of a robot-form model (0 otherwise).
    pub fn joints(&self) -> usize {
        self.robot().map_or(0, |r| r.joints)
    }

    /// The reference signals (explicit in `t`, or the reference-model symbols); empty without a
    /// reference. For the robot form: q_d(t) per joint.
    pub fn reference_signals(&self) -> &[Id] {
        self.reference.as_ref().map_or(&[][..], |r| &r.signals[..])
    }

    /// The joint positions q of a robot-form model (empty otherwise).
    pub fn q(&self) -> &[Symbol] {
        let n = self.robot().map_or(0, |r| r.joints);
        self.states.get(..n).unwrap_or(&[])
    }

    /// The joint velocities q̇ of a robot-form model (empty otherwise).
    pub fn dq(&self) -> &[Symbol] {
        let n = self.robot().map_or(0, |r| r.joints);
        self.states.get(n..2 * n).unwrap_or(&[])
    }

    /// The nominal value of each parameter as a substitution environment.
    pub fn param_value(&self, id: Id) -> Option<f64> {
        self.params
            .iter()
            .find(|p| p.sym.id == id)
            .map(|p| p.nominal)
    }
}

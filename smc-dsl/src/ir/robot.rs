//! The robot form M(q)q̈ + C(q,q̇)q̇ + g(q) = ψ(u) (thesis (7.1)) as resolved IR.

use super::model::{Param, Scalar, SchemeDecl, Symbol};
use crate::diag::SpanRange;
use crate::sym::{Arena, Id};

/// A resolved robot description: n joints, named physical parameters, the matrices of (7.1).
#[derive(Clone, Debug)]
pub struct RobotModel {
    /// Type name of the generated controller.
    pub name: String,
    /// Scalar type of the generated code.
    pub scalar: Scalar,
    /// Sample time T_s.
    pub sample_time: f64,
    /// Every expression lives here.
    pub arena: Arena,
    /// Time `t`.
    pub t: Id,
    /// Joint positions q.
    pub q: Vec<Symbol>,
    /// Joint velocities q̇.
    pub dq: Vec<Symbol>,
    /// Joint torques u.
    pub inputs: Vec<Symbol>,
    /// Physical parameters with their intervals.
    pub params: Vec<Param>,
    /// Inertia matrix M(q), row-major n×n.
    pub mass: Vec<Vec<Id>>,
    /// Coriolis/centripetal matrix C(q, q̇), n×n.
    pub coriolis: Vec<Vec<Id>>,
    /// Gravity torques g(q).
    pub gravity: Vec<Id>,
    /// Actuator limits u*_i of ψ (infinite when not declared).
    pub saturation: Vec<f64>,
    /// Desired trajectory q_d(t), one per joint.
    pub reference: Vec<Id>,
    /// Surface slopes λ_i of σ = ė + Λe.
    pub lambda: Vec<f64>,
    /// The chosen scheme.
    pub scheme: SchemeDecl,
    /// The simulation truth of `smc sim` (`simulate:`), if declared.
    pub simulate: Option<RobotSim>,
    /// Where `robot:` was written.
    pub robot_span: SpanRange,
    /// The whole description.
    pub span: SpanRange,
}

impl RobotModel {
    /// Number of joints.
    pub fn n(&self) -> usize {
        self.q.len()
    }
}

/// `simulate: { q0: […], dq0: […], t_end, substeps, band, m2: 4.2, surge: { at: 2.5, m2: 3.75 } }`
/// of a robot description: the initial joint state, the true physical parameters (the nominal
/// ones unless given) and parametric surges (thesis §7.5: the link-2 deviation changes at 2.5 s).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSim {
    /// Initial joint positions q(0).
    pub q0: Vec<f64>,
    /// Initial joint velocities q̇(0).
    pub dq0: Vec<f64>,
    /// End time.
    pub t_end: f64,
    /// RK4 steps per sample.
    pub substeps: u32,
    /// Reaching band ε of max_i |σ_i| ≤ ε for the metrics.
    pub band: Option<f64>,
    /// True physical parameters, in the order of `RobotModel::params`.
    pub params: Vec<f64>,
    /// Parameter surges in the order written: from `at` on, the given parameters change.
    pub surges: Vec<RobotSurge>,
}

/// A parametric surge of the robot truth.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSurge {
    /// Time of the change.
    pub at: f64,
    /// (parameter index, new true value).
    pub params: Vec<(usize, f64)>,
}

//! The simulation truth of a description (`simulate:`), in f64: what `smc sim` integrates.
//!
//! One type for both plant forms: the state-space form is ẋ = f(x, u, η, t) with the true
//! parameters and the declared disturbance substituted (one right-hand side per surge phase);
//! the robot form is q̇ = q̇, q̈ = M(q)⁻¹(ψ(u) + τ_d − C(q, q̇)q̇ − g(q)) with the true physical
//! parameters and disturbance torques of each phase (M solved numerically per evaluation).

use super::InterpError;
use crate::codegen::sim::true_plant;
use crate::ir::{Model, Plant};
use crate::sym::Id;

/// The plant truth: the phases in time order, the latest one whose time has passed in force.
#[derive(Clone, Debug)]
pub(crate) enum Truth {
    /// No `simulate:` entry.
    None,
    /// ẋ = f per phase, parameters and disturbance substituted.
    Ode(Vec<(f64, Vec<Id>)>),
    /// The robot form: C(q, q̇)q̇ + g(q) per joint in the physical parameters, the true
    /// parameters per phase, and the true disturbance torques τ_d per phase (in t, q, q̇ and the
    /// parameters).
    Robot {
        bias: Vec<Id>,
        phases: Vec<(f64, Vec<f64>)>,
        torques: Vec<(f64, Vec<Id>)>,
    },
}

impl Truth {
    /// The truth of `model` (its arena grows by the substituted expressions).
    pub(crate) fn new(model: &mut Model) -> Result<Truth, InterpError> {
        let spec = model.simulate.clone();
        let mut surges = spec.as_ref().map(|s| s.surges.clone()).unwrap_or_default();
        surges.sort_by(|a, b| a.at.total_cmp(&b.at));
        match &model.plant {
            Plant::Ode(_) => {
                let Some(spec) = spec else {
                    return Ok(Truth::None);
                };
                let base =
                    true_plant(model, &spec, &spec.disturbance).map_err(InterpError::Eval)?;
                let mut phases = vec![(f64::NEG_INFINITY, base)];
                for sg in &surges {
                    let mut dist = spec.disturbance.clone();
                    for (i, e) in &sg.disturbance {
                        if let Some(slot) = dist.get_mut(*i) {
                            *slot = *e;
                        }
                    }
                    let rhs = true_plant(model, &spec, &dist).map_err(InterpError::Eval)?;
                    phases.push((smc_runtime::time::onset(sg.at, model.sample_time), rhs));
                }
                Ok(Truth::Ode(phases))
            }
            Plant::Robot(r) => {
                let r = r.clone();
                let dq: Vec<Id> = model.dq().iter().map(|s| s.id).collect();
                let a = &mut model.arena;
                let mut bias = Vec::new();
                for i in 0..r.joints {
                    let mut s = r.gravity[i];
                    for (k, &dqk) in dq.iter().enumerate() {
                        let t = a.mul(r.coriolis[i][k], dqk);
                        s = a.add(s, t);
                    }
                    bias.push(s);
                }
                // without `simulate:` the truth is the nominal model (M, C, g stay usable)
                let base = spec.as_ref().map_or_else(
                    || model.params.iter().map(|p| p.nominal).collect(),
                    |s| s.params.clone(),
                );
                let mut phases = vec![(f64::NEG_INFINITY, base.clone())];
                let zero = a.num(0.0);
                let mut signals: Vec<Id> = spec.as_ref().map_or_else(
                    || vec![zero; model.uncertainties.len()],
                    |s| s.disturbance.clone(),
                );
                let ws: Vec<Id> = model.uncertainties.iter().map(|u| u.sym.id).collect();
                let torques_with = |a: &mut crate::sym::Arena, signals: &[Id]| {
                    let map: Vec<(Id, Id)> =
                        ws.iter().copied().zip(signals.iter().copied()).collect();
                    r.disturbance
                        .iter()
                        .map(|&tau| a.substitute(tau, &map))
                        .collect::<Result<Vec<Id>, _>>()
                        .map_err(|e| InterpError::Eval(e.to_string()))
                };
                let mut torques = vec![(f64::NEG_INFINITY, torques_with(a, &signals)?)];
                // surges change parameters and signals from their onset on, cumulatively
                for sg in &surges {
                    let at = smc_runtime::time::onset(sg.at, model.sample_time);
                    let mut p = phases.last().map_or(base.clone(), |x| x.1.clone());
                    for &(i, v) in &sg.params {
                        if let Some(slot) = p.get_mut(i) {
                            *slot = v;
                        }
                    }
                    phases.push((at, p));
                    for &(i, e) in &sg.disturbance {
                        if let Some(slot) = signals.get_mut(i) {
                            *slot = e;
                        }
                    }
                    torques.push((at, torques_with(a, &signals)?));
                }
                Ok(Truth::Robot {
                    bias,
                    phases,
                    torques,
                })
            }
        }
    }

    /// Whether there is a truth to simulate (`simulate:` was declared).
    pub(crate) fn is_some(&self, model: &Model) -> bool {
        !matches!(self, Truth::None) && model.simulate.is_some()
    }

    /// The true parameters in force at `t` (the nominal ones for the state-space form, whose
    /// truth has them substituted already).
    pub(crate) fn params<'a>(&'a self, model: &'a Model, t: f64) -> Vec<f64> {
        match self {
            Truth::Robot { phases, .. } => phases
                .iter()
                .rev()
                .find(|p| t >= p.0)
                .or(phases.first())
                .map_or_else(Vec::new, |p| p.1.clone()),
            _ => model.params.iter().map(|p| p.nominal).collect(),
        }
    }

    /// ẋ = f(t, x, u) of the truth, written into `out` (`x` and `out` have the model's states).
    pub(crate) fn derivative(
        &self,
        model: &Model,
        t: f64,
        x: &[f64],
        u: &[f64],
        out: &mut [f64],
    ) -> Result<(), InterpError> {
        match self {
            Truth::None => Err(InterpError::NoSimulation),
            Truth::Ode(phases) => {
                let rhs = phases
                    .iter()
                    .rev()
                    .find(|p| t >= p.0)
                    .or(phases.first())
                    .map(|p| &p.1)
                    .ok_or(InterpError::NoSimulation)?;
                let vals = eval_at(model, rhs, t, x, u, None)?;
                out.iter_mut().zip(vals).for_each(|(o, v)| *o = v);
                Ok(())
            }
            Truth::Robot { bias, torques, .. } => {
                let n = model.joints();
                let p = self.params(model, t);
                let (q, dq) = x.split_at(n.min(x.len()));
                let (mass, b) = mass_and_bias(model, bias, &p, q, dq)?;
                let tau = torques
                    .iter()
                    .rev()
                    .find(|ph| t >= ph.0)
                    .or(torques.first())
                    .map_or(Ok(Vec::new()), |ph| {
                        eval_at(model, &ph.1, t, x, &[], Some(&p))
                    })?;
                let sat = &model.robot_plant().saturation;
                let rhs: Vec<f64> = (0..n)
                    .map(|i| {
                        let s = sat.get(i).copied().unwrap_or(f64::INFINITY);
                        let d = tau.get(i).copied().unwrap_or(0.0);
                        u.get(i).copied().unwrap_or(0.0).max(-s).min(s) + d - b[i]
                    })
                    .collect();
                let ddq = solve(mass, rhs);
                for (o, v) in out.iter_mut().zip(dq.iter().chain(&ddq)) {
                    *o = *v;
                }
                Ok(())
            }
        }
    }

    /// The robot form's M(q) (row-major) and C(q, q̇)q̇ + g(q) with the parameters `p`.
    pub(crate) fn mass_and_bias(
        &self,
        model: &Model,
        p: &[f64],
        q: &[f64],
        dq: &[f64],
    ) -> Result<(Vec<Vec<f64>>, Vec<f64>), InterpError> {
        match self {
            Truth::Robot { bias, .. } => mass_and_bias(model, bias, p, q, dq),
            _ => Err(InterpError::Unsupported(
                "M(q) of a plant that is not in the robot form".into(),
            )),
        }
    }
}

/// Evaluate `ids` at (t, x, u); the parameters take `params` (by declaration order) when given,
/// else their nominal values.
pub(crate) fn eval_at(
    m: &Model,
    ids: &[Id],
    t: f64,
    x: &[f64],
    u: &[f64],
    params: Option<&[f64]>,
) -> Result<Vec<f64>, InterpError> {
    let env = |id: Id| -> Option<f64> {
        if id == m.t {
            return Some(t);
        }
        if let Some(i) = m.inputs.iter().position(|s| s.id == id) {
            return Some(u.get(i).copied().unwrap_or(0.0));
        }
        // the truth's state: the plant's, then the `unmodelled:` blocks'
        let blocks = m.unmodelled.iter().flat_map(|u| u.states());
        if let Some(i) = m.states.iter().chain(blocks).position(|s| s.id == id) {
            return x.get(i).copied();
        }
        let i = m.params.iter().position(|p| p.sym.id == id)?;
        match params {
            Some(p) => p.get(i).copied(),
            None => m.params.get(i).map(|p| p.nominal),
        }
    };
    m.arena
        .eval_many(ids, &env)
        .map_err(|e| InterpError::Eval(e.to_string()))
}

fn mass_and_bias(
    m: &Model,
    bias: &[Id],
    p: &[f64],
    q: &[f64],
    dq: &[f64],
) -> Result<(Vec<Vec<f64>>, Vec<f64>), InterpError> {
    let n = m.joints();
    let ids: Vec<Id> = m
        .robot_plant()
        .mass
        .iter()
        .flatten()
        .chain(bias)
        .copied()
        .collect();
    let x: Vec<f64> = q.iter().chain(dq).copied().collect();
    let v = eval_at(m, &ids, 0.0, &x, &[], Some(p))?;
    let mass = v.chunks(n.max(1)).take(n).map(<[f64]>::to_vec).collect();
    Ok((mass, v.get(n * n..).unwrap_or(&[]).to_vec()))
}

/// Solve A x = b by Gaussian elimination with partial pivoting (A = M(q) ≻ 0 here; a zero pivot
/// gives non-finite entries, never a panic).
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    if a.len() != n || a.iter().any(|r| r.len() != n) {
        return vec![f64::NAN; n];
    }
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c].clone();
        for r in c + 1..n {
            let f = a[r][c] / pivot[c];
            for (v, p) in a[r].iter_mut().zip(&pivot).skip(c) {
                *v -= f * p;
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

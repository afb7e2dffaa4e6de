//! Chapter 7: gain-shaped MIMO SMC for n-link robots (thesis (7.7)–(7.11)) and the conventional
//! robot SMC baselines (7.34)–(7.36). From the robot form this derives the regressor E (7.6), its
//! derivative E_d along the sliding motion, the lumped parameters r with r0 and r̄ (interval
//! arithmetic over the physical intervals), the model properties and the theorem conditions.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

pub mod disturbance;
pub mod model_checks;
pub mod options;
pub mod program;
pub mod recovery;
pub mod regressor;

use super::checks::{Check, CheckKind, Derived, DesignReport};
use super::scheme::{Design, Designed, PlantForm, Scheme};
use crate::diag::Diagnostics;
use crate::ir::Model;
use crate::sym::Id;
pub use options::{GainShapedOptions, RobotClassicOptions, RobotCommon};

/// The switching of the conventional baseline.
#[derive(Clone, Debug)]
pub enum Switching {
    /// −k sign(σ) (7.34).
    Sign,
    /// −k sat(σ/φ) (7.36), one φ per joint.
    Sat(Vec<f64>),
}

/// The chosen law.
#[derive(Clone, Debug)]
pub enum RobotLaw {
    /// Gain-shaped SMC (7.7)–(7.11).
    GainShaped {
        /// LPF1 time constants T1.
        t1: Vec<f64>,
        /// LPF2 time constants T2.
        t2: Vec<f64>,
        /// LPF2 gains Γ2.
        gamma2: Vec<f64>,
        /// F(σ) = K_g|S| gains.
        kg: Vec<f64>,
        /// α > 1 of (7.20).
        alpha: f64,
        /// ρ of (7.20).
        rho: Vec<f64>,
    },
    /// Conventional robot SMC (7.34)–(7.36).
    Classic(Switching),
}

/// A lumped parameter r_j = Σ monomials of physical parameters.
#[derive(Clone, Debug)]
pub struct Lumped {
    /// The expression in the physical parameters.
    pub expr: Id,
    /// Human-readable form.
    pub text: String,
    /// Nominal value r0_j.
    pub nominal: f64,
    /// r̄_j = max |r_j − r0_j| over the parameter box (interval arithmetic).
    pub bound: f64,
}

/// The designed robot controller.
#[derive(Clone, Debug)]
pub struct RobotDesign {
    /// The law.
    pub law: RobotLaw,
    /// Λ.
    pub lambda: Vec<f64>,
    /// ε of (7.9).
    pub eps: Vec<f64>,
    /// Lumped parameters.
    pub lumped: Vec<Lumped>,
    /// E (n × p) in q, q̇ and the `__dqr*`, `__ddqr*` symbols.
    pub e: Vec<Vec<Id>>,
    /// E_d (n × p), additionally in `__dddqr*`.
    pub ed: Vec<Vec<Id>>,
    /// τ_i with the nominal parameters: u_c (7.6).
    pub uc: Vec<Id>,
    /// Symbols q̇_r, q̈_r, q⃛_r per joint.
    pub qr_syms: [Vec<Id>; 3],
    /// λ̄_max(M) over the domain (for (7.19) and Theorem 7.3).
    pub lambda_max: f64,
    /// Bounds of the disturbance torques per joint (zero without `disturbance:`).
    pub disturbance: Vec<disturbance::TorqueBound>,
}

impl RobotLaw {
    /// The scheme name of the law (`scheme:` of the description, the report's scheme).
    pub fn scheme_name(&self) -> &'static str {
        match self {
            RobotLaw::GainShaped { .. } => "gain_shaped",
            RobotLaw::Classic(_) => "robot_classic",
        }
    }
}

/// Gain-shaped MIMO SMC (7.7)–(7.11): a scheme of the robot form. It shares the model checks
/// and the regressor with [`RobotClassic`] ([`design_robot`]); the scheme value carries the law.
pub struct GainShaped;

/// The conventional robot SMC baselines (7.34)–(7.36), a scheme of the robot form.
pub struct RobotClassic;

impl Scheme for GainShaped {
    type Options = GainShapedOptions;
    fn name(&self) -> &'static str {
        "gain_shaped"
    }
    fn form(&self) -> PlantForm {
        PlantForm::Robot
    }
    fn parse(
        &self,
        o: &super::options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<GainShapedOptions> {
        options::parse_gain_shaped(o, m, diags)
    }
    fn design(
        &self,
        m: &mut Model,
        opts: GainShapedOptions,
        diags: &mut Diagnostics,
    ) -> Option<Designed> {
        let (common, law) = opts.law();
        design_robot(m, common, law, diags)
    }
}

impl Scheme for RobotClassic {
    type Options = RobotClassicOptions;
    fn name(&self) -> &'static str {
        "robot_classic"
    }
    fn form(&self) -> PlantForm {
        PlantForm::Robot
    }
    fn parse(
        &self,
        o: &super::options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<RobotClassicOptions> {
        options::parse_robot_classic(o, m, diags)
    }
    fn design(
        &self,
        m: &mut Model,
        opts: RobotClassicOptions,
        diags: &mut Diagnostics,
    ) -> Option<Designed> {
        design_robot(m, opts.common, RobotLaw::Classic(opts.switching), diags)
    }
}

/// Design a robot-form controller with the given law. Hard failures are spanned errors.
pub fn design_robot(
    m: &mut Model,
    common: RobotCommon,
    law: RobotLaw,
    diags: &mut Diagnostics,
) -> Option<Designed> {
    // the model checks assume a model and options without errors (as before the option
    // parsing moved out: any error so far, an unknown option included, stops here)
    if diags.has_errors() {
        return None;
    }
    let rp = m.robot_plant();
    let (q_syms, dq_syms) = (m.q().to_vec(), m.dq().to_vec());
    let n = m.joints();
    let RobotCommon { lambda, eps } = common;
    let gain_shaped = matches!(law, RobotLaw::GainShaped { .. });
    let torques = disturbance::torque_bounds(m, gain_shaped, diags)?;
    let (mut checks, lambda_max) = model_checks::model_checks(m);
    // regressor
    let a = &mut m.arena;
    let qr: [Vec<Id>; 3] = [
        (1..=n).map(|i| a.sym(&format!("__dqr{i}"))).collect(),
        (1..=n).map(|i| a.sym(&format!("__ddqr{i}"))).collect(),
        (1..=n).map(|i| a.sym(&format!("__dddqr{i}"))).collect(),
    ];
    let params: Vec<Id> = m.params.iter().map(|p| p.sym.id).collect();
    let mut tau = Vec::new();
    for i in 0..n {
        let mut s = rp.gravity[i];
        for k in 0..n {
            let t = a.mul(rp.mass[i][k], qr[1][k]);
            s = a.add(s, t);
            let t = a.mul(rp.coriolis[i][k], qr[0][k]);
            s = a.add(s, t);
        }
        tau.push(s);
    }
    let mut rows = Vec::new();
    for (i, &t) in tau.iter().enumerate() {
        match regressor::separate(a, t, &params) {
            Ok(p) => rows.push(p),
            Err(bad) => {
                let text = a.display(bad);
                diags.error(
                    m.plant_span,
                    format!("the robot model is not linear in its parameters: in row {} of M q̈ + C q̇ + g the subexpression `{text}` puts a parameter inside a function of the state, so no regressor E(q, q̇, q̇_r, q̈_r) separates it; write the model so that every parameter enters as a product factor (e.g. `m2*lc2*cos(q2)`, not `cos(lc2*q2)`)", i + 1),
                );
                return None;
            }
        }
    }
    // columns: one per monomial, simplified; merge monomials with identical columns
    let mut monos: Vec<regressor::Mono> = Vec::new();
    for r in &rows {
        for k in r.keys() {
            if !k.is_empty() && !monos.contains(k) {
                monos.push(k.clone());
            }
        }
    }
    let zero = a.num(0.0);
    let mut groups: Vec<(Vec<Id>, Vec<regressor::Mono>)> = Vec::new();
    for mo in &monos {
        let col: Vec<Id> = rows
            .iter()
            .map(|r| {
                let c = r.get(mo).copied().unwrap_or(zero);
                a.simplify(c).map(|x| x.0).unwrap_or(c)
            })
            .collect();
        match groups.iter_mut().find(|g| g.0 == col) {
            Some(g) => g.1.push(mo.clone()),
            None => groups.push((col, vec![mo.clone()])),
        }
    }
    // a state-only remainder (terms without any parameter) is known exactly: part of u_c only
    let env_nom = |p: &[crate::ir::Param]| -> Vec<(Id, f64)> {
        p.iter().map(|x| (x.sym.id, x.nominal)).collect()
    };
    let nominal = env_nom(&m.params);
    let boxes: Vec<(Id, solvers::interval::Interval)> =
        m.params.iter().map(|x| (x.sym.id, x.interval)).collect();
    let mut lumped = Vec::new();
    let mut e_cols = Vec::new();
    for (col, ms) in &groups {
        let mut r = a.num(0.0);
        for mo in ms {
            let me = regressor::mono_expr(a, mo, &params);
            r = a.add(r, me);
        }
        let r0 = a
            .eval(r, &|s| nominal.iter().find(|v| v.0 == s).map(|v| v.1))
            .unwrap_or(f64::NAN);
        let iv = a
            .eval_interval(r, &|s| boxes.iter().find(|v| v.0 == s).map(|v| v.1))
            .unwrap_or(solvers::interval::Interval::ENTIRE);
        let bound = (iv.hi - r0).max(r0 - iv.lo).max(0.0);
        let text = a.display(r);
        lumped.push(Lumped {
            expr: r,
            text,
            nominal: r0,
            bound,
        });
        e_cols.push(col.clone());
    }
    let p = lumped.len();
    let e: Vec<Vec<Id>> = (0..n)
        .map(|i| (0..p).map(|j| e_cols[j][i]).collect())
        .collect();
    // E_d along the sliding motion: q̇ as measured, q̈ = q̈_r
    let mut ed = Vec::new();
    for row in &e {
        let mut out = Vec::new();
        for &x in row {
            let mut d = a.num(0.0);
            for k in 0..n {
                for (wrt, rate) in [
                    (q_syms[k].id, dq_syms[k].id),
                    (dq_syms[k].id, qr[1][k]),
                    (qr[0][k], qr[1][k]),
                    (qr[1][k], qr[2][k]),
                ] {
                    if a.depends_on(x, wrt) {
                        let Ok(dx) = a.diff(x, wrt) else { return None };
                        let t = a.mul(dx, rate);
                        d = a.add(d, t);
                    }
                }
            }
            out.push(a.simplify(d).map(|r| r.0).unwrap_or(d));
        }
        ed.push(out);
    }
    // u_c = τ(r0): the torque with the nominal parameters substituted
    let subst: Vec<(Id, Id)> = m
        .params
        .iter()
        .map(|x| (x.sym.id, x.nominal))
        .collect::<Vec<_>>()
        .into_iter()
        .map(|(s, v)| (s, a.num(v)))
        .collect();
    let mut uc = Vec::new();
    for &t in &tau {
        let Ok(x) = a.substitute(t, &subst) else {
            return None;
        };
        uc.push(a.simplify(x).map(|r| r.0).unwrap_or(x));
    }
    // sampled identity E r = τ at random parameter points (guards the separation)
    let mut rng = model_checks::Lcg::new(0x7_06);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let mut vals: Vec<(Id, f64)> = Vec::new();
        for s in q_syms.iter().chain(dq_syms.iter()) {
            vals.push((s.id, rng.uniform(-3.0, 3.0)));
        }
        for s in qr.iter().flatten() {
            vals.push((*s, rng.uniform(-3.0, 3.0)));
        }
        for x in &m.params {
            vals.push((x.sym.id, rng.uniform(x.interval.lo, x.interval.hi)));
        }
        let env = |s: Id| vals.iter().find(|v| v.0 == s).map(|v| v.1);
        let rv: Vec<f64> = lumped
            .iter()
            .map(|l| a.eval(l.expr, &env).unwrap_or(f64::NAN))
            .collect();
        for i in 0..n {
            let lhs: f64 = (0..p)
                .map(|j| a.eval(e[i][j], &env).unwrap_or(f64::NAN) * rv[j])
                .sum::<f64>();
            let rest = {
                // parameter-free part of τ_i
                let c = rows[i].get(&Vec::new()).copied();
                c.map_or(0.0, |c| a.eval(c, &env).unwrap_or(f64::NAN))
            };
            let rhs = a.eval(tau[i], &env).unwrap_or(f64::NAN);
            let err = (lhs + rest - rhs).abs() / rhs.abs().max(1.0);
            worst = worst.max(if err.is_nan() { f64::INFINITY } else { err });
        }
    }
    let span = m.plant_span;
    checks.push(Check::at_least(1e-9, worst)
        .id("regressor.identity")
        .remedy("the regressor separation is inconsistent; report this model")
        .reference("(7.6)")
        .statement("E(q, q̇, q̇_r, q̈_r) r = M q̈_r + C q̇_r + g (max relative error over 200 random points)")
        .kind(CheckKind::Sampled)
        .hard()
        .span(span));
    let sspan = m.scheme.span;
    for (i, &x) in eps.iter().enumerate() {
        checks.push(
            Check::greater(x, 0.0)
                .id(&format!("eq7.9.eps{}", i + 1))
                .reference("(7.9)")
                .statement(if m.uncertainties.is_empty() {
                    "ε_i > 0: k_i = [|E| r̄]_i + ε_i in the reaching phase"
                } else {
                    "ε_i > 0: k_i = [|E| r̄]_i + β_d,i + ε_i in the reaching phase (β_d ≥ |τ_d|)"
                })
                .kind(CheckKind::Exact)
                .hard()
                .span(sspan),
        );
    }
    for (i, &x) in lambda.iter().enumerate() {
        checks.push(
            Check::greater(x, 0.0)
                .id(&format!("eq7.3.lambda{}", i + 1))
                .reference("(7.3)")
                .statement("λ_i > 0 (σ_i = ė_i + λ_i e_i Hurwitz)")
                .kind(CheckKind::Exact)
                .hard()
                .span(sspan),
        );
    }
    let eps_min = eps.iter().copied().fold(f64::INFINITY, f64::min);
    let mut derived = vec![
        Derived {
            name: "lambda_max_bound".into(),
            value: lambda_max,
            reference:
                "(7.17) Gershgorin bound of λ_max(M) over q ∈ [−π, π]ⁿ and the parameter box".into(),
        },
        Derived {
            name: "reaching_factor".into(),
            value: lambda_max / eps_min,
            reference: "(7.19) t_r ≤ (λ_max/ε_min)·‖σ(0)‖".into(),
        },
    ];
    derived.extend(disturbance::derived(&m.arena, &torques));
    for (j, l) in lumped.iter().enumerate() {
        derived.push(Derived {
            name: format!("r0_{}", j + 1),
            value: l.nominal,
            reference: format!("(7.2) r{} = {}", j + 1, l.text),
        });
        derived.push(Derived {
            name: format!("rbar_{}", j + 1),
            value: l.bound,
            reference: format!("(7.2) |r{} − r0| ≤ r̄ (interval arithmetic)", j + 1),
        });
    }
    if let RobotLaw::GainShaped {
        t1,
        t2,
        alpha,
        rho,
        gamma2,
        kg,
    } = &law
    {
        for i in 0..n {
            checks.push(
                Check::at_least(t2[i], t1[i])
                    .id(&format!("thm7.2.T{}", i + 1))
                    .remedy("choose T2 ≥ T1 per joint (Theorem 7.2)")
                    .reference("Theorem 7.2 (7.20)")
                    .statement("T2 ≥ T1 (joint i)")
                    .kind(CheckKind::Exact)
                    .hard()
                    .span(sspan),
            );
            checks.push(Check::greater(rho[i], 0.0)
                .id(&format!("thm7.2.rho{}", i + 1))
                .reference("Theorem 7.2 (7.20)")
                .statement(if m.uncertainties.is_empty() {
                    "ρ_i > 0; Γ1 = α|E|r̄ + T1|E_d|r̄ + ρ per sample then meets (7.20) with margin ρ_i"
                } else {
                    "ρ_i > 0; Γ1 = α(|E|r̄ + β_d) + T1(|E_d|r̄ + β_ḋ) + ρ per sample then meets (7.20), with the disturbance torque's bounds added to η's, with margin ρ_i"
                })
                .kind(CheckKind::Exact)
                .hard()
                .span(sspan));
            checks.push(
                Check::greater(t1[i], 0.0)
                    .id(&format!("lpf.T1_{}", i + 1))
                    .reference("(7.7)")
                    .statement("T1_i > 0")
                    .kind(CheckKind::Exact)
                    .hard()
                    .span(sspan),
            );
            checks.push(
                Check::greater(gamma2[i] * kg[i], 0.0)
                    .id(&format!("lpf.gain{}", i + 1))
                    .reference("(7.10)–(7.11)")
                    .statement("Γ2_i K_g,i > 0")
                    .kind(CheckKind::Exact)
                    .hard()
                    .span(sspan),
            );
            checks.push(
                Check::at_least(t1[i], 10.0 * m.sample_time)
                    .id(&format!("remark7.3.T1_{}", i + 1))
                    .reference("Remark 7.3")
                    .statement("T1 ≥ 10 T_s (the LPF1 bandwidth well below Nyquist)")
                    .kind(CheckKind::Exact)
                    .soft()
                    .span(sspan),
            );
        }
        checks.push(
            Check::greater(*alpha, 1.0)
                .id("thm7.2.alpha")
                .remedy("choose α > 1")
                .reference("Theorem 7.2 (7.20)")
                .statement("α > 1")
                .kind(CheckKind::Exact)
                .hard()
                .span(sspan),
        );
        let (c, d) = recovery::theorem_7_3(t1, *alpha, rho, lambda_max, &rp.saturation, sspan);
        checks.extend(c);
        derived.extend(d);
    }
    let report = DesignReport {
        name: m.name.clone(),
        chapter: 7,
        scheme: law.scheme_name().into(),
        checks,
        derived,
        laws: Vec::new(),
    };
    let d = RobotDesign {
        law,
        lambda,
        eps,
        lumped,
        e,
        ed,
        uc,
        qr_syms: qr,
        lambda_max,
        disturbance: torques,
    };
    let mut arena = m.arena.clone();
    let program = match program::robot_program(m, &d, &report.laws, &mut arena) {
        Ok(p) => p,
        Err(e) => {
            diags.error(m.scheme.span, e);
            return None;
        }
    };
    m.arena = arena;
    Some(Designed {
        report,
        program,
        detail: Design::Robot(Box::new(d)),
    })
}

#[cfg(test)]
mod tests;

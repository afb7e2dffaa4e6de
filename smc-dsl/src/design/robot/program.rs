//! The controller program of the robot form (chapter 7), a MIMO law over `[T; N]` arrays.
//!
//! `step(t, &q, &dq)` evaluates q_d and its derivatives, σ = ė + Λe, u_c = E r0 (7.6), the bounds
//! [|E| r̄]_i and [|E_d| r̄]_i, then the phase logic: reaching (k_i = [|E|r̄]_i + ε_i, (7.9)) until
//! every σ_i has crossed zero, then LPF1/LPF2 (exact zero-order-hold discretisation, runtime
//! `LowPass` blocks per joint) with Γ1 from (7.20) per sample. The output is ψ(u). A non-finite
//! input or result gives u = 0 and a fault flag, and leaves the state untouched.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::{RobotDesign, RobotLaw, Switching};
use crate::design::common::program::all_finite;
use crate::ir::Model;
use crate::program::{
    Bin, Call, ConstValue, Elem, Expr, Init, Len, LocalId, Program, ProgramBuilder, RegId, Stmt, Ty,
};
use crate::sym::{Arena, Id};

/// The per-sample expressions of the robot law, per joint: σ_i, u_c,i, the bound [|E| r̄]_i + β_d,i
/// of |η_i| and (gain-shaped only) [|E_d| r̄]_i + β_ḋ,i of |η̇_i|, in q, q̇ and t.
#[derive(Clone, Debug)]
pub struct StepExprs {
    /// σ = ė + Λe.
    pub sigma: Vec<Id>,
    /// u_c = E r0 (7.6).
    pub uc: Vec<Id>,
    /// [|E| r̄]_i + β_d,i (the disturbance torque's bound, 0 without one).
    pub eb: Vec<Id>,
    /// [|E_d| r̄]_i + β_ḋ,i (empty for the conventional law).
    pub edb: Vec<Id>,
}

/// Build [`StepExprs`] in `a`: q_d and its derivatives by differentiation in t, q̇_r, q̈_r, q⃛_r
/// substituted into E, E_d and u_c.
pub fn step_exprs(m: &Model, d: &RobotDesign, a: &mut Arena) -> Result<StepExprs, String> {
    let n = m.joints();
    let mut qd = Vec::new();
    for &r in m.reference_signals() {
        let d1 = a.diff(r, m.t).map_err(|e| e.to_string())?;
        let d2 = a.diff(d1, m.t).map_err(|e| e.to_string())?;
        let d3 = a.diff(d2, m.t).map_err(|e| e.to_string())?;
        qd.push([r, d1, d2, d3]);
    }
    let mut subst = Vec::new();
    let mut sigma = Vec::new();
    for k in 0..n {
        let lam = a.num(d.lambda[k]);
        let e = a.sub(m.q()[k].id, qd[k][0]);
        let de = a.sub(m.dq()[k].id, qd[k][1]);
        let le = a.mul(lam, e);
        let lde = a.mul(lam, de);
        let dqr = a.sub(qd[k][1], le);
        let ddqr = a.sub(qd[k][2], lde);
        let lam2 = a.num(d.lambda[k] * d.lambda[k]);
        let l2de = a.mul(lam2, de);
        let dddqr = a.add(qd[k][3], l2de);
        subst.push((d.qr_syms[0][k], dqr));
        subst.push((d.qr_syms[1][k], ddqr));
        subst.push((d.qr_syms[2][k], dddqr));
        sigma.push(a.add(de, le));
    }
    let gain_shaped = matches!(d.law, RobotLaw::GainShaped { .. });
    let mut x = StepExprs {
        sigma,
        uc: Vec::new(),
        eb: Vec::new(),
        edb: Vec::new(),
    };
    for i in 0..n {
        let uc = a.substitute(d.uc[i], &subst).map_err(|e| e.to_string())?;
        x.uc.push(uc);
        let mut eb = a.num(0.0);
        let mut edb = a.num(0.0);
        for (j, lp) in d.lumped.iter().enumerate() {
            if lp.bound <= 0.0 {
                continue;
            }
            let rb = a.num(lp.bound);
            let xe = a.substitute(d.e[i][j], &subst).map_err(|e| e.to_string())?;
            let ax = a.abs(xe);
            let t = a.mul(ax, rb);
            eb = a.add(eb, t);
            if gain_shaped {
                let xd = a
                    .substitute(d.ed[i][j], &subst)
                    .map_err(|e| e.to_string())?;
                let ax = a.abs(xd);
                let t = a.mul(ax, rb);
                edb = a.add(edb, t);
            }
        }
        // the disturbance torque's bounds add to the parametric ones (see `disturbance`)
        if let Some(w) = d.disturbance.get(i) {
            eb = a.add(eb, w.bound);
            if let Some(r) = w.rate {
                edb = a.add(edb, r);
            }
        }
        x.eb.push(eb);
        if gain_shaped {
            x.edb.push(edb);
        }
    }
    Ok(x)
}

fn array(ls: &[LocalId]) -> Expr {
    Expr::Array(ls.iter().map(|l| Expr::local(*l)).collect())
}

fn unpack(ls: &[LocalId]) -> Vec<Option<LocalId>> {
    ls.iter().map(|l| Some(*l)).collect()
}

/// The registers of the gain shaping: whether a sample ran, which σ_i reached zero, σ of the
/// previous sample, the filtered gains K and the LPF1 outputs u_v.
struct ShapingRegs {
    started: RegId,
    reached: RegId,
    prev: RegId,
    k: RegId,
    uv: RegId,
}

/// The robot controller's program; the expressions are built in `a` (the model's arena, which
/// the program's `Eval` ids then refer to).
pub fn robot_program(
    m: &Model,
    d: &RobotDesign,
    laws: &[(String, String)],
    a: &mut Arena,
) -> Result<Program, String> {
    let n = m.joints();
    let x = step_exprs(m, d, a)?;
    let gain_shaped = matches!(d.law, RobotLaw::GainShaped { .. });
    let mut b = ProgramBuilder::new(&m.name, m.sample_time);
    let doc = if gain_shaped {
        "gain-shaped MIMO sliding-mode control of an n-link robot, thesis (7.7)–(7.11)"
    } else {
        "conventional robot sliding-mode control, thesis (7.34)–(7.36)"
    };
    b.docs(
        &[],
        doc,
        laws.iter().map(|(k, v)| format!("- `{k} = {v}`")).collect(),
    );
    b.inputs(m.inputs.iter().map(|u| u.name.clone()).collect());
    let q: Vec<(String, Id)> = m.q().iter().map(|s| (s.name.clone(), s.id)).collect();
    let dq: Vec<(String, Id)> = m.dq().iter().map(|s| (s.name.clone(), s.id)).collect();
    b.arg(
        "q",
        &q,
        Some((
            "JOINTS",
            "Names of the joint positions q, in the order `step` takes them.",
        )),
    );
    b.arg("dq", &dq, None);
    b.bind_time(m.t);
    let arr = Ty::Array(Elem::Real, Len::Fixed(n));
    let sliding = b.bool_reg("sliding", false);
    // the memory of the gain shaping (7.9)–(7.11), only for that law: the conventional one
    // would carry fields nobody reads (a `dead_code` warning in a generated file)
    let shaped = gain_shaped.then(|| ShapingRegs {
        started: b.bool_reg("started", false),
        reached: b.reg(
            "reached",
            Ty::Array(Elem::Bool, Len::Fixed(n)),
            Init::Bools(vec![false; n]),
        ),
        prev: b.reg("prev_sigma", arr, Init::Reals(vec![0.0; n])),
        k: b.reg("k", arr, Init::Reals(vec![0.0; n])),
        uv: b.reg("uv", arr, Init::Reals(vec![0.0; n])),
    });
    let t_r = b.real_reg("t_r", 0.0);
    let sig = b.reals("__sigma", 1, n);
    let uc = b.reals("__uc", 1, n);
    let eb = b.reals("__eb", 1, n);
    let edb = if gain_shaped {
        b.reals("__edb", 1, n)
    } else {
        Vec::new()
    };
    let mut eval = Vec::new();
    for i in 0..n {
        eval.extend([(sig[i], x.sigma[i]), (uc[i], x.uc[i]), (eb[i], x.eb[i])]);
        if gain_shaped {
            eval.push((edb[i], x.edb[i]));
        }
    }
    let mut body = vec![Stmt::Eval(eval)];
    let kk = b.reals("__k", 1, n);
    let uv = b.reals("__uv", 1, n);
    let g1 = b.reals("__gamma1_", 1, n);
    let u = b.reals("__u", 1, n);
    let psat = b.reals("__psi", 1, n);
    let sliding_now = b.local("__sliding", Ty::Bool);
    let mut commit = Vec::new();
    match &d.law {
        RobotLaw::Classic(sw) => {
            for i in 0..n {
                body.push(Stmt::Let(
                    kk[i],
                    Expr::local(eb[i]).add(Expr::Real(d.eps[i])),
                ));
                body.push(Stmt::Let(g1[i], Expr::Real(0.0)));
                body.push(Stmt::Let(uv[i], Expr::Real(0.0)));
            }
            for i in 0..n {
                let s = Expr::local(sig[i]);
                let term = match sw {
                    Switching::Sign => Expr::call(Call::Sign, vec![s]),
                    Switching::Sat(phi) => s
                        .mul(Expr::Real(1.0 / phi[i]))
                        .bin(Bin::Max, Expr::Real(-1.0))
                        .bin(Bin::Min, Expr::Real(1.0)),
                };
                body.push(Stmt::Let(
                    u[i],
                    Expr::local(uc[i]).add(Expr::local(kk[i]).neg().mul(term)),
                ));
            }
            body.push(Stmt::Let(sliding_now, Expr::Bool(false)));
        }
        RobotLaw::GainShaped {
            t1,
            t2,
            gamma2,
            kg,
            alpha,
            rho,
        } => {
            let Some(ShapingRegs {
                started,
                reached,
                prev,
                k: kreg,
                uv: uvreg,
            }) = shaped
            else {
                return Err("the gain-shaped law without its registers".into());
            };
            let ts = m.sample_time;
            let lpf1: Vec<_> = (0..n)
                .map(|i| {
                    let a1 = (-ts / t1[i]).exp();
                    b.constant(
                        &format!("LPF1_{}", i + 1),
                        "",
                        ConstValue::LowPass { a: a1, b: 1.0 - a1 },
                    )
                })
                .collect();
            let lpf2: Vec<_> = (0..n)
                .map(|i| {
                    let a2 = (-ts / t2[i]).exp();
                    b.constant(
                        &format!("LPF2_{}", i + 1),
                        "",
                        ConstValue::LowPass {
                            a: a2,
                            b: (1.0 - a2) * gamma2[i] * kg[i],
                        },
                    )
                })
                .collect();
            let kprev = b.reals("__k_prev", 1, n);
            let uvprev = b.reals("__uv_prev", 1, n);
            let rprev = (0..n)
                .map(|i| b.local(&format!("__reached_prev{}", i + 1), Ty::Bool))
                .collect::<Vec<_>>();
            let rr = (0..n)
                .map(|i| b.local(&format!("__reached{}", i + 1), Ty::Bool))
                .collect::<Vec<_>>();
            let ps = b.reals("__prev", 1, n);
            let us = b.reals("__us", 1, n);
            let entering = b.local("__entering", Ty::Bool);
            body.push(Stmt::Unpack(unpack(&kprev), Expr::reg(kreg)));
            body.push(Stmt::Unpack(unpack(&uvprev), Expr::reg(uvreg)));
            body.push(Stmt::Unpack(unpack(&rprev), Expr::reg(reached)));
            body.push(Stmt::Unpack(unpack(&ps), Expr::reg(prev)));
            // a joint has reached its surface once σ_i changed sign (thesis §7.5: the scheme
            // stays conventional SMC until every σ_i has reached zero)
            for i in 0..n {
                body.push(Stmt::Let(
                    rr[i],
                    Expr::local(rprev[i]).or(Expr::reg(started).and(
                        Expr::local(sig[i])
                            .mul(Expr::local(ps[i]))
                            .bin(Bin::Le, Expr::Real(0.0)),
                    )),
                ));
            }
            body.push(Stmt::Let(
                entering,
                Expr::reg(sliding)
                    .not()
                    .and(Expr::all(rr.iter().map(|r| Expr::local(*r)))),
            ));
            for i in 0..n {
                body.push(Stmt::Let(
                    kk[i],
                    Expr::reg(sliding).select(
                        Expr::local(kprev[i]),
                        Expr::local(eb[i]).add(Expr::Real(d.eps[i])),
                    ),
                ));
            }
            for i in 0..n {
                body.push(Stmt::Let(
                    uv[i],
                    Expr::reg(sliding).select(Expr::local(uvprev[i]), Expr::Real(0.0)),
                ));
            }
            for i in 0..n {
                let s = || Expr::local(sig[i]);
                body.push(Stmt::Let(
                    us[i],
                    s().bin(Bin::Gt, Expr::Real(0.0)).select(
                        Expr::Real(-1.0),
                        s().bin(Bin::Lt, Expr::Real(0.0))
                            .select(Expr::Real(1.0), Expr::Real(0.0)),
                    ),
                ));
            }
            for i in 0..n {
                body.push(Stmt::Let(
                    g1[i],
                    Expr::Real(*alpha)
                        .mul(Expr::local(eb[i]))
                        .add(Expr::Real(t1[i]).mul(Expr::local(edb[i])))
                        .add(Expr::Real(rho[i])),
                ));
            }
            for i in 0..n {
                body.push(Stmt::Let(
                    u[i],
                    Expr::local(uc[i])
                        .add(Expr::local(kk[i]).mul(Expr::local(us[i])))
                        .add(Expr::local(uv[i])),
                ));
            }
            body.push(Stmt::Let(
                sliding_now,
                Expr::reg(sliding).or(Expr::local(entering)),
            ));
            commit.push(Stmt::If(
                Expr::local(entering),
                vec![Stmt::Set(t_r, Expr::time())],
                Vec::new(),
            ));
            commit.push(Stmt::Set(sliding, Expr::local(sliding_now)));
            commit.push(Stmt::Set(started, Expr::Bool(true)));
            commit.push(Stmt::Set(
                reached,
                Expr::Array(rr.iter().map(|r| Expr::local(*r)).collect()),
            ));
            commit.push(Stmt::Set(prev, array(&sig)));
            let next_k = Expr::Array(
                (0..n)
                    .map(|i| {
                        Expr::filter(
                            lpf2[i],
                            Expr::local(kk[i]),
                            Expr::local(sig[i]).un(crate::program::Un::Abs),
                        )
                    })
                    .collect(),
            );
            let next_uv = Expr::Array(
                (0..n)
                    .map(|i| {
                        Expr::filter(
                            lpf1[i],
                            Expr::local(uv[i]),
                            Expr::local(g1[i]).mul(Expr::local(us[i])),
                        )
                    })
                    .collect(),
            );
            commit.push(Stmt::If(
                Expr::local(sliding_now),
                vec![Stmt::Set(kreg, next_k), Stmt::Set(uvreg, next_uv)],
                vec![
                    Stmt::Set(kreg, array(&kk)),
                    Stmt::Set(uvreg, Expr::Array(vec![Expr::Real(0.0); n])),
                ],
            ));
        }
    }
    // ψ(u): the actuator limits of (7.1)
    for i in 0..n {
        let lim = m.robot_plant().saturation[i];
        let v = if lim.is_finite() {
            Expr::local(u[i])
                .bin(Bin::Max, Expr::Real(-lim))
                .bin(Bin::Min, Expr::Real(lim))
        } else {
            Expr::local(u[i])
        };
        body.push(Stmt::Let(psat[i], v));
    }
    // The unsaturated u: a NaN or ±∞ torque must be a fault, not clamped to a limit. What a
    // finite u implies needs no check of its own (each one costs instructions on the M4F):
    // - ψ(u) is a clamp to finite limits (or u itself), so it is finite;
    // - u = u_c + k·s + u_v with s ∈ [−1, 1] finite (sign, sat and the relay of (7.10) are
    //   comparisons or clamps, finite even at a NaN σ): a sum with an infinite or NaN term is
    //   never finite, and k·s is not finite for an infinite k (∞·0 is NaN), so k is finite.
    // σ (stored for the crossing test) and Γ1 (the LPF1 input) are not implied by u.
    let mut finite = u.clone();
    finite.extend(&sig);
    finite.extend(&g1);
    body.push(Stmt::FaultUnless(all_finite(&finite)));
    body.extend(commit);
    b.task("control", 1, body);
    b.output(
        "u",
        "ψ(u): the joint torques after the actuator limits.",
        arr,
        array(&psat),
    )
    .output("sigma", "σ = ė + Λe.", arr, array(&sig))
    .output(
        "k",
        "The switching gains K(t) applied this sample.",
        arr,
        array(&kk),
    )
    .output(
        "uv",
        "The LPF1 output u_v applied this sample.",
        arr,
        array(&uv),
    )
    .output(
        "gamma1",
        "Γ1 of (7.20) this sample (zero for the conventional law).",
        arr,
        array(&g1),
    )
    .output(
        "sliding",
        "Whether the sliding phase (t > t_r) is active.",
        Ty::Bool,
        Expr::local(sliding_now),
    );
    b.accessor_option(
        "reaching_time",
        "The reaching time t_r, once the sliding phase started.",
        Expr::reg(t_r),
        Expr::reg(sliding),
    );
    b.constant("N", "Joints.", ConstValue::Usize(n));
    b.constant("TS", "Sample time.", ConstValue::F64(m.sample_time));
    b.constant(
        "PARAM_NAMES",
        "The physical parameters in declaration order.",
        ConstValue::Strs(m.params.iter().map(|p| p.sym.name.clone()).collect()),
    );
    b.constant(
        "PARAMS_NOMINAL",
        "Their nominal values.",
        ConstValue::F64s(m.params.iter().map(|p| p.nominal).collect()),
    );
    b.constant(
        "LAMBDA_MAX_BOUND",
        "Upper bound of λ_max(M) over the domain (7.17).",
        ConstValue::F64(d.lambda_max),
    );
    b.constant(
        "EPS_MIN",
        "ε_min of (7.18).",
        ConstValue::F64(d.eps.iter().copied().fold(f64::INFINITY, f64::min)),
    );
    b.finish().map_err(|e| e.to_string())
}

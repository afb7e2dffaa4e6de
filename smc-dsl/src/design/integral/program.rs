//! The controller program of integral sliding-mode control (chapter 4): the integral surface
//! (4.4) with its integrator state, κ (4.10), the per-sample gain β (4.5) and the unit vector or
//! its saturation.
//!
//! Discretisation of (4.4): σ_k = H e_k − H e_0 − z_k with z_{k+1} = z_k + T_s·H(f + Bκ)(e_k),
//! the left rectangle rule (forward Euler). The controller knows only e_k at sample k and holds
//! u_k over the interval (ZOH), so the integrand at e_k is what it can use without predicting
//! e_{k+1}; σ_0 = 0 exactly, and the O(T_s) drift per step is a bounded perturbation of σ̇ that
//! the switching term absorbs (α > 0 covers it when β's margin does). A non-finite integrand
//! (states far outside the domain) leaves z as it was, so one bad sample does not latch every
//! later sample into a fault.
//!
//! m > 1 inputs: u_s = −β·ν/‖ν‖ with ν = (HB)ᵀσ (the runtime's `vector::unit`, 0 at ν = 0 and
//! overflow-safe), scaled by min(1, ‖σ‖/φ) with a boundary layer φ; for m = 1 this is
//! −β·sign(HB)·sat(σ/φ).

use super::{IntegralDesign, SurfaceForm};
use crate::design::common::program::{all_finite, standard_outputs, ModelProgram};
use crate::ir::Model;
use crate::program::{Bin, Call, Elem, Expr, Init, Len, LocalId, Program, Stmt, Ty};

/// `if x > 0 { 1 } else if x < 0 { −1 } else { 0 }`.
fn sign_of(x: Expr) -> Expr {
    x.clone().bin(Bin::Gt, Expr::Real(0.0)).select(
        Expr::Real(1.0),
        x.bin(Bin::Lt, Expr::Real(0.0))
            .select(Expr::Real(-1.0), Expr::Real(0.0)),
    )
}

/// The program of an integral (or linear-surface) design.
pub fn integral_program(
    m: &Model,
    d: &IntegralDesign,
    laws: &[(String, String)],
) -> Result<Program, String> {
    let doc = match (d.form, d.kappa.len() > 1) {
        (SurfaceForm::Integral, false) => {
            "integral sliding-mode control, thesis (4.4), (4.5), (4.10)"
        }
        (SurfaceForm::Linear, false) => {
            "conventional linear surface σ = He with κ = −(HB)⁻¹Hf (§4.4 baseline)"
        }
        (SurfaceForm::Integral, true) => {
            "multi-input integral sliding-mode control, thesis (4.4), (4.5), (4.10)"
        }
        (SurfaceForm::Linear, true) => {
            "multi-input conventional linear surface σ = He with κ = −(HB)⁻¹Hf, §4.4 baseline"
        }
    };
    let mut mp = ModelProgram::new(m, doc, laws);
    if d.kappa.len() == 1 {
        single(m, d, &mut mp)?;
    } else {
        multi(m, d, &mut mp)?;
    }
    mp.b.finish().map_err(|e| e.to_string())
}

fn u_c_doc(d: &IntegralDesign) -> &'static str {
    match (d.form, d.kappa.len() > 1) {
        (SurfaceForm::Integral, false) => "Nominal control κ = −(1/r)BᵀPe of (4.10).",
        (SurfaceForm::Linear, false) => "Nominal control κ = −(HB)⁻¹Hf of the linear surface.",
        (_, true) => "Nominal control κ (4.10) (or −(HB)⁻¹Hf for the linear surface).",
    }
}

fn single(m: &Model, d: &IntegralDesign, mp: &mut ModelProgram) -> Result<(), String> {
    let integral = d.form == SurfaceForm::Integral;
    let (prologue, epilogue) = (mp.prologue(), mp.epilogue());
    let b = &mut mp.b;
    let regs = integral.then(|| {
        (
            b.bool_reg("started", false),
            b.real_reg("s0", 0.0),
            b.real_reg("z", 0.0),
        )
    });
    let (sigma, u_c, hb, beta) = (
        b.real("sigma"),
        b.real("u_c"),
        b.real("__hb"),
        b.real("__beta"),
    );
    let (s_lin, drift) = (b.real("__s_lin"), b.real("__drift"));
    let (unit, u_s, u) = (b.real("__unit"), b.real("u_s"), b.real("__u"));
    let mut body = prologue;
    match regs {
        Some((started, s0, z)) => {
            body.push(Stmt::Eval(vec![
                (s_lin, d.s_lin[0]),
                (drift, d.drift[0]),
                (u_c, d.kappa[0]),
                (hb, d.hb[0]),
                (beta, d.beta),
            ]));
            // σ(0) = 0: remember H e(0) at the first sample (4.4)
            body.push(Stmt::If(
                Expr::reg(started).not(),
                vec![
                    Stmt::Set(started, Expr::Bool(true)),
                    Stmt::Set(s0, Expr::local(s_lin)),
                ],
                Vec::new(),
            ));
            body.push(Stmt::Let(
                sigma,
                Expr::local(s_lin).sub(Expr::reg(s0)).sub(Expr::reg(z)),
            ));
        }
        None => body.push(Stmt::Eval(vec![
            (sigma, d.s_lin[0]),
            (u_c, d.kappa[0]),
            (hb, d.hb[0]),
            (beta, d.beta),
        ])),
    }
    // u_s = −β·ν/|ν| with ν = (HB)ᵀσ (m = 1), 0 at σ = 0; or −β·sign(HB)·sat(σ/φ)
    match d.phi {
        None => {
            let nu = b.real("__nu");
            body.push(Stmt::Let(nu, Expr::local(hb).mul(Expr::local(sigma))));
            body.push(Stmt::Let(unit, sign_of(Expr::local(nu))));
        }
        Some(phi) => {
            let (q, qs, sg) = (b.real("__q"), b.real("__qs"), b.real("__sg"));
            body.push(Stmt::Let(q, Expr::local(sigma).mul(Expr::Real(1.0 / phi))));
            let qe = || Expr::local(q);
            body.push(Stmt::Let(
                qs,
                qe().bin(Bin::Gt, Expr::Real(1.0)).select(
                    Expr::Real(1.0),
                    qe().bin(Bin::Lt, Expr::Real(-1.0))
                        .select(Expr::Real(-1.0), qe()),
                ),
            ));
            body.push(Stmt::Let(sg, sign_of(Expr::local(hb))));
            body.push(Stmt::Let(unit, Expr::local(sg).mul(Expr::local(qs))));
        }
    }
    body.push(Stmt::Let(
        u_s,
        Expr::local(beta).neg().mul(Expr::local(unit)),
    ));
    body.push(Stmt::Let(u, Expr::local(u_c).add(Expr::local(u_s))));
    body.push(Stmt::FaultUnless(all_finite(&[u, sigma, u_c])));
    if let Some((_, _, z)) = regs {
        let zn = b.real("__zn");
        body.push(Stmt::Let(
            zn,
            Expr::reg(z).add(Expr::Real(m.sample_time).mul(Expr::local(drift))),
        ));
        body.push(Stmt::If(
            Expr::local(zn).is_finite(),
            vec![Stmt::Set(z, Expr::local(zn))],
            Vec::new(),
        ));
        b.accessor(
            "integral_state",
            "The integrator state z = ∫H(f + Bκ) of (4.4).",
            Ty::Real,
            Expr::reg(z),
        );
    }
    body.extend(epilogue);
    b.task("control", 1, body);
    standard_outputs(b, u, sigma, u_c, u_s, u_c_doc(d));
    b.output(
        "beta",
        "The gain β(e, t) of (4.5) at this sample.",
        Ty::Real,
        Expr::local(beta),
    );
    Ok(())
}

fn array(ls: &[LocalId]) -> Expr {
    Expr::Array(ls.iter().map(|l| Expr::local(*l)).collect())
}

fn multi(m: &Model, d: &IntegralDesign, mp: &mut ModelProgram) -> Result<(), String> {
    let mi = d.kappa.len();
    if d.s_lin.len() != mi || d.drift.len() != mi || d.hb.len() != mi * mi {
        return Err(format!(
            "an `integral` design with {mi} inputs and {} surface rows",
            d.s_lin.len()
        ));
    }
    let integral = d.form == SurfaceForm::Integral;
    let (prologue, epilogue) = (mp.prologue(), mp.epilogue());
    let b = &mut mp.b;
    let arr = Ty::Array(Elem::Real, Len::Fixed(mi));
    let regs = integral.then(|| {
        (
            b.bool_reg("started", false),
            b.reg("s0", arr, Init::Reals(vec![0.0; mi])),
            b.reg("z", arr, Init::Reals(vec![0.0; mi])),
        )
    });
    let s_lin = b.reals("__s_lin_", 0, mi);
    let drift = if integral {
        b.reals("__drift_", 0, mi)
    } else {
        Vec::new()
    };
    let u_c = b.reals("__u_c_", 0, mi);
    let sigma = b.reals("__sigma_", 0, mi);
    let nu = b.reals("__nu_", 0, mi);
    let a = b.reals("__a_", 0, mi);
    let u_s = b.reals("__u_s_", 0, mi);
    let u = b.reals("__u_", 0, mi);
    let beta = b.real("__beta");
    let mut eval = Vec::new();
    for k in 0..mi {
        eval.push((s_lin[k], d.s_lin[k]));
        if integral {
            eval.push((drift[k], d.drift[k]));
        }
        eval.push((u_c[k], d.kappa[k]));
    }
    // a constant HB (constant B) is folded into ν below; only state-dependent entries are computed
    let mut hb_terms = vec![vec![None; mi]; mi];
    for (r, row) in hb_terms.iter_mut().enumerate() {
        for (c, slot) in row.iter_mut().enumerate() {
            let e = d.hb[r * mi + c];
            *slot = Some(match m.arena.as_const(e) {
                Some(v) => Err(v),
                None => {
                    let l = b.real(&format!("__hb_{r}_{c}"));
                    eval.push((l, e));
                    Ok(l)
                }
            });
        }
    }
    eval.push((beta, d.beta));
    let mut body = prologue;
    body.push(Stmt::Eval(eval));
    match regs {
        Some((started, s0, z)) => {
            let s0l = b.reals("__s0_", 0, mi);
            let zl = b.reals("__z_", 0, mi);
            // σ(0) = 0: remember H e(0) at the first sample (4.4)
            body.push(Stmt::If(
                Expr::reg(started).not(),
                vec![
                    Stmt::Set(started, Expr::Bool(true)),
                    Stmt::Set(s0, array(&s_lin)),
                ],
                Vec::new(),
            ));
            body.push(Stmt::Unpack(
                s0l.iter().map(|l| Some(*l)).collect(),
                Expr::reg(s0),
            ));
            body.push(Stmt::Unpack(
                zl.iter().map(|l| Some(*l)).collect(),
                Expr::reg(z),
            ));
            for k in 0..mi {
                body.push(Stmt::Let(
                    sigma[k],
                    Expr::local(s_lin[k])
                        .sub(Expr::local(s0l[k]))
                        .sub(Expr::local(zl[k])),
                ));
            }
            let zn = b.reals("__zn_", 0, mi);
            let mut post = Vec::new();
            for k in 0..mi {
                post.push(Stmt::Let(
                    zn[k],
                    Expr::local(zl[k]).add(Expr::Real(m.sample_time).mul(Expr::local(drift[k]))),
                ));
            }
            post.push(Stmt::If(
                all_finite(&zn),
                vec![Stmt::Set(z, array(&zn))],
                Vec::new(),
            ));
            b.accessor(
                "integral_state",
                "The integrator states z = ∫H(f + Bκ) of (4.4), one per input.",
                arr,
                Expr::reg(z),
            );
            law(
                b, &mut body, mi, &sigma, &nu, &a, &u_s, &u, &u_c, beta, &hb_terms, d.phi,
            );
            body.extend(post);
        }
        None => {
            for k in 0..mi {
                body.push(Stmt::Let(sigma[k], Expr::local(s_lin[k])));
            }
            law(
                b, &mut body, mi, &sigma, &nu, &a, &u_s, &u, &u_c, beta, &hb_terms, d.phi,
            );
        }
    }
    body.extend(epilogue);
    b.task("control", 1, body);
    b.output(
        "u",
        "Control inputs u, in the order of `INPUTS`.",
        arr,
        array(&u),
    )
    .output(
        "sigma",
        "Sliding variables σ (one per input).",
        arr,
        array(&sigma),
    )
    .output("u_c", u_c_doc(d), arr, array(&u_c))
    .output("u_s", "Switching control u_s (4.5).", arr, array(&u_s))
    .output(
        "beta",
        "The gain β(e, t) of (4.5) at this sample.",
        Ty::Real,
        Expr::local(beta),
    );
    Ok(())
}

/// ν = (HB)ᵀσ, the unit vector, u_s and u, the fault test.
#[allow(clippy::too_many_arguments)]
fn law(
    b: &mut crate::program::ProgramBuilder,
    body: &mut Vec<Stmt>,
    mi: usize,
    sigma: &[LocalId],
    nu: &[LocalId],
    a: &[LocalId],
    u_s: &[LocalId],
    u: &[LocalId],
    u_c: &[LocalId],
    beta: LocalId,
    hb: &[Vec<Option<Result<LocalId, f64>>>],
    phi: Option<f64>,
) {
    // ν_c = Σ_r HB_rc σ_r
    for c in 0..mi {
        let terms: Vec<Expr> = (0..mi)
            .filter_map(|r| match hb[r][c] {
                Some(Err(0.0)) | None => None,
                Some(Err(1.0)) => Some(Expr::local(sigma[r])),
                Some(Err(v)) => Some(Expr::Real(v).mul(Expr::local(sigma[r]))),
                Some(Ok(l)) => Some(Expr::local(l).mul(Expr::local(sigma[r]))),
            })
            .collect();
        let v = terms
            .into_iter()
            .reduce(Expr::add)
            .unwrap_or(Expr::Real(0.0));
        body.push(Stmt::Let(nu[c], v));
    }
    body.push(Stmt::Unpack(
        a.iter().map(|l| Some(*l)).collect(),
        Expr::call(Call::Unit, vec![array(nu)]),
    ));
    let scale = phi.map(|phi| {
        let sn = b.real("__sn");
        let scale = b.real("__scale");
        body.push(Stmt::Let(
            sn,
            Expr::call(Call::Norm, vec![array(sigma)]).mul(Expr::Real(1.0 / phi)),
        ));
        body.push(Stmt::Let(
            scale,
            Expr::local(sn)
                .bin(Bin::Lt, Expr::Real(1.0))
                .select(Expr::local(sn), Expr::Real(1.0)),
        ));
        scale
    });
    for k in 0..mi {
        let dir = match scale {
            Some(s) => Expr::local(a[k]).mul(Expr::local(s)),
            None => Expr::local(a[k]),
        };
        body.push(Stmt::Let(u_s[k], Expr::local(beta).neg().mul(dir)));
    }
    for k in 0..mi {
        body.push(Stmt::Let(
            u[k],
            Expr::local(u_c[k]).add(Expr::local(u_s[k])),
        ));
    }
    let mut finite = Vec::new();
    for k in 0..mi {
        finite.extend([u[k], sigma[k], u_c[k]]);
    }
    body.push(Stmt::FaultUnless(all_finite(&finite)));
}

//! Integral sliding-mode control (thesis chapter 4, (4.1)–(4.15)).
//!
//! The plant is declared componentwise in error coordinates (the states are `e`, as in §4.4) with
//! uncertainty symbols whose roles the scheme names: `input_uncertainty` is ΔB (it must enter as
//! B·ΔB·u), `matched` is η_m (it must enter as B·η_m), every other uncertainty is a component of
//! w in η_u = E(e)w (§4.3). The toolkit extracts f(e) = ė|_{u=0, uncertainties=0}, B(e) = ∂ė/∂u and
//! E(e) = ∂ė/∂w symbolically and checks each structural claim.
//!
//! f may be nonlinear with f(0, t) = 0 and may depend on t (Remark 4.4's F(e, t)e; (4.15) is then
//! certified at the vertices of the Jacobian's interval hull over the domain × the time range, see
//! [`nonlinear`]); B may depend on the states (the LMI then uses a Loewner lower
//! bound of B(e)B(e)ᵀ, see `b_state`). ΔB is δ·I for one named δ, or a full ΔB(e, δ) for a list of terms
//! (see `delta_b`).
//!
//! Design: N = (I − B(HB)⁻¹H)E, a sound constant Loewner bound W̄ ⪰ N(e)N(e)ᵀ over the domain
//! (subdivided interval enclosure, see [`upper_bound`](crate::design::common::loewner::upper_bound)), P from the Riccati LMI (4.15) with W̄, checked
//! in the original coordinates; κ = −(1/r)BᵀPe (4.10); the per-sample gain β (4.5). The
//! conventional linear surface σ = He with κ = −(HB)⁻¹Hf (§4.4's baseline) is `surface: linear`.
//!
//! m ≥ 1 inputs: H is m×n, HB m×m (see [`hb`] for its inverse and the gain of β)
//! and the unit vector is u_s = −β(HB)ᵀσ/‖(HB)ᵀσ‖ (4.5); with m = 1 it is −β·sign(HB·σ). With a
//! boundary layer φ the magnitude is scaled by min(1, ‖σ‖/φ), which for m = 1 is
//! −β·sign(HB)·sat(σ/φ). ΔB = δ·I_m for one scalar `input_uncertainty` δ (‖ΔB‖ = |δ|); η_m has one
//! named component per input (`matched: [eta1, eta2]`).

mod b_state;
pub mod bounds;
mod delta_b;
pub mod hb;
mod lmi;
pub mod nonlinear;
pub mod options;
mod plant;
mod program;
mod roles;
mod structure;

use super::checks::{Check, CheckKind, Derived, DesignReport};
use super::common::bounds::eval_over_domain;
use crate::design::scheme::{Design, Designed, PlantForm, Scheme};
use crate::diag::Diagnostics;
use crate::ir::Model;
use crate::sym::Id;
use lmi::{design_lmi, LmiInput};
use nalgebra::DMatrix;
use plant::{plant_parts, PlantParts};
use roles::{bound_of, err};

pub use options::IntegralOptions;

/// Which sliding surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceForm {
    /// σ = He − He(0) − ∫H(f + Bκ) (4.4), κ = −(1/r)BᵀPe (4.10).
    Integral,
    /// σ = He, κ = −(HB)⁻¹Hf: the conventional baseline of §4.4.
    Linear,
}

/// The designed controller.
#[derive(Clone, Debug)]
pub struct IntegralDesign {
    /// Surface form.
    pub form: SurfaceForm,
    /// He (m entries).
    pub s_lin: Vec<Id>,
    /// H(f + Bκ): the integrand of (4.4) (m entries).
    pub drift: Vec<Id>,
    /// κ(e) (m entries).
    pub kappa: Vec<Id>,
    /// HB(e), row-major m×m.
    pub hb: Vec<Id>,
    /// β(e, t) of (4.5).
    pub beta: Id,
    /// β_b(e) ≥ ‖ΔB‖ (Assumption 4.1), the one inside β.
    pub beta_b: Id,
    /// Boundary layer φ of the saturation (None: the unit vector itself).
    pub phi: Option<f64>,
    /// P (integral form).
    pub p: Option<DMatrix<f64>>,
    /// Time spent in the LMI solver (s), for the expansion-time report.
    pub solver_seconds: f64,
}

/// Integral sliding-mode control (chapter 4).
pub struct Integral;

impl Scheme for Integral {
    type Options = IntegralOptions;
    fn name(&self) -> &'static str {
        "integral"
    }
    fn form(&self) -> PlantForm {
        PlantForm::StateSpace
    }
    fn parse(
        &self,
        o: &super::options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<IntegralOptions> {
        options::parse(o, m, diags)
    }
    fn design(
        &self,
        m: &mut Model,
        opts: IntegralOptions,
        diags: &mut Diagnostics,
    ) -> Option<Designed> {
        design_integral(m, opts, diags)
    }
}

/// Design `scheme: integral { r, rho, gamma3?, alpha, matched?, input_uncertainty?,
/// boundary_layer?, surface: integral | linear }` with `surface: sigma = h1*e1 + … ` giving H.
pub fn design_integral(
    m: &mut Model,
    opts: IntegralOptions,
    diags: &mut Diagnostics,
) -> Option<Designed> {
    let scheme_span = m.scheme.span;
    let IntegralOptions {
        form,
        r,
        rho,
        q,
        alpha,
        phi,
        matched,
        input_unc,
        h: h_opt,
        want,
        spans,
    } = opts;
    let full_db = input_unc.as_ref().is_some_and(|r| r.2);
    let mi = m.inputs.len();
    if mi == 0 {
        return err(
            diags,
            m.span,
            "scheme `integral` needs an input: `input: u` or `inputs: [u1, u2]`",
        );
    }
    if m.reference.is_some() {
        return err(diags, m.span, "scheme `integral` works in error coordinates as (4.1): declare the plant in the errors (the states are e) and leave out `reference`");
    }
    let n = m.states.len();
    let xs: Vec<Id> = m.states.iter().map(|s| s.id).collect();
    // H: from `H: [...]` or the linear surface σ = Σ h_i e_i
    let h: Vec<f64> = match h_opt {
        Some(h) => h,
        None if mi > 1 => {
            return err(
                diags,
                scheme_span,
                format!("with {mi} inputs H is {mi}×{n}: give it as `H: [[h11, …, h1{n}], …]` (one row per input)"),
            )
        }
        None => {
            let Some(sf) = m.surface.clone() else {
                return err(
                    diags,
                    scheme_span,
                    "scheme `integral` needs H: `surface: sigma = e1 + 2*e2` or `H: [1, 2]`",
                );
            };
            let mut h = Vec::new();
            for e in m.errors.clone() {
                let d = m.arena.diff(sf.in_errors, e.id).ok()?;
                match m.arena.as_const(d) {
                    Some(c) => h.push(c),
                    None => {
                        return err(
                            diags,
                            sf.span,
                            "the surface must be linear σ = He with constant H (4.4)",
                        )
                    }
                }
            }
            h
        }
    };
    if h.len() != mi * n {
        return err(
            diags,
            spans.h,
            format!(
                "H has {} entries; with {n} states and {mi} input(s) it is {mi}×{n} ({} entries, one row per input)",
                h.len(),
                mi * n
            ),
        );
    }
    let PlantParts {
        zero,
        plant,
        f,
        b,
        db_idx,
        eta_idx,
        w_idx,
        e_cols,
        mut checks,
    } = plant_parts(m, input_unc, matched, diags)?;
    let ps = m.plant_span;
    // HB: a scalar for m = 1 (kept as the thesis writes it), an m×m matrix otherwise
    let (hb_vec, hb_mimo, hb_mig) = if mi == 1 {
        let a = &mut m.arena;
        let mut hb = zero;
        for (hi, bi) in h.iter().zip(&b) {
            let hc = a.num(*hi);
            let t = a.mul(hc, bi[0]);
            hb = a.add(hb, t);
        }
        let (hb_mig, hb_kind) = match m.arena.as_const(hb) {
            Some(c) => (c.abs(), CheckKind::Exact),
            None => match eval_over_domain(m, hb) {
                Ok(iv) => (iv.mig(), CheckKind::Interval),
                Err(msg) => return err(diags, ps, msg),
            },
        };
        checks.push(
            Check::greater(hb_mig, 0.0)
                .id("hb.invertible")
                .remedy(hb::HB_REMEDY)
                .reference("(4.4)/(4.5): HB uniformly invertible")
                .statement("min |HB| over the domain > 0")
                .kind(hb_kind)
                .hard()
                .span(scheme_span),
        );
        (vec![hb], None, hb_mig)
    } else {
        match hb::hb_parts(m, &h, &b, mi, scheme_span) {
            Ok(parts) => {
                checks.push(parts.check.clone());
                (parts.hb.clone(), Some(parts.clone()), parts.margin)
            }
            Err(msg) => return err(diags, spans.h, msg),
        }
    };
    // bounds β_b, β_m, β_u
    let mut delta_b_law = None;
    let beta_b = match db_idx.as_slice() {
        [] => zero,
        [i] if !full_db => bound_of(m, *i, diags)?,
        idx => {
            let bounds: Vec<Id> = idx
                .iter()
                .map(|&i| bound_of(m, i, diags))
                .collect::<Option<_>>()?;
            let sp = spans.input_uncertainty;
            match delta_b::full_delta_b(m, &plant, &b, idx, &bounds, sp) {
                Ok(db) => {
                    checks.push(db.check);
                    delta_b_law = Some(show_list(m, &db.entries));
                    db.beta_b
                }
                Err(msg) => return err(diags, sp, msg),
            }
        }
    };
    // ‖η_m‖ ≤ √Σ β_{m,k}²
    let beta_m = match eta_idx.as_slice() {
        [] => zero,
        [i] => bound_of(m, *i, diags)?,
        idx => {
            let mut s2 = zero;
            for &i in idx {
                let bk = bound_of(m, i, diags)?;
                let sq = m.arena.mul(bk, bk);
                s2 = m.arena.add(s2, sq);
            }
            m.arena.sqrt(s2)
        }
    };
    let mut wbar2 = zero;
    for &j in &w_idx {
        let bj = bound_of(m, j, diags)?;
        let sq = m.arena.mul(bj, bj);
        wbar2 = m.arena.add(wbar2, sq);
    }
    let a = &mut m.arena;
    let mut e_f2 = zero;
    for col in &e_cols {
        for &c in col {
            let sq = a.mul(c, c);
            e_f2 = a.add(e_f2, sq);
        }
    }
    // ‖E‖_F² is often a sum of sin² + cos² pairs (§4.4: exactly 2): simplified once here, so
    // the generated β does not evaluate four trigonometric functions per sample for a constant.
    let e_f2 = a.simplify(e_f2).map(|r| r.0).unwrap_or(e_f2);
    let prod = a.mul(e_f2, wbar2);
    // β_u = ‖E‖_F·‖w̄‖ ≥ ‖E w‖
    let beta_u = a.sqrt(prod);
    let bb_hi = match m.arena.as_const(beta_b) {
        Some(c) => (c, CheckKind::Exact),
        None => match eval_over_domain(m, beta_b) {
            Ok(iv) => (iv.hi, CheckKind::Interval),
            Err(msg) => return err(diags, ps, msg),
        },
    };
    if full_db && bb_hi.0 >= 1.0 {
        return err(
            diags,
            spans.input_uncertainty,
            format!(
                "Assumption 4.1 needs ‖ΔB‖ ≤ β_b < 1, but β_b = {} (the Frobenius norm of ΔB's entrywise bounds) reaches {} over the domain: lower the declared bounds of the terms or shrink the domain",
                m.arena.display(beta_b),
                bb_hi.0
            ),
        );
    }
    checks.push(
        Check::greater(1.0, bb_hi.0)
            .id("assumption4.1.beta_b")
            .reference("Assumption 4.1: ‖ΔB‖ ≤ β_b < 1")
            .statement("1 > max β_b")
            .kind(bb_hi.1)
            .hard()
            .span(scheme_span),
    );
    // κ, P
    let mut derived: Vec<Derived> = Vec::new();
    let mut p_out = None;
    let mut solver_seconds = 0.0;
    let a = &mut m.arena;
    let kappa = match form {
        SurfaceForm::Linear if mi == 1 => {
            // κ = −(HB)⁻¹ H f
            let mut hf = zero;
            for (hi, &fi) in h.iter().zip(&f) {
                let hc = a.num(*hi);
                let t = a.mul(hc, fi);
                hf = a.add(hf, t);
            }
            let q = a.div(hf, hb_vec[0]);
            vec![a.neg(q)]
        }
        SurfaceForm::Linear => {
            // κ = −(HB)⁻¹ H f, m entries
            let hf: Vec<Id> = (0..mi)
                .map(|r| {
                    let mut s = zero;
                    for (i, &fi) in f.iter().enumerate() {
                        let hc = h[r * n + i];
                        if hc != 0.0 {
                            let hn = a.num(hc);
                            let t = a.mul(hn, fi);
                            s = a.add(s, t);
                        }
                    }
                    s
                })
                .collect();
            let inv = hb_mimo.as_ref().map(|p| p.inv.clone()).unwrap_or_default();
            hb::inv_times(a, &inv, &hf)
                .into_iter()
                .map(|q| a.neg(q))
                .collect()
        }
        SurfaceForm::Integral => {
            let (kappa, p) = design_lmi(
                m,
                &LmiInput {
                    f: &f,
                    b: &b,
                    e_cols: &e_cols,
                    h: &h,
                    hb_vec: &hb_vec,
                    hb_inv: hb_mimo.as_ref().map(|p| p.inv.as_slice()),
                    xs: &xs,
                    zero,
                    r,
                    rho,
                    q,
                    beta_u,
                    want,
                    ps,
                    scheme_span,
                    h_span: spans.h,
                    rho_span: spans.rho,
                },
                diags,
                &mut checks,
                &mut derived,
                &mut solver_seconds,
            )?;
            p_out = Some(p);
            kappa
        }
    };
    // drift H(f + Bκ), s_lin = He
    let a = &mut m.arena;
    let (mut drift, mut s_lin) = (Vec::with_capacity(mi), Vec::with_capacity(mi));
    for row in 0..mi {
        let mut dr = zero;
        let mut sl = zero;
        for i in 0..n {
            let hc = a.num(h[row * n + i]);
            let mut fi = f[i];
            for (&bik, &kk) in b[i].iter().zip(&kappa) {
                let bk = a.mul(bik, kk);
                fi = a.add(fi, bk);
            }
            let t = a.mul(hc, fi);
            dr = a.add(dr, t);
            let t = a.mul(hc, xs[i]);
            sl = a.add(sl, t);
        }
        drift.push(dr);
        s_lin.push(sl);
    }
    // β = (β_b‖κ‖ + β_m + ‖(HB)⁻¹H‖·β_u + α)/(1 − β_b); for m = 1 ‖(HB)⁻¹H‖ = ‖H‖/|HB|
    let (hgain, knorm) = match &hb_mimo {
        None => {
            let hn = h.iter().map(|v| v * v).sum::<f64>().sqrt();
            let hnc = a.num(hn);
            let ahb = a.abs(hb_vec[0]);
            (a.div(hnc, ahb), a.abs(kappa[0]))
        }
        Some(parts) => {
            let mut k2 = zero;
            for &k in &kappa {
                let sq = a.mul(k, k);
                k2 = a.add(k2, sq);
            }
            (parts.gain, a.sqrt(k2))
        }
    };
    let t1 = a.mul(beta_b, knorm);
    let t3 = a.mul(hgain, beta_u);
    let al = a.num(alpha);
    let s = a.add(t1, beta_m);
    let s = a.add(s, t3);
    let s = a.add(s, al);
    let one = a.num(1.0);
    let den = a.sub(one, beta_b);
    let beta = a.div(s, den);
    derived.push(Derived {
        name: "hb_min".into(),
        value: hb_mig,
        reference: if mi == 1 {
            "min |HB| over the domain".into()
        } else if hb_mimo.as_ref().is_some_and(|p| p.constant.is_some()) {
            "σ_min(HB) (HB constant)".into()
        } else {
            "min |det HB(e)| over the domain (interval)".into()
        },
    });
    if let Some(parts) = &hb_mimo {
        if let Some(g) = m.arena.as_const(parts.gain) {
            derived.push(Derived {
                name: "hb_inv_h_norm".into(),
                value: g,
                reference: "‖(HB)⁻¹H‖ (spectral, padded) in β of (4.5)".into(),
            });
        }
    }
    let show = show_list;
    let sigma_law = match form {
        SurfaceForm::Integral => format!("H e - H e(0) - integral of {}", show(m, &drift)),
        SurfaceForm::Linear => show(m, &s_lin),
    };
    let sw = match (phi, mi) {
        (Some(p), 1) => format!("sat(sigma/{p})"),
        (None, 1) => "sign(HB*sigma)".to_string(),
        (Some(p), _) => format!("(HB)^T sigma/|(HB)^T sigma| * min(1, |sigma|/{p})"),
        (None, _) => "(HB)^T sigma/|(HB)^T sigma|".to_string(),
    };
    let mut laws = vec![
        ("sigma".to_string(), sigma_law),
        ("kappa".to_string(), show(m, &kappa)),
        ("HB".to_string(), show(m, &hb_vec)),
        ("beta".to_string(), m.arena.display(beta).to_string()),
        ("u".to_string(), format!("kappa - beta*{sw}")),
    ];
    if let Some(db) = delta_b_law {
        laws.push(("Delta_B".to_string(), db));
        laws.push(("beta_b".to_string(), m.arena.display(beta_b).to_string()));
    }
    let report = DesignReport {
        name: m.name.clone(),
        chapter: 4,
        scheme: match form {
            SurfaceForm::Integral => "integral".into(),
            SurfaceForm::Linear => "integral/linear_surface".into(),
        },
        checks,
        derived,
        laws,
    };
    let d = IntegralDesign {
        form,
        s_lin,
        drift,
        kappa,
        hb: hb_vec,
        beta,
        beta_b,
        phi,
        p: p_out,
        solver_seconds,
    };
    let program = match program::integral_program(m, &d, &report.laws) {
        Ok(p) => p,
        Err(e) => {
            diags.error(m.scheme.span, e);
            return None;
        }
    };
    Some(Designed {
        report,
        program,
        detail: Design::Integral(d),
    })
}
/// One expression, or a list `[a, b, …]`, as the report prints laws.
fn show_list(m: &Model, v: &[Id]) -> String {
    if v.len() == 1 {
        m.arena.display(v[0]).to_string()
    } else {
        format!(
            "[{}]",
            v.iter()
                .map(|&x| m.arena.display(x).to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

#[cfg(test)]
mod tests;

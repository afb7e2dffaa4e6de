//! Nonlinear H∞ sliding surface for cascaded systems (thesis chapter 3, (3.8)–(3.17), (3.34)).
//!
//! From the cascaded form (3.1) (extracted by [`cascade`]) the design solves the Riccati
//! inequality (3.25) with Ṗ = 0 for a static P (Remark 3.1: g1 = G1 e1, V1 = ½e1ᵀPe1; for an f1
//! nonlinear in x1, g1 = Ḡe1 with (3.25) solved at every vertex of the interval hull of
//! ∂f1/∂x1, [`nonlinear`]), with the
//! state-dependent C1C1ᵀ replaced by a sound constant bound over the declared domain (the matrix
//! bound W̄ or Remark 3.1's w̄·I, whichever certifies; C1C1ᵀ itself when constant) —
//! or, with `schedule: x_s` (Example 2: r1(x_s), C1(x_s)), for a P̂(x_s) tabulated on a grid and
//! certified between the nodes ([`schedule`]; P̂ and ∂P̂/∂x_s enter the laws as symbols that the
//! generated code binds from the table, and S = D_x1σ1 gets the chain-rule term) — ([`riccati`]
//! holds both), and derives symbolically
//!
//! - σ1 = (1/r1)B1ᵀPe1 + ζ (3.9)/(3.26) with ζ from Assumption 3.4,
//! - σ = σ1 + φ(x2) (3.8), φ(x2) = x2 unless declared with `phi:` (one input, [`phi`]),
//! - u_c = −Γ⁻¹[D_tσ1 + D_x1dσ1·ẋ1d + S(f1 + B1φ) + (D_x2φ)f2 + SC1C1ᵀSᵀσ/(4ρm²)] (3.16) — the
//!   thesis prints "D_x2 f2"; its proof (3.19) and Example 1 (3.41) use (D_x2φ)f2, which is what is
//!   generated. For an explicit x1d(t), D_tσ1 is the total t-derivative (ẋ1d folded in); for a
//!   reference model (3.2) the x_d are symbols the controller integrates, ẋ1d = ψ(x_d, t) enters ζ
//!   and D_x1dσ1·ẋ1d is the chain-rule sum D_xdσ1·ψ,
//! - u_s = −ψ/(1 − ε_b2)·Γᵀσ/(‖Γᵀσ‖ + ε e^{−νt}) (3.34), ψ = ε_b2‖u_c‖ + (1 + ε_b2)φ2 + δ.

// Matrix pieces are small Vec<Vec<Id>> indexed in step with each other: index loops read as the maths.
#![allow(clippy::needless_range_loop)]

pub mod b1_state;
pub mod bound;
pub mod cascade;
pub mod nonlinear;
pub mod options;
pub mod phi;
pub mod program;
pub mod riccati;
pub mod schedule;

use super::checks::{Check, CheckKind, Derived, DesignReport};
use super::jacobian_hull;
use crate::design::scheme::{Design, Designed, PlantForm, Scheme};
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;
use crate::sym::{Arena, Id};
use nalgebra::DMatrix;
pub use options::{HinfOptions, R1};
use solvers::interval::Interval;

/// Default κ of a scheduled P: the nodes solve (3.25) with (1 + κ)I ([`schedule`]).
pub const DEFAULT_MARGIN: f64 = 0.01;

/// P of (3.25) as the laws use it.
#[derive(Clone, Debug)]
pub enum PMat {
    /// Constant P (Remark 3.1).
    Static {
        /// P.
        p: DMatrix<f64>,
        /// λmax of the constant W ⪰ C1C1ᵀ (3.25) was certified with.
        w_bar: f64,
        /// r1.
        r1: f64,
    },
    /// P̂(x_s) interpolated from a certified table.
    Scheduled {
        /// The table.
        table: Box<schedule::PTable>,
        /// Symbols standing for P̂ᵢⱼ in the laws (symmetric: one per upper-triangle entry).
        p: Vec<Vec<Id>>,
        /// Symbols standing for ∂P̂ᵢⱼ/∂x_s.
        dp: Vec<Vec<Id>>,
        /// r1(x_s).
        r1: Id,
        /// x_s.
        var: Id,
        /// P̂ at the centre of the range.
        p_mid: DMatrix<f64>,
    },
}

/// The designed chapter-3 controller (expressions in the states and `t`, one per input).
#[derive(Clone, Debug)]
pub struct HinfDesign {
    /// σ (3.8), one per input.
    pub sigma: Vec<Id>,
    /// u_c (3.16).
    pub u_c: Vec<Id>,
    /// u_s (3.34).
    pub u_s: Vec<Id>,
    /// The static P of (3.25) (for a scheduled P: P̂ at the centre of the schedule range).
    pub p: DMatrix<f64>,
    /// λmax of the constant W ⪰ C1C1ᵀ over the domain that certified P (NaN for a scheduled P).
    pub w_bar: f64,
    /// The scheduled P̂(x_s), when r1/C1 depend on a state (Example 2).
    pub scheduled: Option<Scheduled>,
    /// Seconds spent bounding C1C1ᵀ and solving (3.25) (or tabulating and certifying P̂).
    pub solver_seconds: f64,
    /// The extracted cascaded form.
    pub cascade: cascade::Cascade,
}

/// Nonlinear H∞ sliding surface for cascaded systems (chapter 3).
pub struct Hinf;

impl Scheme for Hinf {
    type Options = HinfOptions;
    fn name(&self) -> &'static str {
        "hinf"
    }
    fn form(&self) -> PlantForm {
        PlantForm::StateSpace
    }
    fn parse(
        &self,
        o: &super::options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<HinfOptions> {
        options::parse(o, m, diags)
    }
    fn design(
        &self,
        m: &mut Model,
        opts: HinfOptions,
        diags: &mut Diagnostics,
    ) -> Option<Designed> {
        design_hinf(m, opts, diags)
    }
}

/// What the code generator needs of a scheduled P.
#[derive(Clone, Debug)]
pub struct Scheduled {
    /// The certified table.
    pub table: schedule::PTable,
    /// Symbols of P̂ᵢⱼ (upper triangle, row by row, as `(i, j, symbol)`).
    pub p: Vec<(usize, usize, Id)>,
    /// Symbols of ∂P̂ᵢⱼ/∂x_s, same order.
    pub dp: Vec<(usize, usize, Id)>,
}

fn simp(a: &mut Arena, e: Id) -> Id {
    a.simplify(e).map(|r| r.0).unwrap_or(e)
}

/// The interval a symbol ranges over in the declared domain.
pub(crate) fn domain_of(m: &Model, s: Id) -> Option<Interval> {
    m.domain.iter().find(|d| d.0 == s).map(|d| d.1)
}

/// Interval enclosure over the whole domain (uncertainty symbols over their ± bound).
pub(crate) fn enclose(m: &Model, e: Id, extra: &[(Id, Interval)]) -> Result<Interval, String> {
    let env = |s: Id| {
        extra
            .iter()
            .find(|p| p.0 == s)
            .map(|p| p.1)
            .or_else(|| domain_of(m, s))
    };
    m.arena.eval_interval(e, &env).map_err(|x| x.to_string())
}

/// Design the `hinf` scheme.
pub fn design_hinf(m: &mut Model, opts: HinfOptions, diags: &mut Diagnostics) -> Option<Designed> {
    let scheme_span = m.scheme.span;
    let HinfOptions {
        r1,
        rho1,
        rho0,
        delta,
        eps,
        nu,
        eps_b2: eps_b2_user,
        phi2: phi2_user,
        kappa,
        schedule,
        phi: phi_opt,
        spans,
    } = opts;
    let c = cascade::extract(m, diags, phi_opt)?;
    let Some(reference) = m.reference.clone() else {
        diags.error(
            m.span,
            "scheme `hinf` needs `reference: { x11 = f(t), … }` or `reference: model { dot(x11d) = …, … } with { … }`: the trajectory x1d of (3.2)",
        );
        return None;
    };
    let mut checks = Vec::new();
    let mut derived = Vec::new();
    // a nonlinear f1: (3.25) at every vertex of the hull of ∂f1/∂x1 ([`nonlinear`])
    if let (Some(_), Some((_, name, sp))) = (&c.b1_state, &schedule) {
        diags.error(*sp, format!("`schedule: {name}` with a state-dependent B1(x1) is not implemented: drop `schedule` (a static P with B1B1ᵀ bounded from below over the domain) or make B1 constant"));
        return None;
    }
    let hull = match (&c.g1, &schedule) {
        // a constant G1 with B1(x1): one vertex, solved by the same LMI
        (Some(g), _) if c.b1_state.is_some() => Some(jacobian_hull::Hull {
            centre: g.clone(),
            varying: Vec::new(),
            vertices: vec![g.clone()],
        }),
        (Some(_), _) => None,
        (None, Some((_, name, sp))) => {
            diags.error(*sp, format!("`schedule: {name}` with a nonlinear f1 (∂f1/∂x1 not constant) is not implemented: the scheduled P(x_s) is certified for a constant G1 only — drop `schedule` (a static P certified at every vertex of the Jacobian's hull, which needs a constant r1 and C1·C1ᵀ bounded over the domain) or make the x1 equations linear in x1"));
            return None;
        }
        (None, None) => {
            let h = nonlinear::g1_hull(m, diags, &c)?;
            nonlinear::reference_in_domain(m, &reference, &c, &h, &mut checks);
            Some(h)
        }
    };
    let g1 = match (&c.g1, &hull) {
        (Some(g), _) => g.clone(),
        (None, Some(h)) => h.centre.clone(),
        (None, None) => return None,
    };
    let (n, mm) = (c.x1.len(), c.x2.len());
    let span = scheme_span;
    let a = &mut m.arena;
    let zero = a.num(0.0);

    // --- W = C1 C1ᵀ and its sound bound over the domain
    let mut w = vec![vec![zero; n]; n];
    for i in 0..n {
        for j in 0..n {
            let mut s = zero;
            for k in 0..c.eta1.len() {
                let t = a.mul(c.c1[i][k], c.c1[j][k]);
                s = a.add(s, t);
            }
            w[i][j] = simp(a, s);
        }
    }
    let loewner = match c.b1_state {
        Some(_) => Some(b1_state::bound(
            m,
            diags,
            &c,
            m.plant_span,
            &mut checks,
            &mut derived,
        )?),
        None => None,
    };
    let b1 = c.b1.clone();
    // wall time of the numerical part (λmax bound + CARE, or the grid solve + certification):
    // for the expansion-time report only, never in REPORT (snapshots stay deterministic)
    let solver_start = std::time::Instant::now();
    let pm = match (r1, schedule) {
        (R1::Const(r1v), None) if hull.is_some() => {
            let (p, bound) = nonlinear::vertex_p(
                m,
                diags,
                &riccati::Data {
                    w: &w,
                    g1: &g1,
                    b1: &b1,
                    rho1,
                    span,
                    rho1_span: spans.rho1,
                },
                hull.as_ref()?,
                r1v,
                loewner.as_ref(),
                &mut checks,
                &mut derived,
            )?;
            PMat::Static {
                p,
                w_bar: bound.lambda_max(),
                r1: r1v,
            }
        }
        (R1::Const(r1v), None) => {
            let (p, bound) = riccati::static_p(
                m,
                diags,
                &riccati::Data {
                    w: &w,
                    g1: &g1,
                    b1: &b1,
                    rho1,
                    span,
                    rho1_span: spans.rho1,
                },
                r1v,
                &mut checks,
                &mut derived,
            )?;
            PMat::Static {
                p,
                w_bar: bound.lambda_max(),
                r1: r1v,
            }
        }
        (r1, Some((var, name, sp))) => {
            let r1e = match r1 {
                R1::Const(v) => m.arena.num(v),
                R1::Expr(e) => e,
            };
            riccati::scheduled_p(
                m,
                diags,
                &riccati::Data {
                    w: &w,
                    g1: &g1,
                    b1: &b1,
                    rho1,
                    span,
                    rho1_span: spans.rho1,
                },
                &riccati::Schedule {
                    var,
                    name,
                    span: sp,
                    r1: r1e,
                    r1_span: spans.r1,
                    kappa,
                },
                &c,
                &mut checks,
                &mut derived,
            )?
        }
        (R1::Expr(_), None) => return None,
    };
    let solver_seconds = solver_start.elapsed().as_secs_f64();
    checks.push(
        Check::greater(rho0, rho1)
            .id("thm3.2.rho0")
            .remedy("raise `rho0` above `rho1` (Theorem 3.2 needs ρm = √(ρ0² − ρ1²) > 0)")
            .reference("Theorem 3.2")
            .statement("ρ0 > ρ1")
            .kind(CheckKind::Exact)
            .hard()
            .span(spans.rho0),
    );
    let rho_m = (rho0 * rho0 - rho1 * rho1).max(0.0).sqrt();
    derived.push(Derived {
        name: "rho_m".into(),
        value: rho_m,
        reference: "ρm = √(ρ0² − ρ1²) (3.16)".into(),
    });

    // --- ε_b2 ≥ ‖ΔB2‖ and φ2 ≥ ‖η2‖ over the domain
    let mut unc_boxes: Vec<(Id, Interval)> = Vec::new();
    for u in &m.uncertainties {
        let Some((b, bspan)) = u.bound else { continue };
        match enclose(m, b, &[]) {
            Ok(iv) if iv.is_finite() => unc_boxes.push((u.sym.id, Interval::new(-iv.hi, iv.hi))),
            _ => {
                diags.error(
                    bspan,
                    format!(
                        "the bound on `{}` must be bounded over `domain`",
                        u.sym.name
                    ),
                );
                return None;
            }
        }
    }
    for &k in c.delta_b.iter().chain(c.eta2.iter().flatten()) {
        if m.uncertainties[k].bound.is_none() {
            diags.error(
                m.uncertainties[k].sym.span,
                format!(
                    "`{}` needs a bound `|{}| <= …` (Assumptions 3.1/3.2)",
                    m.uncertainties[k].sym.name, m.uncertainties[k].sym.name
                ),
            );
            return None;
        }
    }
    let mut mags = vec![vec![0.0; mm]; mm];
    for r in 0..mm {
        for q in 0..mm {
            match enclose(m, c.delta_b2[r][q], &unc_boxes) {
                Ok(iv) => mags[r][q] = iv.mag(),
                Err(e) => {
                    diags.error(m.plant_span, format!("bounding ΔB2: {e}"));
                    return None;
                }
            }
        }
    }
    let n1 = (0..mm)
        .map(|q| (0..mm).map(|r| mags[r][q]).sum::<f64>())
        .fold(0.0, f64::max);
    let ninf = (0..mm)
        .map(|r| mags[r].iter().sum::<f64>())
        .fold(0.0, f64::max);
    let eb2_bound = (n1 * ninf).sqrt();
    let eps_b2 = match eps_b2_user {
        Some(v) => {
            checks.push(
                Check::at_least(v, eb2_bound)
                    .id("ass3.1.eps_b2")
                    .reference("Assumption 3.1")
                    .statement(
                        "ε_b2 ≥ ‖ΔB2‖ over the domain (√(‖ΔB2‖₁‖ΔB2‖∞) with interval entries)",
                    )
                    .kind(CheckKind::Interval)
                    .hard()
                    .span(spans.eps_b2),
            );
            v
        }
        None => eb2_bound,
    };
    derived.push(Derived {
        name: "eps_b2".into(),
        value: eps_b2,
        reference: "Assumption 3.1".into(),
    });
    checks.push(
        Check::greater(1.0, eps_b2)
            .id("ass3.1.lt1")
            .reference("Assumption 3.1")
            .statement("1 > ε_b2")
            .kind(CheckKind::Interval)
            .hard()
            .span(m.plant_span),
    );
    let mut phi2_sq = 0.0;
    for &k in c.eta2.iter().flatten() {
        let b = unc_boxes
            .iter()
            .find(|p| p.0 == m.uncertainties[k].sym.id)
            .map_or(0.0, |p| p.1.hi);
        phi2_sq += b * b;
    }
    let phi2_bound = phi2_sq.sqrt();
    let phi2 = match phi2_user {
        Some(v) => {
            checks.push(
                Check::at_least(v, phi2_bound)
                    .id("ass3.2.phi2")
                    .reference("Assumption 3.2")
                    .statement("φ2 ≥ ‖η2‖ (√Σ bound²)")
                    .kind(CheckKind::Interval)
                    .hard()
                    .span(spans.phi2),
            );
            v
        }
        None => phi2_bound,
    };
    derived.push(Derived {
        name: "phi2".into(),
        value: phi2,
        reference: "Assumption 3.2".into(),
    });

    // --- Γ = (D_x2 φ) B2 = B2, full rank over the domain (Assumption 3.3)
    let mut gamma = c.b2.clone();
    if let (Some((_, dphi)), Some((_, sp))) = (c.phi, phi_opt) {
        phi::invertible(m, diags, c.x2[0], dphi, sp, &mut checks)?;
        let g = m.arena.mul(dphi, gamma[0][0]);
        gamma[0][0] = simp(&mut m.arena, g);
    }
    let a = &mut m.arena;
    let det = if mm == 1 {
        gamma[0][0]
    } else {
        let p1 = a.mul(gamma[0][0], gamma[1][1]);
        let p2 = a.mul(gamma[0][1], gamma[1][0]);
        a.sub(p1, p2)
    };
    let det = simp(a, det);
    let det_iv = match enclose(m, det, &[]) {
        Ok(iv) => iv,
        Err(e) => {
            diags.error(m.plant_span, format!("bounding det Γ: {e}"));
            return None;
        }
    };
    checks.push(
        Check::greater(det_iv.mig(), 0.0)
            .id("ass3.3.gamma")
            .remedy("Γ = (D_x2φ)B2 must be invertible over the whole domain (Assumption 3.3): make B2 and φ' nonzero there, or narrow `domain` to where they are")
            .reference("Assumption 3.3")
            .statement("min |det Γ| over the domain > 0, Γ = (D_x2 φ)B2")
            .kind(CheckKind::Interval)
            .hard()
            .span(m.plant_span),
    );

    // --- σ1 = B1ᵀPe1/r1 + ζ, ζ = (B1ᵀB1)⁻¹B1ᵀ(f1(0) + G1x1d − ẋ1d)
    let a = &mut m.arena;
    let t = m.t;
    let x1d: Vec<Id> = c.x1.iter().map(|&i| reference.signals[i]).collect();
    // ẋ1d: the model's right-hand side ψ(x_d, t) for a reference model (3.2) (the x_d are then
    // symbols integrated by the controller), d/dt of the explicit x1d(t) otherwise
    let mut dx1d = Vec::with_capacity(n);
    match &reference.model {
        Some(rm) => dx1d.extend(c.x1.iter().map(|&i| rm.rhs[i])),
        None => {
            for &s in &x1d {
                let d = a.diff(s, t).ok()?;
                dx1d.push(d);
            }
        }
    }
    // v = f1(x1d, t) − ẋ1d: written f1(0, t) + G1x1d − ẋ1d when f1 is linear in x1 (Remark 3.1)
    let x1_zero: Vec<(Id, Id)> = c.x1.iter().map(|&i| (m.states[i].id, zero)).collect();
    let x1_ref: Vec<(Id, Id)> =
        c.x1.iter()
            .zip(&x1d)
            .map(|(&i, &d)| (m.states[i].id, d))
            .collect();
    let mut v = Vec::with_capacity(n);
    for r in 0..n {
        let mut s = if hull.is_some() {
            a.substitute(c.f1[r], &x1_ref).ok()?
        } else {
            let mut s = a.substitute(c.f1[r], &x1_zero).ok()?;
            for q in 0..n {
                let k = a.num(g1[(r, q)]);
                let term = a.mul(k, x1d[q]);
                s = a.add(s, term);
            }
            s
        };
        s = a.sub(s, dx1d[r]);
        v.push(simp(a, s));
    }
    // B1 as expressions: numbers, or B1(x1) (one input, [`b1_state`])
    let b1e: Vec<Vec<Id>> = match &c.b1_state {
        Some(col) => col.iter().map(|&e| vec![e]).collect(),
        None => (0..n)
            .map(|r| (0..mm).map(|k| a.num(b1[(r, k)])).collect())
            .collect(),
    };
    let mut zeta = Vec::with_capacity(mm);
    if c.b1_state.is_some() {
        // ζ = B1(x1)ᵀv / (B1(x1)ᵀB1(x1)), defined by the check `ass3.4.b1_rank`
        let (mut num, mut den) = (zero, zero);
        for r in 0..n {
            let t = a.mul(b1e[r][0], v[r]);
            num = a.add(num, t);
            let sq = a.powi(b1e[r][0], 2);
            den = a.add(den, sq);
        }
        let z = a.div(num, den);
        zeta.push(simp(a, z));
    } else {
        let btb = b1.transpose() * &b1;
        let Some(btb_inv) = btb.try_inverse() else {
            diags.error(
                m.plant_span,
                "B1 must have full column rank (Assumption 3.4: f1 − f̄ = g1 + B1ζ)",
            );
            return None;
        };
        let pinv = btb_inv * b1.transpose();
        for k in 0..mm {
            let mut s = zero;
            for r in 0..n {
                let kk = a.num(pinv[(k, r)]);
                let term = a.mul(kk, v[r]);
                s = a.add(s, term);
            }
            zeta.push(simp(a, s));
        }
    }
    let mut residual_ok = true;
    let mut residual_symbolic = true;
    for r in 0..n {
        let mut s = v[r];
        for k in 0..mm {
            let term = a.mul(b1e[r][k], zeta[k]);
            s = a.sub(s, term);
        }
        match cascade::is_zero(a, s) {
            Some(sym) => residual_symbolic &= sym,
            None => residual_ok = false,
        }
    }
    let kind = if residual_symbolic {
        CheckKind::Exact
    } else {
        CheckKind::Sampled
    };
    checks.push(Check::at_least(if residual_ok { 0.0 } else { -1.0 }, 0.0)
        .id("ass3.4.zeta")
        .remedy("make the reference compatible with the x1 equations: ẋ1d − f1(x1d, t) (= ẋ1d − f1(0) − G1·x1d for an f1 linear in x1) must lie in the range of B1 (for a reference model, its x1 rows without x2 must equal the plant's, e.g. `dot(x11d) = x12d` for `dot(x11) = x12 + …`)")
        .reference("Assumption 3.4")
        .statement(if hull.is_some() {
            "f1(x1d, t) − ẋ1d lies in the range of B1 (residual (I − B1B1⁺)(f1(x1d, t) − ẋ1d) = 0; g1 = f1(x1) − f1(x1d) = Ḡe1)"
        } else {
            "f1 − f̄ − G1e1 lies in the range of B1 (residual (I − B1B1⁺)(f1 − ẋ1d − G1e1) = 0)"
        })
            .kind(kind)
            .hard()
            .span(reference.span));
    let e1: Vec<Id> =
        c.x1.iter()
            .zip(&x1d)
            .map(|(&i, &d)| a.sub(m.states[i].id, d))
            .collect();
    // K = B1ᵀP/r1: numbers for a static P, expressions in the P̂ symbols and r1(x_s) otherwise
    let kmat: Vec<Vec<Id>> = match &pm {
        PMat::Static { p, r1, .. } if c.b1_state.is_some() => (0..mm)
            .map(|k| {
                (0..n)
                    .map(|q| {
                        let mut s = zero;
                        for r in 0..n {
                            let pr = a.num(p[(r, q)] / *r1);
                            let t = a.mul(b1e[r][k], pr);
                            s = a.add(s, t);
                        }
                        simp(a, s)
                    })
                    .collect()
            })
            .collect(),
        PMat::Static { p, r1, .. } => {
            let bp = b1.transpose() * p / *r1;
            (0..mm)
                .map(|k| (0..n).map(|q| a.num(bp[(k, q)])).collect())
                .collect()
        }
        PMat::Scheduled { p, r1, .. } => (0..mm)
            .map(|k| {
                (0..n)
                    .map(|q| {
                        let mut s = zero;
                        for r in 0..n {
                            let bb = a.num(b1[(r, k)]);
                            let t = a.mul(bb, p[r][q]);
                            s = a.add(s, t);
                        }
                        let s = a.div(s, *r1);
                        simp(a, s)
                    })
                    .collect()
            })
            .collect(),
    };
    let mut sigma1 = Vec::with_capacity(mm);
    for k in 0..mm {
        let mut s = zeta[k];
        for q in 0..n {
            let term = a.mul(kmat[k][q], e1[q]);
            s = a.add(s, term);
        }
        sigma1.push(simp(a, s));
    }
    let sigma: Vec<Id> = (0..mm)
        .map(|k| {
            let s = a.add(sigma1[k], c.phi.map_or(m.states[c.x2[k]].id, |p| p.0));
            simp(a, s)
        })
        .collect();
    // --- u_c (3.16)
    let rho_m2 = 4.0 * rho_m * rho_m;
    // SC1 (m × l), S = D_x1 σ1
    let mut s_mat = vec![vec![zero; n]; mm];
    for k in 0..mm {
        for (q, &i) in c.x1.iter().enumerate() {
            let mut d = a.diff(sigma1[k], m.states[i].id).ok()?;
            // chain rule through P̂(x_s): + Σ ∂σ1/∂P̂ᵢⱼ · ∂P̂ᵢⱼ/∂x_s
            if let PMat::Scheduled { p, dp, var, .. } = &pm {
                if *var == m.states[i].id {
                    for r in 0..n {
                        for s2 in r..n {
                            let g = a.diff(sigma1[k], p[r][s2]).ok()?;
                            let t = a.mul(g, dp[r][s2]);
                            d = a.add(d, t);
                        }
                    }
                }
            }
            s_mat[k][q] = simp(a, d);
        }
    }
    let l = c.eta1.len();
    let mut sc = vec![vec![zero; l]; mm];
    for k in 0..mm {
        for j in 0..l {
            let mut s = zero;
            for q in 0..n {
                let term = a.mul(s_mat[k][q], c.c1[q][j]);
                s = a.add(s, term);
            }
            sc[k][j] = s;
        }
    }
    let mut bracket = Vec::with_capacity(mm);
    for k in 0..mm {
        let mut s = a.diff(sigma1[k], t).ok()?;
        // σ1 depends on t also through the reference-model state: + D_xd σ1 · ψ(x_d, t)
        if let Some(rm) = &reference.model {
            for (sym, &psi) in reference.syms.iter().zip(&rm.rhs) {
                let g = a.diff(sigma1[k], sym.id).ok()?;
                let term = a.mul(g, psi);
                s = a.add(s, term);
            }
        }
        for q in 0..n {
            let term = a.mul(s_mat[k][q], c.f1_phi[q]);
            s = a.add(s, term);
        }
        // (D_x2φ)f2 (the proof's form of (3.16)); f2 itself for φ(x2) = x2
        let f2k = match c.phi {
            Some((_, dphi)) => a.mul(dphi, c.f2[k]),
            None => c.f2[k],
        };
        s = a.add(s, f2k);
        // (SC1C1ᵀSᵀσ)_k / (4ρm²)
        for k2 in 0..mm {
            let mut dot = zero;
            for j in 0..l {
                let term = a.mul(sc[k][j], sc[k2][j]);
                dot = a.add(dot, term);
            }
            let coef = a.num(1.0 / rho_m2);
            let term = a.mul(dot, sigma[k2]);
            let term = a.mul(coef, term);
            s = a.add(s, term);
        }
        bracket.push(s);
    }
    let ginv: Vec<Vec<Id>> = if mm == 1 {
        let one = a.num(1.0);
        vec![vec![a.div(one, gamma[0][0])]]
    } else {
        let n01 = a.neg(gamma[0][1]);
        let n10 = a.neg(gamma[1][0]);
        vec![
            vec![a.div(gamma[1][1], det), a.div(n01, det)],
            vec![a.div(n10, det), a.div(gamma[0][0], det)],
        ]
    };
    let mut u_c = Vec::with_capacity(mm);
    for k in 0..mm {
        let mut s = zero;
        for q in 0..mm {
            let term = a.mul(ginv[k][q], bracket[q]);
            s = a.add(s, term);
        }
        let s = a.neg(s);
        u_c.push(simp(a, s));
    }
    // --- u_s (3.34)
    let mut uc_sq = zero;
    for &x in &u_c {
        let sq = a.powi(x, 2);
        uc_sq = a.add(uc_sq, sq);
    }
    let uc_norm = if mm == 1 {
        a.abs(u_c[0])
    } else {
        a.sqrt(uc_sq)
    };
    let kb = a.num(eps_b2);
    let psi0 = a.num((1.0 + eps_b2) * phi2 + delta);
    let psi = a.mul(kb, uc_norm);
    let psi = a.add(psi, psi0);
    let gts: Vec<Id> = (0..mm)
        .map(|k| {
            let mut s = zero;
            for q in 0..mm {
                let term = a.mul(gamma[q][k], sigma[q]);
                s = a.add(s, term);
            }
            simp(a, s)
        })
        .collect();
    let gts_norm = if mm == 1 {
        a.abs(gts[0])
    } else {
        let mut s = zero;
        for &g in &gts {
            let sq = a.powi(g, 2);
            s = a.add(s, sq);
        }
        a.sqrt(s)
    };
    let mnu = a.num(-nu);
    let ex = a.mul(mnu, t);
    let ex = a.exp(ex);
    let epsn = a.num(eps);
    let smooth = a.mul(epsn, ex);
    let den = a.add(gts_norm, smooth);
    // ε e^{−νt} underflows to 0 for large t: the floor keeps u_s defined (= 0) at ‖σ‖ = 0
    let floor = a.num(1e-30);
    let den = a.max(den, floor);
    let gain = a.num(-1.0 / (1.0 - eps_b2));
    let gain = a.mul(gain, psi);
    let gain = a.div(gain, den);
    let u_s: Vec<Id> = gts.iter().map(|&g| a.mul(gain, g)).collect();
    derived.push(Derived {
        name: "psi0".into(),
        value: (1.0 + eps_b2) * phi2 + delta,
        reference: "ψ = ε_b2‖u_c‖ + (1 + ε_b2)φ2 + δ".into(),
    });
    let mut laws = Vec::new();
    for k in 0..mm {
        laws.push((
            format!(
                "sigma{}",
                if mm == 1 {
                    String::new()
                } else {
                    (k + 1).to_string()
                }
            ),
            a.display(sigma[k]),
        ));
    }
    for k in 0..mm {
        laws.push((
            format!(
                "u_c{}",
                if mm == 1 {
                    String::new()
                } else {
                    (k + 1).to_string()
                }
            ),
            a.display(u_c[k]),
        ));
    }
    laws.push((
        "u_s".into(),
        format!(
            "−ψ/(1 − {eps_b2})·Γᵀσ/(‖Γᵀσ‖ + {eps}·exp(−{nu}t)), ψ = {eps_b2}‖u_c‖ + {}",
            (1.0 + eps_b2) * phi2 + delta
        ),
    ));
    if let PMat::Scheduled { table, .. } = &pm {
        laws.push((
            "P".into(),
            format!(
                "P̂({0}) = P_TABLE.lookup({0}), linear in P_TABLE ({1} nodes on [{2}, {3}]); __smc_p_i_j are its entries, __smc_dp_i_j their derivatives in {0}",
                table.var_name,
                table.nodes.len(),
                table.lo,
                table.hi
            ),
        ));
    }
    let _ = (c.symbolic, SpanRange::single);
    if !c.symbolic {
        checks.push(Check::at_least(0.0, 0.0)
            .id("cascade.form")
            .reference("(3.1)")
            .statement("the plant equals f1 + B1x2 + C1η1 and f2 + B2(I+ΔB2)(u + η2) (verified at 64 sample points, not symbolically)")
            .kind(CheckKind::Sampled)
            .soft()
            .span(m.plant_span));
    }
    let report = DesignReport {
        name: m.name.clone(),
        chapter: 3,
        scheme: "hinf".into(),
        checks,
        derived,
        laws,
    };
    let (p, w_bar, scheduled) = match pm {
        PMat::Static { p, w_bar, .. } => (p, w_bar, None),
        PMat::Scheduled {
            table,
            p,
            dp,
            p_mid,
            ..
        } => {
            let tri = |s: &Vec<Vec<Id>>| {
                let mut v = Vec::new();
                for i in 0..n {
                    for j in i..n {
                        v.push((i, j, s[i][j]));
                    }
                }
                v
            };
            let sch = Scheduled {
                table: *table,
                p: tri(&p),
                dp: tri(&dp),
            };
            (p_mid, f64::NAN, Some(sch))
        }
    };
    let d = HinfDesign {
        sigma,
        u_c,
        u_s,
        p,
        w_bar,
        scheduled,
        solver_seconds,
        cascade: c,
    };
    let program = match program::hinf_program(m, &d, &report.laws) {
        Ok(p) => p,
        Err(e) => {
            diags.error(m.scheme.span, e);
            return None;
        }
    };
    Some(Designed {
        report,
        program,
        detail: Design::Hinf(Box::new(d)),
    })
}

#[cfg(test)]
mod bound_tests;
#[cfg(test)]
mod nonlinear_tests;

//! A nonlinear f1(x1, t) in the `hinf` design (Assumption 3.4 beyond Remark 3.1's g1 = G1e1).
//!
//! With x1 and x1d in the declared convex domain box, Assumption 3.4's decomposition is
//!
//! ```text
//! f1(x1, t) − ẋ1d = [f1(x1d + e1, t) − f1(x1d, t)] + [f1(x1d, t) − ẋ1d] = Ḡ(x1, x1d, t)·e1 + B1ζ,
//! ```
//!
//! with Ḡ = ∫₀¹ ∂f1/∂x1(x1d + s·e1, t) ds (mean-value theorem in integral form; the segment stays
//! in the box) and ζ = B1⁺(f1(x1d, t) − ẋ1d), whose residual (I − B1B1⁺)(f1(x1d, t) − ẋ1d) must be
//! zero (checked where ζ is formed). Every entry of Ḡ lies in the interval enclosure of that
//! entry of ∂f1/∂x1 over the domain ([`crate::design::jacobian_hull`]), and the residual of
//! (3.25) is affine in G for a fixed P, so one P solving the LMI form of (3.25) at every vertex of
//! that interval matrix makes V1 = ½e1ᵀPe1 satisfy (3.25) along the closed loop while x1 stays
//! in the domain. σ1, D_tσ1, D_x1dσ1·ẋ1d and S = D_x1σ1 are formed symbolically as in the linear
//! case (S = B1ᵀP/r1; ζ carries the nonlinearity through f1(x1d, t)), and u_c keeps f1 itself.

use super::b1_state::{Loewner, THETAS};
use super::cascade::Cascade;
use super::domain_of;
use super::riccati::{c1_bounds, C1Bound, Data};
use crate::design::checks::{Check, CheckKind, Derived};
use crate::design::common::reference;
use crate::design::common::riccati::lmi::{
    min_feasible_rho_points, riccati_inequality_lmi_points, riccati_residual, RhoSearch,
    RiccatiLmiOptions, RiccatiPoint,
};
use crate::design::jacobian_hull::{self, Hull, HullError, MAX_VARYING};
use crate::diag::Diagnostics;
use crate::ir::{Model, Reference};
use crate::sym::Id;
use nalgebra::DMatrix;
use solvers::interval::Interval;

/// The interval hull of ∂f1/∂x1 over the domain, or a spanned error saying what to change.
pub fn g1_hull(m: &mut Model, diags: &mut Diagnostics, c: &Cascade) -> Option<Hull> {
    let x1: Vec<Id> = c.x1.iter().map(|&i| m.states[i].id).collect();
    match jacobian_hull::hull(m, &c.f1, &x1) {
        Ok(h) => Some(h),
        Err(HullError::TooMany(k)) => {
            diags.error(m.plant_span, format!("∂f1/∂x1 has {k} state-dependent entries; the `hinf` design certifies (3.25) at every vertex of their interval hull and handles at most {MAX_VARYING} (2^{MAX_VARYING} LMI points): make more of the x1 equations linear in x1, or move a nonlinear term into an uncertainty of C1·η1 with its bound"));
            None
        }
        Err(HullError::Eval(e)) => {
            diags.error(
                m.plant_span,
                format!("enclosing ∂f1/∂x1 (f1 = the x1 equations without x2 and η1) over the domain for Assumption 3.4: {e}"),
            );
            None
        }
    }
}

/// x1d stays inside the domain of every x1 state the Jacobian depends on (the segment from x1d
/// to x1 must lie in the box) over the time range the bounds cover
/// ([`reference::covered_reach`]): interval arithmetic for an explicit x1d(t), RK4 samples of
/// the reference model (3.2) on the horizon otherwise ("Sampled").
pub fn reference_in_domain(
    m: &mut Model,
    reference: &Reference,
    c: &Cascade,
    hull: &Hull,
    checks: &mut Vec<Check>,
) {
    let x1: Vec<usize> = c.x1.clone();
    let used: Vec<usize> = (0..x1.len())
        .filter(|&q| {
            let s = m.states[x1[q]].id;
            hull.varying.iter().any(|v| m.arena.depends_on(v.expr, s))
        })
        .collect();
    let states: Vec<usize> = used.iter().map(|&q| x1[q]).collect();
    let (reach, kind, range) = reference::covered_reach(m, reference, &states);
    let mut margin = f64::INFINITY;
    let mut names = Vec::new();
    for (slot, &q) in used.iter().enumerate() {
        let st = &m.states[x1[q]];
        names.push(st.name.clone());
        let dom = domain_of(m, st.id).unwrap_or(Interval::new(f64::NAN, f64::NAN));
        let mg = (reach[slot].0 - dom.lo).min(dom.hi - reach[slot].1);
        margin = margin.min(if mg.is_nan() { f64::NEG_INFINITY } else { mg });
    }
    if used.is_empty() {
        return;
    }
    checks.push(Check::at_least(margin, 0.0)
        .id("ass3.4.reference_in_domain")
        .remedy("widen `domain` for the x1 states ∂f1/∂x1 depends on until it contains the reference x1d over the whole time range (declare `t in [0, T]` in `domain` to shorten the range checked), or keep the reference inside the box")
        .reference("Assumption 3.4 (g1 = Ḡe1)")
        .statement(&format!(
            "x1d of [{}] stays inside the domain over {range} (distance to the box edge ≥ 0{})",
            names.join(", "),
            if kind == CheckKind::Sampled { ", RK4 samples (step max(T_s, range/20000))" } else { ", interval arithmetic on 4096 pieces" }
        ))
            .kind(kind)
            .hard()
            .span(reference.span));
}

/// "the 2 vertices", or "the single vertex" (f1 linear in x1 with a state-dependent B1).
fn vertices(k: usize) -> String {
    if k == 1 {
        "the single vertex".into()
    } else {
        format!("the {k} vertices")
    }
}

/// P ≻ 0 solving the LMI form of (3.25) at every vertex of the hull of ∂f1/∂x1 with the first
/// constant bound W ⪰ C1C1ᵀ ([`c1_bounds`]) that certifies, certified by λmax of the residual at
/// every vertex.
#[allow(clippy::too_many_arguments)] // as `riccati::scheduled_p`: model, sinks, the problem pieces
pub fn vertex_p(
    m: &mut Model,
    diags: &mut Diagnostics,
    d: &Data,
    hull: &Hull,
    r1: f64,
    loewner: Option<&Loewner>,
    checks: &mut Vec<Check>,
    derived: &mut Vec<Derived>,
) -> Option<(DMatrix<f64>, C1Bound)> {
    let (bounds, _) = c1_bounds(m, diags, d, derived)?;
    // a state-dependent B1(x1): B = √(1 − θ)B0, W = w̄I + 4ρ1²(1/θ − 1)D/r1 ([`super::b1_state`])
    let thetas: Vec<Option<f64>> = match loewner {
        Some(_) => THETAS.iter().map(|&t| Some(t)).collect(),
        None => vec![None],
    };
    let points_for = |bound: &C1Bound, theta: Option<f64>| -> Vec<RiccatiPoint> {
        let (b, w) = match (theta, loewner) {
            (Some(th), Some(l)) => (
                &l.b0 * (1.0 - th).sqrt(),
                &bound.w + l.d() * (4.0 * d.rho1 * d.rho1 * (1.0 / th - 1.0) / r1),
            ),
            _ => (d.b1.clone(), bound.w.clone()),
        };
        hull.vertices
            .iter()
            .map(|g| RiccatiPoint {
                g: g.clone(),
                b: b.clone(),
                r: r1,
                w: w.clone(),
            })
            .collect()
    };
    let opts = RiccatiLmiOptions::default();
    let mut chosen = None;
    let mut last = None;
    'search: for bound in &bounds {
        for &th in &thetas {
            let points = points_for(bound, th);
            match riccati_inequality_lmi_points(&points, d.rho1, &opts) {
                Ok(s) if s.certified => {
                    chosen = Some((bound.clone(), th, points, s));
                    break 'search;
                }
                other => last = Some((bound.clone(), points, other)),
            }
        }
    }
    let (bound, theta, points, sol) = match (chosen, last) {
        (Some(c), _) => (c.0, c.1, c.2, Ok(c.3)),
        (None, Some((b, pts, other))) => (b, None, pts, other),
        (None, None) => return None,
    };
    let n = d.b1.nrows();
    let p = match sol {
        Ok(s) if s.certified => s.p?,
        other => {
            let status = match &other {
                Ok(s) if s.riccati_max_eig.is_empty() => format!("LMI status {:?}", s.lmi.status),
                Ok(s) => format!(
                    "LMI status {:?}, λmax(R(P)) per vertex {:?}",
                    s.lmi.status, s.riccati_max_eig
                ),
                Err(e) => e.to_string(),
            };
            let search = RhoSearch {
                lo: 1e-3,
                hi: 1e4,
                rel_tol: 1e-3,
                max_steps: 40,
            };
            let hint = if let Some(l) = loewner {
                format!("with B1(x1) the bound B1B1ᵀ ⪰ (1 − θ)B0B0ᵀ − (1/θ − 1)D (‖B1 − B0‖ ≤ {:.6}) was tried for θ ∈ {THETAS:?}: raise `rho1`, lower `r1`, or narrow the domain of the states B1 depends on (a smaller β)", l.beta)
            } else {
                match min_feasible_rho_points(&points, &search, &opts) {
                Ok(r) => match r.rho {
                    Some(rho) => format!("the smallest ρ1 the LMI bisection certifies at every vertex for r1 = {r1} is {rho:.4}: raise `rho1` to at least that, lower `r1`, or narrow the domain (a smaller Jacobian hull)"),
                    None => format!("no ρ1 ≤ 1e4 is feasible at every vertex for r1 = {r1}: lower `r1` or narrow the domain"),
                },
                Err(e) => format!("the ρ1 bisection failed: {e}"),
            }
            };
            diags.error(d.rho1_span, format!("the Riccati inequality (3.25) has no common P ≻ 0 at {} of the hull of ∂f1/∂x1 for ρ1 = {}, r1 = {r1}, {} (λmax {:.6}): {status}; {hint}", vertices(hull.vertices.len()), d.rho1, bound.kind.describe(), bound.lambda_max()));
            return None;
        }
    };
    let ev = p.clone().symmetric_eigenvalues();
    checks.push(
        Check::greater(ev.min(), 0.0)
            .id("riccati.P_pos")
            .reference("Remark 3.1")
            .statement("λmin(P) > 0")
            .kind(CheckKind::Exact)
            .hard()
            .span(d.span),
    );
    let lam = points
        .iter()
        .map(|pt| {
            riccati_residual(&p, pt, d.rho1)
                .symmetric_eigenvalues()
                .max()
        })
        .fold(f64::NEG_INFINITY, f64::max);
    checks.push(Check::greater(-lam, 0.0)
        .id("riccati.3.25")
        .reference("(3.25) with Ṗ = 0, g1 = Ḡe1")
        .statement(&if loewner.is_some() {
            format!("−max over {} G of the interval hull of ∂f1/∂x1 of λmax(½(PG + GᵀP) − P((1 − θ)B0B0ᵀ/r1 − W'/(4ρ1²))P + I) > 0 with W' = W + 4ρ1²(1/θ − 1)D/r1 (B1(x1), check riccati.b1_lower) and {}, so (3.25) holds there", vertices(points.len()), bound.kind.describe())
        } else {
            format!("−max over {} G of the interval hull of ∂f1/∂x1 of λmax(½(PG + GᵀP) − P(B1B1ᵀ/r1 − W/(4ρ1²))P + I) > 0 with {}, so (3.25) holds there", vertices(points.len()), bound.kind.describe())
        })
            .kind(CheckKind::Interval)
            .hard()
            .span(d.span));
    if let (Some(th), Some(l)) = (theta, loewner) {
        checks.push(Check::greater(1.0 - th, 0.0)
            .id("riccati.b1_lower")
            .reference("(3.25), B1(x1)")
            .statement(&format!("the residual above uses B1B1ᵀ ⪰ (1 − θ)B0B0ᵀ − (1/θ − 1)D with θ = {th}, D = diag(d_r·Σd) ⪰ ΔBΔBᵀ, d = {:?} ≥ |B1(x1) − B0| per row over the domain (interval), folded into W: 1 − θ > 0", l.dev))
            .kind(CheckKind::Interval)
            .hard()
            .span(d.span));
        derived.push(Derived {
            name: "b1_theta".into(),
            value: th,
            reference: "θ of the Loewner bound of B1(x1)B1(x1)ᵀ (first certified of 0.5, 0.3, 0.7, 0.15, 0.85)".into(),
        });
    }
    derived.push(Derived {
        name: "jacobian_vertices".into(),
        value: points.len() as f64,
        reference: format!(
            "vertices of the interval hull of ∂f1/∂x1 over the domain ({} state-dependent entries)",
            hull.varying.len()
        ),
    });
    for v in &hull.varying {
        derived.push(Derived {
            name: format!("dF1[{}][{}]_lo", v.row + 1, v.col + 1),
            value: v.lo,
            reference: format!("∂f1/∂x1 entry {} over the domain", m.arena.display(v.expr)),
        });
        derived.push(Derived {
            name: format!("dF1[{}][{}]_hi", v.row + 1, v.col + 1),
            value: v.hi,
            reference: "upper end of the same enclosure".into(),
        });
    }
    derived.push(Derived {
        name: "riccati_max_eig".into(),
        value: lam,
        reference: "max over the vertices of λmax of the (3.25) residual".into(),
    });
    for i in 0..n {
        for j in 0..n {
            derived.push(Derived {
                name: format!("P[{}][{}]", i + 1, j + 1),
                value: p[(i, j)],
                reference: "(3.25) LMI at every Jacobian vertex (smallest-gain P)".into(),
            });
        }
    }
    Some((p, bound))
}

//! P of the Riccati inequality (3.25): static (Remark 3.1, C1C1ᵀ bounded by w̄I over the domain)
//! or scheduled on one null-space state (Example 2, [`super::schedule`]), with their checks.

// Matrix pieces are small Vec<Vec<Id>> indexed in step with each other: index loops read as the maths.
#![allow(clippy::needless_range_loop)]

use super::schedule::{self, ScheduleError};
use super::{bound, cascade::Cascade, domain_of, enclose, PMat};
use crate::design::checks::{Check, CheckKind, Derived};
use crate::design::common::riccati::care::{scalar_bound, solve_thesis_riccati};
use crate::design::common::riccati::lmi::{
    min_feasible_rho, riccati_inequality_lmi, riccati_residual, RhoSearch, RiccatiLmiOptions,
    RiccatiPoint,
};
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;
use solvers::interval::Interval;

/// What both designs of P read.
pub struct Data<'a> {
    /// C1C1ᵀ as expressions.
    pub w: &'a [Vec<Id>],
    /// G1.
    pub g1: &'a DMatrix<f64>,
    /// B1.
    pub b1: &'a DMatrix<f64>,
    /// ρ1.
    pub rho1: f64,
    /// The scheme (where the checks point).
    pub span: SpanRange,
    /// `rho1:`.
    pub rho1_span: SpanRange,
}

/// The scheduling choice.
pub struct Schedule {
    /// The scheduling state.
    pub var: Id,
    /// Its name.
    pub name: String,
    /// `schedule:`.
    pub span: SpanRange,
    /// r1(x_s).
    pub r1: Id,
    /// `r1:`.
    pub r1_span: SpanRange,
    /// κ (`margin:`).
    pub kappa: f64,
}

/// A sound bound w̄ ≥ λmax(C1C1ᵀ) over the domain (branch and bound), recorded as `w_bar`.
pub fn w_bar(
    m: &mut Model,
    diags: &mut Diagnostics,
    d: &Data,
    derived: &mut Vec<Derived>,
) -> Option<f64> {
    let mut vars: Vec<Id> = Vec::new();
    for row in d.w {
        for &e in row {
            for s in m.arena.free_syms(e) {
                if !vars.contains(&s) {
                    vars.push(s);
                }
            }
        }
    }
    let mut boxes = Vec::new();
    for &v in &vars {
        match domain_of(m, v) {
            Some(b) if b.is_finite() => boxes.push(b),
            _ => {
                let name = m.arena.sym_name(v).unwrap_or("?").to_string();
                diags.error(m.span, format!("C1·C1ᵀ depends on `{name}`: declare its range in `domain: {{ {name} in [lo, hi] }}` so that the Riccati inequality (3.25) can be certified over it"));
                return None;
            }
        }
    }
    let eb = match bound::lambda_max_bound(&mut m.arena, d.w, &vars, &boxes, 2e-5, 40_000) {
        Ok(b) => b,
        Err(e) => {
            diags.error(
                m.plant_span,
                format!("bounding λmax(C1·C1ᵀ) over the domain: {e}"),
            );
            return None;
        }
    };
    let w_bar = eb.upper;
    derived.push(Derived { name: "w_bar".into(), value: w_bar, reference: format!("sound bound λmax(C1C1ᵀ) ≤ w̄ over the domain (branch and bound, {} cells; largest value found {:.9})", eb.cells, eb.sampled) });
    Some(w_bar)
}

/// Static P: sound bound w̄ ≥ λmax(C1C1ᵀ) over the domain, then (3.25) with Ṗ = 0 and w̄I.
pub fn static_p(
    m: &mut Model,
    diags: &mut Diagnostics,
    d: &Data,
    r1: f64,
    checks: &mut Vec<Check>,
    derived: &mut Vec<Derived>,
) -> Option<(DMatrix<f64>, f64)> {
    let (g1, b1, rho1, span) = (d.g1.clone(), d.b1.clone(), d.rho1, d.span);
    let n = g1.nrows();
    let w_bar = w_bar(m, diags, d, derived)?;
    // --- P from (3.25) with W = w̄(1 + 1e-6)·I: the stabilising solution of the equation, so
    // R(P; w̄I) = −(1e-6·w̄)P²/(4ρ1²) ≺ 0 strictly, and R(P; C1C1ᵀ(x)) ⪯ R(P; w̄I) on the domain.
    let w_design = scalar_bound(n, w_bar * (1.0 + 1e-6));
    let care = solve_thesis_riccati(&g1, &b1, r1, rho1, &w_design);
    let p = match care {
        Ok(s) if s.status.is_stabilising() => s.x,
        other => {
            let status = match &other {
                Ok(s) => format!("{:?} (residual {:.2e})", s.status, s.residual),
                Err(e) => e.to_string(),
            };
            let search = min_feasible_rho(
                &g1,
                &b1,
                r1,
                &[scalar_bound(n, w_bar)],
                &RhoSearch {
                    lo: 1e-3,
                    hi: 1e4,
                    rel_tol: 1e-3,
                    max_steps: 40,
                },
                &RiccatiLmiOptions::default(),
            );
            let at = riccati_inequality_lmi(
                &g1,
                &b1,
                r1,
                rho1,
                &[scalar_bound(n, w_bar)],
                &RiccatiLmiOptions::default(),
            )
            .map_or_else(
                |e| e.to_string(),
                |s| format!("{:?}, certified {}", s.lmi.status, s.certified),
            );
            let hint = match search {
                Ok(r) => match r.rho {
                    Some(rho) => format!("LMI (X = P⁻¹) at ρ1 = {rho1}: {at}; the smallest ρ1 the LMI bisection certifies feasible for r1 = {r1} is {rho:.4}: raise `rho1` to at least that, or lower `r1`"),
                    None => format!("no ρ1 ≤ 1e4 is feasible for r1 = {r1}: lower `r1`"),
                },
                Err(e) => format!("the ρ1 bisection failed: {e}"),
            };
            diags.error(d.rho1_span, format!("the Riccati inequality (3.25) has no solution P ≻ 0 for ρ1 = {rho1}, r1 = {r1}, C1C1ᵀ ⪯ {w_bar:.6}·I: CARE status {status}; {hint}"));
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
            .span(span),
    );
    let res = riccati_residual(
        &p,
        &RiccatiPoint {
            g: g1.clone(),
            b: b1.clone(),
            r: r1,
            w: scalar_bound(n, w_bar),
        },
        rho1,
    );
    let lam = res.symmetric_eigenvalues().max();
    checks.push(Check::greater(-lam, 0.0)
        .id("riccati.3.25")
        .reference("(3.25) with Ṗ = 0")
        .statement("−λmax(½(PG1 + G1ᵀP) − P(B1B1ᵀ/r1 − w̄I/(4ρ1²))P + I) > 0, and C1C1ᵀ ⪯ w̄I over the domain, so (3.25) holds there")
        .kind(CheckKind::Interval)
        .hard()
        .span(span));
    for i in 0..n {
        for j in 0..n {
            derived.push(Derived {
                name: format!("P[{}][{}]", i + 1, j + 1),
                value: p[(i, j)],
                reference: "(3.25) stabilising solution".into(),
            });
        }
    }
    Some((p, w_bar))
}

/// The symbols standing for P̂(x_s) and ∂P̂/∂x_s in the derived laws (upper triangle shared).
fn p_symbols(m: &mut Model, n: usize, prefix: &str) -> Vec<Vec<Id>> {
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let (a, b) = (i.min(j) + 1, i.max(j) + 1);
                    m.arena.sym(&format!("__smc_{prefix}_{a}_{b}"))
                })
                .collect()
        })
        .collect()
}

/// Scheduled P(x_s): r1 and C1C1ᵀ may depend on x_s only; (3.25) solved on a grid over the
/// domain of x_s and certified between the nodes for the interpolated P̂ ([`schedule::build`]).
#[allow(clippy::too_many_arguments)]
pub fn scheduled_p(
    m: &mut Model,
    diags: &mut Diagnostics,
    d: &Data,
    s: &Schedule,
    c: &Cascade,
    checks: &mut Vec<Check>,
    derived: &mut Vec<Derived>,
) -> Option<PMat> {
    let n = d.g1.nrows();
    let Some(si) = m.states.iter().position(|x| x.id == s.var) else {
        diags.error(s.span, "`schedule` must name a state");
        return None;
    };
    if !c.x1.contains(&si) {
        diags.error(s.span, format!("`schedule: {}`: the scheduling variable must be a null-space state x1 (one whose equation has no input); P(x1) of (3.25) is a function of e1's states", s.name));
        return None;
    }
    let name = s.name.as_str();
    for sym in m.arena.free_syms(s.r1) {
        if sym != s.var {
            let other = m.arena.sym_name(sym).unwrap_or("?").to_string();
            diags.error(s.r1_span, format!("`r1` may depend on the scheduling state `{name}` only, but it uses `{other}`: write r1 as a function of `{name}` (or schedule on `{other}`)"));
            return None;
        }
    }
    for row in d.w {
        for &e in row {
            for sym in m.arena.free_syms(e) {
                if sym != s.var {
                    let other = m.arena.sym_name(sym).unwrap_or("?").to_string();
                    diags.error(m.plant_span, format!("with `schedule: {name}`, C1·C1ᵀ may depend on `{name}` only, but it depends on `{other}`: a P scheduled on one state cannot cover it; drop `schedule` (static P with C1·C1ᵀ bounded over the domain) or schedule on the state C1 depends on"));
                    return None;
                }
            }
        }
    }
    let range = match domain_of(m, s.var) {
        Some(b) if b.is_finite() && b.width() > 0.0 => b,
        _ => {
            diags.error(s.span, format!("`schedule: {name}` needs the range of `{name}` to tabulate P over: declare `domain: {{ {name} in [lo, hi] }}`"));
            return None;
        }
    };
    // r1 > 0 over the range, by interval evaluation on 256 sub-intervals
    let pieces = 256;
    let mut r1_lo = f64::INFINITY;
    for k in 0..pieces {
        let lo = range.lo + range.width() * k as f64 / pieces as f64;
        let hi = if k + 1 == pieces {
            range.hi
        } else {
            range.lo + range.width() * (k + 1) as f64 / pieces as f64
        };
        let iv = Interval::new(lo, hi);
        match m.arena.eval_interval(s.r1, &|x| (x == s.var).then_some(iv)) {
            Ok(v) => r1_lo = r1_lo.min(v.lo),
            Err(e) => {
                diags.error(
                    s.r1_span,
                    format!(
                        "evaluating `r1` over `{name}` ∈ [{}, {}]: {e}",
                        range.lo, range.hi
                    ),
                );
                return None;
            }
        }
    }
    if r1_lo.is_nan() || r1_lo <= 0.0 {
        diags.error(s.r1_span, format!("`r1` must be positive over the domain `{name}` ∈ [{}, {}] (it weighs the control in the H∞ cost of (3.9)), but its interval enclosure reaches {r1_lo:.6}: change r1 or narrow the domain of `{name}`", range.lo, range.hi));
        return None;
    }
    checks.push(
        Check::greater(r1_lo, 0.0)
            .id("riccati.r1_pos")
            .reference("(3.9)")
            .statement(&format!(
                "min r1({name}) over the domain > 0 (interval, 256 sub-intervals)"
            ))
            .kind(CheckKind::Interval)
            .hard()
            .span(s.r1_span),
    );
    let problem = schedule::Problem {
        g: d.g1,
        b: d.b1,
        rho: d.rho1,
        r1: s.r1,
        w: d.w,
        var: s.var,
        var_name: name,
        range,
        kappa: s.kappa,
    };
    let table = match schedule::build(&mut m.arena, &problem) {
        Ok(t) => t,
        Err(ScheduleError::Eval(e)) => {
            diags.error(s.span, format!("tabulating P({name}): {e}"));
            return None;
        }
        Err(ScheduleError::NoSolution { at, status }) => {
            diags.error(d.rho1_span, format!("the Riccati inequality (3.25) has no stabilising solution at {name} = {at} (ρ1 = {}, κ = {}): CARE status {status}; raise `rho1`, enlarge r1 or narrow the domain of `{name}`", d.rho1, s.kappa));
            return None;
        }
        Err(ScheduleError::NotCertified { nodes, cell, bound }) => {
            diags.error(s.span, format!("the interpolated P({name}) cannot be certified between grid points: with {nodes} nodes over [{}, {}] the residual of (3.25) on the cell {name} ∈ [{:.6}, {:.6}] has λmax ≤ {bound:.3e}, not < 0; raise `margin` (now {}: the nodes solve (3.25) with (1 + margin)·I) or narrow the domain of `{name}`", range.lo, range.hi, cell.0, cell.1, s.kappa));
            return None;
        }
    };
    checks.push(
        Check::greater(table.min_eig, 0.0)
            .id("riccati.P_pos")
            .reference("Remark 3.1")
            .statement(&format!(
                "min over the {} nodes of λmin(P) > 0 (P̂ between nodes is a convex combination)",
                table.nodes.len()
            ))
            .kind(CheckKind::Exact)
            .hard()
            .span(s.span),
    );
    checks.push(Check::greater(table.margin, 0.0)
        .id("riccati.3.25")
        .reference("(3.25) with Ṗ = 0")
        .statement(&format!("−λmax(½(P̂G1 + G1ᵀP̂) − P̂(B1B1ᵀ/r1 − C1C1ᵀ/(4ρ1²))P̂ + I) > 0 for the interpolated P̂({name}) over the whole domain (interval arithmetic, {} boxes, {} grid refinements)", table.boxes, table.refinements))
        .kind(CheckKind::Interval)
        .hard()
        .span(d.span));
    // the ½Ṗ term: Ṗ = (∂P̂/∂x_s)·ẋ_s
    let tolerance = 2.0 * table.margin / table.slope;
    derived.push(Derived {
        name: "grid_nodes".into(),
        value: table.nodes.len() as f64,
        reference: format!("uniform grid of {name} over [{}, {}]", table.lo, table.hi),
    });
    derived.push(Derived {
        name: "kappa".into(),
        value: table.kappa,
        reference: "nodes solve (3.25) with (1 + κ)I: R(P_i) = −κI".into(),
    });
    derived.push(Derived {
        name: "riccati_margin".into(),
        value: table.margin,
        reference: "certified: R(P̂) ⪯ −margin·I between the nodes".into(),
    });
    derived.push(Derived {
        name: "dP_max".into(),
        value: table.slope,
        reference: format!("‖∂P̂/∂{name}‖ ≤ dP_max (Frobenius norm of the cell slopes)"),
    });
    derived.push(Derived {
        name: "rate_tolerance".into(),
        value: tolerance,
        reference: format!("(3.25) including ½Ṗ holds while |d{name}/dt| ≤ 2·margin/dP_max"),
    });
    let mut unc: Vec<(Id, Interval)> = Vec::new();
    for u in &m.uncertainties {
        if let Some((b, _)) = u.bound {
            if let Ok(iv) = enclose(m, b, &[]) {
                unc.push((u.sym.id, Interval::new(-iv.mag(), iv.mag())));
            }
        }
    }
    if let Some(iv) = enclose(m, m.rhs()[si], &unc)
        .ok()
        .filter(|iv| iv.is_finite())
    {
        let rate = iv.mag();
        derived.push(Derived { name: "rate_bound".into(), value: rate, reference: format!("|d{name}/dt| ≤ rate_bound over the domain (interval enclosure of its plant row, uncertainties at their bounds)") });
        checks.push(Check::at_least(table.margin, 0.5 * table.slope * rate)
            .id("riccati.pdot")
            .reference("(3.25), ½Ṗ term")
            .statement(&format!("certified margin ≥ ½·dP_max·max|d{name}/dt| over the domain, so (3.25) holds with Ṗ = (∂P̂/∂{name})·d{name}/dt (the thesis takes Ṗ = 0)"))
            .kind(CheckKind::Interval)
            .soft()
            .span(s.span));
    }
    let centre = 0.5 * (table.lo + table.hi);
    let p_mid = table.at(centre);
    for i in 0..n {
        for j in 0..n {
            derived.push(Derived {
                name: format!("P[{}][{}]", i + 1, j + 1),
                value: p_mid[(i, j)],
                reference: format!("P̂({name} = {centre}) of the scheduled table"),
            });
        }
    }
    let p = p_symbols(m, n, "p");
    let dp = p_symbols(m, n, "dp");
    Some(PMat::Scheduled {
        table: Box::new(table),
        p,
        dp,
        r1: s.r1,
        var: s.var,
        p_mid,
    })
}

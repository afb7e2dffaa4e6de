//! P of the Riccati inequality (3.25): static (Remark 3.1, C1C1ᵀ bounded by w̄I over the domain)
//! or scheduled on one null-space state (Example 2, [`super::schedule`]), with their checks.

// Matrix pieces are small Vec<Vec<Id>> indexed in step with each other: index loops read as the maths.
#![allow(clippy::needless_range_loop)]

use super::schedule::{self, ScheduleError};
use super::{bound, cascade::Cascade, domain_of, enclose, PMat};
use crate::design::checks::{Check, CheckKind, Derived};
use crate::design::common::loewner;
use crate::design::common::riccati::care::{scalar_bound, solve_thesis_riccati};
use crate::design::common::riccati::lmi::{
    min_feasible_rho, riccati_residual, RhoSearch, RiccatiLmiOptions, RiccatiPoint,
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

/// How the constant W ⪰ C1(x)C1(x)ᵀ that (3.25) is solved with was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum C1BoundKind {
    /// C1 is constant: W = C1C1ᵀ itself, nothing is bounded.
    Exact,
    /// The matrix bound W̄ ⪰ C1(x)C1(x)ᵀ over the domain ([`loewner::upper_bound`]).
    Matrix,
    /// Remark 3.1's scalar bound w̄I with w̄ ≥ λmax(C1(x)C1(x)ᵀ) over the domain.
    Scalar,
}

impl C1BoundKind {
    /// The words the checks and errors use.
    pub fn describe(self) -> &'static str {
        match self {
            C1BoundKind::Exact => "W = C1C1ᵀ (constant)",
            C1BoundKind::Matrix => "W = W̄ ⪰ C1C1ᵀ over the domain (matrix bound)",
            C1BoundKind::Scalar => "W = w̄I ⪰ C1C1ᵀ over the domain (Remark 3.1's scalar bound)",
        }
    }
    /// The kind of a check that rests on the bound.
    pub fn check_kind(self) -> CheckKind {
        match self {
            C1BoundKind::Exact => CheckKind::Exact,
            C1BoundKind::Matrix | C1BoundKind::Scalar => CheckKind::Interval,
        }
    }
}

/// One constant upper bound of C1C1ᵀ over the domain.
#[derive(Clone, Debug)]
pub struct C1Bound {
    /// The matrix (3.25) is solved and certified with.
    pub w: DMatrix<f64>,
    /// How it was obtained.
    pub kind: C1BoundKind,
}

impl C1Bound {
    /// λmax(W).
    pub fn lambda_max(&self) -> f64 {
        self.w.clone().symmetric_eigenvalues().max()
    }
}

/// The constant bounds of C1C1ᵀ over the domain to solve (3.25) with, best first: C1C1ᵀ itself
/// when it is constant; otherwise the matrix bounds W̄ ([`loewner::upper_bound`]: W_c + λI and
/// W_c + D) and the scalar bound w̄I, a bound ⪰ another dropped (the inequality is monotone in W),
/// the rest tried smaller trace first. Records `w_bar` (λmax(C1C1ᵀ) for a constant C1, the
/// scalar bound's w̄ otherwise) and the tightest matrix bound.
pub fn c1_bounds(
    m: &mut Model,
    diags: &mut Diagnostics,
    d: &Data,
    derived: &mut Vec<Derived>,
) -> Option<(Vec<C1Bound>, f64)> {
    c1_vars(m, diags, d)?;
    let matrix = match loewner::upper_bound(m, d.w, "C1·C1ᵀ") {
        Ok(b) => b,
        Err(e) => {
            diags.error(m.plant_span, format!("{e}: the Riccati inequality (3.25) is certified over the domain with a constant bound of C1·C1ᵀ"));
            return None;
        }
    };
    if matrix.exact {
        let exact = C1Bound {
            w: matrix.matrix,
            kind: C1BoundKind::Exact,
        };
        let w_bar = exact.lambda_max();
        derived.push(Derived {
            name: "w_bar".into(),
            value: w_bar,
            reference: "λmax(C1C1ᵀ), C1 constant: (3.25) is solved with C1C1ᵀ itself".into(),
        });
        return Some((vec![exact], w_bar));
    }
    let w_bar = scalar_w_bar(m, diags, d, derived)?;
    let n = matrix.matrix.nrows();
    let mut candidates = vec![
        C1Bound {
            w: scalar_bound(n, w_bar),
            kind: C1BoundKind::Scalar,
        },
        C1Bound {
            w: matrix.matrix,
            kind: C1BoundKind::Matrix,
        },
    ];
    if let Some(diagonal) = matrix.diagonal {
        candidates.push(C1Bound {
            w: diagonal,
            kind: C1BoundKind::Matrix,
        });
    }
    // drop every bound that is ⪰ another (the inequality is monotone in W), smaller trace first
    let dominated = |a: &C1Bound, b: &C1Bound| (&a.w - &b.w).symmetric_eigenvalues().min() >= 0.0;
    let mut kept: Vec<C1Bound> = Vec::new();
    for (i, c) in candidates.iter().enumerate() {
        let beaten = candidates
            .iter()
            .enumerate()
            .any(|(j, o)| j != i && dominated(c, o) && (!dominated(o, c) || j < i));
        if !beaten {
            kept.push(c.clone());
        }
    }
    kept.sort_by(|a, b| a.w.trace().total_cmp(&b.w.trace()));
    if let Some(best) = kept.iter().find(|b| b.kind == C1BoundKind::Matrix) {
        derived.push(Derived {
            name: "c1_matrix_bound_lambda_max".into(),
            value: best.lambda_max(),
            reference: "λmax(W̄) of the tightest matrix bound W̄ ⪰ C1C1ᵀ over the domain (interval hull on a subdivision)".into(),
        });
        for i in 0..n {
            for j in 0..n {
                derived.push(Derived {
                    name: format!("W_bar[{}][{}]", i + 1, j + 1),
                    value: best.w[(i, j)],
                    reference: "matrix bound W̄ ⪰ C1C1ᵀ over the domain".into(),
                });
            }
        }
    }
    Some((kept, w_bar))
}

/// The symbols C1C1ᵀ depends on and their domain boxes; an error naming the first without one.
fn c1_vars(m: &Model, diags: &mut Diagnostics, d: &Data) -> Option<(Vec<Id>, Vec<Interval>)> {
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
    Some((vars, boxes))
}

/// A sound bound w̄ ≥ λmax(C1C1ᵀ) over the domain (branch and bound), recorded as `w_bar`.
fn scalar_w_bar(
    m: &mut Model,
    diags: &mut Diagnostics,
    d: &Data,
    derived: &mut Vec<Derived>,
) -> Option<f64> {
    let (vars, boxes) = c1_vars(m, diags, d)?;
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

/// The smallest ρ1 for which (3.25) with Ṗ = 0 and the constant `w` has a stabilising P ≻ 0
/// whose residual is negative definite (bisection on the CARE, relative 1e-4; `None` when even
/// ρ1 = 1e4 fails). Monotone: a larger ρ1 shrinks the −PWP/(4ρ1²) term.
pub fn rho1_min_care(
    g1: &DMatrix<f64>,
    b1: &DMatrix<f64>,
    r1: f64,
    w: &DMatrix<f64>,
) -> Option<f64> {
    let ok = |rho1: f64| static_solution(g1, b1, r1, rho1, w).is_ok();
    let (mut lo, mut hi) = (1e-3, 1e4);
    if !ok(hi) {
        return None;
    }
    if ok(lo) {
        return Some(lo);
    }
    while hi / lo > 1.0 + 1e-4 {
        let mid = (lo * hi).sqrt();
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// P ≻ 0 of (3.25) with Ṗ = 0 for the constant bound `w`, and λmax of its residual (< 0): the
/// stabilising solution of the equation with W = w + π·I, so that R(P; w) = −πP²/(4ρ1²) ≺ 0
/// strictly, and R(P; C1C1ᵀ(x)) ⪯ R(P; w) on the domain. π = 1e-6·max(λmax(w), 4ρ1²) keeps
/// that margin ≥ 1e-6·λmin(P)², above rounding, however large ρ1 is.
/// The error is the CARE status, or why P is not certified.
fn static_solution(
    g1: &DMatrix<f64>,
    b1: &DMatrix<f64>,
    r1: f64,
    rho1: f64,
    w: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, f64), String> {
    let n = g1.nrows();
    let lam_w = w.clone().symmetric_eigenvalues().max();
    let pad = 1e-6 * lam_w.max(4.0 * rho1 * rho1).max(1e-9);
    let w_design = w + scalar_bound(n, pad);
    let p = match solve_thesis_riccati(g1, b1, r1, rho1, &w_design) {
        Ok(s) if s.status.is_stabilising() => s.x,
        Ok(s) => return Err(format!("{:?} (residual {:.2e})", s.status, s.residual)),
        Err(e) => return Err(e.to_string()),
    };
    let point = RiccatiPoint {
        g: g1.clone(),
        b: b1.clone(),
        r: r1,
        w: w.clone(),
    };
    let lam = riccati_residual(&p, &point, rho1)
        .symmetric_eigenvalues()
        .max();
    let pmin = p.clone().symmetric_eigenvalues().min();
    if lam < 0.0 && pmin > 0.0 {
        Ok((p, lam))
    } else {
        Err(format!(
            "stabilising, but λmin(P) = {pmin:.3e}, λmax of the residual = {lam:.3e}"
        ))
    }
}

/// Static P: (3.25) with Ṗ = 0 and the first constant bound of C1C1ᵀ ([`c1_bounds`]) for which
/// the CARE gives a certified P; the smallest certified ρ1 of every candidate bound is recorded
/// (what the bound costs), and named in the error when none certifies.
pub fn static_p(
    m: &mut Model,
    diags: &mut Diagnostics,
    d: &Data,
    r1: f64,
    checks: &mut Vec<Check>,
    derived: &mut Vec<Derived>,
) -> Option<(DMatrix<f64>, C1Bound)> {
    let (g1, b1, rho1, span) = (d.g1.clone(), d.b1.clone(), d.rho1, d.span);
    let n = g1.nrows();
    let (bounds, w_bar) = c1_bounds(m, diags, d, derived)?;
    let mut failures = Vec::new();
    let mut chosen = None;
    for bound in &bounds {
        match static_solution(&g1, &b1, r1, rho1, &bound.w) {
            Ok((p, lam)) => {
                chosen = Some((p, lam, bound.clone()));
                break;
            }
            Err(status) => failures.push(format!("with {}: CARE {status}", bound.kind.describe())),
        }
    }
    let mut rho1_mins: Vec<(C1BoundKind, Option<f64>)> = bounds
        .iter()
        .map(|b| (b.kind, rho1_min_care(&g1, &b1, r1, &b.w)))
        .collect();
    if !bounds.iter().any(|b| b.kind == C1BoundKind::Scalar) {
        // what Remark 3.1's scalar bound would cost (it is not tried: a tighter bound is ⪯ it)
        let scalar = scalar_bound(n, w_bar);
        rho1_mins.push((C1BoundKind::Scalar, rho1_min_care(&g1, &b1, r1, &scalar)));
    }
    let Some((p, lam, bound)) = chosen else {
        let hint = match rho1_mins
            .iter()
            .filter_map(|(k, r)| r.map(|r| (k, r)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
        {
            Some((k, rho)) => {
                let w = &bounds.iter().find(|b| b.kind == *k)?.w;
                let lmi = min_feasible_rho(
                    &g1,
                    &b1,
                    r1,
                    std::slice::from_ref(w),
                    &RhoSearch {
                        lo: 1e-3,
                        hi: 1e4,
                        rel_tol: 1e-3,
                        max_steps: 40,
                    },
                    &RiccatiLmiOptions::default(),
                );
                let lmi = match lmi {
                    Ok(r) => r.rho.map_or(
                        "the LMI bisection finds no feasible ρ1 ≤ 1e4".to_string(),
                        |r| format!("the LMI (X = P⁻¹) bisection certifies from ρ1 = {r:.4}"),
                    ),
                    Err(e) => format!("the LMI bisection failed: {e}"),
                };
                format!("the smallest ρ1 with a certified P for r1 = {r1} is {rho:.4} ({}; {lmi}): raise `rho1` to at least that, or lower `r1`", k.describe())
            }
            None => format!("no ρ1 ≤ 1e4 gives a certified P for r1 = {r1}: lower `r1`"),
        };
        diags.error(d.rho1_span, format!("the Riccati inequality (3.25) has no certified solution P ≻ 0 for ρ1 = {rho1}, r1 = {r1}: {}; {hint}", failures.join("; ")));
        return None;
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
    checks.push(Check::greater(-lam, 0.0)
        .id("riccati.3.25")
        .reference("(3.25) with Ṗ = 0")
        .statement(&format!("−λmax(½(PG1 + G1ᵀP) − P(B1B1ᵀ/r1 − W/(4ρ1²))P + I) > 0 with {}, so (3.25) holds there", bound.kind.describe()))
        .kind(bound.kind.check_kind())
        .hard()
        .span(span));
    let used = bounds
        .iter()
        .position(|b| b.w == bound.w)
        .map_or((bound.kind, None), |k| rho1_mins[k]);
    record_rho1_mins(&rho1_mins, used, derived);
    for i in 0..n {
        for j in 0..n {
            derived.push(Derived {
                name: format!("P[{}][{}]", i + 1, j + 1),
                value: p[(i, j)],
                reference: "(3.25) stabilising solution".into(),
            });
        }
    }
    Some((p, bound))
}

/// `rho1_min` (the bound used) and `rho1_min_<kind>` (the best bound of each kind): the
/// smallest ρ1 with a certified P, so the report says what a bound costs.
fn record_rho1_mins(
    mins: &[(C1BoundKind, Option<f64>)],
    used: (C1BoundKind, Option<f64>),
    derived: &mut Vec<Derived>,
) {
    let what = "smallest ρ1 with a certified static P for this r1 (CARE bisection)";
    // no ρ1 ≤ 1e4 certifies: nothing to record (a non-finite number never reaches REPORT)
    if let (kind, Some(value)) = used {
        derived.push(Derived {
            name: "rho1_min".into(),
            value,
            reference: format!("{what}, {}: the bound used", kind.describe()),
        });
    }
    for (kind, suffix) in [
        (C1BoundKind::Exact, "exact"),
        (C1BoundKind::Matrix, "matrix"),
        (C1BoundKind::Scalar, "scalar"),
    ] {
        let best = mins
            .iter()
            .filter(|m| m.0 == kind)
            .filter_map(|m| m.1)
            .min_by(f64::total_cmp);
        if let Some(value) = best {
            derived.push(Derived {
                name: format!("rho1_min_{suffix}"),
                value,
                reference: format!("{what}, {}", kind.describe()),
            });
        }
    }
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

//! Bounds over the domain × parameter box × time, shared by every scheme that starts from
//! σ̇ = θ + ρ(u + η) (2.3).
//!
//! The generated law evaluates θ and ρ at the **nominal** parameters p̂ (u_c = −θ(p̂)/ρ(p̂)),
//! while the plant runs at some p in the declared box. Along the true plant
//!
//! ```text
//! σ̇ = θ(p) + ρ(p)(u + Σ c_j(p)·η_j),   c_j = (∂σ̇/∂η_j)/ρ,
//!    = ρ(p)·(u − u_c(p̂) + η_eff),     η_eff = u_c(p̂) − u_c(p) + Σ c_j(p)·η_j,
//! ```
//!
//! so every theorem about σ̇ = θ + ρ(u + η) with |η| ≤ β0 holds for the true plant with ρ(p) in
//! place of ρ and the effective bound β_eff = sup |u_c(p̂) − u_c(p)| + Σ sup |c_j(p)|·β_j
//! (η_j may take either sign: the sup over |η_j| ≤ β_j of |a + Σ c_jη_j| is exactly that sum),
//! the sup over the domain × box × time. [`effective_bound`] computes it; [`rho_range`] the signed
//! range of ρ(p) (whose sign must be that of ρ(p̂) everywhere).
//!
//! Sups are found by best-first branch and bound on interval enclosures ([`maximise`]): the
//! upper bound is sound (every cell's natural interval extension), the largest value found at a
//! cell centre says how tight it is. Kinds follow: a constant is `Exact`, anything bounded over
//! a box is `Interval`.

use crate::design::checks::CheckKind;
use crate::ir::Model;
use crate::sym::{Arena, Id};
use solvers::interval::Interval;

/// Cells a branch and bound may split before it returns its (sound) upper bound.
const MAX_CELLS: usize = 3000;

/// Relative gap between the upper bound and the best value found at which the search stops.
const REL_TOL: f64 = 1e-7;

/// The ranges every design-time bound ranges over: the `domain` boxes (a state without one is
/// unbounded and makes the bound fail), `t` (its `domain` box, else [0, ∞): the controller runs
/// from t = 0), each parameter with an interval, and a reference model's states at the domain
/// of the state they track (the reference-in-domain check proves them there).
#[derive(Clone, Debug)]
pub struct DesignBox {
    vars: Vec<(Id, Interval)>,
}

impl DesignBox {
    /// The box of a model.
    pub fn of(m: &Model) -> DesignBox {
        let mut vars: Vec<(Id, Interval)> = m.domain.clone();
        if !vars.iter().any(|v| v.0 == m.t) {
            vars.push((m.t, Interval::new(0.0, f64::INFINITY)));
        }
        for p in &m.params {
            if !vars.iter().any(|v| v.0 == p.sym.id) {
                vars.push((p.sym.id, p.interval));
            }
        }
        if let Some(r) = m.reference.as_ref().filter(|r| r.model.is_some()) {
            for (s, x) in r.syms.iter().zip(&m.states) {
                if let Some(iv) = m.domain.iter().find(|d| d.0 == x.id).map(|d| d.1) {
                    vars.push((s.id, iv));
                }
            }
        }
        DesignBox { vars }
    }

    /// The range of `s` in the box (`None`: not in it).
    pub fn get(&self, s: Id) -> Option<Interval> {
        self.vars.iter().find(|v| v.0 == s).map(|v| v.1)
    }
}

/// The result of a branch and bound: `upper` ≥ the true sup (sound), `found` ≤ it (a value taken
/// at a point of the box, `at`).
#[derive(Clone, Debug)]
pub struct Sup {
    /// Sound upper bound of the sup.
    pub upper: f64,
    /// The largest value found at a point.
    pub found: f64,
    /// Where it was found (symbol, value).
    pub at: Vec<(Id, f64)>,
    /// `Exact` for a constant, `Interval` otherwise.
    pub kind: CheckKind,
}

impl Sup {
    /// Where the largest value was found, as `x1 = …, l = …` (empty for a constant).
    pub fn witness(&self, a: &Arena) -> String {
        let parts: Vec<String> = self
            .at
            .iter()
            .map(|(s, v)| format!("{} = {v:.6}", a.display(*s)))
            .collect();
        parts.join(", ")
    }
}

/// sup of `e` over the box (`sign = 1`) or −inf of `e` (`sign = −1`), by best-first branch and
/// bound. Errors name the expression and the symbol that has no range, or say it is unbounded.
fn extreme(a: &Arena, e: Id, bx: &DesignBox, sign: f64) -> Result<Sup, String> {
    let free = a.free_syms(e);
    if let Some(s) = free.iter().find(|&&s| bx.get(s).is_none()) {
        return Err(format!(
            "`{}` depends on `{}`, which has no range: declare `domain: {{ {} in [lo, hi], … }}`",
            a.display(e),
            a.display(*s),
            a.display(*s)
        ));
    }
    let vars: Vec<(Id, Interval)> = free
        .iter()
        .map(|&s| (s, bx.get(s).unwrap_or(Interval::ENTIRE)))
        .collect();
    let hi_of = |cell: &[Interval]| -> Result<f64, String> {
        let env = |s: Id| vars.iter().position(|v| v.0 == s).map(|k| cell[k]);
        let v = a.eval_interval(e, &env).map_err(|x| x.to_string())?;
        let h = if sign > 0.0 { v.hi } else { -v.lo };
        Ok(if h.is_nan() { f64::INFINITY } else { h })
    };
    let at_centre = |cell: &[Interval]| -> Option<(f64, Vec<(Id, f64)>)> {
        // an unbounded range (t ∈ [0, ∞)) is sampled at its finite end, not at ±f64::MAX
        let at = |c: &Interval| match (c.is_finite(), c.lo.is_finite(), c.hi.is_finite()) {
            (true, _, _) => c.mid(),
            (false, true, _) => c.lo,
            (false, false, true) => c.hi,
            _ => 0.0,
        };
        let pt: Vec<(Id, f64)> = vars.iter().zip(cell).map(|(v, c)| (v.0, at(c))).collect();
        let env = |s: Id| pt.iter().find(|p| p.0 == s).map(|p| p.1);
        let v = sign * a.eval(e, &env).ok()?;
        v.is_finite().then_some((v, pt))
    };
    let root: Vec<Interval> = vars.iter().map(|v| v.1).collect();
    let root_hi = hi_of(&root)?;
    let (mut found, mut at) = at_centre(&root).unwrap_or((f64::NEG_INFINITY, Vec::new()));
    let mut open = vec![(root, root_hi)];
    let mut done: Vec<f64> = Vec::new();
    let mut cells = 0;
    while let Some(best) = (0..open.len()).max_by(|&i, &j| open[i].1.total_cmp(&open[j].1)) {
        let upper = open[best].1;
        if upper - found <= REL_TOL * found.abs().max(1.0) || cells >= MAX_CELLS {
            break;
        }
        let (cell, hi) = open.swap_remove(best);
        // split the widest finite dimension, relative to its range in the whole box
        let k = (0..cell.len())
            .filter(|&k| cell[k].is_finite() && cell[k].width() > 0.0)
            .max_by(|&i, &j| {
                let r = |k: usize| cell[k].width() / vars[k].1.width().max(f64::MIN_POSITIVE);
                r(i).total_cmp(&r(j))
            });
        let Some(k) = k else {
            done.push(hi);
            continue;
        };
        let (l, r) = cell[k].split();
        for half in [l, r] {
            let mut c = cell.clone();
            c[k] = half;
            if let Some((v, pt)) = at_centre(&c) {
                if v > found {
                    (found, at) = (v, pt);
                }
            }
            let h = hi_of(&c)?;
            open.push((c, h));
        }
        cells += 1;
    }
    let upper = open
        .iter()
        .map(|c| c.1)
        .chain(done)
        .fold(f64::NEG_INFINITY, f64::max);
    if !upper.is_finite() {
        let env = |s: Id| vars.iter().find(|v| v.0 == s).map(|v| v.1);
        let culprit = where_unbounded(a, e, &env);
        if a.sym_name(culprit).is_none() {
            return Err(format!(
                "`{}` is unbounded over the declared domain × parameter box × t: its sub-expression `{}` is unbounded although its operands are bounded (a division by a range containing 0, or a pole of tan/ln); narrow `domain` to exclude that point or rewrite the plant/surface",
                a.display(e),
                a.display(culprit)
            ));
        }
        return Err(format!(
            "`{}` is unbounded over the declared domain × parameter box × t; bound every state it uses in `domain: {{ … }}` (and `t` if it grows with time)",
            a.display(e)
        ));
    }
    let kind = if vars.is_empty() {
        CheckKind::Exact
    } else {
        CheckKind::Interval
    };
    Ok(Sup {
        upper: sign * upper,
        found: sign * found.max(f64::MIN).min(upper),
        at,
        kind,
    })
}

/// sup e over the box, by best-first branch and bound (the upper bound is sound).
pub fn maximise(a: &Arena, e: Id, bx: &DesignBox) -> Result<Sup, String> {
    extreme(a, e, bx, 1.0)
}

/// inf e over the box: `upper` is a sound *lower* bound, `found` a value taken.
pub fn minimise(a: &Arena, e: Id, bx: &DesignBox) -> Result<Sup, String> {
    extreme(a, e, bx, -1.0)
}

/// Interval enclosure of an expression over the declared domain and parameter intervals (one
/// natural interval extension, no time range: an expression in `t` needs a `t` box).
pub fn eval_over_domain(m: &Model, e: Id) -> Result<Interval, String> {
    enclose(m, e, None)
}

/// Interval enclosure of `e` over the declared domain, the parameter intervals and, when given,
/// `t ∈ t_range`. An unbounded enclosure is an error that names the sub-expression where the
/// bound is lost (a division by an interval containing 0, a pole of tan or ln) when that is the
/// cause, and asks for a `domain` only when a name has none.
pub fn enclose(m: &Model, e: Id, t_range: Option<Interval>) -> Result<Interval, String> {
    let env = |s: Id| -> Option<Interval> {
        if s == m.t {
            if let Some(tb) = t_range {
                return Some(tb);
            }
        }
        if let Some((_, iv)) = m.domain.iter().find(|(d, _)| *d == s) {
            return Some(*iv);
        }
        m.params.iter().find(|p| p.sym.id == s).map(|p| p.interval)
    };
    match m.arena.eval_interval(e, &env) {
        Ok(iv) if iv.is_finite() => Ok(iv),
        Ok(_) => {
            let culprit = where_unbounded(&m.arena, e, &env);
            if m.arena.sym_name(culprit).is_some() {
                Err(format!(
                    "`{}` is unbounded over the declared domain: `{}` has no bounded range; declare `domain: {{ {} in [lo, hi], … }}`",
                    m.arena.display(e),
                    m.arena.display(culprit),
                    m.arena.display(culprit)
                ))
            } else {
                Err(format!(
                    "`{}` is unbounded over the declared domain: its sub-expression `{}` is unbounded although its operands are bounded (a division by a range containing 0, or a pole of tan/ln); narrow `domain` to exclude that point or rewrite the plant/surface",
                    m.arena.display(e),
                    m.arena.display(culprit)
                ))
            }
        }
        Err(err) => Err(format!(
            "`{}` depends on names without a domain ({err}); declare `domain: {{ x1 in [lo, hi], … }}`",
            m.arena.display(e)
        )),
    }
}

/// The innermost sub-expression of `e` whose enclosure is unbounded while every operand's is
/// bounded (or a leaf with an unbounded range): where the bound is lost.
fn where_unbounded(a: &Arena, e: Id, env: &dyn Fn(Id) -> Option<Interval>) -> Id {
    let bounded = |x: Id| a.eval_interval(x, env).is_ok_and(|iv| iv.is_finite());
    let mut at = e;
    while let Some(&child) = a.children(at).iter().find(|&&c| !bounded(c)) {
        at = child;
    }
    at
}

/// θ, ρ and ∂σ̇/∂η_j with the parameters that carry an interval still symbolic (the plant's
/// truth); σ and a reference model at the nominal values (they are the controller's own).
#[derive(Clone, Debug)]
pub struct BoxedDynamics {
    /// θ(x, t, p).
    pub theta: Id,
    /// ρ(x, t, p).
    pub rho: Id,
    /// ∂σ̇/∂η_j (x, t, p) per uncertainty.
    pub eta: Vec<Id>,
}

/// The signed range of ρ(p) over the domain × box: (inf, sup, kind).
#[derive(Clone, Copy, Debug)]
pub struct RhoRange {
    /// A sound lower bound of ρ.
    pub lo: f64,
    /// A sound upper bound of ρ.
    pub hi: f64,
    /// How it was obtained.
    pub kind: CheckKind,
}

impl RhoRange {
    /// min |ρ| (0 when the range contains 0).
    pub fn min_abs(&self) -> f64 {
        Interval::new(self.lo, self.hi).mig()
    }
    /// max |ρ|.
    pub fn max_abs(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }
}

/// [`RhoRange`] of the true ρ(p).
pub fn rho_range(m: &Model, d: &BoxedDynamics) -> Result<RhoRange, String> {
    if let Some(r) = m.arena.as_const(d.rho) {
        return Ok(RhoRange {
            lo: r,
            hi: r,
            kind: CheckKind::Exact,
        });
    }
    let bx = DesignBox::of(m);
    let lo = minimise(&m.arena, d.rho, &bx)?;
    let hi = maximise(&m.arena, d.rho, &bx)?;
    Ok(RhoRange {
        lo: lo.upper,
        hi: hi.upper,
        kind: CheckKind::Interval,
    })
}

/// β_eff of the module docs, with its parts.
#[derive(Clone, Debug)]
pub struct Effective {
    /// sup over domain × box × t of |u_c(p̂) − u_c(p)| + Σ |c_j(p)|·β_j.
    pub beta: Sup,
    /// u_c(p̂) − u_c(p) when some interval parameter enters θ/ρ (`None`: zero).
    pub mismatch: Option<Id>,
    /// c_j(p) = (∂σ̇/∂η_j)/ρ(p) per uncertainty.
    pub coef: Vec<Id>,
}

fn simp(a: &mut Arena, e: Id) -> Id {
    a.simplify(e).map(|r| r.0).unwrap_or(e)
}

/// The parameters with an interval wider than a point.
fn interval_params(m: &Model) -> Vec<Id> {
    m.params
        .iter()
        .filter(|p| p.varies())
        .map(|p| p.sym.id)
        .collect()
}

/// β_eff for a law whose compensation is `u_c` (at p̂); `bounds[j]` is β_j of uncertainty j.
pub fn effective_bound(
    m: &mut Model,
    d: &BoxedDynamics,
    u_c: Id,
    bounds: &[Id],
) -> Result<Effective, String> {
    let ps = interval_params(m);
    let a = &mut m.arena;
    let uses_box = |a: &Arena, e: Id| ps.iter().any(|&p| a.depends_on(e, p));
    // without a compensation in the law (u_c = 0) the switching term must dominate θ/ρ itself
    let uncompensated = a.as_const(u_c) == Some(0.0);
    let mismatch = if uses_box(a, d.theta) || uses_box(a, d.rho) || uncompensated {
        let q = a.div(d.theta, d.rho);
        // u_c(p̂) − u_c(p) = u_c(p̂) + θ(p)/ρ(p)
        let s = a.add(u_c, q);
        Some(simp(a, s))
    } else {
        None
    };
    let mut total = match mismatch {
        Some(x) => a.abs(x),
        None => a.num(0.0),
    };
    let mut coef = Vec::new();
    for (&dj, &bj) in d.eta.iter().zip(bounds) {
        let c = a.div(dj, d.rho);
        let c = simp(a, c);
        coef.push(c);
        let ca = a.abs(c);
        let term = a.mul(ca, bj);
        total = a.add(total, term);
    }
    let total = simp(a, total);
    let beta = maximise(&m.arena, total, &DesignBox::of(m))?;
    Ok(Effective {
        beta,
        mismatch,
        coef,
    })
}

/// sup |d/dt (u_c(p̂) − u_c(p))| along the plant (for βd of Assumption 2.1): the chain rule over
/// the states whose ẋ does not contain the input or an uncertainty, `t`, and a reference model.
/// An error when the mismatch depends on a state whose ẋ contains u or η (its rate is not bounded
/// by the domain).
pub fn mismatch_rate(m: &mut Model, mismatch: Id) -> Result<Sup, String> {
    let rhs = m.rhs().to_vec();
    let wild: Vec<Id> = m
        .inputs
        .iter()
        .map(|u| u.id)
        .chain(m.uncertainties.iter().map(|w| w.sym.id))
        .collect();
    let a = &mut m.arena;
    let mut rate = a.diff(mismatch, m.t).map_err(|e| e.to_string())?;
    for (s, &f) in m.states.iter().zip(&rhs) {
        let dx = a.diff(mismatch, s.id).map_err(|e| e.to_string())?;
        let dx = simp(a, dx);
        if a.as_const(dx) == Some(0.0) {
            continue;
        }
        if wild.iter().any(|&w| a.depends_on(f, w)) {
            return Err(format!(
                "the compensation error u_c(p̂) − u_c(p) = {} depends on `{}`, whose rate contains the input or an uncertainty: βd of the effective disturbance is not bounded",
                a.display(mismatch),
                s.name
            ));
        }
        let t = a.mul(dx, f);
        rate = a.add(rate, t);
    }
    if let Some(r) = m.reference.as_ref() {
        if let Some(rm) = &r.model {
            for (s, &psi) in r.syms.iter().zip(&rm.rhs) {
                let dx = a.diff(mismatch, s.id).map_err(|e| e.to_string())?;
                let t = a.mul(dx, psi);
                rate = a.add(rate, t);
            }
        }
    }
    let r = a.abs(rate);
    let r = simp(a, r);
    maximise(&m.arena, r, &DesignBox::of(m))
}

/// The declared bound of every uncertainty (`rate`: of its derivative), or an error at the
/// uncertainty that lacks one; `why` names the assumption that needs it.
pub fn declared_bounds(
    m: &Model,
    rate: bool,
    why: &str,
    diags: &mut crate::diag::Diagnostics,
) -> Option<Vec<Id>> {
    let mut out = Vec::new();
    for w in &m.uncertainties {
        let b = if rate { w.rate_bound } else { w.bound };
        match b {
            Some((e, _)) => out.push(e),
            None => {
                let n = &w.sym.name;
                let form = if rate {
                    format!("|dot({n})| <= value")
                } else {
                    format!("|{n}| <= value")
                };
                diags.error(
                    w.sym.span,
                    format!("uncertainty `{n}` needs a bound `{form}` ({why})"),
                );
                return None;
            }
        }
    }
    Some(out)
}

/// (β0, βd, kind) of η_eff = u_c(p̂) − u_c(p) + Σ c_j(p)η_j (the module docs) over the domain ×
/// parameter box × t: β0 = sup |η_eff|, βd = sup |η̇_eff| ≤ sup |d/dt(u_c(p̂) − u_c(p))|
/// ([`mismatch_rate`]) + Σ sup |c_j|·βd_j (c_j constant in time: it may depend on the
/// parameters only). Closed-loop filtering's Assumption 2.1 and the super-twisting
/// condition's L = |ρ|max·βd.
pub fn effective_rate(
    m: &mut Model,
    d: &BoxedDynamics,
    u_c: Id,
    etas: &[Id],
    rates: &[Id],
) -> Result<(f64, f64, CheckKind), String> {
    let eff = effective_bound(m, d, u_c, etas)?;
    let moving: Vec<Id> = m.states.iter().map(|s| s.id).chain([m.t]).collect();
    let a = &mut m.arena;
    let mut rate = a.num(0.0);
    for (&c, &r) in eff.coef.iter().zip(rates) {
        if moving.iter().any(|&x| a.depends_on(c, x)) {
            return Err(format!("the coefficient {} of an uncertainty in σ̇/ρ depends on the state or t: its rate is not bounded by βd", a.display(c)));
        }
        let ca = a.abs(c);
        let t = a.mul(ca, r);
        rate = a.add(rate, t);
    }
    let rate = a.simplify(rate).map(|r| r.0).unwrap_or(rate);
    let mut beta_d = maximise(&m.arena, rate, &DesignBox::of(m))?;
    if let Some(x) = eff.mismatch {
        let r = mismatch_rate(m, x)?;
        beta_d.upper += r.upper;
        beta_d.kind = CheckKind::Interval;
    }
    let kind = if eff.beta.kind == CheckKind::Exact && beta_d.kind == CheckKind::Exact {
        CheckKind::Exact
    } else {
        CheckKind::Interval
    };
    Ok((eff.beta.upper, beta_d.upper, kind))
}

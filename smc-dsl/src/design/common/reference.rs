//! The reference against the domain: every bound a scheme proves over `domain` holds along the
//! closed loop only while the states stay there, and in sliding they follow the reference, so the
//! reference (each state's x_id, the given ones and the derivatives derived from them) must stay
//! inside the box of every state that has one. Explicit x_d(t): interval arithmetic on pieces of
//! the time range ("Interval"); a reference model: RK4 samples ("Sampled").

use crate::design::checks::{Check, CheckKind};
use crate::ir::{Model, Reference};
use crate::sym::Id;
use solvers::interval::Interval;

/// The remedy of a reference that leaves the declared domain.
const REMEDY: &str = "widen `domain` of the named state until it contains its reference (and the reference's derivatives for the higher states) over the whole time range (declare `t in [0, T]` in `domain` to shorten the range checked), or keep the reference inside the box";

/// Horizon of the check when neither `domain` has a `t` box nor `simulate` a `t_end`.
pub const DEFAULT_HORIZON: f64 = 1000.0;

/// Sub-intervals of the horizon for the interval enclosure of an explicit x_d(t).
const PIECES: usize = 4096;

/// The time range the check covers: the `t` box of `domain`, else `[0, t_end]`, else
/// `[0, DEFAULT_HORIZON]`; with a word saying which.
pub fn horizon(m: &Model) -> (Interval, &'static str) {
    let t_box = m.domain.iter().find(|d| d.0 == m.t).map(|d| d.1);
    if let Some(iv) = t_box.filter(|iv| iv.is_finite()) {
        return (iv, "the domain's t box");
    }
    match &m.simulate {
        Some(s) if s.t_end.is_finite() && s.t_end > 0.0 => {
            (Interval::new(0.0, s.t_end), "the simulated time range")
        }
        _ => (
            Interval::new(0.0, DEFAULT_HORIZON),
            "t ∈ [0, 1000] (no t box, no simulate)",
        ),
    }
}

/// (lowest, highest) value the reference of each state in `states` (indices) takes over the
/// horizon, and how that was established.
pub fn reach(
    m: &Model,
    r: &Reference,
    states: &[usize],
    h: Interval,
) -> (Vec<(f64, f64)>, CheckKind) {
    let mut out = vec![(f64::INFINITY, f64::NEG_INFINITY); states.len()];
    match &r.model {
        None => {
            // parameters of an explicit reference at their nominal values (as the controller uses)
            let params: Vec<(Id, Interval)> = m
                .params
                .iter()
                .map(|p| (p.sym.id, Interval::point(p.nominal)))
                .collect();
            for k in 0..PIECES {
                let at = |k: usize| h.lo + h.width() * k as f64 / PIECES as f64;
                let iv = Interval::new(at(k), if k + 1 == PIECES { h.hi } else { at(k + 1) });
                let env = |s: Id| {
                    if s == m.t {
                        Some(iv)
                    } else {
                        params.iter().find(|p| p.0 == s).map(|p| p.1)
                    }
                };
                for (slot, &q) in states.iter().enumerate() {
                    let v = r
                        .signals
                        .get(q)
                        .map_or(Ok(Interval::ENTIRE), |&e| m.arena.eval_interval(e, &env));
                    let v = v.unwrap_or(Interval::ENTIRE);
                    out[slot] = (out[slot].0.min(v.lo), out[slot].1.max(v.hi));
                }
            }
            (out, CheckKind::Interval)
        }
        Some(rm) => {
            let syms: Vec<Id> = r.syms.iter().map(|s| s.id).collect();
            let mut x = rm.init.clone();
            // at most 20 000 RK4 steps: the design runs inside the proc macro
            let dt = m.sample_time.max(h.width() / 20_000.0);
            let steps = (h.width() / dt).ceil() as usize;
            let f = |t: f64, x: &[f64]| -> Vec<f64> {
                let env = |s: Id| {
                    if s == m.t {
                        Some(t)
                    } else {
                        syms.iter().position(|&y| y == s).map(|i| x[i])
                    }
                };
                rm.rhs
                    .iter()
                    .map(|&e| m.arena.eval(e, &env).unwrap_or(f64::NAN))
                    .collect()
            };
            let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
                a.iter().zip(b).map(|(p, q)| p + s * q).collect()
            };
            // between two samples the reference is bracketed by the cubic Hermite interpolant
            // of the samples and their derivatives, widened by its error bound h⁴/384·|x⁗|, x⁗
            // estimated from the jumps of the interpolants' third derivatives (so a peak between
            // samples is not missed: issue 13, found by the soundness harness)
            let mut prev: Option<(Vec<f64>, Vec<f64>)> = None;
            let mut third: Vec<Option<f64>> = vec![None; states.len()];
            for k in 0..=steps {
                let t = h.lo + k as f64 * dt;
                let k1 = f(t, &x);
                for (slot, &q) in states.iter().enumerate() {
                    let v = x.get(q).copied().unwrap_or(f64::NAN);
                    let (mut lo, mut hi) = (v, v);
                    if let Some((px, pf)) = &prev {
                        let (a, b) = (px.get(q).copied(), pf.get(q).copied());
                        let d = k1.get(q).copied();
                        if let (Some(x0), Some(f0), Some(f1)) = (a, b, d) {
                            let (plo, phi, d3) = hermite_range(x0, v, f0, f1, dt);
                            let jump = third[slot].map_or(0.0, |p: f64| (d3 - p).abs());
                            third[slot] = Some(d3);
                            let err = 2.0 * dt.powi(4) / 384.0 * jump / dt;
                            lo = plo - err;
                            hi = phi + err;
                        }
                    }
                    if !(lo.is_finite() && hi.is_finite()) {
                        (lo, hi) = (f64::NEG_INFINITY, f64::INFINITY);
                    }
                    out[slot] = (out[slot].0.min(lo), out[slot].1.max(hi));
                }
                prev = Some((x.clone(), k1.clone()));
                let k2 = f(t + dt / 2.0, &add(&x, &k1, dt / 2.0));
                let k3 = f(t + dt / 2.0, &add(&x, &k2, dt / 2.0));
                let k4 = f(t + dt, &add(&x, &k3, dt));
                for i in 0..x.len() {
                    x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            (out, CheckKind::Sampled)
        }
    }
}

/// (min, max) over [0, h] of the cubic Hermite interpolant with values x0, x1 and slopes f0, f1
/// at the ends, and its (constant) third derivative.
fn hermite_range(x0: f64, x1: f64, f0: f64, f1: f64, h: f64) -> (f64, f64, f64) {
    // p(s) = x0 + b s + c s² + d s³ on s ∈ [0, 1], t = s h
    let b = h * f0;
    let c = 3.0 * (x1 - x0) - 2.0 * h * f0 - h * f1;
    let d = 2.0 * (x0 - x1) + h * f0 + h * f1;
    let p = |s: f64| x0 + s * (b + s * (c + s * d));
    let (mut lo, mut hi) = (x0.min(x1), x0.max(x1));
    // stationary points: b + 2c s + 3d s² = 0
    let roots: [Option<f64>; 2] = if d.abs() > 1e-300 {
        let disc = 4.0 * c * c - 12.0 * d * b;
        if disc >= 0.0 {
            let r = disc.sqrt();
            [
                Some((-2.0 * c + r) / (6.0 * d)),
                Some((-2.0 * c - r) / (6.0 * d)),
            ]
        } else {
            [None, None]
        }
    } else if c.abs() > 1e-300 {
        [Some(-b / (2.0 * c)), None]
    } else {
        [None, None]
    };
    for s in roots
        .into_iter()
        .flatten()
        .filter(|s| (0.0..=1.0).contains(s))
    {
        lo = lo.min(p(s));
        hi = hi.max(p(s));
    }
    (lo, hi, 6.0 * d / (h * h * h))
}

/// The enclosure of each explicit reference signal of `states` over t ∈ [from, ∞), the
/// parameters at their nominal values (ENTIRE where it cannot be enclosed).
fn tail_enclosure(m: &Model, r: &Reference, states: &[usize], from: f64) -> Vec<(f64, f64)> {
    let iv = Interval::new(from, f64::INFINITY);
    let env = |s: Id| {
        if s == m.t {
            Some(iv)
        } else {
            m.params
                .iter()
                .find(|p| p.sym.id == s)
                .map(|p| Interval::point(p.nominal))
        }
    };
    states
        .iter()
        .map(|&q| {
            let v = r
                .signals
                .get(q)
                .map_or(Ok(Interval::ENTIRE), |&e| m.arena.eval_interval(e, &env))
                .unwrap_or(Interval::ENTIRE);
            let lo = if v.lo.is_nan() {
                f64::NEG_INFINITY
            } else {
                v.lo
            };
            let hi = if v.hi.is_nan() { f64::INFINITY } else { v.hi };
            (lo, hi)
        })
        .collect()
}

/// (lowest, highest) value the reference of each state in `states` takes over the time range the
/// design bounds cover, how that was established, and that range in words: the horizon
/// ([`horizon`]) and, without a `t` box (the bounds then range over t ∈ [0, ∞), [`DesignBox`]),
/// [h.hi, ∞) by one interval enclosure of an explicit reference (a reference model is only
/// sampled on the horizon, and says so).
///
/// [`DesignBox`]: super::bounds::DesignBox
pub fn covered_reach(
    m: &Model,
    r: &Reference,
    states: &[usize],
) -> (Vec<(f64, f64)>, CheckKind, String) {
    let (h, what) = horizon(m);
    let (mut reached, kind) = reach(m, r, states, h);
    let t_boxed = m.domain.iter().any(|d| d.0 == m.t && d.1.is_finite());
    let tail = !t_boxed && r.model.is_none();
    if tail {
        for (slot, lohi) in tail_enclosure(m, r, states, h.hi).into_iter().enumerate() {
            reached[slot] = (reached[slot].0.min(lohi.0), reached[slot].1.max(lohi.1));
        }
    }
    let after = if tail {
        format!(
            " and, by one interval enclosure, [{}, ∞) (no `t` box: the design bounds range over t ≥ 0)",
            h.hi
        )
    } else {
        String::new()
    };
    (reached, kind, format!("{what} [{}, {}]{after}", h.lo, h.hi))
}

/// The check `id` that the reference of each state in `states` stays inside that state's
/// `domain` box over the horizon, and after it when no `t` box bounds the time: lhs = the
/// smallest distance to a box edge (negative: outside, by that much). Nothing when no listed
/// state has a box.
pub fn in_domain_check(
    m: &Model,
    r: &Reference,
    states: &[usize],
    id: &str,
    theorem: &str,
) -> Option<Check> {
    let boxed: Vec<(usize, Interval)> = states
        .iter()
        .filter_map(|&q| {
            m.domain
                .iter()
                .find(|d| d.0 == m.states[q].id)
                .map(|d| (q, d.1))
        })
        .collect();
    if boxed.is_empty() {
        return None;
    }
    let idx: Vec<usize> = boxed.iter().map(|b| b.0).collect();
    let (reached, kind, range) = covered_reach(m, r, &idx);
    let mut margin = f64::INFINITY;
    let mut worst = String::new();
    let mut names = Vec::new();
    for ((q, dom), (lo, hi)) in boxed.iter().zip(&reached) {
        let name = &m.states[*q].name;
        names.push(name.clone());
        let mg = (lo - dom.lo).min(dom.hi - hi);
        let mg = if mg.is_nan() { f64::NEG_INFINITY } else { mg };
        if mg < margin {
            margin = mg;
            worst = format!(
                "{name}d ∈ [{lo:.6}, {hi:.6}] against {name} ∈ [{}, {}]",
                dom.lo, dom.hi
            );
        }
    }
    let how = if kind == CheckKind::Sampled {
        "RK4 samples at step max(T_s, range/20000), the cubic Hermite interpolant between them widened by its error bound h⁴/384·|x⁗| with x⁗ estimated from the samples"
    } else {
        "interval arithmetic on 4096 pieces"
    };
    Some(
        Check::at_least(margin, 0.0)
            .id(id)
            .reference(theorem)
            .statement(&format!(
                "the reference of [{}] stays inside the domain over {range} (distance to the box edge ≥ 0, {how}); closest: {worst}",
                names.join(", "),
            ))
            .kind(kind)
            .hard()
            .span(r.span),
    )
}

/// `reference.in_domain` for a scheme over a state-space model: the reference of every state
/// with a `domain` box (nothing without a reference or a box).
pub fn scheme_check(m: &Model) -> Option<Check> {
    let r = m.reference.as_ref()?;
    let all: Vec<usize> = (0..m.states.len().min(r.signals.len())).collect();
    in_domain_check(
        m,
        r,
        &all,
        "reference.in_domain",
        "§2.2: the design bounds hold on `domain`",
    )
    .map(|c| c.remedy(REMEDY))
}

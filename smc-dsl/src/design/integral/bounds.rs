//! The bound conditions (a)–(c) after (4.8), asked for with `bound_conditions: all` (or `a`, `b`,
//! `c`) in `scheme: integral`.
//!
//! With V = ½eᵀPe (Remark 4.4, P from (4.15)), γ3 = q·eᵀe, the thesis' γ4 = (1/4ρ²)‖NᵀPe‖²
//! (Theorem 4.1, with the exact N(e), not the bound W̄: the smaller γ4, the safer) and
//! β_a = ‖eᵀP(I − B(HB)⁻¹H)‖·β_u(e), β_u = ‖E(e)‖_F‖w̄‖ as in β of (4.5), the margin is
//! L(e) = γ3 + γ4 − β_a.
//!
//! - (c) locally uniformly ultimately bounded: L > 0 on η1 < ‖e‖ < η2 with γ1(η2) > γ2(η1),
//!   γ1 = ½λ_min(P)s², γ2 = ½λ_max(P)s². η2 is the radius of the largest ball about 0 inside the
//!   domain; η1 is the smallest radius the toolkit certifies: L is enclosed by interval
//!   arithmetic on boxes, boxes with L_lo ≤ 0 are bisected (to a width limit) and η1 is the
//!   largest ‖e‖ on a box that stays uncertified. Sound (Interval). The ultimate bound on the
//!   sliding manifold is ε = η1·√(λ_max/λ_min).
//! - (a) globally asymptotically stable: L > 0 for every e ≠ 0. Interval boxes cannot certify
//!   this near e = 0 (L(0) = 0), so (a) passes only when β_a ≡ 0; otherwise the check reports
//!   the most negative L found at box centres (a counterexample, when negative, is a proof that
//!   (a) fails) or "not certified".
//! - (b) globally uniformly ultimately bounded: the thesis writes lim_{r→∞} sup_{‖e‖≥r}; the
//!   condition its argument needs is the lim inf, which is what is checked: β_u is enclosed over
//!   unbounded states (so the domain does not enter), β̄_u < ∞ gives
//!   (γ3 + γ4)/β_a ≥ q‖e‖/(‖P(I − B(HB)⁻¹H)‖·β̄_u) → ∞. The checked number is that slope.

use crate::design::checks::{Check, CheckKind, Derived};
use crate::diag::SpanRange;
use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;
use solvers::interval::Interval;

/// Which conditions the user asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Wanted {
    /// (a)
    pub a: bool,
    /// (b)
    pub b: bool,
    /// (c)
    pub c: bool,
}

impl Wanted {
    /// From the option's name: `all`, `a`, `b`, `c`.
    pub fn parse(name: &str) -> Option<Wanted> {
        Some(match name {
            "all" => Wanted {
                a: true,
                b: true,
                c: true,
            },
            "a" => Wanted {
                a: true,
                ..Wanted::default()
            },
            "b" => Wanted {
                b: true,
                ..Wanted::default()
            },
            "c" => Wanted {
                c: true,
                ..Wanted::default()
            },
            _ => return None,
        })
    }
}

/// What the design hands over.
pub struct BoundInput<'a> {
    /// P of (4.15) (already scaled by γ3's q).
    pub p: &'a DMatrix<f64>,
    /// M = I − B(HB)⁻¹H (constant).
    pub mm: &'a DMatrix<f64>,
    /// N(e) rows (n × l).
    pub nmat: &'a [Vec<Id>],
    /// β_u(e).
    pub beta_u: Id,
    /// γ3 = q·eᵀe.
    pub q: f64,
    /// ρ.
    pub rho: f64,
}

/// The most box evaluations the refinement may spend.
const BUDGET: usize = 200_000;

fn norm_range(b: &[Interval]) -> (f64, f64) {
    let (mut lo2, mut hi2) = (0.0f64, 0.0f64);
    for iv in b {
        let mig = if iv.lo <= 0.0 && iv.hi >= 0.0 {
            0.0
        } else {
            iv.lo.abs().min(iv.hi.abs())
        };
        let mag = iv.lo.abs().max(iv.hi.abs());
        lo2 += mig * mig;
        hi2 += mag * mag;
    }
    // outward for the rounding of the sums and roots
    (lo2.sqrt() * (1.0 - 1e-12), hi2.sqrt() * (1.0 + 1e-12))
}

/// The checks (and derived numbers) asked for, at `span`.
pub fn bound_checks(
    m: &mut Model,
    inp: &BoundInput,
    want: Wanted,
    span: SpanRange,
) -> Result<(Vec<Check>, Vec<Derived>), String> {
    let n = m.states.len();
    let xs: Vec<Id> = m.states.iter().map(|s| s.id).collect();
    let a = &mut m.arena;
    let zero = a.num(0.0);
    // Pe
    let pe: Vec<Id> = (0..n)
        .map(|i| {
            let mut s = zero;
            for (j, &x) in xs.iter().enumerate() {
                let c = inp.p[(i, j)];
                if c != 0.0 {
                    let cn = a.num(c);
                    let t = a.mul(cn, x);
                    s = a.add(s, t);
                }
            }
            s
        })
        .collect();
    // ‖eᵀPM‖
    let mut r2 = zero;
    for k in 0..n {
        let mut s = zero;
        for (i, &pi) in pe.iter().enumerate() {
            let c = inp.mm[(i, k)];
            if c != 0.0 {
                let cn = a.num(c);
                let t = a.mul(cn, pi);
                s = a.add(s, t);
            }
        }
        let sq = a.mul(s, s);
        r2 = a.add(r2, sq);
    }
    let rn = a.sqrt(r2);
    let beta_a = a.mul(rn, inp.beta_u);
    // γ4 = ‖NᵀPe‖²/(4ρ²)
    let l = inp.nmat.first().map_or(0, Vec::len);
    let mut g4 = zero;
    for c in 0..l {
        let mut s = zero;
        for (i, &pi) in pe.iter().enumerate() {
            let t = a.mul(inp.nmat[i][c], pi);
            s = a.add(s, t);
        }
        let sq = a.mul(s, s);
        g4 = a.add(g4, sq);
    }
    let k4 = a.num(1.0 / (4.0 * inp.rho * inp.rho));
    let g4 = a.mul(k4, g4);
    let mut g3 = zero;
    for &x in &xs {
        let sq = a.mul(x, x);
        g3 = a.add(g3, sq);
    }
    let qn = a.num(inp.q);
    let g3 = a.mul(qn, g3);
    let gs = a.add(g3, g4);
    let lmargin = a.sub(gs, beta_a);
    let beta_a_zero = m.arena.as_const(beta_a) == Some(0.0);

    let mut checks = Vec::new();
    let mut derived = Vec::new();
    let eig = inp.p.clone().symmetric_eigen().eigenvalues;
    let (lmin, lmax) = (eig.min(), eig.max());

    // the domain as boxes about 0
    let dom: Vec<Interval> = xs
        .iter()
        .map(|x| {
            m.domain
                .iter()
                .find(|(d, _)| d == x)
                .map(|d| d.1)
                .ok_or_else(|| {
                    "the bound conditions (4.8) need a `domain` bounding every state".to_string()
                })
        })
        .collect::<Result<_, _>>()?;
    let eta2 = dom
        .iter()
        .map(|iv| {
            if iv.lo < 0.0 && iv.hi > 0.0 {
                (-iv.lo).min(iv.hi)
            } else {
                0.0
            }
        })
        .fold(f64::INFINITY, f64::min);
    if eta2.is_nan() || eta2 <= 0.0 {
        return Err(
            "the bound conditions (4.8) are about e = 0: the domain must contain 0 in its interior"
                .into(),
        );
    }
    let eval_box = |m: &Model, b: &[Interval]| -> Result<Interval, String> {
        let env = |s: Id| xs.iter().position(|x| *x == s).map(|i| b[i]);
        m.arena
            .eval_interval(lmargin, &env)
            .map_err(|e| e.to_string())
    };
    let eval_pt = |m: &Model, p: &[f64]| -> Option<f64> {
        let env = |s: Id| xs.iter().position(|x| *x == s).map(|i| p[i]);
        m.arena.eval(lmargin, &env).ok()
    };
    // the width below which a box is not bisected: fine in 1-D/2-D, coarser in higher dimension
    // so the refinement of the L = 0 contour stays within the budget
    let rel = match n {
        1 | 2 => 1e-4,
        3 => 2e-3,
        _ => 2e-2,
    };
    let min_w = dom
        .iter()
        .map(|iv| iv.hi - iv.lo)
        .fold(f64::INFINITY, f64::min)
        * rel;
    // refinement: uncertified boxes overlapping ‖e‖ < η2 are bisected
    let mut work: Vec<Vec<Interval>> = vec![dom.clone()];
    let mut eta1: f64 = 0.0;
    let mut worst_pt = (f64::INFINITY, vec![0.0; n]);
    let mut evals = 0usize;
    let mut exhausted = false;
    while let Some(b) = work.pop() {
        let (nlo, nhi) = norm_range(&b);
        if nlo >= eta2 || nhi <= eta1 {
            continue;
        }
        evals += 1;
        let iv = eval_box(m, &b)?;
        if iv.lo > 0.0 {
            continue;
        }
        let c: Vec<f64> = b.iter().map(|x| x.mid()).collect();
        if let Some(v) = eval_pt(m, &c) {
            if v < worst_pt.0 && c.iter().any(|x| *x != 0.0) {
                worst_pt = (v, c.clone());
            }
        }
        let (k, w) = b
            .iter()
            .enumerate()
            .map(|(i, x)| (i, x.hi - x.lo))
            .fold((0, 0.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if w <= min_w || evals >= BUDGET {
            exhausted |= evals >= BUDGET;
            eta1 = eta1.max(nhi);
            continue;
        }
        let mid = b[k].mid();
        let (mut l, mut r) = (b.clone(), b);
        l[k] = Interval::new(l[k].lo, mid);
        r[k] = Interval::new(mid, r[k].hi);
        work.push(l);
        work.push(r);
    }
    let eta1 = eta1.min(eta2);
    if want.c {
        let allowed = eta2 * (lmin / lmax).sqrt();
        checks.push(Check::greater(allowed, eta1)
            .id("bound.c")
            .reference("(4.8)(c): locally uniformly ultimately bounded")
            .statement("γ3 + γ4 > β_a on η1 < ‖e‖ < η2 (interval, refined boxes) with γ1(η2) > γ2(η1): η2·√(λ_min(P)/λ_max(P)) > η1")
            .kind(CheckKind::Interval)
            .soft()
            .span(span));
        derived.push(Derived {
            name: "bound_c_eta1".into(),
            value: eta1,
            reference: if exhausted {
                "smallest η1 certified (box budget exhausted: an upper estimate)".into()
            } else {
                "smallest η1 certified by the box refinement".into()
            },
        });
        derived.push(Derived {
            name: "bound_c_eta2".into(),
            value: eta2,
            reference: "largest ball about 0 inside the domain".into(),
        });
        derived.push(Derived {
            name: "bound_c_ultimate_bound".into(),
            value: eta1 * (lmax / lmin).sqrt(),
            reference: "ε = γ1⁻¹(γ2(η1)) = η1·√(λ_max(P)/λ_min(P)): ‖e‖ ends up ≤ ε on the sliding manifold".into(),
        });
    }
    if want.a {
        // L(0) = 0: boxes never certify (a) near 0; pass only when β_a ≡ 0
        let (lhs, kind, statement) = if beta_a_zero {
            (
                1.0,
                CheckKind::Exact,
                "β_a ≡ 0 (no unmatched η_u), so γ3 + γ4 > β_a = 0 for e ≠ 0",
            )
        } else if worst_pt.0 < 0.0 {
            (
                worst_pt.0,
                CheckKind::Sampled,
                "γ3 + γ4 − β_a > 0 for all e ≠ 0: violated at a point (the lhs is L there; a counterexample)",
            )
        } else {
            (
                0.0,
                CheckKind::Interval,
                "γ3 + γ4 − β_a > 0 for all e ≠ 0: not certified near e = 0 (interval boxes cannot, L(0) = 0)",
            )
        };
        checks.push(
            Check::greater(lhs, 0.0)
                .id("bound.a")
                .reference("(4.8)(a): globally asymptotically stable sliding manifold")
                .statement(statement)
                .kind(kind)
                .soft()
                .span(span),
        );
        if worst_pt.0 < 0.0 {
            derived.push(Derived {
                name: "bound_a_counterexample_norm".into(),
                value: worst_pt.1.iter().map(|x| x * x).sum::<f64>().sqrt(),
                reference: "‖e‖ at the point where γ3 + γ4 < β_a".into(),
            });
        }
    }
    if want.b {
        let unbounded = |s: Id| -> Option<Interval> {
            xs.contains(&s)
                .then(|| Interval::new(f64::NEG_INFINITY, f64::INFINITY))
        };
        let bu = m
            .arena
            .eval_interval(inp.beta_u, &unbounded)
            .map(|iv| iv.hi)
            .unwrap_or(f64::INFINITY);
        let pm = inp.p * inp.mm;
        let pmn = pm.clone().svd(false, false).singular_values.max() * (1.0 + 1e-9);
        let slope = if bu.is_finite() && pmn * bu > 0.0 {
            inp.q / (pmn * bu)
        } else if bu.is_finite() {
            f64::MAX
        } else {
            0.0
        };
        checks.push(Check::greater(slope, 0.0)
            .id("bound.b")
            .reference("(4.8)(b): globally uniformly ultimately bounded (lim inf form)")
            .statement("β_u bounded on Rⁿ (interval over unbounded states), so (γ3 + γ4)/β_a ≥ s·‖e‖ → ∞ with s = q/(‖P(I − B(HB)⁻¹H)‖·sup β_u) > 0")
            .kind(CheckKind::Interval)
            .soft()
            .span(span));
        if slope > 0.0 && slope < f64::MAX {
            derived.push(Derived {
                name: "bound_b_radius".into(),
                value: 1.0 / slope,
                reference: "(γ3 + γ4)/β_a > 1 for every ‖e‖ > this radius".into(),
            });
        }
    }
    Ok((checks, derived))
}

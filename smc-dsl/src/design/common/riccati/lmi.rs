//! The thesis' Riccati inequalities (3.25) and (4.15) as LMIs, built on the general LMI layer
//! [`solvers::lmi`] (the Schur form, the objective and the ρ search are design choices of the
//! thesis' schemes and live here).
//!
//! With `Ṗ = 0` both read
//!
//! ```text
//! R(P) = ½(PG + GᵀP) − P (BBᵀ/r − W/(4ρ²)) P + I ⪯ 0,   P ≻ 0,
//! ```
//!
//! with `(G, B, r, W) = (G₁, B₁, r₁, C₁C₁ᵀ)` in chapter 3 (attenuation ρ₁) and
//! `(F, B, r, NNᵀ)` in chapter 4. `R` is not affine in `P` (the `−P BBᵀP/r`
//! term), so we pass to `X = P⁻¹`: the congruence `2·X R(P) X` gives
//! `GX + XGᵀ − 2BBᵀ/r + W/(2ρ²) + 2X² ⪯ 0`, and the Schur complement with
//! `2X² = X (½I)⁻¹ X` gives the LMI in `X`
//!
//! ```text
//! M(X) = [ −(GX + XGᵀ) + 2BBᵀ/r − W/(2ρ²)   X  ]
//!        [              X                   ½I ]  ⪰ margin·I.
//! ```
//!
//! **Keeping `P = X⁻¹`.** The feasible `X` form a bounded convex set whose
//! *smallest* elements approach the singular `X = 0` (`P → ∞`), so minimising
//! `trace X` is useless, and a bare feasibility point can be nearly singular.
//! We impose `X ⪰ I/p_max` (equivalently `P ⪯ p_max·I`, a bound on the
//! controller gain `Bᵀ P / r`), and by default **maximise `trace X`**: for a
//! strict solution the stabilising Riccati solution `P₊` is the smallest `P`
//! satisfying `R(P) ⪯ 0`, so the largest `X` approaches `P₊⁻¹` as the margin
//! shrinks, giving the smallest-gain `P` the inequality allows. The margin
//! keeps the point strictly inside (`M ⪰ margin·I` implies `R(P) ≺ 0`).
//! Alternatively [`RiccatiObjective::MaxMargin`] maximises the margin itself.
//!
//! **Robustness.** `M` is affine in `W`, so imposing `M(X; Wₖ) ⪰ margin·I`
//! with a common `X` for every vertex `Wₖ` of a convex set (e.g. a sound
//! enclosure of `{C₁(x)C₁(x)ᵀ : x ∈ domain}`) proves the inequality on the
//! whole convex hull. [`RiccatiPoint`] also lets `G`, `B`, `r` vary per point.
//!
//! **Attenuation.** Feasibility is monotone in ρ (a larger ρ shrinks the
//! `W/(2ρ²)` term, `W ⪰ 0`), so [`min_feasible_rho`] bisects on ρ; a point
//! counts as feasible only when solved *and* certified.
//!
//! Every solution is checked in the original coordinates: `P = X⁻¹` and
//! `λ_max(R(P))` at every point (it must be negative).

use nalgebra::DMatrix;
use solvers::lmi::{
    sym_eigs, LinExpr, LmiError, LmiProblem, LmiSolution, LmiStatus, MatExpr, SolveOptions, SymVar,
};

/// One point at which the Riccati inequality is imposed.
#[derive(Clone, Debug, PartialEq)]
pub struct RiccatiPoint {
    /// System matrix `G₁` (ch. 3) or `F` (ch. 4), `n × n`.
    pub g: DMatrix<f64>,
    /// Input matrix `B`, `n × m`.
    pub b: DMatrix<f64>,
    /// Control weight `r > 0`.
    pub r: f64,
    /// Disturbance term `W = C₁C₁ᵀ` or `NNᵀ`, `n × n`, symmetric PSD.
    pub w: DMatrix<f64>,
}

/// What to optimise over the feasible `X`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RiccatiObjective {
    /// Maximise `trace X`: `P = X⁻¹` as small as allowed (smallest gains).
    #[default]
    MinGain,
    /// Maximise `t` subject to `M(X) ⪰ t·I` at every point (most robust `X`);
    /// feasible only if the optimal `t` reaches `margin`.
    MaxMargin,
}

/// Options of the Riccati LMIs.
#[derive(Clone, Debug, PartialEq)]
pub struct RiccatiLmiOptions {
    /// `M(X) ⪰ margin·I` at every point (`> 0` for a strict inequality). It
    /// must exceed the solver tolerance (≈ 1e-8) for the result to be
    /// certified: with a margin at rounding level the optimum sits on the
    /// boundary and `R(P) ≺ 0` cannot be confirmed.
    pub margin: f64,
    /// Bound `P ⪯ p_max·I`, imposed as `X ⪰ I/p_max`.
    pub p_max: f64,
    /// Objective.
    pub objective: RiccatiObjective,
    /// Clarabel settings.
    pub solve: SolveOptions,
}

impl Default for RiccatiLmiOptions {
    fn default() -> Self {
        Self {
            margin: 1e-6,
            p_max: 1e6,
            objective: RiccatiObjective::MinGain,
            solve: SolveOptions::default(),
        }
    }
}

/// Result of a Riccati LMI.
// `x` is read by the tests only (and shown by `Debug`): the point the LMI solved for.
#[allow(dead_code)]
#[derive(Clone, Debug)]
pub struct RiccatiLmiSolution {
    /// The underlying LMI solution (status, residuals, certificate).
    pub lmi: LmiSolution,
    /// `X` at the returned point (`None` for infeasibility certificates).
    pub x: Option<DMatrix<f64>>,
    /// `P = X⁻¹` when `X` is invertible.
    pub p: Option<DMatrix<f64>>,
    /// `λ_max(R(P))` at every point, in order (empty without `P`).
    pub riccati_max_eig: Vec<f64>,
    /// Solved, LMI certificate holds, `λ_min(P) > 0` and every `λ_max(R(P)) < 0`.
    pub certified: bool,
}

fn check_point(k: usize, pt: &RiccatiPoint, n: usize) -> Result<(), LmiError> {
    let dim = |what, exp: (usize, usize), got: (usize, usize)| {
        if exp == got {
            Ok(())
        } else {
            Err(LmiError::Dimension {
                what,
                expected: exp,
                got,
            })
        }
    };
    dim("G must be n × n", (n, n), pt.g.shape())?;
    dim("B must have n rows", (n, pt.b.ncols()), pt.b.shape())?;
    dim("W must be n × n", (n, n), pt.w.shape())?;
    if !(pt.r > 0.0 && pt.r.is_finite()) {
        return Err(LmiError::InvalidParameter {
            name: "r",
            value: pt.r,
            why: "must be finite and > 0",
        });
    }
    let finite =
        pt.g.iter()
            .chain(pt.b.iter())
            .chain(pt.w.iter())
            .all(|v| v.is_finite());
    if !finite {
        return Err(LmiError::NonFinite(format!("Riccati point {k}")));
    }
    Ok(())
}

/// `R(P) = ½(PG + GᵀP) − P (BBᵀ/r − W/(4ρ²)) P + I` (the thesis' left-hand side).
pub fn riccati_residual(p: &DMatrix<f64>, pt: &RiccatiPoint, rho: f64) -> DMatrix<f64> {
    let s = &pt.b * pt.b.transpose() / pt.r - &pt.w / (4.0 * rho * rho);
    let n = p.nrows();
    (p * &pt.g + pt.g.transpose() * p) * 0.5 - p * s * p + DMatrix::identity(n, n)
}

/// The Schur-form LMI block `M(X)` at one point (see the module docs).
fn schur_block(pt: &RiccatiPoint, x: SymVar, rho: f64) -> Result<MatExpr, LmiError> {
    let n = x.dim();
    let xe = MatExpr::var(x);
    let gx = xe.lmul(&pt.g)?;
    let lyap = gx.add(&gx.transpose())?; // GX + XGᵀ
    let c = &pt.b * pt.b.transpose() * (2.0 / pt.r) - &pt.w / (2.0 * rho * rho);
    let top_left = lyap.scale(-1.0).add_const(&c)?;
    MatExpr::blocks(&[
        vec![top_left, xe.clone()],
        vec![xe, MatExpr::identity(n, 0.5)],
    ])
}

/// Solves the Riccati inequality at every point of `points` with a common `P`.
pub fn riccati_inequality_lmi_points(
    points: &[RiccatiPoint],
    rho: f64,
    opts: &RiccatiLmiOptions,
) -> Result<RiccatiLmiSolution, LmiError> {
    let Some(first) = points.first() else {
        return Err(LmiError::Dimension {
            what: "at least one Riccati point",
            expected: (1, 0),
            got: (0, 0),
        });
    };
    if !(rho > 0.0 && rho.is_finite()) {
        return Err(LmiError::InvalidParameter {
            name: "rho",
            value: rho,
            why: "must be finite and > 0",
        });
    }
    if !(opts.p_max > 0.0 && opts.p_max.is_finite()) {
        return Err(LmiError::InvalidParameter {
            name: "p_max",
            value: opts.p_max,
            why: "must be finite and > 0",
        });
    }
    let n = first.g.nrows();
    for (k, pt) in points.iter().enumerate() {
        check_point(k, pt, n)?;
    }
    let mut prob = LmiProblem::new();
    let x = prob.sym_var(n);
    let t = (opts.objective == RiccatiObjective::MaxMargin).then(|| prob.scalar_var());
    for (k, pt) in points.iter().enumerate() {
        let m = schur_block(pt, x, rho)?;
        match t {
            Some(t) => prob.add_lmi(
                &format!("riccati[{k}]"),
                m.sub(&MatExpr::scalar(t, DMatrix::identity(2 * n, 2 * n)))?,
                0.0,
            )?,
            None => prob.add_lmi(&format!("riccati[{k}]"), m, opts.margin)?,
        }
    }
    prob.add_lmi("X >= I/p_max", MatExpr::var(x), 1.0 / opts.p_max)?;
    match t {
        Some(t) => prob.maximize(LinExpr::scalar(t, 1.0)),
        None => prob.maximize(LinExpr::trace(&MatExpr::var(x))?),
    }
    let lmi = prob.solve(&opts.solve)?;
    let xv = lmi.certificate.is_some().then(|| lmi.sym_value(x));
    let p = xv
        .as_ref()
        .and_then(|xv| xv.clone().try_inverse())
        .map(|p| (&p + p.transpose()) * 0.5);
    let riccati_max_eig: Vec<f64> = match &p {
        Some(p) => points
            .iter()
            .map(|pt| {
                sym_eigs(&riccati_residual(p, pt, rho))
                    .0
                    .last()
                    .copied()
                    .unwrap_or(f64::NAN)
            })
            .collect(),
        None => Vec::new(),
    };
    let margin_ok = match t {
        Some(t) => lmi.scalar_value(t) >= opts.margin,
        None => true,
    };
    let p_pd = p
        .as_ref()
        .is_some_and(|p| sym_eigs(p).0.first().is_some_and(|&l| l > 0.0));
    let certified = lmi.is_certified()
        && margin_ok
        && p_pd
        && !riccati_max_eig.is_empty()
        && riccati_max_eig.iter().all(|&l| l < 0.0);
    Ok(RiccatiLmiSolution {
        lmi,
        x: xv,
        p,
        riccati_max_eig,
        certified,
    })
}

/// The Riccati inequality for fixed `G` (`a`), `B`, `r` and a list of
/// disturbance terms `W = CCᵀ` (or `NNᵀ`), one LMI per `W`, common `P`.
/// Pass one `W` for the nominal problem, or the vertices of an enclosure for
/// the robust one.
pub fn riccati_inequality_lmi(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: f64,
    rho: f64,
    cc_t: &[DMatrix<f64>],
    opts: &RiccatiLmiOptions,
) -> Result<RiccatiLmiSolution, LmiError> {
    riccati_inequality_lmi_points(&points_of(a, b, r, cc_t), rho, opts)
}

/// Bisection settings for [`min_feasible_rho`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RhoSearch {
    /// Lower end of the bracket (> 0).
    pub lo: f64,
    /// Upper end of the bracket; must be feasible.
    pub hi: f64,
    /// Stop when `hi − lo ≤ rel_tol·hi`.
    pub rel_tol: f64,
    /// Bisection step limit.
    pub max_steps: usize,
}

impl Default for RhoSearch {
    fn default() -> Self {
        Self {
            lo: 1e-3,
            hi: 1e3,
            rel_tol: 1e-4,
            max_steps: 60,
        }
    }
}

/// Result of [`min_feasible_rho`].
// The bracket's lower end, the solution and the history are read by the tests only (and shown
// by `Debug`): the designs use the certified ρ.
#[allow(dead_code)]
#[derive(Clone, Debug)]
pub struct RhoResult {
    /// Smallest ρ found feasible (certified), `None` if even `hi` is not.
    pub rho: Option<f64>,
    /// Largest ρ found not certified feasible (the bracket's lower end).
    pub rho_infeasible: Option<f64>,
    /// The certified solution at `rho` (or the failed one at `hi`).
    pub solution: RiccatiLmiSolution,
    /// Every ρ tried, with its status and whether it was certified.
    pub history: Vec<(f64, LmiStatus, bool)>,
}

/// Smallest attenuation level ρ for which the (robust) Riccati LMI is
/// certified feasible, by bisection on `[search.lo, search.hi]`.
pub fn min_feasible_rho_points(
    points: &[RiccatiPoint],
    search: &RhoSearch,
    opts: &RiccatiLmiOptions,
) -> Result<RhoResult, LmiError> {
    if !(search.lo > 0.0 && search.hi > search.lo && search.hi.is_finite()) {
        return Err(LmiError::InvalidParameter {
            name: "rho bracket",
            value: search.lo,
            why: "need 0 < lo < hi < ∞",
        });
    }
    let mut history = Vec::new();
    let run = |rho: f64, history: &mut Vec<_>| -> Result<RiccatiLmiSolution, LmiError> {
        let s = riccati_inequality_lmi_points(points, rho, opts)?;
        history.push((rho, s.lmi.status, s.certified));
        Ok(s)
    };
    let top = run(search.hi, &mut history)?;
    if !top.certified {
        return Ok(RhoResult {
            rho: None,
            rho_infeasible: Some(search.hi),
            solution: top,
            history,
        });
    }
    let bottom = run(search.lo, &mut history)?;
    if bottom.certified {
        return Ok(RhoResult {
            rho: Some(search.lo),
            rho_infeasible: None,
            solution: bottom,
            history,
        });
    }
    let (mut lo, mut hi, mut best) = (search.lo, search.hi, top);
    for _ in 0..search.max_steps {
        if hi - lo <= search.rel_tol * hi {
            break;
        }
        let mid = (lo * hi)
            .sqrt()
            .max(lo + 0.25 * (hi - lo))
            .min(hi - 0.25 * (hi - lo));
        let s = run(mid, &mut history)?;
        if s.certified {
            hi = mid;
            best = s;
        } else {
            lo = mid;
        }
    }
    Ok(RhoResult {
        rho: Some(hi),
        rho_infeasible: Some(lo),
        solution: best,
        history,
    })
}

/// [`min_feasible_rho_points`] for fixed `G`, `B`, `r` and a list of `W = CCᵀ`.
pub fn min_feasible_rho(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: f64,
    cc_t: &[DMatrix<f64>],
    search: &RhoSearch,
    opts: &RiccatiLmiOptions,
) -> Result<RhoResult, LmiError> {
    min_feasible_rho_points(&points_of(a, b, r, cc_t), search, opts)
}

/// One Riccati point per C1C1ᵀ bound of a single (G, B, r).
fn points_of(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: f64,
    cc_t: &[DMatrix<f64>],
) -> Vec<RiccatiPoint> {
    cc_t.iter()
        .map(|w| RiccatiPoint {
            g: a.clone(),
            b: b.clone(),
            r,
            w: w.clone(),
        })
        .collect()
}

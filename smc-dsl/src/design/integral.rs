//! Integral sliding-mode control (thesis chapter 4, (4.1)–(4.15)).
//!
//! The plant is declared componentwise in error coordinates (the states are `e`, as in §4.4) with
//! uncertainty symbols whose roles the scheme names: `input_uncertainty` is ΔB (it must enter as
//! B·ΔB·u), `matched` is η_m (it must enter as B·η_m), every other uncertainty is a component of
//! w in η_u = E(e)w (§4.3). The toolkit extracts f(e) = ė|_{u=0, uncertainties=0}, B(e) = ∂ė/∂u and
//! E(e) = ∂ė/∂w symbolically and checks each structural claim.
//!
//! f may be nonlinear with f(0) = 0 (Remark 4.4's F(e)e; (4.15) is then certified at the vertices
//! of the Jacobian's interval hull, see [`super::integral_nonlinear`]); B must be constant for the
//! integral surface (the linear baseline accepts B(e)).
//!
//! Design: N = (I − B(HB)⁻¹H)E, a sound constant Loewner bound W̄ ⪰ N(e)N(e)ᵀ over the domain
//! (subdivided interval enclosure, see [`nn_bound`]), P from the Riccati LMI (4.15) with W̄, checked
//! in the original coordinates; κ = −(1/r)BᵀPe (4.10); the per-sample gain β (4.5). The
//! conventional linear surface σ = He with κ = −(HB)⁻¹Hf (§4.4's baseline) is `surface: linear`.
//!
//! m ≥ 1 inputs: H is m×n, HB m×m (see [`super::integral_hb`] for its inverse and the gain of β)
//! and the unit vector is u_s = −β(HB)ᵀσ/‖(HB)ᵀσ‖ (4.5); with m = 1 it is −β·sign(HB·σ). With a
//! boundary layer φ the magnitude is scaled by min(1, ‖σ‖/φ), which for m = 1 is
//! −β·sign(HB)·sat(σ/φ). ΔB = δ·I_m for one scalar `input_uncertainty` δ (‖ΔB‖ = |δ|); η_m has one
//! named component per input (`matched: [eta1, eta2]`).

use super::checks::{Check, CheckKind, Derived, DesignReport, Severity};
use super::classic::eval_over_domain;
use super::integral_bounds;
use super::integral_hb;
use super::integral_nonlinear;
use super::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{Model, OptionValue};
use crate::sym::{Arena, Id};
use nalgebra::DMatrix;
use solvers::interval::Interval;
use solvers::lmi::riccati::{
    min_feasible_rho_points, riccati_inequality_lmi, riccati_inequality_lmi_points,
    riccati_residual, RhoSearch, RiccatiLmiOptions, RiccatiPoint,
};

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
    /// Boundary layer φ of the saturation (None: the unit vector itself).
    pub phi: Option<f64>,
    /// P (integral form).
    pub p: Option<DMatrix<f64>>,
    /// Report.
    pub report: DesignReport,
    /// Time spent in the LMI solver (s), for the expansion-time report.
    pub solver_seconds: f64,
}

fn err<T>(diags: &mut Diagnostics, at: SpanRange, msg: impl std::fmt::Display) -> Option<T> {
    diags.error(at, msg);
    None
}

/// A role option naming one uncertainty (`matched: eta`).
fn role(
    o: &Options,
    key: &str,
    m: &Model,
    diags: &mut Diagnostics,
) -> Option<Option<(usize, SpanRange)>> {
    let Some(opt) = o.get(key) else {
        return Some(None);
    };
    let found = match &opt.value {
        OptionValue::Name(n) => m.uncertainties.iter().position(|w| &w.sym.name == n),
        OptionValue::Expr(e) => m.uncertainties.iter().position(|w| w.sym.id == *e),
        _ => None,
    };
    match found {
        Some(i) => Some(Some((i, opt.span))),
        None => err(
            diags,
            opt.span,
            format!("`{key}` must name one declared uncertainty (`{key}: eta` with `uncertainty: {{ |eta| <= … }}`)"),
        ),
    }
}

/// A role option naming one uncertainty per input (`matched: eta` for m = 1,
/// `matched: [eta1, eta2]` for m = 2).
fn roles(
    o: &Options,
    key: &str,
    m: &Model,
    diags: &mut Diagnostics,
) -> Option<Option<(Vec<usize>, SpanRange)>> {
    let Some(opt) = o.get(key) else {
        return Some(None);
    };
    if let OptionValue::Names(v) = &opt.value {
        let idx: Option<Vec<usize>> = v
            .iter()
            .map(|(_, id)| m.uncertainties.iter().position(|w| w.sym.id == *id))
            .collect();
        return match idx {
            Some(i) => Some(Some((i, opt.span))),
            None => err(
                diags,
                opt.span,
                format!("`{key}` must name declared uncertainties"),
            ),
        };
    }
    role(o, key, m, diags).map(|r| r.map(|(i, sp)| (vec![i], sp)))
}

/// Points of the domain grid (3 per state) for sampled structural checks.
fn grid(m: &Model) -> Vec<Vec<(Id, f64)>> {
    let mut pts: Vec<Vec<(Id, f64)>> = vec![Vec::new()];
    for s in &m.states {
        let iv = m
            .domain
            .iter()
            .find(|(d, _)| *d == s.id)
            .map_or(Interval::new(-1.0, 1.0), |d| d.1);
        let vals = [iv.lo, 0.5 * (iv.lo + iv.hi), iv.hi];
        pts = pts
            .into_iter()
            .flat_map(|p| {
                vals.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push((s.id, *v));
                    q
                })
            })
            .collect();
    }
    pts
}

/// Whether `e` is zero: symbolically (Exact), or at every grid point with u = 1.3, t = 0.7 and
/// the other symbols 0.4 (Sampled).
fn is_zero(m: &Model, e: Id) -> (bool, CheckKind) {
    if let Some(c) = m.arena.as_const(e) {
        return (c == 0.0, CheckKind::Exact);
    }
    let ok = grid(m).iter().all(|p| {
        let env = |s: Id| -> Option<f64> {
            Some(p.iter().find(|(d, _)| *d == s).map_or(
                if m.inputs.iter().any(|u| u.id == s) {
                    1.3
                } else if s == m.t {
                    0.7
                } else {
                    0.4
                },
                |d| d.1,
            ))
        };
        m.arena.eval(e, &env).is_ok_and(|v| v.abs() <= 1e-12)
    });
    (ok, CheckKind::Sampled)
}

/// A sound constant bound W̄ ⪰ W(e) = N(e)N(e)ᵀ for every e in the domain, and a lower estimate
/// of max σ_max(N)² (at the box centres), and whether W is constant.
///
/// Each entry of W is enclosed by interval arithmetic on every box of a subdivision of the
/// domain along the states W depends on (≤ 4096 boxes). On a box, W − W_mid has entries bounded
/// by the radii, so W ⪯ W_mid + diag(Σ_j rad_ij) (Gershgorin). With the centre W_c of all boxes'
/// midpoints, W ⪯ W_c + λ I with λ = max_k λ_max(W_k − W_c), one LMI point instead of thousands.
/// The LMI is monotone in W (the −W/(2ρ²) term), so a P certified at W̄ is certified for all e.
pub fn nn_bound(m: &Model, w: &[Vec<Id>]) -> Result<(DMatrix<f64>, f64, bool), String> {
    let n = w.len();
    let consts: Option<Vec<f64>> = w.iter().flatten().map(|&e| m.arena.as_const(e)).collect();
    if let Some(c) = consts {
        let wm = DMatrix::from_row_slice(n, n, &c);
        let l = wm.clone().symmetric_eigen().eigenvalues.max();
        return Ok((wm, l, true));
    }
    let mut vars: Vec<Id> = Vec::new();
    for &e in w.iter().flatten() {
        for s in m.arena.free_syms(e) {
            if !vars.contains(&s) {
                vars.push(s);
            }
        }
    }
    let ranges: Vec<Interval> = vars
        .iter()
        .map(|v| {
            m.domain
                .iter()
                .find(|(d, _)| d == v)
                .map(|d| d.1)
                .ok_or_else(|| {
                    format!(
                        "N(e)N(e)ᵀ depends on `{}`, which has no `domain` bound; declare `domain: {{ {} in [lo, hi], … }}`",
                        m.arena.sym_name(*v).unwrap_or("?"),
                        m.arena.sym_name(*v).unwrap_or("x1")
                    )
                })
        })
        .collect::<Result<_, _>>()?;
    let k = match vars.len() {
        1 => 4096,
        2 => 64,
        3 => 16,
        4 => 8,
        _ => 2,
    };
    let total = (k as u64).pow(vars.len() as u32).min(1 << 16);
    let mut boxes: Vec<(DMatrix<f64>, DMatrix<f64>)> = Vec::new();
    for idx in 0..total {
        let mut rem = idx;
        let sub: Vec<Interval> = ranges
            .iter()
            .map(|r| {
                let i = (rem % k as u64) as f64;
                rem /= k as u64;
                let h = (r.hi - r.lo) / k as f64;
                Interval::new(r.lo + i * h, (r.lo + (i + 1.0) * h).min(r.hi))
            })
            .collect();
        let env = |s: Id| -> Option<Interval> { vars.iter().position(|v| *v == s).map(|i| sub[i]) };
        let mut mid = DMatrix::zeros(n, n);
        let mut rad = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let iv = m
                    .arena
                    .eval_interval(w[i][j], &env)
                    .map_err(|e| e.to_string())?;
                if !iv.is_finite() {
                    return Err("N(e)N(e)ᵀ is unbounded over the domain".into());
                }
                mid[(i, j)] = 0.5 * (iv.lo + iv.hi);
                // rounding of the midpoint is covered by widening the radius
                rad[(i, j)] = 0.5 * (iv.hi - iv.lo) * (1.0 + 1e-12) + 1e-15 * mid[(i, j)].abs();
            }
        }
        let mid = (&mid + mid.transpose()) * 0.5;
        boxes.push((mid, rad));
    }
    let count = boxes.len() as f64;
    let centre = boxes
        .iter()
        .fold(DMatrix::zeros(n, n), |acc, (mid, _)| acc + mid)
        / count;
    let mut lambda = f64::NEG_INFINITY;
    let mut smax2: f64 = 0.0;
    for (mid, rad) in &boxes {
        let mut d = mid - &centre;
        for i in 0..n {
            d[(i, i)] += (0..n).map(|j| rad[(i, j)]).sum::<f64>();
        }
        let d = (&d + d.transpose()) * 0.5;
        lambda = lambda.max(d.symmetric_eigen().eigenvalues.max());
        smax2 = smax2.max(mid.clone().symmetric_eigen().eigenvalues.max());
    }
    // a tiny relative pad covers the rounding of the eigenvalue computation
    let lambda = lambda.max(0.0) * (1.0 + 1e-9) + 1e-12;
    Ok((centre + DMatrix::identity(n, n) * lambda, smax2, false))
}

/// Numbers of a list option `H: [1, 2]`.
fn list(o: &Options, key: &str, diags: &mut Diagnostics) -> Option<Option<Vec<f64>>> {
    let Some(opt) = o.get(key) else {
        return Some(None);
    };
    match &opt.value {
        OptionValue::List(v) => Some(Some(v.clone())),
        OptionValue::Num(v) => Some(Some(vec![*v])),
        _ => err(
            diags,
            opt.span,
            format!("`{key}` takes a list of numbers `[h1, …, hn]`"),
        ),
    }
}

/// The uncertainties' bounds, nominal parameters folded.
fn bound_of(m: &mut Model, i: usize, diags: &mut Diagnostics) -> Option<Id> {
    let w = m.uncertainties[i].clone();
    let Some((b, _)) = w.bound else {
        return err(
            diags,
            w.sym.span,
            format!(
                "uncertainty `{}` needs a bound `|{}| <= …` (Assumption 4.1)",
                w.sym.name, w.sym.name
            ),
        );
    };
    fold_params(m, b)
}

fn fold_params(m: &mut Model, e: Id) -> Option<Id> {
    let sub: Vec<(Id, Id)> = m
        .params
        .clone()
        .iter()
        .map(|p| (p.sym.id, m.arena.num(p.nominal)))
        .collect();
    m.arena.substitute(e, &sub).ok()
}

/// Design `scheme: integral { r, rho, gamma3?, alpha, matched?, input_uncertainty?,
/// boundary_layer?, surface: integral | linear }` with `surface: sigma = h1*e1 + … ` giving H.
pub fn design_integral(m: &mut Model, diags: &mut Diagnostics) -> Option<IntegralDesign> {
    let scheme = m.scheme.clone();
    let o = Options::new(&scheme.options, scheme.span, "scheme `integral`");
    let form = match o.get("surface") {
        None => Some(SurfaceForm::Integral),
        Some(opt) => match &opt.value {
            OptionValue::Name(n) if n == "integral" => Some(SurfaceForm::Integral),
            OptionValue::Name(n) if n == "linear" => Some(SurfaceForm::Linear),
            _ => err(
                diags,
                opt.span,
                "`surface` is `integral` ((4.4), the default) or `linear` (σ = He, κ = −(HB)⁻¹Hf)",
            ),
        },
    };
    let r = o.optional_positive("r", diags);
    let rho = o.optional_positive("rho", diags);
    let q = o.optional_positive("gamma3", diags).unwrap_or(1.0);
    let alpha = o.positive("alpha", diags);
    let phi = o.optional_positive("boundary_layer", diags);
    let matched = roles(&o, "matched", m, diags);
    let input_unc = role(&o, "input_uncertainty", m, diags);
    let h_opt = list(&o, "H", diags);
    let want = match o.get("bound_conditions") {
        None => Some(None),
        Some(opt) => match &opt.value {
            OptionValue::Name(nm) => match integral_bounds::Wanted::parse(nm) {
                Some(w) => Some(Some((w, opt.span))),
                None => err(
                    diags,
                    opt.span,
                    "`bound_conditions` is `all`, `a`, `b` or `c` (the conditions after (4.8))",
                ),
            },
            _ => err(
                diags,
                opt.span,
                "`bound_conditions` is `all`, `a`, `b` or `c` (the conditions after (4.8))",
            ),
        },
    };
    o.finish(diags);
    let want = want?;
    let (form, alpha, matched, input_unc, h_opt) = (form?, alpha?, matched?, input_unc?, h_opt?);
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
    if let (SurfaceForm::Linear, Some((_, sp))) = (form, want) {
        return err(diags, sp, "`bound_conditions` ((4.8)(a)–(c)) are about V = ½eᵀPe of the integral surface: use them with `surface: integral`");
    }
    let (r, rho) = match (form, r, rho) {
        (SurfaceForm::Integral, Some(r), Some(rho)) => (r, rho),
        (SurfaceForm::Integral, _, _) => {
            return err(
                diags,
                scheme.span,
                "scheme `integral` needs `r: …` and `rho: …` of (4.10)/(4.15)",
            )
        }
        (SurfaceForm::Linear, r, rho) => (r.unwrap_or(1.0), rho.unwrap_or(1.0)),
    };
    let n = m.states.len();
    let us: Vec<Id> = m.inputs.iter().map(|u| u.id).collect();
    let xs: Vec<Id> = m.states.iter().map(|s| s.id).collect();
    // H: from `H: [...]` or the linear surface σ = Σ h_i e_i
    let h: Vec<f64> = match h_opt {
        Some(h) => h,
        None if mi > 1 => {
            return err(
                diags,
                scheme.span,
                format!("with {mi} inputs H is {mi}×{n}: give it as `H: [[h11, …, h1{n}], …]` (one row per input)"),
            )
        }
        None => {
            let Some(sf) = m.surface.clone() else {
                return err(
                    diags,
                    scheme.span,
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
            o.span_of("H"),
            format!(
                "H has {} entries; with {n} states and {mi} input(s) it is {mi}×{n} ({} entries, one row per input)",
                h.len(),
                mi * n
            ),
        );
    }
    // f, B, E by differentiation; parameters at their nominal values
    let a: &mut Arena = &mut m.arena;
    let zero = a.num(0.0);
    let plant: Vec<Id> = m.plant.clone();
    let sub_p: Vec<(Id, Id)> = m
        .params
        .iter()
        .map(|p| (p.sym.id, a.num(p.nominal)))
        .collect();
    let plant: Vec<Id> = plant
        .iter()
        .map(|&e| a.substitute(e, &sub_p))
        .collect::<Result<_, _>>()
        .ok()?;
    let unc: Vec<Id> = m.uncertainties.iter().map(|w| w.sym.id).collect();
    let mut zero_all: Vec<(Id, Id)> = unc.iter().map(|&d| (d, zero)).collect();
    let nominal: Vec<Id> = plant
        .iter()
        .map(|&e| a.substitute(e, &zero_all))
        .collect::<Result<_, _>>()
        .ok()?;
    zero_all.extend(us.iter().map(|&u| (u, zero)));
    let f: Vec<Id> = plant
        .iter()
        .map(|&e| a.substitute(e, &zero_all))
        .collect::<Result<_, _>>()
        .ok()?;
    // b[i][k] = ∂ė_i/∂u_k
    let b: Vec<Vec<Id>> = nominal
        .iter()
        .map(|&e| {
            us.iter()
                .map(|&u| a.diff(e, u))
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<_, _>>()
        .ok()?;
    let mut checks: Vec<Check> = Vec::new();
    let ps = m.plant_span;
    // affine in u
    let mut affine = (true, CheckKind::Exact);
    for &bik in b.iter().flatten() {
        for &u in &us {
            let d = m.arena.diff(bik, u).ok()?;
            let z = is_zero(m, d);
            affine = (affine.0 && z.0, worse(affine.1, z.1));
        }
    }
    checks.push(flag(
        "plant.affine",
        "(4.1): ė = f(e) + B(e)u + …",
        "∂²ė/∂u² = 0",
        affine,
        ps,
    ));
    // roles of the uncertainties
    let (mut db_idx, mut eta_idx): (Option<usize>, Vec<usize>) = (None, Vec::new());
    if let Some((i, span)) = input_unc {
        db_idx = Some(i);
        let d = unc[i];
        let mut ok = (true, CheckKind::Exact);
        for (k, &e) in plant.iter().enumerate() {
            let others: Vec<(Id, Id)> = unc
                .iter()
                .filter(|&&x| x != d)
                .map(|&x| (x, zero))
                .collect();
            let e0 = m.arena.substitute(e, &others).ok()?;
            let de = m.arena.diff(e0, d).ok()?;
            // ΔB = δ·I_m: ∂ė/∂δ = B·u
            let mut bu = zero;
            for (&bik, &u) in b[k].iter().zip(&us) {
                let t = m.arena.mul(bik, u);
                bu = m.arena.add(bu, t);
            }
            let diff = m.arena.sub(de, bu);
            let z = is_zero(m, diff);
            ok = (ok.0 && z.0, worse(ok.1, z.1));
        }
        checks.push(flag(
            "plant.delta_b",
            "(4.1): ΔB enters as B·ΔB·u",
            "∂ė/∂ΔB = B·u",
            ok,
            span,
        ));
    }
    if let Some((idx, span)) = matched {
        if idx.len() != mi {
            return err(
                diags,
                span,
                format!(
                    "η_m ∈ R^m has one component per input: name {mi} uncertainties, `matched: [{}]`",
                    (1..=mi).map(|k| format!("eta{k}")).collect::<Vec<_>>().join(", ")
                ),
            );
        }
        eta_idx.clone_from(&idx);
        let mut ok = (true, CheckKind::Exact);
        for (k, &e) in plant.iter().enumerate() {
            for (c, &i) in idx.iter().enumerate() {
                let de = m.arena.diff(e, unc[i]).ok()?;
                let diff = m.arena.sub(de, b[k][c]);
                let z = is_zero(m, diff);
                ok = (ok.0 && z.0, worse(ok.1, z.1));
            }
        }
        checks.push(flag(
            "plant.matched",
            "(4.1): η_m enters as B·η_m",
            "∂ė/∂η_m = B",
            ok,
            span,
        ));
    }
    let w_idx: Vec<usize> = (0..unc.len())
        .filter(|i| Some(*i) != db_idx && !eta_idx.contains(i))
        .collect();
    // E columns
    let mut e_cols: Vec<Vec<Id>> = Vec::new();
    let mut lin_w = (true, CheckKind::Exact);
    for &j in &w_idx {
        let col: Vec<Id> = plant
            .iter()
            .map(|&e| m.arena.diff(e, unc[j]))
            .collect::<Result<_, _>>()
            .ok()?;
        for &c in &col {
            for s in us.iter().copied().chain(unc.iter().copied()) {
                let d = m.arena.diff(c, s).ok()?;
                let z = is_zero(m, d);
                lin_w = (lin_w.0 && z.0, worse(lin_w.1, z.1));
            }
        }
        e_cols.push(col);
    }
    checks.push(flag(
        "plant.unmatched",
        "§4.3: η_u = E(e)w",
        "∂ė/∂w_j depends on e only",
        lin_w,
        ps,
    ));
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
        checks.push(Check::greater(
            "hb.invertible",
            "(4.4)/(4.5): HB uniformly invertible",
            "min |HB| over the domain > 0",
            hb_mig,
            0.0,
            hb_kind,
            Severity::Hard,
            scheme.span,
        ));
        (vec![hb], None, hb_mig)
    } else {
        match integral_hb::hb_parts(m, &h, &b, mi, scheme.span) {
            Ok(parts) => {
                checks.push(parts.check.clone());
                (parts.hb.clone(), Some(parts.clone()), parts.margin)
            }
            Err(msg) => return err(diags, o.span_of("H"), msg),
        }
    };
    // bounds β_b, β_m, β_u
    let beta_b = match db_idx {
        Some(i) => bound_of(m, i, diags)?,
        None => zero,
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
    checks.push(Check::greater(
        "assumption4.1.beta_b",
        "Assumption 4.1: ‖ΔB‖ ≤ β_b < 1",
        "1 > max β_b",
        1.0,
        bb_hi.0,
        bb_hi.1,
        Severity::Hard,
        scheme.span,
    ));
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
            integral_hb::inv_times(a, &inv, &hf)
                .into_iter()
                .map(|q| a.neg(q))
                .collect()
        }
        SurfaceForm::Integral => {
            // f = F(e)e (Remark 4.4) with a constant P: F(e) = ∫₀¹ ∂f/∂e(se) ds lies in the
            // interval hull of the Jacobian over the domain (a box about 0), and (4.15) is affine
            // in F, so the vertices of that hull are the LMI points (see `integral_nonlinear`)
            let fv = match integral_nonlinear::f_vertices(m, &f, ps) {
                Ok(v) => v,
                Err(msg) => return err(diags, ps, msg),
            };
            let fm = fv.centre.clone();
            let mut bm = DMatrix::zeros(n, mi);
            for i in 0..n {
                for k in 0..mi {
                    match m.arena.as_const(b[i][k]) {
                        Some(c) => bm[(i, k)] = c,
                        None => {
                            return err(
                                diags,
                                ps,
                                format!(
                                    "B(e) depends on the states (∂ė{}/∂{} = {}); the integral design solves (4.15) with a constant B (Remark 4.4): a state-dependent B(e) needs (4.15) with B(e)B(e)ᵀ over the domain, which is not implemented — make B constant (move the state dependence into f or into `input_uncertainty`), or use `surface: linear`, which supports B(e)",
                                    i + 1,
                                    m.inputs[k].name,
                                    m.arena.display(b[i][k])
                                ),
                            )
                        }
                    }
                }
            }
            checks.extend(fv.checks.iter().cloned());
            // N = (I − B(HB)⁻¹H)E with the constant M = I − B(HB)⁻¹H
            let mut mm = DMatrix::identity(n, n);
            if mi == 1 {
                let hbc = m.arena.as_const(hb_vec[0]).unwrap_or(f64::NAN);
                for i in 0..n {
                    for j in 0..n {
                        mm[(i, j)] -= bm[(i, 0)] * h[j] / hbc;
                    }
                }
            } else {
                let hm = DMatrix::from_row_slice(mi, n, &h);
                let Some(inv) = (&hm * &bm).try_inverse() else {
                    return err(
                        diags,
                        o.span_of("H"),
                        "HB = H·B is singular; choose H with H·B invertible",
                    );
                };
                mm -= &bm * inv * hm;
            }
            let a = &mut m.arena;
            let mut nmat: Vec<Vec<Id>> = vec![Vec::new(); n];
            for (i, row) in nmat.iter_mut().enumerate() {
                for col in &e_cols {
                    let mut s = zero;
                    for (k, &c) in col.iter().enumerate() {
                        let coef = mm[(i, k)];
                        if coef != 0.0 {
                            let cn = a.num(coef);
                            let t = a.mul(cn, c);
                            s = a.add(s, t);
                        }
                    }
                    row.push(s);
                }
            }
            let mut wsym = vec![vec![zero; n]; n];
            for i in 0..n {
                for k in 0..n {
                    let mut s = zero;
                    for (&ni, &nk) in nmat[i].iter().zip(&nmat[k]) {
                        let t = a.mul(ni, nk);
                        s = a.add(s, t);
                    }
                    wsym[i][k] = s;
                }
            }
            let (wbar, smax2, exact) = match nn_bound(m, &wsym) {
                Ok(v) => v,
                Err(msg) => return err(diags, ps, msg),
            };
            let w_kind = if exact {
                CheckKind::Exact
            } else {
                CheckKind::Interval
            };
            let wbar_max = wbar.clone().symmetric_eigen().eigenvalues.max();
            derived.push(Derived {
                name: "sigma_max_N_bound".into(),
                value: wbar_max.max(0.0).sqrt(),
                reference: "σ_max(N) ≤ √λ_max(W̄), W̄ ⪰ N(e)N(e)ᵀ over the domain (thesis: \"the singular value of N, which is 1\")".into(),
            });
            derived.push(Derived {
                name: "sigma_max_N_sampled".into(),
                value: smax2.max(0.0).sqrt(),
                reference: "max σ_max(N) at the subdivision's box centres (a lower estimate)"
                    .into(),
            });
            let opts = RiccatiLmiOptions::default();
            let (rs, rhos) = (r / q, rho / q.sqrt());
            let t0 = std::time::Instant::now();
            let scaled: Vec<RiccatiPoint> = fv
                .vertices
                .iter()
                .map(|g| RiccatiPoint {
                    g: g.clone(),
                    b: bm.clone(),
                    r: rs,
                    w: wbar.clone(),
                })
                .collect();
            let sol = riccati_inequality_lmi_points(&scaled, rhos, &opts);
            solver_seconds += t0.elapsed().as_secs_f64();
            let sol = match sol {
                Ok(s) => s,
                Err(e) => {
                    return err(
                        diags,
                        scheme.span,
                        format!("the Riccati LMI (4.15) could not be set up: {e}"),
                    )
                }
            };
            let rho_span = o.span_of("rho");
            if !sol.certified {
                let search = RhoSearch {
                    lo: 1e-3,
                    hi: 1e3,
                    rel_tol: 1e-3,
                    max_steps: 40,
                };
                let best = min_feasible_rho_points(&scaled, &search, &opts);
                let hint = match best {
                    Ok(b) => match b.rho {
                        Some(rmin) => format!("the smallest ρ the toolkit certifies for r = {r} is {:.4} (bisection over [1e-3, 1e3]): raise `rho` to at least that, or lower `r`", rmin * q.sqrt()),
                        None => format!("no ρ ≤ 1e3 is certified feasible for r = {r}: lower `r`"),
                    },
                    Err(e) => format!("the bisection on ρ failed: {e}"),
                };
                return err(
                    diags,
                    rho_span,
                    format!(
                        "the Riccati inequality (4.15) with r = {r}, ρ = {rho} is not certified feasible (solver status {:?}, λ_max(R(P)) = {:?}); {hint}",
                        sol.lmi.status, sol.riccati_max_eig
                    ),
                );
            }
            let p = sol.p.clone()? * q;
            let lmin = p.clone().symmetric_eigen().eigenvalues.min();
            checks.push(Check::greater(
                "p.positive_definite",
                "Remark 4.4: P ≻ 0",
                "λ_min(P) > 0",
                lmin,
                0.0,
                CheckKind::Exact,
                Severity::Hard,
                scheme.span,
            ));
            let pt = RiccatiPoint {
                g: fm.clone(),
                b: bm.clone(),
                r,
                w: wbar.clone(),
            };
            // γ3 = q·eᵀe adds (q − 1)·I to the residual with γ3 = eᵀe; the worst vertex of F
            let lmax = fv
                .vertices
                .iter()
                .map(|g| {
                    let pv = RiccatiPoint {
                        g: g.clone(),
                        ..pt.clone()
                    };
                    let res = riccati_residual(&p, &pv, rho) + DMatrix::identity(n, n) * (q - 1.0);
                    res.symmetric_eigen().eigenvalues.max()
                })
                .fold(f64::NEG_INFINITY, f64::max);
            let w_kind = if fv.vertices.len() > 1 {
                CheckKind::Interval
            } else {
                w_kind
            };
            checks.push(Check::greater(
                "eq4.15",
                "(4.15) with Ṗ = 0: ½(PF + FᵀP) − P(BBᵀ/r − W̄/(4ρ²))P + γ3·I ≺ 0",
                &if fv.vertices.len() > 1 {
                    format!(
                        "−max_v λ_max(R(P)) > 0 over the {} vertices of F(e)'s interval hull, W̄ ⪰ N(e)N(e)ᵀ on the domain",
                        fv.vertices.len()
                    )
                } else {
                    "−λ_max(R(P)) > 0, W̄ ⪰ N(e)N(e)ᵀ on the domain".to_string()
                },
                -lmax,
                0.0,
                w_kind,
                Severity::Hard,
                rho_span,
            ));
            for (nm, v) in [
                ("P11", p[(0, 0)]),
                ("P12", p[(0, n - 1)]),
                ("P22", p[(n - 1, n - 1)]),
            ] {
                derived.push(Derived {
                    name: nm.into(),
                    value: v,
                    reference: "(4.15) solved by the LMI layer (smallest-gain P)".into(),
                });
            }
            // the thesis' reading NNᵀ = I, for comparison with its printed P (single input: the
            // §4.4 example)
            let t0 = std::time::Instant::now();
            let th = (mi == 1 && fv.vertices.len() == 1).then(|| {
                riccati_inequality_lmi(&fm, &bm, rs, rhos, &[DMatrix::identity(n, n)], &opts)
            });
            solver_seconds += t0.elapsed().as_secs_f64();
            if let Some(Ok(th)) = th {
                if let Some(pth) = th.p {
                    let pth = pth * q;
                    derived.push(Derived {
                        name: "P11_thesis_reading".into(),
                        value: pth[(0, 0)],
                        reference: "P of (4.15) with NNᵀ = I (the thesis' σ_max(N) = 1)".into(),
                    });
                    derived.push(Derived {
                        name: "P12_thesis_reading".into(),
                        value: pth[(0, n - 1)],
                        reference: "P of (4.15) with NNᵀ = I".into(),
                    });
                    derived.push(Derived {
                        name: "P22_thesis_reading".into(),
                        value: pth[(n - 1, n - 1)],
                        reference: "P of (4.15) with NNᵀ = I".into(),
                    });
                    let rt = riccati_residual(&pth, &pt, rho);
                    derived.push(Derived {
                        name: "thesis_P_residual_max_eig".into(),
                        value: rt.symmetric_eigen().eigenvalues.max(),
                        reference: "λ_max of (4.15) at the NNᵀ = I solution with the sound W̄ (> 0: not certified for the true N)".into(),
                    });
                }
            }
            // the solver time is kept out of the report: REPORT must be deterministic

            // κ = −(1/r) Bᵀ P e
            let a = &mut m.arena;
            let mut kappa = Vec::with_capacity(mi);
            for kk in 0..mi {
                let mut k = zero;
                for i in 0..n {
                    for j in 0..n {
                        let c = -bm[(i, kk)] * p[(i, j)] / r;
                        if c != 0.0 {
                            let cn = a.num(c);
                            let t = a.mul(cn, xs[j]);
                            k = a.add(k, t);
                        }
                    }
                }
                kappa.push(k);
            }
            if let Some((w, sp)) = want {
                let inp = integral_bounds::BoundInput {
                    p: &p,
                    mm: &mm,
                    nmat: &nmat,
                    beta_u,
                    q,
                    rho,
                };
                match integral_bounds::bound_checks(m, &inp, w, sp) {
                    Ok((c, d)) => {
                        checks.extend(c);
                        derived.extend(d);
                    }
                    Err(msg) => return err(diags, sp, msg),
                }
            }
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
    let show = |m: &Model, v: &[Id]| -> String {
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
    };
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
    let laws = vec![
        ("sigma".to_string(), sigma_law),
        ("kappa".to_string(), show(m, &kappa)),
        ("HB".to_string(), show(m, &hb_vec)),
        ("beta".to_string(), m.arena.display(beta).to_string()),
        ("u".to_string(), format!("kappa - beta*{sw}")),
    ];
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
    Some(IntegralDesign {
        form,
        s_lin,
        drift,
        kappa,
        hb: hb_vec,
        beta,
        phi,
        p: p_out,
        report,
        solver_seconds,
    })
}

fn worse(a: CheckKind, b: CheckKind) -> CheckKind {
    if a == CheckKind::Sampled || b == CheckKind::Sampled {
        CheckKind::Sampled
    } else if a == CheckKind::Interval || b == CheckKind::Interval {
        CheckKind::Interval
    } else {
        CheckKind::Exact
    }
}

fn flag(
    id: &str,
    reference: &str,
    statement: &str,
    (ok, kind): (bool, CheckKind),
    span: SpanRange,
) -> Check {
    Check::at_least(
        id,
        reference,
        statement,
        if ok { 1.0 } else { 0.0 },
        1.0,
        kind,
        Severity::Hard,
        span,
    )
}

#[cfg(test)]
#[path = "integral_tests.rs"]
mod tests;

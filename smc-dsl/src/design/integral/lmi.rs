//! The integral surface's nominal law (thesis (4.10), (4.15), Remark 4.4): N = (I − B(HB)⁻¹H)E,
//! the sound bound W̄ ⪰ NNᵀ, P from the Riccati LMI at the vertices of F(e)'s interval hull, the
//! checks of P, the thesis' NNᵀ = I reading for comparison, κ = −(1/r)BᵀPe and, when asked, the
//! bound conditions (a)–(c) after (4.8).

use super::b_state;
use super::bounds;
use super::nonlinear;
use super::roles::err;
use crate::design::checks::{Check, CheckKind, Derived};
use crate::design::common::loewner;
use crate::design::common::riccati::lmi::{
    min_feasible_rho_points, riccati_inequality_lmi, riccati_inequality_lmi_points,
    riccati_residual, RhoSearch, RiccatiLmiOptions, RiccatiPoint,
};
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;

/// What the LMI step needs from the rest of the design.
pub(super) struct LmiInput<'a> {
    /// f(e).
    pub f: &'a [Id],
    /// B(e) as rows.
    pub b: &'a [Vec<Id>],
    /// The columns of E.
    pub e_cols: &'a [Vec<Id>],
    /// H, row-major m×n.
    pub h: &'a [f64],
    /// HB, row-major m×m.
    pub hb_vec: &'a [Id],
    /// (HB)⁻¹, row-major m×m, when m > 1 (symbolic; used with a state-dependent B(e)).
    pub hb_inv: Option<&'a [Id]>,
    /// The states.
    pub xs: &'a [Id],
    /// The symbol 0.
    pub zero: Id,
    /// r of (4.10).
    pub r: f64,
    /// ρ of (4.15).
    pub rho: f64,
    /// γ3 = q·eᵀe.
    pub q: f64,
    /// β_u(e).
    pub beta_u: Id,
    /// The bound conditions asked for.
    pub want: Option<(bounds::Wanted, SpanRange)>,
    /// Where the plant, the scheme, `H` and `rho` are.
    pub ps: SpanRange,
    /// The scheme's span.
    pub scheme_span: SpanRange,
    /// `H`'s span.
    pub h_span: SpanRange,
    /// `rho`'s span.
    pub rho_span: SpanRange,
}

/// κ and P of the integral surface, the checks and derived numbers pushed.
pub(super) fn design_lmi(
    m: &mut Model,
    inp: &LmiInput<'_>,
    diags: &mut Diagnostics,
    checks: &mut Vec<Check>,
    derived: &mut Vec<Derived>,
    solver_seconds: &mut f64,
) -> Option<(Vec<Id>, DMatrix<f64>)> {
    let LmiInput {
        f,
        b,
        e_cols,
        h,
        hb_vec,
        hb_inv,
        xs,
        zero,
        r,
        rho,
        q,
        beta_u,
        want,
        ps,
        scheme_span,
        h_span,
        rho_span,
    } = *inp;
    let n = m.states.len();
    let mi = m.inputs.len();
    // f = F(e)e (Remark 4.4) with a constant P: F(e) = ∫₀¹ ∂f/∂e(se) ds lies in the
    // interval hull of the Jacobian over the domain (a box about 0), and (4.15) is affine
    // in F, so the vertices of that hull are the LMI points (see `nonlinear`)
    let fv = match nonlinear::f_vertices(m, f, ps) {
        Ok(v) => v,
        Err(msg) => return err(diags, ps, msg),
    };
    let fm = fv.centre.clone();
    // B constant, or B(e) with the Loewner lower bound of `b_state`
    let b_hull = match b_state::b_hull(m, b) {
        Ok(hull) => hull,
        Err(msg) => return err(diags, ps, msg),
    };
    let b_state = b.iter().flatten().any(|&e| m.arena.as_const(e).is_none());
    if b_state {
        if let Some((_, sp)) = want {
            return err(diags, sp, "`bound_conditions` with a state-dependent B(e) are not implemented (β_a needs ‖eᵀP(I − B(HB)⁻¹H)‖ with B(e)): drop `bound_conditions` or make B constant");
        }
    }
    let bm = b_hull.b0.clone();
    checks.extend(fv.checks.iter().cloned());
    // N = (I − B(HB)⁻¹H)E with the constant M = I − B(HB)⁻¹H
    let mut mm = DMatrix::identity(n, n);
    if b_state {
        // M(e) is symbolic below; the constant M is unused (bound conditions are rejected)
    } else if mi == 1 {
        let hbc = m.arena.as_const(hb_vec[0]).unwrap_or(f64::NAN);
        for i in 0..n {
            for j in 0..n {
                mm[(i, j)] -= bm[(i, 0)] * h[j] / hbc;
            }
        }
    } else {
        let hm = DMatrix::from_row_slice(mi, n, h);
        let Some(inv) = (&hm * &bm).try_inverse() else {
            return err(
                diags,
                h_span,
                "HB = H·B is singular; choose H with H·B invertible",
            );
        };
        mm -= &bm * inv * hm;
    }
    let a = &mut m.arena;
    let mut nmat: Vec<Vec<Id>> = vec![Vec::new(); n];
    if b_state {
        // M(e) = I − B(e)(HB(e))⁻¹H symbolically
        let inv: Vec<Id> = match hb_inv {
            Some(v) => v.to_vec(),
            None => {
                let one = a.num(1.0);
                vec![a.div(one, hb_vec[0])]
            }
        };
        let msym = b_state::m_symbolic(a, b, &inv, h);
        for (i, row) in nmat.iter_mut().enumerate() {
            for col in e_cols {
                let mut s = zero;
                for (k, &c) in col.iter().enumerate() {
                    if a.as_const(msym[i][k]) != Some(0.0) {
                        let t = a.mul(msym[i][k], c);
                        s = a.add(s, t);
                    }
                }
                let s = a.simplify(s).map(|x| x.0).unwrap_or(s);
                row.push(s);
            }
        }
    } else {
        for (i, row) in nmat.iter_mut().enumerate() {
            for col in e_cols {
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
    let (wbar, smax2, exact) = match loewner::upper_bound(m, &wsym, "N(e)N(e)ᵀ") {
        Ok(b) => (b.tightest(), b.sampled_lambda_max.max(0.0), b.exact),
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
        reference: "max σ_max(N) at the subdivision's box centres (a lower estimate)".into(),
    });
    let opts = RiccatiLmiOptions::default();
    let (rs, rhos) = (r / q, rho / q.sqrt());
    let t0 = std::time::Instant::now();
    let points = |bb: &DMatrix<f64>, ww: &DMatrix<f64>| -> Vec<RiccatiPoint> {
        fv.vertices
            .iter()
            .map(|g| RiccatiPoint {
                g: g.clone(),
                b: bb.clone(),
                r: rs,
                w: ww.clone(),
            })
            .collect()
    };
    // B(e): the θ of the Loewner lower bound with the largest certified margin
    let (b_eff, w_eff) = if b_state {
        let mut best: Option<(f64, f64)> = None;
        for &th in &b_state::THETAS {
            let (bp, wp) = b_state::loewner_b_w(&b_hull, &wbar, r, rho, th);
            if let Ok(sol) = riccati_inequality_lmi_points(&points(&bp, &wp), rhos, &opts) {
                let margin = -sol
                    .riccati_max_eig
                    .iter()
                    .copied()
                    .fold(f64::NEG_INFINITY, f64::max);
                if sol.certified && best.is_none_or(|b| margin > b.1) {
                    best = Some((th, margin));
                }
            }
        }
        let Some((th, _)) = best else {
            *solver_seconds += t0.elapsed().as_secs_f64();
            return err(
                diags,
                rho_span,
                format!(
                    "B(e) depends on the states and (4.15) with its Loewner lower bound B(e)B(e)ᵀ ⪰ (1 − θ)B0B0ᵀ − (1/θ − 1)D (B0 = the midpoint of B's interval hull, D ⪰ (B(e) − B0)(B(e) − B0)ᵀ over the domain: diagonal, or δ̄²I with δ̄ = {:.4} ≥ ‖B(e) − B0‖) is not certified for any θ in 0.05, 0.10, …, 0.95 with r = {r}, ρ = {rho}: raise `rho`, lower `r`, or shrink the domain so that B(e) varies less",
                    b_hull.delta
                ),
            );
        };
        derived.push(Derived {
            name: "b_variation_bound".into(),
            value: b_hull.delta,
            reference: "δ̄ ≥ ‖B(e) − B0‖ over the domain (Frobenius norm of the interval radii)"
                .into(),
        });
        derived.push(Derived {
            name: "b_loewner_theta".into(),
            value: th,
            reference: "θ of BBᵀ ⪰ (1 − θ)B0B0ᵀ − (1/θ − 1)D, D ⪰ ΔBΔBᵀ diagonal or δ̄²I (scanned, largest margin)".into(),
        });
        b_state::loewner_b_w(&b_hull, &wbar, r, rho, th)
    } else {
        (bm.clone(), wbar.clone())
    };
    let scaled = points(&b_eff, &w_eff);
    let sol = riccati_inequality_lmi_points(&scaled, rhos, &opts);
    *solver_seconds += t0.elapsed().as_secs_f64();
    let sol = match sol {
        Ok(s) => s,
        Err(e) => {
            return err(
                diags,
                scheme_span,
                format!("the Riccati LMI (4.15) could not be set up: {e}"),
            )
        }
    };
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
    checks.push(
        Check::greater(lmin, 0.0)
            .id("p.positive_definite")
            .reference("Remark 4.4: P ≻ 0")
            .statement("λ_min(P) > 0")
            .kind(CheckKind::Exact)
            .hard()
            .span(scheme_span),
    );
    let pt = RiccatiPoint {
        g: fm.clone(),
        b: b_eff.clone(),
        r,
        w: w_eff.clone(),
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
    // B(e): the Loewner bound rests on the interval hull of B(e)
    let w_kind = if fv.vertices.len() > 1 || b_state {
        CheckKind::Interval
    } else {
        w_kind
    };
    let vertices = |n: usize| {
        if n == 1 {
            "the 1 vertex".to_string()
        } else {
            format!("the {n} vertices")
        }
    };
    checks.push(Check::greater(-lmax, 0.0)
        .id("eq4.15")
        .reference("(4.15) with Ṗ = 0: ½(PF + FᵀP) − P(BBᵀ/r − W̄/(4ρ²))P + γ3·I ≺ 0")
        .statement(&match (&fv.time, fv.vertices.len() > 1) {
            _ if b_state => format!("−max_v λ_max(R(P)) > 0 over {} of F's interval hull{}, BBᵀ replaced by its Loewner lower bound (1 − θ)B0B0ᵀ − (1/θ − 1)D ⪯ B(e)B(e)ᵀ (D ⪰ ΔBΔBᵀ diagonal or δ̄²I) and W̄ ⪰ N(e)N(e)ᵀ on the domain", vertices(fv.vertices.len()), fv.time.as_ref().map_or(String::new(), |tt| format!(" on the domain × {tt}"))),
            (Some(tt), _) => format!("−max_v λ_max(R(P)) > 0 over the {} vertices of F(e, t)'s interval hull on the domain × {tt}, W̄ ⪰ N(e)N(e)ᵀ on the domain", fv.vertices.len()),
            (None, true) => format!("−max_v λ_max(R(P)) > 0 over the {} vertices of F(e)'s interval hull, W̄ ⪰ N(e)N(e)ᵀ on the domain", fv.vertices.len()),
            (None, false) => "−λ_max(R(P)) > 0, W̄ ⪰ N(e)N(e)ᵀ on the domain".to_string(),
        })
            .kind(w_kind)
            .hard()
            .span(rho_span));
    for i in 0..n {
        for j in 0..n {
            derived.push(Derived {
                name: format!("P[{}][{}]", i + 1, j + 1),
                value: p[(i, j)],
                reference: "(4.15) solved by the LMI layer (smallest-gain P)".into(),
            });
        }
    }
    // the thesis' reading NNᵀ = I, for comparison with its printed P (single input, two
    // states: the §4.4 example)
    let t0 = std::time::Instant::now();
    let th = (n == 2 && mi == 1 && fv.vertices.len() == 1 && !b_state)
        .then(|| riccati_inequality_lmi(&fm, &bm, rs, rhos, &[DMatrix::identity(n, n)], &opts));
    *solver_seconds += t0.elapsed().as_secs_f64();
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
                value: pth[(0, 1)],
                reference: "P of (4.15) with NNᵀ = I".into(),
            });
            derived.push(Derived {
                name: "P22_thesis_reading".into(),
                value: pth[(1, 1)],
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
            if b_state {
                // κ_k = −(1/r)Σ_i B_ik(e)·(Pe)_i with the true B(e), per sample
                if a.as_const(b[i][kk]) == Some(0.0) {
                    continue;
                }
                let mut pe = zero;
                for j in 0..n {
                    let c = -p[(i, j)] / r;
                    if c != 0.0 {
                        let cn = a.num(c);
                        let t = a.mul(cn, xs[j]);
                        pe = a.add(pe, t);
                    }
                }
                let t = a.mul(b[i][kk], pe);
                k = a.add(k, t);
                continue;
            }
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
        let inp = bounds::BoundInput {
            p: &p,
            mm: &mm,
            nmat: &nmat,
            beta_u,
            q,
            rho,
        };
        match bounds::bound_checks(m, &inp, w, sp) {
            Ok((c, d)) => {
                checks.extend(c);
                derived.extend(d);
            }
            Err(msg) => return err(diags, sp, msg),
        }
    }
    Some((kappa, p))
}

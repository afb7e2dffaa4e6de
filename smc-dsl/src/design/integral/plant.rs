//! The plant of (4.1) taken apart: f(e) = ė|_{u=0, uncertainties=0}, B(e) = ∂ė/∂u and the
//! columns of E(e) = ∂ė/∂w (§4.3) by symbolic differentiation, with the structural checks that
//! the named uncertainties enter as the scheme says (ΔB as B·ΔB·u, η_m as B·η_m, w linearly).

use super::structure::{flag, is_zero, worse};
use crate::design::checks::{Check, CheckKind};
use crate::diag::SpanRange;
use crate::ir::Model;
use crate::sym::{Arena, Id};

/// The remedy of a matched uncertainty that does not enter through B.
const MATCHED_REMEDY: &str = "write each matched uncertainty as entering through its input's column of B (`… + b*(u + eta)`), or leave it out of `matched` so it becomes a component of w in η_u = E(e)w";
/// The remedy of an unmatched uncertainty that is not E(e)w.
const UNMATCHED_REMEDY: &str = "each unmatched uncertainty w_j must enter linearly, multiplied by a function of the states only (η_u = E(e)w)";
/// The remedy of an input uncertainty that does not enter as B·ΔB·u (shared with the full ΔB).
pub(super) const DELTA_B_REMEDY: &str = "write the input uncertainty as `(1 + db)*u` wherever u enters (ΔB = δ·I), or leave it out of `input_uncertainty`";

/// What the design needs from the plant.
pub(super) struct PlantParts {
    /// The symbol 0.
    pub zero: Id,
    /// f(e), n entries.
    pub f: Vec<Id>,
    /// B(e) as rows: `b[i][k]` = ∂ė_i/∂u_k.
    pub b: Vec<Vec<Id>>,
    /// The plant with its parameters at their nominal values.
    pub plant: Vec<Id>,
    /// The indices of ΔB's uncertainty terms (one δ of ΔB = δI, or the terms of a full ΔB).
    pub db_idx: Vec<usize>,
    /// The indices of η_m's components.
    pub eta_idx: Vec<usize>,
    /// The indices of w's components.
    pub w_idx: Vec<usize>,
    /// The columns of E (one per component of w).
    pub e_cols: Vec<Vec<Id>>,
    /// The structural checks.
    pub checks: Vec<Check>,
}

/// f, B, E and the roles' checks; `None` when a symbolic operation fails.
pub(super) fn plant_parts(
    m: &mut Model,
    input_unc: Option<(Vec<usize>, SpanRange, bool)>,
    matched: Option<(Vec<usize>, SpanRange)>,
    diags: &mut crate::diag::Diagnostics,
) -> Option<PlantParts> {
    crate::design::common::params::refuse_intervals(
        m,
        diags,
        "integral",
        &[],
        "declare its effect as an uncertainty term (a matched η_m, an unmatched w with its bound, or ΔB)",
    )?;
    let mi = m.inputs.len();
    let us: Vec<Id> = m.inputs.iter().map(|u| u.id).collect();
    let rhs = m.rhs().to_vec();
    let a: &mut Arena = &mut m.arena;
    let zero = a.num(0.0);
    let plant: Vec<Id> = rhs;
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
    checks.push(
        flag(
            "plant.affine",
            "(4.1): ė = f(e) + B(e)u + …",
            "∂²ė/∂u² = 0",
            affine,
            ps,
        )
        .remedy("the plant must be affine in the inputs (ė = f + B(e)u + …)"),
    );
    // roles of the uncertainties
    let (mut db_idx, mut eta_idx): (Vec<usize>, Vec<usize>) = (Vec::new(), Vec::new());
    if let Some((idx, _, true)) = &input_unc {
        // a full ΔB: checked by `delta_b`
        db_idx.clone_from(idx);
    }
    if let Some((idx, span, false)) = input_unc {
        let i = idx[0];
        db_idx = vec![i];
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
        checks.push(
            flag(
                "plant.delta_b",
                "(4.1): ΔB enters as B·ΔB·u",
                "∂ė/∂ΔB = B·u",
                ok,
                span,
            )
            .remedy(DELTA_B_REMEDY),
        );
    }
    if let Some((idx, span)) = matched {
        if idx.len() != mi {
            return super::roles::err(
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
        checks.push(
            flag(
                "plant.matched",
                "(4.1): η_m enters as B·η_m",
                "∂ė/∂η_m = B",
                ok,
                span,
            )
            .remedy(MATCHED_REMEDY),
        );
    }
    let w_idx: Vec<usize> = (0..unc.len())
        .filter(|i| !db_idx.contains(i) && !eta_idx.contains(i))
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
    checks.push(
        flag(
            "plant.unmatched",
            "§4.3: η_u = E(e)w",
            "∂ė/∂w_j depends on e only",
            lin_w,
            ps,
        )
        .remedy(UNMATCHED_REMEDY),
    );
    Some(PlantParts {
        zero,
        plant,
        f,
        b,
        db_idx,
        eta_idx,
        w_idx,
        e_cols,
        checks,
    })
}

//! A full input uncertainty ΔB(e, δ) ∈ R^{m×m} in the integral design (thesis (4.1), Assumption 4.1).
//!
//! `input_uncertainty: [d1, …, dk]` names the uncertainty terms that enter through u. With them
//! kept and every other uncertainty zeroed, ∂ė/∂u = B + D(e, δ); (4.1) needs D = B·ΔB, which is
//! checked (`plant.delta_b`) with ΔB = B⁺D, B⁺ = (BᵀB)⁻¹Bᵀ (B constant with full column rank, so
//! ΔB is the unique solution when one exists). The terms must also leave ė at u = 0 untouched.
//!
//! ΔB must be linear in the terms, ΔB = Σ_l C_l(e)·δ_l (checked: ∂ΔB/∂δ_l is free of every δ).
//! Then each entry obeys |ΔB_jk| ≤ Σ_l |C_l,jk(e)|·β_l(e) with |δ_l| ≤ β_l(e) the declared bounds,
//! and β_b(e) = ‖[Σ_l |C_l,jk|·β_l]_jk‖_F ≥ ‖ΔB‖_F ≥ ‖ΔB‖ (spectral) is a sound per-sample bound.
//! The same expression is the β_b of the generated β (4.5) and is the one whose interval maximum
//! over the domain must be < 1 (Assumption 4.1), so the law and the check cannot drift apart.

use super::structure::{flag, is_zero, worse};
use crate::design::checks::{Check, CheckKind};
use crate::diag::SpanRange;
use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;

/// ΔB and its bound.
pub(super) struct DeltaB {
    /// β_b(e) ≥ ‖ΔB(e, δ)‖ for every admissible δ.
    pub beta_b: Id,
    /// ΔB(e, δ), row-major m×m (for the report).
    pub entries: Vec<Id>,
    /// The structural check `plant.delta_b`.
    pub check: Check,
}

fn simp(m: &mut Model, e: Id) -> Id {
    m.arena.simplify(e).map(|r| r.0).unwrap_or(e)
}

/// ΔB = B⁺(∂ė/∂u − B) for the terms `ds` (indices into the uncertainties) with bounds `bounds`;
/// `plant` has its parameters folded, `b` is the nominal B as rows.
pub(super) fn full_delta_b(
    m: &mut Model,
    plant: &[Id],
    b: &[Vec<Id>],
    ds: &[usize],
    bounds: &[Id],
    span: SpanRange,
) -> Result<DeltaB, String> {
    let n = plant.len();
    let mi = m.inputs.len();
    let zero = m.arena.num(0.0);
    let us: Vec<Id> = m.inputs.iter().map(|u| u.id).collect();
    let dsym: Vec<Id> = ds.iter().map(|&i| m.uncertainties[i].sym.id).collect();
    let others: Vec<(Id, Id)> = m
        .uncertainties
        .iter()
        .map(|w| w.sym.id)
        .filter(|s| !dsym.contains(s))
        .map(|s| (s, zero))
        .collect();
    let mut bc = DMatrix::zeros(n, mi);
    for (i, row) in b.iter().enumerate() {
        for (k, &e) in row.iter().enumerate() {
            bc[(i, k)] = m.arena.as_const(e).ok_or_else(|| {
                format!(
                    "a full ΔB (`input_uncertainty: [..]`) needs a constant B, but ∂ė{}/∂{} = {} depends on the states — make B constant or name one scalar δ (`input_uncertainty: d`, ΔB = δI)",
                    i + 1,
                    m.inputs[k].name,
                    m.arena.display(e)
                )
            })?;
        }
    }
    let Some(btb_inv) = (bc.transpose() * &bc).try_inverse() else {
        return Err("B has no full column rank, so ΔB in B(I + ΔB)u is not determined by ∂ė/∂u: make the inputs act independently".into());
    };
    let bp = btb_inv * bc.transpose();
    // D = ∂ė/∂u − B with the terms kept; and the terms' effect at u = 0 (must vanish)
    let mut dmat = vec![vec![zero; mi]; n];
    let mut ok = (true, CheckKind::Exact);
    let zero_u: Vec<(Id, Id)> = us.iter().map(|&u| (u, zero)).collect();
    for (i, &e) in plant.iter().enumerate() {
        let ed = m.arena.substitute(e, &others).map_err(|x| x.to_string())?;
        for k in 0..mi {
            let bd = m.arena.diff(ed, us[k]).map_err(|x| x.to_string())?;
            let d = m.arena.sub(bd, b[i][k]);
            dmat[i][k] = simp(m, d);
        }
        let e0 = m.arena.substitute(ed, &zero_u).map_err(|x| x.to_string())?;
        for &d in &dsym {
            let de = m.arena.diff(e0, d).map_err(|x| x.to_string())?;
            let z = is_zero(m, de);
            ok = (ok.0 && z.0, worse(ok.1, z.1));
        }
    }
    // ΔB = B⁺D
    let mut entries = Vec::with_capacity(mi * mi);
    for j in 0..mi {
        for k in 0..mi {
            let mut s = zero;
            for (i, row) in dmat.iter().enumerate() {
                let c = bp[(j, i)];
                if c != 0.0 {
                    let cn = m.arena.num(c);
                    let t = m.arena.mul(cn, row[k]);
                    s = m.arena.add(s, t);
                }
            }
            entries.push(simp(m, s));
        }
    }
    // D − B·ΔB = 0
    for (i, row) in dmat.iter().enumerate() {
        for (k, &dik) in row.iter().enumerate() {
            let mut s = dik;
            for j in 0..mi {
                let c = bc[(i, j)];
                if c != 0.0 {
                    let cn = m.arena.num(c);
                    let t = m.arena.mul(cn, entries[j * mi + k]);
                    s = m.arena.sub(s, t);
                }
            }
            let s = simp(m, s);
            let z = is_zero(m, s);
            ok = (ok.0 && z.0, worse(ok.1, z.1));
        }
    }
    let check = flag(
        "plant.delta_b",
        "(4.1): ΔB enters as B·ΔB·u",
        "∂ė/∂u − B = B·ΔB(e, δ) with ΔB = B⁺(∂ė/∂u − B), and ė at u = 0 is free of δ",
        ok,
        span,
    )
    .remedy(super::plant::DELTA_B_REMEDY);
    // β_b = ‖[Σ_l |∂ΔB_jk/∂δ_l|·β_l]‖_F, ΔB linear in δ
    let mut entry_bounds: Vec<Id> = Vec::new();
    for (jk, &e) in entries.iter().enumerate() {
        let mut bound = zero;
        for (l, &d) in dsym.iter().enumerate() {
            let c = m.arena.diff(e, d).map_err(|x| x.to_string())?;
            let c = simp(m, c);
            if let Some(&other) = dsym.iter().find(|&&x| m.arena.depends_on(c, x)) {
                return Err(format!(
                    "ΔB{}{} = {} is not linear in the uncertainty terms (its derivative in `{}` depends on `{}`): the bound β_b ≥ ‖ΔB‖ sums |coefficient|·bound per term — write each entry as Σ c(e)·δ",
                    jk / mi + 1,
                    jk % mi + 1,
                    m.arena.display(e),
                    m.arena.sym_name(d).unwrap_or("?"),
                    m.arena.sym_name(other).unwrap_or("?")
                ));
            }
            if m.arena.as_const(c) == Some(0.0) {
                continue;
            }
            let ac = m.arena.abs(c);
            let t = m.arena.mul(ac, bounds[l]);
            bound = m.arena.add(bound, t);
        }
        if bound != zero {
            entry_bounds.push(bound);
        }
    }
    // one nonzero entry (m = 1 above all): its bound is the norm, without a sqrt of a square
    let beta_b = match entry_bounds.as_slice() {
        [] => zero,
        [one] => simp(m, *one),
        many => {
            let mut s2 = zero;
            for &bd in many {
                let sq = m.arena.mul(bd, bd);
                s2 = m.arena.add(s2, sq);
            }
            let s2 = simp(m, s2);
            m.arena.sqrt(s2)
        }
    };
    Ok(DeltaB {
        beta_b,
        entries,
        check,
    })
}

#[cfg(test)]
#[path = "delta_b_tests.rs"]
mod tests;

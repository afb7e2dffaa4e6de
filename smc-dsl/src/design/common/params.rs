//! Parameter intervals a scheme's theorem does not cover.
//!
//! Schemes whose design solves a Riccati inequality for one nominal plant (chapters 3 and 4), and
//! the Nussbaum law (chapter 5: only b may be unknown), fold the parameters to their nominal
//! values. A declared interval would then vanish unseen and
//! every check would pass for a plant that was never examined: such a scheme refuses it, and
//! says how the same variation is expressed in what its theorem does cover.

use crate::diag::Diagnostics;
use crate::ir::Model;
use crate::sym::Id;

/// `None` (with an error at the parameter) when a parameter with a non-degenerate interval
/// appears in the plant or in an uncertainty's bound, other than those in `except` (the ones the
/// scheme's theorem does cover). `scheme` names the scheme, `instead` says what to declare
/// instead.
pub fn refuse_intervals(
    m: &Model,
    diags: &mut Diagnostics,
    scheme: &str,
    except: &[Id],
    instead: &str,
) -> Option<()> {
    let rhs = m.rhs();
    let bounds = m
        .uncertainties
        .iter()
        .flat_map(|w| [w.bound, w.rate_bound])
        .flatten()
        .map(|(e, _)| e);
    let used: Vec<Id> = rhs.iter().copied().chain(bounds).collect();
    for p in &m.params {
        let varies = p.varies() && !except.contains(&p.sym.id);
        if varies && used.iter().any(|&r| m.arena.depends_on(r, p.sym.id)) {
            diags.error(
                p.sym.span,
                format!(
                    "scheme `{scheme}` designs for the nominal plant: parameter `{}` ∈ [{}, {}] carries an interval its design would fold to the nominal value unchecked; give it a value (`{} = {}`) and {instead}",
                    p.sym.name, p.interval.lo, p.interval.hi, p.sym.name, p.nominal
                ),
            );
            return None;
        }
    }
    Some(())
}

/// `(symbol, value)` for every parameter with a point interval: what folds them to numbers in an
/// expression whose interval parameters stay symbolic (the checks' view of the true plant).
pub fn point_substitution(params: &[crate::ir::Param], a: &mut crate::sym::Arena) -> Vec<(Id, Id)> {
    params
        .iter()
        .filter(|p| !p.varies())
        .map(|p| (p.sym.id, a.num(p.nominal)))
        .collect()
}

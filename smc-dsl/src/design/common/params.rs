//! Parameter intervals a scheme's theorem does not cover.
//!
//! Schemes whose design solves a Riccati inequality for one nominal plant (chapters 3 and 4)
//! fold the parameters to their nominal values. A declared interval would then vanish unseen and
//! every check would pass for a plant that was never examined: such a scheme refuses it, and
//! says how the same variation is expressed in what its theorem does cover.

use crate::diag::Diagnostics;
use crate::ir::Model;

/// `None` (with an error at the parameter) when a parameter with a non-degenerate interval
/// appears in the plant. `scheme` names the scheme, `instead` says what to declare instead.
pub fn refuse_intervals(
    m: &Model,
    diags: &mut Diagnostics,
    scheme: &str,
    instead: &str,
) -> Option<()> {
    let rhs = m.rhs();
    for p in &m.params {
        let varies = p.interval.lo < p.interval.hi;
        if varies && rhs.iter().any(|&r| m.arena.depends_on(r, p.sym.id)) {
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

//! A state-dependent B1(x1) (one input) in the `hinf` design.
//!
//! (3.25) has −P·B1B1ᵀ/r1·P; with B1 = B1(x1) a constant P needs a Loewner lower bound of
//! B1(x1)B1(x1)ᵀ over the domain. Writing B1 = B0 + ΔB with B0 the midpoint of B1's interval
//! enclosure and ‖ΔB(x1)‖ ≤ β (interval arithmetic), for every θ ∈ (0, 1)
//!
//! ```text
//! B1B1ᵀ = B0B0ᵀ + B0ΔBᵀ + ΔBB0ᵀ + ΔBΔBᵀ ⪰ (1 − θ)B0B0ᵀ − (1/θ − 1)ΔBΔBᵀ ⪰ (1 − θ)B0B0ᵀ − (1/θ − 1)D
//! ```
//!
//! (from (√θB0 + ΔB/√θ)(…)ᵀ ⪰ 0), with D = diag(d_r·Σ_s d_s) ⪰ ΔBΔBᵀ for |ΔB_r| ≤ d_r (D − ΔBΔBᵀ
//! is diagonally dominant with a non-negative diagonal, hence PSD; d_r from interval arithmetic,
//! and D ⪯ β²I·n at worst, so rows where B1 does not vary cost nothing). The negative part is
//! folded into the disturbance term of (3.25): −P(1/θ − 1)D/r1·P = +P·W'/(4ρ1²)·P with
//! W' = 4ρ1²(1/θ − 1)D/r1, so the LMI of [`super::nonlinear::vertex_p`] is solved with
//! B = √(1 − θ)·B0 and W = w̄I + W' — for a few θ,
//! the first certified one kept. ζ = B1(x1)⁺(f1(x1d, t) − ẋ1d) then depends on x1 (σ1, S = D_x1σ1
//! are formed symbolically) and B1(x1)ᵀB1(x1) > 0 over the domain is checked by interval
//! arithmetic.

use super::cascade::Cascade;
use super::enclose;
use crate::design::checks::{Check, CheckKind, Derived};
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::Model;
use nalgebra::DMatrix;

/// The candidate θ of the bound, in the order tried.
pub const THETAS: [f64; 5] = [0.5, 0.3, 0.7, 0.15, 0.85];

/// B0 and β with ‖B1(x1) − B0‖ ≤ β over the domain.
#[derive(Clone, Debug)]
pub struct Loewner {
    /// Midpoint of B1's enclosure.
    pub b0: DMatrix<f64>,
    /// Bound on ‖B1(x1) − B0‖₂ over the domain.
    pub beta: f64,
    /// d_r ≥ |B1_r(x1) − B0_r| over the domain, per row.
    pub dev: Vec<f64>,
}

impl Loewner {
    /// D = diag(d_r·Σ d_s) ⪰ ΔBΔBᵀ.
    pub fn d(&self) -> DMatrix<f64> {
        let s: f64 = self.dev.iter().sum();
        DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            self.dev.len(),
            self.dev.iter().map(|d| d * s),
        ))
    }
}

/// B0, β and the check B1ᵀB1 > 0 over the domain.
pub fn bound(
    m: &mut Model,
    diags: &mut Diagnostics,
    c: &Cascade,
    span: SpanRange,
    checks: &mut Vec<Check>,
    derived: &mut Vec<Derived>,
) -> Option<Loewner> {
    let col = c.b1_state.clone()?;
    let n = col.len();
    let mut b0 = DMatrix::zeros(n, 1);
    let mut beta2 = 0.0;
    let mut devs = Vec::with_capacity(n);
    for (r, &e) in col.iter().enumerate() {
        let iv = match enclose(m, e, &[]) {
            Ok(iv) if iv.is_finite() => iv,
            Ok(_) | Err(_) => {
                diags.error(span, format!("B1 depends on the state ({}); bounding it needs the range of every x1 state it uses: declare them in `domain`", m.arena.display(e)));
                return None;
            }
        };
        b0[(r, 0)] = iv.mid();
        let dev = (iv.hi - iv.mid()).max(iv.mid() - iv.lo);
        beta2 += dev * dev;
        devs.push(dev);
    }
    let beta = beta2.sqrt();
    // B1ᵀB1 > 0 over the domain (ζ = B1ᵀv/(B1ᵀB1) is then defined)
    let a = &mut m.arena;
    let mut btb = a.num(0.0);
    for &e in &col {
        let sq = a.powi(e, 2);
        btb = a.add(btb, sq);
    }
    let lo = enclose(m, btb, &[]).map_or(0.0, |iv| iv.lo);
    checks.push(Check::greater(lo, 0.0)
        .id("ass3.4.b1_rank")
        .reference("Assumption 3.4, B1(x1)")
        .statement("min B1(x1)ᵀB1(x1) over the domain > 0 (interval): ζ = B1⁺(f1(x1d, t) − ẋ1d) is defined")
        .kind(CheckKind::Interval)
        .hard()
        .span(span));
    derived.push(Derived {
        name: "b1_beta".into(),
        value: beta,
        reference: "‖B1(x1) − B0‖ ≤ β over the domain, B0 the midpoint of B1's enclosure".into(),
    });
    for r in 0..n {
        derived.push(Derived {
            name: format!("B0[{}]", r + 1),
            value: b0[(r, 0)],
            reference: "midpoint of the interval enclosure of B1(x1)".into(),
        });
    }
    Some(Loewner {
        b0,
        beta,
        dev: devs,
    })
}

//! Not in the thesis' §4.4 as printed: the general form (4.1) with a full input uncertainty
//! ΔB(e, δ) (Assumption 4.1 with a state-dependent β_b(e)).
//!
//! `IsmcStateDb` is §4.4 case 1 with the thesis' own Δb = 0.2 cos e2 written as a term of the
//! plant, (1 + 0.2 cos(e2)·d)u with |d| ≤ 1, and `input_uncertainty: [d]`: the toolkit derives
//! ΔB = 0.2 cos(e2)·d and the per-sample bound β_b(e) = 0.2|cos e2| (≤ 0.2, the thesis' constant
//! β_b, checked < 1 by interval arithmetic), so the switching gain β of (4.5) is smaller wherever
//! cos e2 < 1. Same truth as `IsmcCase1` (d = 1): the closed loops are compared in the tests.
//! `LinearStateDb` is its linear-surface baseline.
//!
//! `IsmcTimeVarying` is §4.4 case 1 with a time-varying drift f(e, t): F21 = −(2 + 1.5 sin t)
//! instead of −2. (4.15) is certified with one constant P at the vertices of the interval hull
//! of ∂f/∂e over the domain × t ∈ [0, ∞) (interval sin of an unbounded t is [−1, 1], so
//! F21 ∈ [−3.5, −0.5]); f(0, t) = 0 holds symbolically. The controller evaluates f(e, t) per
//! sample in the integrand H(f + Bκ) of (4.4). `LinearTimeVarying` is its baseline
//! (κ = −(Hb)⁻¹Hf(e, t)).
//!
//! `IsmcStateB` is §4.4 case 1 with a state-dependent input matrix b(e) = [0, 1 + 0.1 sin e1]ᵀ
//! (ΔB and η_m enter through it). (4.15) is certified with the Loewner lower bound
//! b(e)b(e)ᵀ ⪰ (1 − θ)b0b0ᵀ − (1/θ − 1)δ̄²I (b0 = [0, 1], δ̄ = 0.1, θ scanned), which costs ρ:
//! ρ = 1.2 of §4.4 is not certified with it, ρ = 2 is. κ = −(1/r)b(e)ᵀPe is evaluated per
//! sample. `LinearStateB` is its baseline.

/// §4.4 with Δb written as a term of the plant.
macro_rules! ch4_general_db {
    ($(#[$doc:meta])* $name:ident, scheme: { $($scheme:tt)* }) => {
        $crate::ch4!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: f64,
            sample_time: 1e-3,
            states: [x1, x2],
            input: u,
            plant: { dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2,
                     dot(x2) = -2*x1 - 4*x2 + (1 + 0.2*cos(x2)*d)*u + eta + sin(x1)*w1 + cos(x1)*w2 },
            uncertainty: { |d| <= 1, |eta| <= 1, |w1| <= 1, |w2| <= 1 },
            domain: { x1 in [-2, 2], x2 in [-2, 2] },
            scheme: integral { H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: [d],
                               boundary_layer: 0.02, $($scheme)* },
            simulate: { x0: [0.5, 0.5], substeps: 4, t_end: 20, d: 1, eta: sin(pi*t),
                        w1: 0.05*sin(0.5*t), w2: 0.05*cos(0.5*t) },
        });
    };
}

ch4_general_db!(/// §4.4 case 1 with ΔB = 0.2 cos(e2)·d, β_b(e) = 0.2|cos e2| per sample.
    IsmcStateDb,
    scheme: { surface: integral, r: 0.1, rho: 1.2 });

ch4_general_db!(/// The linear-surface baseline of `IsmcStateDb`.
    LinearStateDb,
    scheme: { surface: linear });

/// §4.4 with a time-varying drift f(e, t).
macro_rules! ch4_general_t {
    ($(#[$doc:meta])* $name:ident, scheme: { $($scheme:tt)* }) => {
        $crate::ch4!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: f64,
            sample_time: 1e-3,
            states: [x1, x2],
            input: u,
            plant: { dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2,
                     dot(x2) = -(2 + 1.5*sin(t))*x1 - 4*x2 + (1 + db)*u + eta + sin(x1)*w1 + cos(x1)*w2 },
            uncertainty: { |db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1 },
            domain: { x1 in [-2, 2], x2 in [-2, 2] },
            scheme: integral { H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: db,
                               boundary_layer: 0.02, $($scheme)* },
            simulate: { x0: [0.5, 0.5], substeps: 4, t_end: 20, db: 0.2*cos(x2), eta: sin(pi*t),
                        w1: 0.05*sin(0.5*t), w2: 0.05*cos(0.5*t) },
        });
    };
}

ch4_general_t!(/// §4.4 case 1 with f(e, t): F21 = −(2 + 1.5 sin t).
    IsmcTimeVarying,
    scheme: { surface: integral, r: 0.1, rho: 1.2 });

ch4_general_t!(/// The linear-surface baseline of `IsmcTimeVarying`.
    LinearTimeVarying,
    scheme: { surface: linear });

/// §4.4 with a state-dependent b(e).
macro_rules! ch4_general_b {
    ($(#[$doc:meta])* $name:ident, scheme: { $($scheme:tt)* }) => {
        $crate::ch4!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: f64,
            sample_time: 1e-3,
            states: [x1, x2],
            input: u,
            plant: { dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2,
                     dot(x2) = -2*x1 - 4*x2 + (1 + 0.1*sin(x1))*((1 + db)*u + eta) + sin(x1)*w1 + cos(x1)*w2 },
            uncertainty: { |db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1 },
            domain: { x1 in [-2, 2], x2 in [-2, 2] },
            scheme: integral { H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: db,
                               boundary_layer: 0.02, $($scheme)* },
            simulate: { x0: [0.5, 0.5], substeps: 4, t_end: 20, db: 0.2*cos(x2), eta: sin(pi*t),
                        w1: 0.05*sin(0.5*t), w2: 0.05*cos(0.5*t) },
        });
    };
}

ch4_general_b!(/// §4.4 case 1 with b(e) = [0, 1 + 0.1 sin e1]ᵀ (Loewner-bounded (4.15), ρ = 2).
    IsmcStateB,
    scheme: { surface: integral, r: 0.1, rho: 2 });

ch4_general_b!(/// The linear-surface baseline of `IsmcStateB`.
    LinearStateB,
    scheme: { surface: linear });

/// The general-form controllers: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("IsmcStateDb", IsmcStateDb::SOURCE),
    ("LinearStateDb", LinearStateDb::SOURCE),
    ("IsmcTimeVarying", IsmcTimeVarying::SOURCE),
    ("LinearTimeVarying", LinearTimeVarying::SOURCE),
    ("IsmcStateB", IsmcStateB::SOURCE),
    ("LinearStateB", LinearStateB::SOURCE),
];

use super::{rk4, Ch4Run};

/// The closed-loop runs of the general-form controllers (the §4.4 harness, 20 s each): `IsmcStateDb`,
/// `LinearStateDb`, `IsmcTimeVarying`, `LinearTimeVarying`, `IsmcStateB`, `LinearStateB`.
pub fn run_all() -> Vec<Ch4Run> {
    vec![
        run_ch4!(IsmcStateDb),
        run_ch4!(LinearStateDb),
        run_ch4!(IsmcTimeVarying),
        run_ch4!(LinearTimeVarying),
        run_ch4!(IsmcStateB),
        run_ch4!(LinearStateB),
    ]
}

//! Theorem 7.3 (sliding-motion recovery after a parametric surge at t1) as numbers.
//!
//! The proof bounds, for t > t1 while σ_i keeps its sign (an assumption the proof uses when it
//! pulls sign σ out of the LPF1 integral (7.30)),
//! V̇ ≤ −|σ|ᵀ[K θ − e^{−(t−t1)/T1}|u_v(t1)|] − |σ|ᵀ[(1 − e^{−(t−t1)/T1})Γ1θ − |E|r̄].
//! The thesis waits for K to outgrow the first bracket (t_σ, which depends on the excursion |σ|
//! and so has no a-priori value). Dropping K ≥ 0 and using |u_v(t1)| ≤ |E|r̄ (before the surge u_v
//! is the equivalent control −η2 = −E r̃2 of an uncertainty inside r̄, with E slowly varying over
//! the recovery) with Γ1θ ≥ α|E|r̄ + ρ from (7.20), the sum of the brackets is at least
//! (α − 1 − (α + 1)e)|E|r̄ + (1 − e)ρ, e = e^{−(t−t1)/T1}. It is ≥ (1 − e)ρ once
//! t − t1 ≥ T1 ln((α + 1)/(α − 1)): an a-priori t_σ that also covers the proof's t_γ =
//! T1 ln(α/(α − 1)). From t2 = t1 + max(t_σ, t_γ) on, V̇ ≤ −|σ|ᵀ(1 − e^{−(t2−t1)/T1})ρ and (7.19)'s
//! argument gives t3 − t2 ≤ λ_max/[(1 − e^{−(t2−t1)/T1})ρ]_min ‖σ(t2)‖.

use crate::design::checks::{Check, CheckKind, Derived};
use crate::diag::SpanRange;

/// The Theorem 7.3 checks (bounded actuation for the passivity argument) and derived bounds.
pub fn theorem_7_3(
    t1: &[f64],
    alpha: f64,
    rho: &[f64],
    lambda_max: f64,
    saturation: &[f64],
    span: SpanRange,
) -> (Vec<Check>, Vec<Derived>) {
    let checks = saturation
        .iter()
        .enumerate()
        .map(|(i, &u)| {
            Check::greater(u, 0.0)
                .id(&format!("thm7.3.saturation{}", i + 1))
                .reference("Theorem 7.3")
                .statement(
                    "0 < u*_i < ∞: bounded torque keeps q̇ finite over finite time (passivity), \
                 which the recovery argument needs",
                )
                .kind(CheckKind::Exact)
                .soft()
                .span(span)
        })
        .collect();
    let t1max = t1.iter().copied().fold(0.0, f64::max);
    let t_gamma = t1max * (alpha / (alpha - 1.0)).ln();
    let t_sigma = t1max * ((alpha + 1.0) / (alpha - 1.0)).ln();
    let t2 = t_gamma.max(t_sigma);
    let rate = t1
        .iter()
        .zip(rho)
        .map(|(&t, &r)| (1.0 - (-t2 / t).exp()) * r)
        .fold(f64::INFINITY, f64::min);
    let derived = vec![
        Derived {
            name: "recovery_t_gamma".into(),
            value: t_gamma,
            reference: "Theorem 7.3: α − 1 − α e^{−(t−t1)/T1} ≥ 0 from t − t1 ≥ T1 ln(α/(α−1))"
                .into(),
        },
        Derived {
            name: "recovery_t_sigma".into(),
            value: t_sigma,
            reference: "Theorem 7.3, a-priori t_σ − t1 ≤ T1 ln((α+1)/(α−1)) (K ≥ 0 dropped, \
                        |u_v(t1)| ≤ |E|r̄, σ_i one-signed on [t1, t])"
                .into(),
        },
        Derived {
            name: "recovery_t2".into(),
            value: t2,
            reference: "Theorem 7.3: t2 − t1 = max(t_σ, t_γ)".into(),
        },
        Derived {
            name: "recovery_rate".into(),
            value: rate,
            reference: "Theorem 7.3 (7.33): V̇ ≤ −|σ|ᵀ(1 − e^{−(t2−t1)/T1})ρ, min over joints"
                .into(),
        },
        Derived {
            name: "recovery_factor".into(),
            value: lambda_max / rate,
            reference: "Theorem 7.3: t3 − t2 ≤ λ_max/[(1 − e^{−(t2−t1)/T1})ρ]_min ‖σ(t2)‖".into(),
        },
    ];
    (checks, derived)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_and_the_unbounded_actuator() {
        let span = SpanRange::single(proc_macro2::Span::call_site());
        let (c, d) = theorem_7_3(
            &[0.1, 0.2],
            1.5,
            &[2.0, 1.0],
            3.0,
            &[50.0, f64::INFINITY],
            span,
        );
        let v = |n: &str| d.iter().find(|x| x.name == n).unwrap().value;
        // the slowest filter sets t2: 0.2 ln 5 > 0.2 ln 3
        assert!((v("recovery_t2") - 0.2 * 5f64.ln()).abs() < 1e-12);
        // rates per joint: (1 − e^{−t2/0.1})·2 and (1 − 1/5)·1; the second is smaller
        assert!((v("recovery_rate") - 0.8).abs() < 1e-12);
        assert!((v("recovery_factor") - 3.0 / 0.8).abs() < 1e-12);
        assert!(
            c[0].pass && !c[1].pass,
            "an unlimited actuator fails the soft check"
        );
    }
}

//! The stability of the sliding motion σ(e) = 0, one check for every scheme whose surface is
//! written in the errors (`classic`, `closed_loop_filtering`, `nussbaum`, …).
//!
//! On σ = 0 with σ = c_1e_1 + … + c_ne_n (c_n ≠ 0) the chain of integrators moves as
//! λ^(n−1) + (c_(n−1)/c_n)λ^(n−2) + … + c_1/c_n, which must be Hurwitz (§6.2.1, (2.1)): the Routh
//! test decides it exactly. A surface nonlinear in e (σ = e2 − e1 + e1³) has no such polynomial;
//! its linearisation at e = 0, c_i = ∂σ/∂e_i(0), decides *local* stability by Lyapunov's indirect
//! method: every root in the open left half plane proves the sliding motion locally
//! asymptotically stable (a pass that says it is local), a root in the right half plane proves
//! it unstable (a hard failure), and a root on the imaginary axis decides nothing (a soft
//! finding; σ = e2 + e1³ is stable, but not by its linearisation).

use crate::design::checks::{Check, CheckKind};
use crate::design::hurwitz::routh;
use crate::diag::SpanRange;
use crate::sym::{Arena, Id};
use nalgebra::DMatrix;

/// The remedy of a surface whose sliding motion is not stable.
pub const HURWITZ_REMEDY: &str =
    "choose surface coefficients that make the polynomial Hurwitz (for σ = e2 + c·e1: c > 0)";

/// How far from the imaginary axis a root of the linearisation must be to decide (relative to
/// the largest root magnitude).
const AXIS_TOLERANCE: f64 = 1e-9;

/// ∂σ/∂e_i at e = 0 when they are constants (σ in the errors only), else `None`.
pub fn linearised_coefficients(a: &mut Arena, sigma: Id, errors: &[Id]) -> Option<Vec<f64>> {
    let zero = a.num(0.0);
    let at_zero: Vec<(Id, Id)> = errors.iter().map(|&e| (e, zero)).collect();
    let mut cs = Vec::new();
    for &e in errors {
        let d = a.diff(sigma, e).ok()?;
        let d0 = a.substitute(d, &at_zero).ok()?;
        let d0 = a.simplify(d0).map(|r| r.0).unwrap_or(d0);
        cs.push(a.as_const(d0).filter(|c| c.is_finite())?);
    }
    Some(cs)
}

/// The `surface.hurwitz` check: `linear` holds the constant ∂σ/∂e_i of a linear surface,
/// `linearised` those of the linearisation at e = 0 (computed when `linear` is `None`).
pub fn stability_check(
    linear: Option<&[f64]>,
    linearised: Option<&[f64]>,
    span: SpanRange,
) -> Check {
    match (linear, linearised) {
        (Some([c1]), _) => Check::greater(c1.abs(), 0.0)
            .id("surface.hurwitz")
            .remedy(HURWITZ_REMEDY)
            .reference("§6.2.1 / (2.1): Hurwitz surface")
            .statement("σ = c1·e1 with |c1| > 0: on σ = 0 the error is 0, there is no sliding dynamics to stabilise")
            .kind(CheckKind::Exact)
            .hard()
            .span(span),
        (Some(cs), _) => {
            let r = routh(&monic_tail(cs));
            Check::greater(r.min_first_column, 0.0)
                .id("surface.hurwitz")
                .remedy(HURWITZ_REMEDY)
                .reference("§6.2.1 / (2.1): Hurwitz surface")
                .statement("λ^(n-1) + c_(n-1)λ^(n-2) + … + c_1 is Hurwitz (Routh: smallest first-column entry > 0)")
                .kind(CheckKind::Exact)
                .hard()
                .span(span)
        }
        (None, Some(cs)) => linearised_check(cs, span),
        (None, None) => Check::decided(f64::NAN, 0.0, f64::NAN, false)
            .id("surface.hurwitz")
            .remedy(HURWITZ_REMEDY)
            .reference("§6.2.1")
            .statement("σ is nonlinear in e and its linearisation at e = 0 is not constant: stability of the sliding motion is not verified by the toolkit")
            .kind(CheckKind::Sampled)
            .soft()
            .span(span),
    }
}

/// [c_1/c_n, …, c_(n−1)/c_n]: the polynomial's coefficients below the leading 1.
fn monic_tail(cs: &[f64]) -> Vec<f64> {
    let cn = cs[cs.len() - 1];
    cs[..cs.len() - 1].iter().map(|c| c / cn).collect()
}

/// The largest real part of the roots of λ^m + a_(m−1)λ^(m−1) + … + a_0 (`tail` = [a_0, …]),
/// and the largest root magnitude (the scale of the axis tolerance); −∞ for m = 0.
fn root_extremes(tail: &[f64]) -> (f64, f64) {
    let m = tail.len();
    if m == 0 {
        return (f64::NEG_INFINITY, 0.0);
    }
    // companion matrix: ones on the subdiagonal, −a in the last column
    let mut c = DMatrix::<f64>::zeros(m, m);
    for i in 1..m {
        c[(i, i - 1)] = 1.0;
    }
    for (i, a) in tail.iter().enumerate() {
        c[(i, m - 1)] = -a;
    }
    let eig = c.complex_eigenvalues();
    let max_re = eig.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    let scale = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
    (max_re, scale)
}

fn linearised_check(cs: &[f64], span: SpanRange) -> Check {
    let c_n = cs[cs.len() - 1];
    let tail = monic_tail(cs);
    let (max_re, scale) = root_extremes(&tail);
    let shown = cs
        .iter()
        .enumerate()
        .map(|(i, c)| format!("c{} = {c}", i + 1))
        .collect::<Vec<_>>()
        .join(", ");
    let tol = AXIS_TOLERANCE * scale.max(1.0);
    let base = Check::greater(-max_re, 0.0)
        .id("surface.hurwitz")
        .remedy(HURWITZ_REMEDY)
        .reference("§6.2.1, Lyapunov's indirect method")
        .kind(CheckKind::Exact)
        .span(span);
    if !(c_n.is_finite() && c_n != 0.0 && max_re.is_finite() || tail.is_empty()) {
        return base
            .statement(&format!("σ is nonlinear in e; its linearisation at e = 0 ({shown}) has no usable polynomial: stability of the sliding motion is not verified by the toolkit"))
            .kind(CheckKind::Sampled)
            .soft();
    }
    if max_re.abs() <= tol {
        return Check::decided(-max_re, 0.0, -max_re, false)
            .id("surface.hurwitz")
            .remedy(HURWITZ_REMEDY)
            .reference("§6.2.1, Lyapunov's indirect method")
            .statement(&format!("σ is nonlinear in e; its linearisation at e = 0 ({shown}) has a root on the imaginary axis (max Re λ = {max_re:e}), which decides nothing: stability of the sliding motion is not verified by the toolkit"))
            .kind(CheckKind::Sampled)
            .soft()
            .span(span);
    }
    base.statement(&format!("σ is nonlinear in e; linearised at e = 0 ({shown}) the sliding motion has its roots in the left half plane (−max Re λ > 0): locally asymptotically stable near e = 0, not verified beyond"))
        .hard()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// σ = e2 + c·e1 + d·e1³.
    fn check_of(c: f64, d: f64) -> Check {
        let mut a = Arena::new();
        let (e1, e2) = (a.sym("e1"), a.sym("e2"));
        let (c, d) = (a.num(c), a.num(d));
        let lin = a.mul(c, e1);
        let cube = a.powi(e1, 3);
        let cub = a.mul(d, cube);
        let s = a.add(e2, lin);
        let sigma = a.add(s, cub);
        let cs = linearised_coefficients(&mut a, sigma, &[e1, e2]).expect("constant");
        let span = SpanRange::single(proc_macro2::Span::call_site());
        stability_check(None, Some(&cs), span)
    }

    #[test]
    fn a_nonlinear_surface_is_decided_by_its_linearisation() {
        // e2 − e1 + e1³: linearised e2 − e1, the sliding motion ė1 = e1 is unstable
        let c = check_of(-1.0, 1.0);
        assert!(
            !c.pass && c.severity == crate::design::Severity::Hard,
            "{c:?}"
        );
        // e2 + 2 e1 + e1³: ė1 = −2e1 near 0, locally stable
        let c = check_of(2.0, 1.0);
        assert!(
            c.pass && c.severity == crate::design::Severity::Hard,
            "{c:?}"
        );
        assert!(c.statement.contains("locally"));
        // e2 + e1³: the linearisation has the root 0 and decides nothing
        let c = check_of(0.0, 1.0);
        assert!(
            !c.pass && c.severity == crate::design::Severity::Soft,
            "{c:?}"
        );
    }

    #[test]
    fn roots_of_the_companion_matrix() {
        // (λ + 1)(λ + 2) = λ² + 3λ + 2
        let (re, scale) = root_extremes(&[2.0, 3.0]);
        assert!((re + 1.0).abs() < 1e-12 && (scale - 2.0).abs() < 1e-12);
        assert_eq!(root_extremes(&[]).0, f64::NEG_INFINITY);
        // λ² + 1: on the axis
        assert!(root_extremes(&[1.0, 0.0]).0.abs() < 1e-12);
    }
}

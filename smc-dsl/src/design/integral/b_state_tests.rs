//! Tests of the state-dependent B(e) in the integral surface: P certified with the Loewner lower
//! bound satisfies (4.15) with the true B(e) at sampled points, a P solved at the midpoint B0 only
//! does not (so the bound is what makes it sound), and the design's κ uses B(e) per sample.

use crate::design::common::riccati::lmi::{riccati_inequality_lmi, riccati_residual, RiccatiPoint};
use crate::design::Design;
use crate::{compile_str, CodegenOptions, Compiled};
use nalgebra::{dmatrix, DMatrix};

/// §4.4 with b(e) = [0, 1 + 0.1 sin e1]ᵀ.
fn src(rho: f64, r: f64) -> String {
    format!(
        "name: C, sample_time: 0.001, states: [x1, x2], input: u, \
         plant: {{ dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2, \
                   dot(x2) = -2*x1 - 4*x2 + (1 + 0.1*sin(x1))*((1 + db)*u + eta) + sin(x1)*w1 + cos(x1)*w2 }}, \
         uncertainty: {{ |db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1 }}, \
         domain: {{ x1 in [-2, 2], x2 in [-2, 2] }}, \
         scheme: integral {{ H: [1, 2], r: {r}, rho: {rho}, alpha: 0.5, matched: eta, \
                             input_uncertainty: db }},"
    )
}

fn compiled(s: &str) -> Result<Compiled, String> {
    compile_str(s, CodegenOptions::default()).map_err(|e| {
        e.into_iter()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join("\n")
    })
}

/// max over sampled e1 (g = 1 + 0.1 sin e1) and e2 of λ_max of (4.15) with the true B(e), N(e).
fn worst_residual(p: &DMatrix<f64>, r: f64, rho: f64) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for i in 0..=40 {
        let e1 = -2.0 + 0.1 * f64::from(i);
        let g = 1.0 + 0.1 * e1.sin();
        for j in 0..=8 {
            let e2 = -2.0 + 0.5 * f64::from(j);
            // N = (I − b(hb)⁻¹h)E with b = [0, g]: M = [[1, 0], [−½, 0]] for every g
            let mm = dmatrix![1.0, 0.0; -0.5, 0.0];
            let e = dmatrix![e2.cos(), e2.sin(); e1.sin(), e1.cos()];
            let nm = &mm * e;
            let pt = RiccatiPoint {
                g: dmatrix![0.0, 1.0; -2.0, -4.0],
                b: dmatrix![0.0; g],
                r,
                w: &nm * nm.transpose(),
            };
            let l = riccati_residual(p, &pt, rho)
                .symmetric_eigen()
                .eigenvalues
                .max();
            worst = worst.max(l);
        }
    }
    worst
}

#[test]
fn b_of_e_design_is_sound_at_sampled_points() {
    let (r, rho) = (0.1, 2.0);
    let c = compiled(&src(rho, r)).expect("compiles");
    let Design::Integral(d) = &c.design.detail else {
        panic!("not integral")
    };
    let rep = &c.design.report;
    let lmi = rep.checks.iter().find(|c| c.id == "eq4.15").unwrap();
    assert!(lmi.pass && lmi.statement.contains("Loewner"), "{lmi:?}");
    let get = |n: &str| rep.derived.iter().find(|x| x.name == n).unwrap().value;
    let delta = get("b_variation_bound");
    // sin over [−2, 2] has the hull [−1, 1]: δ̄ = 0.1 (padded)
    assert!((0.1..0.1 + 1e-9).contains(&delta), "{delta}");
    let p = d.p.clone().expect("P");
    let worst = worst_residual(&p, r, rho);
    eprintln!(
        "θ = {}, δ̄ = {delta}, worst sampled λ_max = {worst}",
        get("b_loewner_theta")
    );
    assert!(worst < 0.0, "(4.15) violated with the true B(e): {worst}");
    // the midpoint alone is not enough: P solved at B0 = [0, 1] with the same W̄ fails somewhere
    // 1.25·I ⪰ N(e)N(e)ᵀ (σ_max(N)² ≤ 1.25 here), so only B differs from the design
    let wbar = 1.25 * DMatrix::<f64>::identity(2, 2);
    let p0 = riccati_inequality_lmi(
        &dmatrix![0.0, 1.0; -2.0, -4.0],
        &dmatrix![0.0; 1.0],
        r,
        rho,
        &[wbar],
        &Default::default(),
    )
    .expect("LMI")
    .p
    .expect("P0");
    let worst0 = worst_residual(&p0, r, rho);
    eprintln!("midpoint-only P: worst sampled λ_max = {worst0}");
    assert!(worst0 > 0.0, "{worst0}");
    // κ = −(1/r)B(e)ᵀPe uses sin(x1) per sample
    let kappa = &rep.laws.iter().find(|(n, _)| n == "kappa").unwrap().1;
    assert!(kappa.contains("sin(x1)"), "{kappa}");
}

#[test]
fn b_of_e_not_certified_says_what_to_change() {
    // far too small a ρ (the constant-B design needs ρ ≥ 1.13) is not certified
    let e = compiled(&src(0.3, 0.1)).expect_err("not certified");
    assert!(e.contains("Loewner lower bound"), "{e}");
    assert!(e.contains("raise `rho`"), "{e}");
}

#[test]
fn two_inputs_with_b_of_e_use_the_symbolic_hb_inverse() {
    // B(e) = [[0, 0], [g, 0], [0, 1]], g = 1 + 0.1 sin e1; H = [[0, 1, 0], [0, 0, 1]]:
    // M = I − B(HB)⁻¹H = diag(1, 0, 0) for every g, N = [0.5, 0, 0]ᵀ
    let s = "name: C, sample_time: 0.001, states: [x1, x2, x3], inputs: [u1, u2], \
             plant: { dot(x1) = x2 + 0.5*w1, dot(x2) = -x1 + x3 + (1 + 0.1*sin(x1))*u1, \
                      dot(x3) = -x2 - x3 + u2 }, \
             uncertainty: { |w1| <= 0.1 }, \
             domain: { x1 in [-2, 2], x2 in [-2, 2], x3 in [-2, 2] }, \
             scheme: integral { H: [[0, 1, 0], [0, 0, 1]], r: 0.1, rho: 2, alpha: 0.5 },";
    let c = compiled(s).expect("compiles");
    let Design::Integral(d) = &c.design.detail else {
        panic!("not integral")
    };
    assert!(c.design.report.hard_failures().next().is_none());
    // f and N are constant here; the certificate still rests on B(e)'s interval hull
    let lmi = c
        .design
        .report
        .checks
        .iter()
        .find(|c| c.id == "eq4.15")
        .unwrap();
    assert_eq!(lmi.kind, crate::design::CheckKind::Interval);
    let p = d.p.clone().expect("P");
    let mut worst = f64::NEG_INFINITY;
    for i in 0..=40 {
        let g = 1.0 + 0.1 * (-2.0 + 0.1 * f64::from(i)).sin();
        let pt = RiccatiPoint {
            g: dmatrix![0.0, 1.0, 0.0; -1.0, 0.0, 1.0; 0.0, -1.0, -1.0],
            b: dmatrix![0.0, 0.0; g, 0.0; 0.0, 1.0],
            r: 0.1,
            w: dmatrix![0.25, 0.0, 0.0; 0.0, 0.0, 0.0; 0.0, 0.0, 0.0],
        };
        let l = riccati_residual(&p, &pt, 2.0)
            .symmetric_eigen()
            .eigenvalues
            .max();
        worst = worst.max(l);
    }
    assert!(worst < 0.0, "(4.15) violated with the true B(e): {worst}");
    let smax = c
        .design
        .report
        .derived
        .iter()
        .find(|x| x.name == "sigma_max_N_bound")
        .unwrap()
        .value;
    assert!((0.5..0.5 + 1e-6).contains(&smax), "σ_max(N) bound {smax}");
}

//! Describing functions against closed forms, and the chapter 9 limit-cycle analysis of the DC servo.
use solvers::describing::*;
use solvers::freq::*;
use solvers::interval::Interval;
use std::f64::consts::PI;

/// Independent check: the full-period formula (1/(πA))∫₀^{2π} f(A sin θ) sin θ dθ by the midpoint
/// rule with many points (slowly but surely convergent for these piecewise-smooth integrands).
fn df_midpoint(f: &dyn OddNonlinearity, a: f64, n: usize) -> f64 {
    let h = 2.0 * PI / n as f64;
    let s: f64 = (0..n)
        .map(|i| {
            let t = (i as f64 + 0.5) * h;
            f.eval(a * t.sin()) * t.sin()
        })
        .sum();
    s * h / (PI * a)
}

#[test]
fn sign_matches_closed_form() {
    let f = Sign::new(5.3).unwrap();
    for a in [1e-4, 0.01, 0.3, 1.0, 7.0, 1e3] {
        let v = describing_function(&f, a).unwrap();
        let c = f.closed_form(a);
        assert!((v.n - c).abs() <= 1e-13 * c, "A={a}: {} vs {c}", v.n);
        assert!(v.err <= 1e-12 * c);
    }
}

#[test]
fn saturation_matches_closed_form_across_the_kink() {
    let f = Saturation::new(2.0, 0.5).unwrap();
    for a in [0.1, 0.5, 0.5000001, 0.7, 1.3, 10.0, 1e4] {
        let v = describing_function(&f, a).unwrap().n;
        let c = f.closed_form(a);
        assert!((v - c).abs() <= 1e-13 * c, "A={a}: {v} vs {c}");
    }
}

#[test]
fn zinober_limits_and_independent_quadrature() {
    let f = Zinober::new(1.5, 0.2).unwrap();
    let small = describing_function(&f, 1e-7).unwrap().n;
    assert!((small - 1.5 / 0.2).abs() < 1e-4 * 7.5);
    let big = describing_function(&f, 1e6).unwrap().n;
    assert!((big / (4.0 * 1.5 / (PI * 1e6)) - 1.0).abs() < 1e-6);
    for a in [0.05, 0.2, 1.0, 3.0] {
        let v = describing_function(&f, a).unwrap().n;
        let m = df_midpoint(&f, a, 200_000);
        assert!((v - m).abs() < 1e-8 * v, "A={a}: {v} vs {m}");
    }
}

#[test]
fn fractional_start_point_series_and_monotonicity() {
    // Thesis §9.4: α = 0.08, δ = 1 gives H(0) = −0.013; α = 0.3, δ = 1.5 gives −0.04 (k = 5.3).
    let f1 = Fractional::new(5.3, 1.0, 0.08).unwrap();
    assert!((f1.h0() + 0.013).abs() < 5e-4, "{}", f1.h0());
    let f2 = Fractional::new(5.3, 1.5, 0.3).unwrap();
    assert!((f2.h0() + 0.040).abs() < 5e-4, "{}", f2.h0());
    for f in [f1, f2] {
        // −1/N(A) → −δα/(k(2α+δ)) as A → 0
        let n = describing_function(&f, 1e-9).unwrap().n;
        assert!((-1.0 / n - f.h0()).abs() < 1e-8 * f.h0().abs());
        assert!((f.n0() * f.h0() + 1.0).abs() < 1e-14);
        // (9.15) to third order for A ≤ δ
        for a in [1e-3, 1e-2, 0.05] {
            let a = a * f.delta;
            let v = describing_function(&f, a).unwrap().n;
            let s = f.series3(a);
            // remainder: the next term of (9.13), k(4δ₁−3δ)A³/δ⁵ times (4/π)∫sin⁵ < 1, doubled
            let (d, d1) = (f.delta, f.delta1());
            let rem = 2.0 * f.k * (4.0 * d1 - 3.0 * d) * a.powi(3) / d.powi(5);
            assert!((v - s).abs() < rem, "A={a} {v} {s} {rem}");
        }
        // N decreasing in A, hence H(A) < H(0) for A > 0 (proof of Theorem 9.1)
        let mut prev = f.n0();
        for i in 0..200 {
            let a = 1e-4 * 1.1f64.powi(i);
            let v = describing_function(&f, a).unwrap().n;
            assert!(v < prev, "not decreasing at A={a}");
            prev = v;
            let m = df_midpoint(&f, a, 20_000);
            assert!((v - m).abs() < 1e-6 * v);
        }
        // and → 4k/(πA) for large A
        let a = 1e7;
        let v = describing_function(&f, a).unwrap().n;
        assert!((v * PI * a / (4.0 * f.k) - 1.0).abs() < 1e-5);
    }
    assert!(Fractional::new(1.0, -1.0, 0.1).is_err());
    assert!(describing_function(&f1, 0.0).is_err());
}

#[test]
fn sign_limit_cycle_on_third_order_lag() {
    // 1/(s+1)^3 crosses at ω = √3 with |G| = 1/8, so 4k/(πA) = 8: A = k/(2π).
    let g = Tf::from_descending(&[1.0], &[1.0, 3.0, 3.0, 1.0]);
    let f = Sign::new(2.0).unwrap();
    let lc = predict_limit_cycles(&g, &f, &LimitCycleOptions::default()).unwrap();
    assert_eq!(lc.len(), 1, "{lc:?}");
    let c = lc[0];
    assert!((c.omega - 3f64.sqrt()).abs() < 1e-12);
    assert!(
        (c.amplitude - 2.0 / (2.0 * PI)).abs() < 1e-12,
        "{}",
        c.amplitude
    );
    assert!(c.residual < 1e-12 && c.dn_da < 0.0);
    // Zinober with a large δ: N(0) = k/δ = 2 < 8, no intersection.
    let z = Zinober::new(2.0, 1.0).unwrap();
    assert!(predict_limit_cycles(&g, &z, &LimitCycleOptions::default())
        .unwrap()
        .is_empty());
}

/// The DC servo of §9.4: G D1 D2 with parameters (L_q, R, k_t, τ1, τ2), each ±20% (also used by
/// the brute-force checks in `worst_brute`).
pub struct Servo;
const C1: f64 = 6.0;
impl ParamFamily for Servo {
    fn dim(&self) -> usize {
        5
    }
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        let c = T::cst;
        let (lq, r, kt, t1, t2) = (p[0], p[1], p[2], p[3], p[4]);
        let (j, ks, bs) = (6.0e-2, 0.255, 0.075);
        // G = b(s + c1)/(s² + a1 s + a0)   (9.9)
        let g = Tf::from_descending(&[c(1.0 / j), c(C1 / j)], &[c(1.0), c(bs / j), c(ks / j)]);
        // D1 = k_t/(L_q s + R)   (9.5)
        let d1 = Tf::from_descending(&[kt], &[lq, r]);
        // D2 (9.7), k1 = k2 = 1, as two factors
        let d2a = Tf::from_descending(
            &[t1, c(1.0) + c(C1) * t2, c(C1)],
            &[t1 * t2, t1 + t2, c(1.0)],
        );
        let d2b = Tf::from_descending(&[c(1.0)], &[c(1.0), c(C1)]);
        g.series(&d1).series(&d2a).series(&d2b)
    }
}

pub fn servo_box() -> Vec<Interval> {
    [11.6e-3, 2.215, 1.0, 0.01, 0.008]
        .iter()
        .map(|&v| Interval::new(0.8 * v, 1.2 * v))
        .collect()
}

fn crossing(p: &[f64]) -> Crossover {
    let tf = Servo.build::<f64>(p);
    worst_crossover_point(&tf, 1e-2, 1e5, 200).unwrap().unwrap()
}

#[test]
fn servo_chapter_9() {
    let bx = servo_box();
    let nominal: Vec<f64> = bx.iter().map(|i| i.mid()).collect();
    let gd = Servo.build::<f64>(&nominal);
    let c = crossing(&nominal);
    // Thesis Fig. 9.8: crossings between n = −0.0176 and m = −0.034 over the ±20% variations.
    assert!((c.mag - 0.02504).abs() < 1e-4, "{c:?}");
    // Varying one parameter at a time reproduces the thesis' m and n (within 6%) ...
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for k in 0..5 {
        for v in [bx[k].lo, bx[k].hi] {
            let mut p = nominal.clone();
            p[k] = v;
            let m = crossing(&p).mag;
            lo = lo.min(m);
            hi = hi.max(m);
        }
    }
    assert!(
        (lo / 0.0176 - 1.0).abs() < 0.06 && (hi / 0.034 - 1.0).abs() < 0.06,
        "{lo} {hi}"
    );
    // ... but all five varying jointly push the worst crossing much further left.
    // The certified bound closes to 2% well within the budget (≈145 000 bounds, under a second).
    let opts = WorstCaseOptions {
        omega_range: (1e-1, 1e4),
        rel_tol: 2e-2,
        max_cells: 400_000,
        ..Default::default()
    };
    let w = worst_crossover(&Servo, &bx, &opts).unwrap();
    eprintln!("servo worst case: {w:?}");
    assert_eq!(w.status, WorstCaseStatus::Converged, "{w:?}");
    assert!(
        w.lower >= w.vertex_value && w.lower > 0.0535 && w.lower < 0.0545,
        "{w:?}"
    );
    assert!(w.upper >= w.lower && w.upper <= 1.02 * w.lower, "{w:?}");
    let worst_p = w.best.clone().unwrap().params;
    // α = 0.08, δ = 1: the start −0.013 lies right of the nominal crossing: limit cycle predicted.
    let f1 = Fractional::new(5.3, 1.0, 0.08).unwrap();
    assert!(!theorem_9_1(&f1, w.lower).unwrap().holds);
    let lc = predict_limit_cycles(&gd, &f1, &LimitCycleOptions::default()).unwrap();
    assert!(!lc.is_empty());
    for l in &lc {
        assert!(l.residual < 1e-9, "{l:?}");
        assert!((l.omega - c.w).abs() < 1e-9);
    }
    eprintln!("predicted limit cycles (alpha=0.08, delta=1, nominal): {lc:?}");
    // α = 0.3, δ = 1.5 (the thesis' fix, start −0.040): no limit cycle at the nominal plant, but
    // it fails Theorem 9.1 for the joint worst case, where a limit cycle is predicted.
    let f2 = Fractional::new(5.3, 1.5, 0.3).unwrap();
    assert!(
        predict_limit_cycles(&gd, &f2, &LimitCycleOptions::default())
            .unwrap()
            .is_empty()
    );
    assert!(!theorem_9_1(&f2, w.lower).unwrap().holds);
    let gw = Servo.build::<f64>(&worst_p);
    let lc = predict_limit_cycles(&gw, &f2, &LimitCycleOptions::default()).unwrap();
    assert!(!lc.is_empty());
    eprintln!("predicted limit cycles (alpha=0.3, delta=1.5, joint worst plant): {lc:?}");
    // The design helper returns an α meeting the test against the certified bound with 10% margin.
    let a = design_alpha(5.3, 1.5, w.upper, 0.1).unwrap();
    let fa = Fractional::new(5.3, 1.5, a).unwrap();
    let t = theorem_9_1(&fa, w.upper).unwrap();
    assert!(t.holds && (t.margin - 0.1).abs() < 1e-9, "{a} {t:?}");
    assert!(
        predict_limit_cycles(&gw, &fa, &LimitCycleOptions::default())
            .unwrap()
            .is_empty()
    );
    eprintln!(
        "design: alpha = {a} for delta = 1.5 against gamma <= {}",
        w.upper
    );
    assert!(design_alpha(5.3, 0.1, w.upper, 0.1).is_err());
}

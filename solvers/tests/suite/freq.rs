//! Frequency-domain tests: closed forms for crossovers, connections, and the certified worst case.
use solvers::freq::*;
use solvers::interval::Interval;

fn third_order() -> Tf<f64> {
    // 1/(s+1)^3: phase −180° at ω = √3, |G| = 1/8.
    Tf::from_descending(&[1.0], &[1.0, 3.0, 3.0, 1.0])
}

#[test]
fn poly_arithmetic_and_jw() {
    let p = Poly::from_descending(&[1.0, 2.0, 3.0]); // s²+2s+3
    let q = Poly::from_descending(&[1.0, -1.0]); // s−1
    assert_eq!(p.mul(&q).c, vec![-3.0, 1.0, 1.0, 1.0]);
    assert_eq!(p.add(&q).c, vec![2.0, 3.0, 1.0]);
    assert_eq!(p.sub(&q).c, vec![4.0, 1.0, 1.0]);
    let w = 1.7;
    let v = p.eval_jw(w);
    // (jw)^2 + 2 jw + 3 = (3 − w²) + j 2w
    assert!((v.re - (3.0 - w * w)).abs() < 1e-15 && (v.im - 2.0 * w).abs() < 1e-15);
    assert_eq!(p.eval(2.0), 11.0);
}

#[test]
fn crossover_of_third_order_lag() {
    let c = phase_crossovers(&third_order(), 1e-3, 1e3, 100).unwrap();
    assert_eq!(c.len(), 1);
    assert!((c[0].w - 3f64.sqrt()).abs() < 1e-12, "{}", c[0].w);
    assert!((c[0].mag - 0.125).abs() < 1e-14);
    assert!((c[0].re + 0.125).abs() < 1e-14 && c[0].im_residual < 1e-15);
}

#[test]
fn delay_crossovers_follow_the_spiral() {
    // e^{-sT}/(s+1): crossings where atan(ω) + ωT = π(2k+1).
    let t = 0.5;
    let g = Tf::from_descending(&[1.0], &[1.0, 1.0]).with_delay(t);
    let c = phase_crossovers(&g, 1e-2, 200.0, 50).unwrap();
    assert!(c.len() >= 15, "{}", c.len());
    for (k, x) in c.iter().enumerate() {
        let ph = x.w.atan() + x.w * t;
        let target = std::f64::consts::PI * (2 * k + 1) as f64;
        assert!((ph - target).abs() < 1e-9, "k={k} ph={ph}");
        assert!((x.mag - 1.0 / (1.0 + x.w * x.w).sqrt()).abs() < 1e-12);
    }
    // the worst is the first crossing
    let w = worst_crossover_point(&g, 1e-2, 200.0, 50).unwrap().unwrap();
    assert_eq!(w.w, c[0].w);
}

#[test]
fn connections() {
    let g = Tf::from_descending(&[1.0], &[1.0, 1.0]);
    let cl = g.feedback(&Tf::gain(1.0)).unwrap(); // 1/(s+2)
    let v = cl.eval_jw(3.0);
    let e = Complex::new(1.0, 0.0) / Complex::new(2.0, 3.0);
    assert!((v - e).abs() < 1e-15);
    let par = g.parallel(&Tf::gain(2.0)).unwrap(); // (2s+3)/(s+1)
    let v = par.eval_jw(0.7);
    let e = Complex::new(3.0, 1.4) / Complex::new(1.0, 0.7);
    assert!((v - e).abs() < 1e-15);
    let s = g.series(&g).scale(3.0);
    assert_eq!(s.den().c, vec![1.0, 2.0, 1.0]);
    assert_eq!(s.num().c, vec![3.0]);
    assert!(g.clone().with_delay(0.1).feedback(&g).is_err());
    assert!(g.clone().with_delay(0.1).parallel(&g).is_err());
    assert!(Tf::new(Poly::new(vec![1.0]), Poly::new(vec![0.0]))
        .checked()
        .is_err());
}

#[test]
fn response_and_nyquist() {
    let g = third_order().with_delay(0.1);
    let grid = log_grid(1e-2, 1e2, 400).unwrap();
    let r = frequency_response(&g, &grid);
    for p in &r {
        let expect = -3.0 * p.w.atan().to_degrees() - (p.w * 0.1).to_degrees();
        assert!(
            (p.phase_deg - expect).abs() < 1e-9,
            "{} {}",
            p.phase_deg,
            expect
        );
        assert!((p.mag - (1.0 + p.w * p.w).powf(-1.5)).abs() < 1e-14);
    }
    let n = nyquist(&g, &grid);
    assert_eq!(n.len(), grid.len());
    assert!(log_grid(1.0, 0.5, 10).is_err());
}

/// G(s; p, q) = (1 + 16 p q (1−p)(1−q)) / (s+1)³: worst crossing at the interior point (½, ½)
/// with magnitude 2/8, while every vertex gives 1/8.
struct Interior;
impl ParamFamily for Interior {
    fn dim(&self) -> usize {
        2
    }
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        let one = T::cst(1.0);
        let k = one + T::cst(16.0) * p[0] * p[1] * (one - p[0]) * (one - p[1]);
        Tf::from_descending(&[k], &[one, T::cst(3.0), T::cst(3.0), one])
    }
}

#[test]
fn worst_case_interior_beats_vertices() {
    let bx = [Interval::new(0.0, 1.0), Interval::new(0.0, 1.0)];
    let opts = WorstCaseOptions {
        omega_range: (1e-2, 1e2),
        rel_tol: 2e-2,
        ..Default::default()
    };
    let r = worst_crossover(&Interior, &bx, &opts).unwrap();
    assert_eq!(r.status, WorstCaseStatus::Converged, "{r:?}");
    assert!((r.vertex_value - 0.125).abs() < 1e-12);
    assert!(r.lower <= 0.25 + 1e-12 && r.lower > 0.2495, "{r:?}");
    assert!(r.upper >= 0.25 && r.upper <= 0.25 * 1.0201, "{r:?}");
    let b = r.best.unwrap();
    assert!((b.params[0] - 0.5).abs() < 0.05 && (b.params[1] - 0.5).abs() < 0.05);
    assert!((b.w - 3f64.sqrt()).abs() < 1e-9);
}

/// A delayed first-order lag with uncertain gain, pole and delay.
struct Delayed;
impl ParamFamily for Delayed {
    fn dim(&self) -> usize {
        3
    }
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        Tf::from_descending(&[p[0]], &[T::cst(1.0), p[1]]).with_delay(p[2])
    }
}

#[test]
fn worst_case_upper_dominates_dense_sampling() {
    let bx = [
        Interval::new(0.8, 1.2),
        Interval::new(0.5, 2.0),
        Interval::new(0.2, 0.4),
    ];
    let opts = WorstCaseOptions {
        omega_range: (1e-2, 1e3),
        rel_tol: 1e-2,
        ..Default::default()
    };
    let r = worst_crossover(&Delayed, &bx, &opts).unwrap();
    // dense independent sampling of the box
    let mut sampled: f64 = 0.0;
    let n = 9;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let f =
                    |iv: Interval, t: usize| iv.lo + (iv.hi - iv.lo) * t as f64 / (n - 1) as f64;
                let p = [f(bx[0], i), f(bx[1], j), f(bx[2], k)];
                let tf = Delayed.build::<f64>(&p);
                if let Some(c) = worst_crossover_point(&tf, 1e-2, 1e3, 100).unwrap() {
                    sampled = sampled.max(c.mag);
                }
            }
        }
    }
    assert_eq!(r.status, WorstCaseStatus::Converged, "{r:?}");
    assert!(
        r.upper >= sampled * (1.0 - 1e-12),
        "{r:?} sampled {sampled}"
    );
    assert!(r.lower >= sampled * (1.0 - 1e-9), "{r:?} sampled {sampled}");
    assert!(r.upper <= r.lower * (1.0 + 1.01e-2) + 1e-12, "{r:?}");
}

/// A family with no negative-axis crossing at all (second-order lag): the bound proves it.
struct Second;
impl ParamFamily for Second {
    fn dim(&self) -> usize {
        1
    }
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        Tf::from_descending(&[T::cst(1.0)], &[T::cst(1.0), p[0], T::cst(1.0)])
    }
}

#[test]
fn worst_case_none_and_bad_input() {
    let r = worst_crossover(
        &Second,
        &[Interval::new(0.5, 2.0)],
        &WorstCaseOptions {
            max_cells: 20_000,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.best.is_none());
    assert_eq!(r.lower, 0.0);
    // A 2nd-order lag approaches the negative real axis only at ω → ∞, so the tail bound decays
    // and the certified bound is tiny.
    assert!(r.upper < 1e-6, "{r:?}");
    assert!(worst_crossover(&Second, &[], &Default::default()).is_err());
    assert!(worst_crossover(&Second, &[Interval::ENTIRE], &Default::default()).is_err());
}

mod enclosure {
    //! The branch-and-bound is only as sound as the interval evaluation of G(jω) over a box:
    //! every point value must lie inside it.
    use super::*;
    use proptest::prelude::*;

    /// An uncertain third-order plant with a delay, all coefficients parameter-dependent.
    struct Rich;
    impl ParamFamily for Rich {
        fn dim(&self) -> usize {
            4
        }
        fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
            let one = T::cst(1.0);
            let a = Tf::from_descending(&[p[0], one], &[one, p[1], p[1] * p[2]]);
            let b = Tf::from_descending(&[p[2]], &[p[3], one]);
            a.series(&b).with_delay(p[3] * T::cst(0.1))
        }
    }

    fn sub(lo: f64, hi: f64, s: f64, t: f64) -> (Interval, f64, f64) {
        let a = lo + (hi - lo) * s.min(t);
        let b = lo + (hi - lo) * s.max(t);
        (Interval::new(a, b), a, b)
    }

    proptest! {
        #[test]
        fn interval_response_contains_points(
            s in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..=1.0), 5),
        ) {
            let ranges = [(0.1, 3.0), (0.2, 4.0), (0.5, 2.0), (0.01, 1.0), (0.0, 50.0)];
            let mut bx = Vec::new();
            let mut pt = Vec::new();
            for (k, &(lo, hi)) in ranges.iter().enumerate() {
                let (iv, a, b) = sub(lo, hi, s[k].0, s[k].1);
                bx.push(iv);
                pt.push(a + (b - a) * s[k].2);
            }
            let w = bx.pop().unwrap();
            let wp = pt.pop().unwrap();
            let g = Rich.build::<Interval>(&bx).eval_jw(w);
            let gp = Rich.build::<f64>(&pt).eval_jw(wp);
            prop_assert!(g.re.contains(gp.re), "re {:?} {}", g.re, gp.re);
            prop_assert!(g.im.contains(gp.im), "im {:?} {}", g.im, gp.im);
        }
    }
}

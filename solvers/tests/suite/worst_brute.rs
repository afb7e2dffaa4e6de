//! The certified worst crossing against brute force: a fine parameter grid times a dense frequency
//! scan must never exceed `upper`, must come close to `lower`, and `lower` must be a real crossing.
//!
//! Why: `upper` is only useful if it is sound, and a too-small bound passes every self-consistency
//! check. Each test also asserts that a bound 10% too low would be caught by its grid, so the
//! comparison has teeth.
use crate::describing::{servo_box, Servo};
use solvers::freq::*;
use solvers::interval::Interval;

/// Largest crossing magnitude over `n` points per side (ends included) and a scan of
/// `per_decade` points per decade over `[lo, hi]`, with the parameters where it occurs.
fn brute<F: ParamFamily>(
    fam: &F,
    bx: &[Interval],
    n: usize,
    (lo, hi): (f64, f64),
    per_decade: usize,
) -> (f64, Vec<f64>) {
    let d = bx.len();
    let mut best = (0.0, vec![]);
    for idx in 0..n.pow(d as u32) {
        let p: Vec<f64> = (0..d)
            .map(|k| {
                let t = (idx / n.pow(k as u32)) % n;
                bx[k].lo + (bx[k].hi - bx[k].lo) * t as f64 / (n - 1) as f64
            })
            .collect();
        let tf = fam.build::<f64>(&p);
        if let Some(c) = worst_crossover_point(&tf, lo, hi, per_decade).unwrap() {
            if c.mag > best.0 {
                best = (c.mag, p);
            }
        }
    }
    best
}

/// `lower` is the magnitude of an actual crossing at `best`: recompute it from scratch.
fn check_lower_is_a_crossing<F: ParamFamily>(fam: &F, w: &WorstCase, range: (f64, f64)) {
    let b = w.best.as_ref().expect("a crossing was found");
    assert_eq!(b.mag, w.lower);
    let tf = fam.build::<f64>(&b.params);
    let g = tf.eval_jw(b.w);
    assert!(g.re < 0.0 && g.im.abs() <= 1e-9 * g.abs(), "{g:?} {b:?}");
    assert!((g.abs() - w.lower).abs() <= 1e-12 * w.lower, "{g:?} {b:?}");
    // A full scan at the same parameters sees at least that crossing, and nothing above `upper`.
    let c = worst_crossover_point(&tf, range.0, range.1, 400)
        .unwrap()
        .unwrap();
    assert!(
        c.mag >= w.lower * (1.0 - 1e-9) && c.mag <= w.upper,
        "{c:?} {w:?}"
    );
}

/// The bracket against the brute-force maximum `m`: `m ≤ upper`, `m ≥ lower − tol·lower`, and a
/// bound 10% too low would be below `m` (the grid is fine enough to catch it).
fn check_bracket(w: &WorstCase, m: f64, tol: f64) {
    assert!(m <= w.upper, "unsound: brute force {m} > upper {}", w.upper);
    assert!(m >= w.lower * (1.0 - tol), "{m} {w:?}");
    assert!(0.9 * w.upper < m, "grid too coarse to catch a 10% error");
}

#[test]
fn servo_bracket_against_grid() {
    let bx = servo_box();
    let range = (1e-1, 1e4);
    let opts = WorstCaseOptions {
        omega_range: range,
        rel_tol: 2e-2,
        max_cells: 400_000,
        ..Default::default()
    };
    let w = worst_crossover(&Servo, &bx, &opts).unwrap();
    assert_eq!(w.status, WorstCaseStatus::Converged, "{w:?}");
    check_lower_is_a_crossing(&Servo, &w, range);
    let (m, at) = brute(&Servo, &bx, 7, range, 60);
    eprintln!("servo: brute force {m} at {at:?}; {w:?}");
    check_bracket(&w, m, 1e-6);
}

/// `ω_n² / ((s² + 2ζω_n s + ω_n²)(s + 1)) · e^{−sT}`, parameters `(ζ, ω_n, T)`: the crossing
/// magnitude decreases in ζ and grows with T, but peaks at an interior ω_n (the resonance must sit
/// where the lag and the delay bring the phase to −180°), so no vertex is the worst case.
struct Resonant;
impl ParamFamily for Resonant {
    fn dim(&self) -> usize {
        3
    }
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        ResonantLag.build(&p[..2]).with_delay(p[2])
    }
}

/// [`Resonant`] without its delay, for [`worst_crossover_with_delay`].
struct ResonantLag;
impl ParamFamily for ResonantLag {
    fn dim(&self) -> usize {
        2
    }
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        let c = T::cst;
        let (z, wn) = (p[0], p[1]);
        let w2 = wn.sqr();
        let res = Tf::from_descending(&[w2], &[c(1.0), c(2.0) * z * wn, w2]);
        res.series(&Tf::from_descending(&[c(1.0)], &[c(1.0), c(1.0)]))
    }
}

fn resonant_box() -> Vec<Interval> {
    vec![
        Interval::new(0.3, 0.5),
        Interval::new(0.5, 3.0),
        Interval::new(0.1, 0.3),
    ]
}

const RESONANT_RANGE: (f64, f64) = (1e-2, 1e2);

fn resonant_opts() -> WorstCaseOptions {
    WorstCaseOptions {
        omega_range: RESONANT_RANGE,
        rel_tol: 1e-2,
        max_cells: 400_000,
        ..Default::default()
    }
}

#[test]
fn resonant_delayed_interior_worst_against_grid() {
    let bx = resonant_box();
    let w = worst_crossover(&Resonant, &bx, &resonant_opts()).unwrap();
    // The delay makes infinitely many crossings; the tail bound still lets the search converge.
    assert_eq!(w.status, WorstCaseStatus::Converged, "{w:?}");
    check_lower_is_a_crossing(&Resonant, &w, RESONANT_RANGE);
    let b = w.best.clone().unwrap();
    let wn = bx[1];
    assert!(
        b.params[1] > wn.lo + 0.1 * (wn.hi - wn.lo) && b.params[1] < wn.hi - 0.1 * (wn.hi - wn.lo),
        "worst ω_n should be interior: {b:?}"
    );
    assert!(w.lower > 1.05 * w.vertex_value, "{w:?}");
    let (m, at) = brute(&Resonant, &bx, 21, RESONANT_RANGE, 100);
    eprintln!("resonant: brute force {m} at {at:?}; {w:?}");
    // The grid misses the interior peak by a little (spacing 0.125 in ω_n).
    check_bracket(&w, m, 1e-2);
}

#[test]
fn delay_helper_matches_a_family_with_its_own_delay() {
    let bx = resonant_box();
    let opts = resonant_opts();
    let own = worst_crossover(&Resonant, &bx, &opts).unwrap();
    let helped = worst_crossover_with_delay(&ResonantLag, &bx[..2], bx[2], &opts).unwrap();
    assert_eq!(helped.status, WorstCaseStatus::Converged, "{helped:?}");
    assert!(helped.lower <= own.upper && own.lower <= helped.upper);
    // Both bracket the same γ to 1%.
    assert!(
        (helped.lower / own.lower - 1.0).abs() < 1.1e-2,
        "{helped:?} {own:?}"
    );
    let b = helped.best.unwrap();
    assert_eq!(b.params.len(), 3);
    assert!(
        b.params[2] > bx[2].hi - 0.05 * (bx[2].hi - bx[2].lo),
        "largest delay is worst: {b:?}"
    );
    assert!(worst_crossover_with_delay(&ResonantLag, &bx, bx[2], &opts).is_err());
    assert!(
        worst_crossover_with_delay(&ResonantLag, &bx[..2], Interval::new(-1.0, 0.1), &opts)
            .is_err()
    );
}

/// The servo with an unmodelled sensor delay of 0…2 ms, through the helper: the Nyquist curve now
/// spirals into the origin, the search still terminates (tail bound), the delay can only push the
/// worst crossing left, and a grid over all six parameters stays below the certified bound.
#[test]
fn servo_with_sensor_delay_against_grid() {
    let bx = servo_box();
    let delay = Interval::new(0.0, 2e-3);
    let range = (1e-1, 1e4);
    let opts = WorstCaseOptions {
        omega_range: range,
        rel_tol: 2e-2,
        max_cells: 400_000,
        ..Default::default()
    };
    let w = worst_crossover_with_delay(&Servo, &bx, delay, &opts).unwrap();
    assert_eq!(w.status, WorstCaseStatus::Converged, "{w:?}");
    let plain = worst_crossover(&Servo, &bx, &opts).unwrap();
    assert!(w.lower >= plain.lower, "{w:?} {plain:?}");
    let fam = WithDelay { family: &Servo };
    let mut full = bx.clone();
    full.push(delay);
    check_lower_is_a_crossing(&fam, &w, range);
    let (m, at) = brute(&fam, &full, 5, range, 60);
    eprintln!("servo + delay: brute force {m} at {at:?}; {w:?}");
    check_bracket(&w, m, 1e-6);
}

//! Bounds of the negative-real-axis crossing magnitude over one branch-and-bound cell `P' × Ω'`.
//!
//! Why per factor: the rectangular enclosure of the product `Π Nᵢ/Dᵢ` suffers badly from the
//! dependency effect (each factor's box is rotated and inflated by the next), so `Im G ∋ 0` holds on
//! almost every cell. Each factor's numerator and denominator, evaluated at `jΩ'` over `P'`, is a
//! small complex box; its argument and modulus are enclosed tightly, and
//! - the phase `Σ arg Nᵢ − Σ arg Dᵢ − ωT` must contain an odd multiple of π for a crossing
//!   (otherwise the cell is discarded),
//! - the magnitude is at most `Π sup|Nᵢ| / inf|Dᵢ|` (the delay has modulus 1).
//!
//! The product's `Re`/`Im` enclosure is kept as a second, independent discard rule and bound
//! (`|G| = −Re G` at a crossing). On the servo it changes nothing (same bounds without it) and costs
//! ≈10%; it is kept for one-factor families, where no product inflates the box.
use super::complex::Complex;
use super::phase::{arg_enclosure, may_be_odd_pi};
use super::poly::Poly;
use super::tf::Tf;
use crate::interval::Interval;
use core::f64::consts::FRAC_PI_2;

/// Phase and modulus enclosures of one polynomial value box.
struct PolyBox {
    /// `None`: the box may contain 0, the phase is unbounded.
    arg: Option<Interval>,
    /// Enclosure of the modulus.
    modulus: Interval,
}

impl PolyBox {
    fn of(z: Complex<Interval>) -> PolyBox {
        PolyBox {
            arg: arg_enclosure(z),
            modulus: z.norm_sqr().sqrt(),
        }
    }
}

/// Running product over the factors: magnitude upper bound and phase enclosure (`None` once some
/// phase is unbounded).
struct Accum {
    mag: f64,
    phase: Option<Interval>,
}

impl Accum {
    fn new(delay_phase: Option<Interval>) -> Accum {
        Accum {
            mag: 1.0,
            phase: delay_phase,
        }
    }

    /// Multiply by `n/d`; `phase_offset` is added to the phase (multiples of π/2 for the tail's
    /// reversed polynomials) and `kz` is an extra modulus factor (the tail's `z^{dD−dN}`).
    fn push(&mut self, n: PolyBox, d: PolyBox, phase_offset: Interval, kz: f64) {
        let q = Interval::point(n.modulus.hi) * Interval::point(kz) / Interval::point(d.modulus.lo);
        self.mag = (Interval::point(self.mag) * q).hi;
        self.phase = match (self.phase, n.arg, d.arg) {
            (Some(p), Some(a), Some(b)) => Some(p + a - b + phase_offset),
            _ => None,
        };
    }

    /// The bound, or `None` when the phase proves there is no crossing. A NaN (∞·0) bound is ∞.
    fn finish(self) -> Option<f64> {
        if self.phase.is_some_and(|p| !may_be_odd_pi(p)) {
            return None;
        }
        Some(if self.mag.is_nan() {
            f64::INFINITY
        } else {
            self.mag.max(0.0)
        })
    }
}

/// Bound on a band `ω ∈ w ⊂ [0, ∞)`: `None` when no crossing can lie in the cell. Each polynomial
/// is evaluated once; the product's rectangular enclosure is built from the same boxes (the same
/// value [`Tf::eval_jw`] encloses).
pub fn band_bound(tf: &Tf<Interval>, w: Interval) -> Option<f64> {
    let wt = w * tf.delay;
    let mut g = Complex::new(Interval::point(1.0), Interval::point(0.0));
    let mut acc = Accum::new(Some(-wt));
    for f in &tf.factors {
        let (n, d) = (f.num.eval_jw(w), f.den.eval_jw(w));
        g = g * n / d;
        acc.push(PolyBox::of(n), PolyBox::of(d), Interval::point(0.0), 1.0);
    }
    let g = g * Complex::new(wt.cos(), -wt.sin());
    if g.im.lo > 0.0 || g.im.hi < 0.0 || g.re.lo >= 0.0 {
        return None;
    }
    let b = acc.finish()?;
    Some(b.min(-g.re.lo))
}

/// Bound on the tail `ω = 1/z`, `z ∈ z ⊂ [0, ∞)`: with reversed polynomials `Ñ(s) = sⁿ N(1/s)`,
/// `N(jω) = (jω)ⁿ Ñ(−jz)`, so `|N| = ωⁿ |Ñ(jz)|` and `arg N = nπ/2 − arg Ñ(jz)` (real
/// coefficients: `Ñ(−jz)` is the conjugate). The delay phase is `−T/z`: unbounded on a tail that
/// reaches z = 0 (ω = ∞) unless `T` is exactly 0, so the first tail cell of a delayed family is
/// bounded by magnitude only. (Series connections add delays by interval addition, which widens
/// `0 + 0` by one subnormal: such a family counts as delayed there, which is merely conservative.)
pub fn tail_bound(tf: &Tf<Interval>, z: Interval) -> Option<f64> {
    let t = tf.delay;
    let delay_phase = if z.lo > 0.0 {
        Some(-(t / z))
    } else if t.lo == 0.0 && t.hi == 0.0 {
        Some(Interval::point(0.0))
    } else {
        None
    };
    let mut acc = Accum::new(delay_phase);
    for f in &tf.factors {
        let (nd, dd) = (f.num.degree() as i32, f.den.degree() as i32);
        let n = reversed_box(&f.num, z);
        let d = reversed_box(&f.den, z);
        let zk = z.powi(dd - nd).hi;
        // arg N − arg D = (nN − nD)π/2 − arg Ñ + arg D̃: swap the roles of the two arguments.
        let offset = Interval::point(FRAC_PI_2) * Interval::point(f64::from(nd - dd));
        let n_swapped = PolyBox {
            arg: d.arg,
            modulus: n.modulus,
        };
        let d_swapped = PolyBox {
            arg: n.arg,
            modulus: d.modulus,
        };
        acc.push(n_swapped, d_swapped, offset, zk);
    }
    acc.finish().filter(|b| *b > 0.0)
}

fn reversed_box(p: &Poly<Interval>, z: Interval) -> PolyBox {
    PolyBox::of(p.reversed().eval_jw(z))
}

#[cfg(test)]
mod tests {
    //! Soundness: a cell that contains a known crossing is never discarded, and its bound is at
    //! least that crossing's magnitude (random cells around the crossings of random points).
    use super::*;
    use crate::freq::response::phase_crossovers;
    use crate::freq::scalar::Scalar;

    /// `k ω_n² (s + a) / ((s² + 2ζω_n s + ω_n²)(s + 1)(τ s + 1)) · e^{−sT}` over
    /// `(ζ, ω_n, k, a, τ, T)`: several factors sharing ω, a zero, and a delay.
    fn family<T: Scalar>(p: &[T]) -> Tf<T> {
        let c = T::cst;
        let w2 = p[1].sqr();
        let res = Tf::from_descending(
            &[p[2] * w2, p[2] * w2 * p[3]],
            &[c(1.0), c(2.0) * p[0] * p[1], w2],
        );
        res.series(&Tf::from_descending(&[c(1.0)], &[c(1.0), c(1.0)]))
            .series(&Tf::from_descending(&[c(1.0)], &[p[4], c(1.0)]))
            .with_delay(p[5])
    }

    const LO: [f64; 6] = [0.05, 0.3, 0.5, 0.2, 0.01, 0.0];
    const HI: [f64; 6] = [0.8, 5.0, 3.0, 4.0, 0.5, 0.5];

    /// Deterministic uniform numbers in [0, 1) (xorshift), so a failure is reproducible.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn cells_around_crossings_are_kept_and_bound_them() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut checked = 0;
        for _ in 0..300 {
            let mut p: Vec<f64> = (0..6)
                .map(|k| LO[k] + (HI[k] - LO[k]) * rng.next())
                .collect();
            // Half the points without delay: finitely many crossings, a different phase regime.
            let delayed = rng.next() < 0.5;
            if !delayed {
                p[5] = 0.0;
            }
            let tf = family::<f64>(&p);
            for c in phase_crossovers(&tf, 1e-2, 1e3, 100).unwrap() {
                // A random cell containing (p, ω_c), of random relative size.
                let h = 10f64.powf(-4.0 * rng.next());
                let mut cell: Vec<Interval> = (0..6)
                    .map(|k| {
                        let w = h * (HI[k] - LO[k]);
                        Interval::new(p[k] - w * rng.next(), p[k] + w * rng.next())
                    })
                    .collect();
                if !delayed {
                    cell[5] = Interval::point(0.0);
                }
                let (a, b) = (rng.next(), rng.next());
                let band = Interval::new(c.w * (1.0 - h * a), c.w * (1.0 + h * b));
                let tfi = family::<Interval>(&cell);
                let ub = band_bound(&tfi, band);
                assert!(
                    ub.is_some_and(|u| u >= c.mag),
                    "{p:?} {c:?} {cell:?} {band:?} {ub:?}"
                );
                // The tail form holds it too: in a narrow `z = 1/ω` band (where the phase rule
                // bites) and in the whole tail from just below the crossing.
                let zc = 1.0 / c.w;
                let (a, b) = (rng.next(), rng.next());
                for z in [
                    Interval::new(zc * (1.0 - h * a), zc * (1.0 + h * b)),
                    Interval::new(0.0, 1.0 / band.lo),
                ] {
                    let ut = tail_bound(&tfi, z);
                    assert!(ut.is_some_and(|u| u >= c.mag), "{p:?} {c:?} {z:?} {ut:?}");
                }
                checked += 1;
            }
        }
        assert!(checked > 300, "{checked}");
    }
}

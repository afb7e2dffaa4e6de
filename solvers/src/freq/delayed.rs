//! The worst crossing of a family with an uncertain pure delay appended.
//!
//! Why: unmodelled sensor or computation delay is the usual reason a describing-function analysis
//! must be repeated, and it is simpler to state "this plant family, times `e^{−sT}` for
//! `T ∈ [T₀, T₁]`" than to rewrite the family. With a delay the Nyquist curve spirals into the
//! origin and crosses the negative real axis infinitely often; the supremum stays finite (the
//! rational part is strictly proper) and the search terminates through the tail bound, whose
//! modulus decays like `ω^{−(relative degree)}` whatever the delay phase.
use super::scalar::Scalar;
use super::tf::Tf;
use super::worst::{worst_crossover, ParamFamily, WorstCase, WorstCaseOptions};
use super::FreqError;
use crate::interval::Interval;

/// `fam` times `e^{−sT}`, the delay `T` being one more parameter, the last one.
#[derive(Clone, Copy, Debug)]
pub struct WithDelay<'a, F> {
    /// The delay-free (or already delayed: delays add) family.
    pub family: &'a F,
}

impl<F: ParamFamily> ParamFamily for WithDelay<'_, F> {
    fn dim(&self) -> usize {
        self.family.dim() + 1
    }
    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        let (inner, delay) = p.split_at(self.family.dim());
        self.family.build(inner).with_delay(delay[0])
    }
}

/// [`worst_crossover`] of `fam · e^{−sT}` over `pbox × delay`: the returned `best.params` end with
/// the worst delay. `delay` must be finite and non-negative.
pub fn worst_crossover_with_delay<F: ParamFamily>(
    fam: &F,
    pbox: &[Interval],
    delay: Interval,
    opts: &WorstCaseOptions,
) -> Result<WorstCase, FreqError> {
    if pbox.len() != fam.dim() {
        return Err(FreqError::BadBox {
            got: pbox.len(),
            want: fam.dim(),
        });
    }
    if !(delay.is_finite() && delay.lo >= 0.0) {
        return Err(FreqError::BadOptions("delay must be finite and >= 0"));
    }
    let mut bx = pbox.to_vec();
    bx.push(delay);
    worst_crossover(&WithDelay { family: fam }, &bx, opts)
}

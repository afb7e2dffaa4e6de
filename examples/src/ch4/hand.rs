//! Hand-written implementations of the §4.4 ISMC law: the baseline the generated `IsmcCase1` is
//! measured against (criterion bench `ch4_step`). Same constants (κ gains from the certified P),
//! same left-rectangle integral surface, same saturation and fault contract.

use smc_runtime::Real;

const K1: f64 = -7.784390399644539;
const K2: f64 = -2.7434246677143035;

/// Hand-written ISMC state.
#[derive(Clone, Debug, Default)]
pub struct HandIsmc {
    started: bool,
    s0: f64,
    z: f64,
    /// Use cos² + sin² = 1 in β (an identity the toolkit's simplifier does not know).
    pub simplified: bool,
}

impl HandIsmc {
    /// One sample: (u, σ, fault).
    #[inline]
    pub fn step(&mut self, t: f64, x: &[f64; 2]) -> (f64, f64, bool) {
        let [x1, x2] = *x;
        if !(t.is_finite() && x1.is_finite() && x2.is_finite()) {
            return (0.0, 0.0, true);
        }
        let kappa = K1 * x1 + K2 * x2;
        let s_lin = x1 + 2.0 * x2;
        let drift = x2 + 2.0 * (-2.0 * x1 - 4.0 * x2 + kappa);
        let ef = if self.simplified {
            2.0
        } else {
            let (c2, s2) = (<f64 as Real>::cos(x2), <f64 as Real>::sin(x2));
            let (s1, c1) = (<f64 as Real>::sin(x1), <f64 as Real>::cos(x1));
            <f64 as Real>::sqrt(2.0 * (c2 * c2 + s1 * s1 + s2 * s2 + c1 * c1))
        };
        let beta = 1.25 * (1.118033988749895 * ef + 0.2 * kappa.abs() + 1.5);
        if !self.started {
            self.started = true;
            self.s0 = s_lin;
        }
        let sigma = s_lin - self.s0 - self.z;
        let u = kappa - beta * (sigma * 50.0).clamp(-1.0, 1.0);
        if !(u.is_finite() && sigma.is_finite()) {
            return (0.0, 0.0, true);
        }
        let z = self.z + 0.001 * drift;
        if z.is_finite() {
            self.z = z;
        }
        (u, sigma, false)
    }
}

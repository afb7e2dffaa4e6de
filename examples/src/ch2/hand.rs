//! A careful hand-written implementation of the §2.5 proposed law (SMC with closed-loop
//! filtering): the baseline the generated `VdpFiltering` is measured against (criterion bench
//! `ch2_step`, example `callgrind_ch2`). Same law, same exact-ZOH filter coefficients, same
//! reference-model RK4 step, same `Real` math and fault contract as the generated code.

use smc_runtime::Real;

/// LPF pole factor e^{−T_s/τ} with τ = 0.1, T_s = 1 ms.
const A: f64 = 0.990_049_833_749_168_1;
/// LPF1 input gain γ1(1 − e^{−T_s/τ1}), γ1 = 2(2β0 + βdτ1) = 92.4159….
const B1: f64 = 0.919_553_833_256_856_2;
/// LPF2 input gain γ2(1 − e^{−T_s/τ2}), γ2 = 25.
const B2: f64 = 0.248_754_156_270_798_67;
/// k(0) = β0 + βk.
const K0: f64 = 35.0;
/// 1/(βk|ρ|min): the worst-case reaching-time bound factor.
const TR_FACTOR: f64 = 0.05;
const TS: f64 = 1e-3;

/// Hand-written Van der Pol controller state.
#[derive(Clone, Debug)]
pub struct HandVdpFiltering {
    xd: [f64; 2],
    started: bool,
    t_r: f64,
    sliding: bool,
    u_v: f64,
    k: f64,
    /// Count of fault samples.
    pub faults: u32,
}

impl Default for HandVdpFiltering {
    fn default() -> Self {
        Self::new()
    }
}

/// The reference model ẋd = ψ(xd), μ_d = 1.
#[inline(always)]
fn psi(x1d: f64, x2d: f64) -> (f64, f64) {
    (x2d, -x1d + x2d * (1.0 - x1d * x1d))
}

impl HandVdpFiltering {
    /// The initial controller state.
    pub const fn new() -> Self {
        Self {
            xd: [2.0, 1.0],
            started: false,
            t_r: 0.0,
            sliding: false,
            u_v: 0.0,
            k: K0,
            faults: 0,
        }
    }

    /// One sample: returns u (0 on a fault sample).
    #[inline]
    pub fn step(&mut self, t: f64, x: &[f64; 2]) -> f64 {
        let [x1, x2] = *x;
        if !(t.is_finite() && x1.is_finite() && x2.is_finite()) {
            self.faults = self.faults.saturating_add(1);
            return 0.0;
        }
        let [x1d, x2d] = self.xd;
        let e1 = x1 - x1d;
        let e2 = x2 - x2d;
        let sigma = e1 + e2;
        // σ̇ = e2 + ẋ2 − ẋ2d with ẋ2 = −2x1 + 3(1 − x1²)x2 + u + η, ẋ2d = ψ2(xd): u_c = −θ
        let (_, dx2d) = psi(x1d, x2d);
        let u_c = -(e2 - 2.0 * x1 + 3.0 * (1.0 - x1 * x1) * x2 - dx2d);
        if !self.started {
            self.started = true;
            self.t_r = t + Real::abs(sigma) * TR_FACTOR;
        }
        // the filters start at the first sample at or after t_r; a threshold within a
        // millionth of a sample counts as reached (t_r = 1.5·0.05 rounds to 0.07500000000000001,
        // the sample at 0.075 is the thesis' switch), as GRAMMAR.md's time-threshold rule says
        if !self.sliding && t >= self.t_r - 1e-6 * TS {
            self.sliding = true;
            self.u_v = 0.0;
            self.k = K0;
        }
        let u_sw = -smc_runtime::switching::sign(sigma);
        let (k_s, u_v) = if self.sliding {
            (self.k, self.u_v)
        } else {
            (K0, 0.0)
        };
        let u = u_c + k_s * u_sw + u_v;
        if !(u.is_finite() && sigma.is_finite() && u_c.is_finite()) {
            self.faults = self.faults.saturating_add(1);
            return 0.0;
        }
        if self.sliding {
            self.u_v = A * self.u_v + B1 * u_sw;
            self.k = A * self.k + B2 * Real::sqrt(Real::abs(sigma));
        }
        // classic RK4 of the reference model over one sample
        let h = TS;
        let (a1, a2) = psi(x1d, x2d);
        let (b1, b2) = psi(x1d + 0.5 * h * a1, x2d + 0.5 * h * a2);
        let (c1, c2) = psi(x1d + 0.5 * h * b1, x2d + 0.5 * h * b2);
        let (d1, d2) = psi(x1d + h * c1, x2d + h * c2);
        self.xd = [
            x1d + h / 6.0 * (a1 + 2.0 * b1 + 2.0 * c1 + d1),
            x2d + h / 6.0 * (a2 + 2.0 * b2 + 2.0 * c2 + d2),
        ];
        u
    }
}

#[cfg(test)]
mod tests {
    use super::HandVdpFiltering;

    /// The baseline is only a fair comparison if it is the same law: sample by sample equal
    /// to the generated controller along a trajectory that crosses σ = 0 and the phase switch.
    #[test]
    fn hand_written_law_matches_the_generated_controller() {
        let mut gen = crate::ch2::VdpFiltering::new();
        let mut hand = HandVdpFiltering::new();
        for k in 0..3000 {
            let t = 1e-3 * f64::from(k);
            let x = [
                1.5 * (-t).exp() + 0.3 * (9.0 * t).sin(),
                0.4 * (5.0 * t).cos(),
            ];
            let g = gen.step(t, &x).u;
            let h = hand.step(t, &x);
            assert!(
                (g - h).abs() <= 1e-9 * (1.0 + g.abs()),
                "k = {k}: {g} vs {h}"
            );
        }
        assert_eq!(hand.step(f64::NAN, &[0.0, 0.0]), 0.0);
        assert_eq!(hand.faults, 1);
    }
}

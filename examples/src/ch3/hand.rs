//! A careful hand-written implementation of §3.5 Example 1's law (3.41)/(3.42) — the quality bar
//! the generated `step()` is measured against (ns/step in `benches/ch3_step.rs`).
//!
//! Written from the thesis, not from the generated code: S = [0 1]P/r1 is constant, ζ(t) =
//! −ẋ12d − 2x11d − 4x12d, D_tσ1 = −S·ẋ1d + ζ̇, u_c = −[D_tσ1 + S(f1 + b1x2) + f2 + |SC1|²σ/(4ρm²)],
//! u_s = −ψ/(1 − ε_b2)·σ/(|σ| + ε e^{−νt}), ψ = ε_b2|u_c| + (1 + ε_b2)φ2 + δ. One sin/cos of πt,
//! the trigonometric functions of the state, one exp; every constant folded at construction.
//! The design numbers (P, ρm, ε_b2, ψ0) are read from the generated design's report.

use smc_runtime::report::DesignReport;
use std::f64::consts::PI;

/// The hand-written Example-1 controller.
#[derive(Clone, Copy, Debug)]
pub struct HandEx1 {
    /// S = [0 1]P/r1.
    s: [f64; 2],
    /// 1/(4ρm²).
    inv_4rm2: f64,
    /// ε_b2.
    kb: f64,
    /// (1 + ε_b2)φ2 + δ.
    psi0: f64,
    /// 1/(1 − ε_b2).
    gain: f64,
    /// ε, ν of the smoothing.
    eps: f64,
    nu: f64,
}

/// One output sample: u, σ, u_c, u_s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandOutput {
    /// u = u_c + u_s.
    pub u: f64,
    /// σ.
    pub sigma: f64,
    /// u_c.
    pub u_c: f64,
    /// u_s.
    pub u_s: f64,
}

impl HandEx1 {
    /// From a generated Example-1 design report, with r1, ε, ν of the description.
    pub fn from_report(r: &DesignReport, r1: f64, eps: f64, nu: f64) -> HandEx1 {
        let d = |n: &str| r.derived(n).unwrap_or(f64::NAN);
        let rho_m = d("rho_m");
        let kb = d("eps_b2");
        HandEx1 {
            s: [d("P[2][1]") / r1, d("P[2][2]") / r1],
            inv_4rm2: 1.0 / (4.0 * rho_m * rho_m),
            kb,
            psi0: d("psi0"),
            gain: 1.0 / (1.0 - kb),
            eps,
            nu,
        }
    }

    /// One sample at time `t` for x = [x11, x12, x2].
    #[inline]
    pub fn step(&self, t: f64, x: &[f64; 3]) -> HandOutput {
        let [x11, x12, x2] = *x;
        let [s1, s2] = self.s;
        let (sn, cs) = (PI * t).sin_cos();
        // x11d = 0.2 sin πt, x12d = ẋ11d
        let (x11d, x12d) = (0.2 * sn, 0.2 * PI * cs);
        let (dx11d, dx12d, ddx12d) = (x12d, -0.2 * PI * PI * sn, -0.2 * PI * PI * PI * cs);
        let zeta = -dx12d - 2.0 * x11d - 4.0 * x12d;
        let dzeta = -ddx12d - 2.0 * dx11d - 4.0 * dx12d;
        let sigma = x2 + s1 * (x11 - x11d) + s2 * (x12 - x12d) + zeta;
        let dt_sigma1 = dzeta - s1 * dx11d - s2 * dx12d;
        let s_f = s1 * x12 + s2 * (-2.0 * x11 - 4.0 * x12 + x2);
        let (s11, c11) = x11.sin_cos();
        let (s12, c12) = x12.sin_cos();
        let sc1 = s1 * c12 + s2 * s11;
        let sc2 = s1 * s12 + s2 * c11;
        let u_c =
            -(dt_sigma1 + s_f + x11 * x2.sin() + (sc1 * sc1 + sc2 * sc2) * sigma * self.inv_4rm2);
        let psi = self.kb * u_c.abs() + self.psi0;
        let den = (sigma.abs() + self.eps * (-self.nu * t).exp()).max(1e-30);
        let u_s = -self.gain * psi * sigma / den;
        HandOutput {
            u: u_c + u_s,
            sigma,
            u_c,
            u_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ch3::HinfEx1Rho18 as G;

    /// Along a 10 s closed loop of the generated controller (RK4 on its simulation truth), the
    /// hand-written law gives the same σ, u_c, u_s to 1e-9.
    #[test]
    fn hand_equals_generated_along_a_run() {
        let hand = HandEx1::from_report(&G::REPORT, 0.1, 1.0, 0.1);
        let mut g = G::new();
        let mut x = G::SIM_X0;
        let (ts, sub) = (G::SAMPLE_TIME, G::SIM_SUBSTEPS.max(1));
        let h = ts / f64::from(sub);
        let mut worst: f64 = 0.0;
        for k in 0..10_000 {
            let t = f64::from(k) * ts;
            let o = g.step(t, &x);
            let m = hand.step(t, &x);
            for (a, b) in [
                (o.u, m.u),
                (o.sigma, m.sigma),
                (o.u_c, m.u_c),
                (o.u_s, m.u_s),
            ] {
                worst = worst.max((a - b).abs() / a.abs().max(1.0));
            }
            for j in 0..sub {
                let tj = t + f64::from(j) * h;
                let add = |x: &[f64; 3], k: &[f64; 3], s: f64| {
                    [x[0] + s * k[0], x[1] + s * k[1], x[2] + s * k[2]]
                };
                let k1 = G::sim_plant(tj, &x, o.u);
                let k2 = G::sim_plant(tj + 0.5 * h, &add(&x, &k1, 0.5 * h), o.u);
                let k3 = G::sim_plant(tj + 0.5 * h, &add(&x, &k2, 0.5 * h), o.u);
                let k4 = G::sim_plant(tj + h, &add(&x, &k3, h), o.u);
                for i in 0..3 {
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
        assert!(worst <= 1e-9, "hand vs generated: {worst:e}");
    }
}

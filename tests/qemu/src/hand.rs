//! Careful hand-written f32 implementations of two of the laws, the baseline SPEC §6 measures the
//! generated `step()` against (instructions per step on the M4F, same inputs, same run).
//!
//! Written from the thesis, not from the generated code, with the same contract as the generated
//! controllers (non-finite inputs or results give a fault output) and the same math routines
//! (`smc_runtime::Real`, the f32 routines the generated code calls): the comparison is of the law's
//! arithmetic, not of a sine implementation.

use smc_runtime::report::DesignReport;
use smc_runtime::switching::sat;
use smc_runtime::Real;

/// One output sample: u, σ, u_c, u_s and the fault flag.
#[derive(Clone, Copy, Debug, Default)]
pub struct Out {
    /// u = u_c + u_s.
    pub u: f32,
    /// σ.
    pub sigma: f32,
    /// u_c.
    pub u_c: f32,
    /// u_s.
    pub u_s: f32,
    /// A non-finite input or result.
    pub fault: bool,
}

fn finite(v: &[f32]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// §6.4 case 1 with saturation: x1d = 1 − sin t, σ = e2 + 5e1, u = u_c − k·sat(σ, α) with
/// σ̇ = u + η − ẍ1d + 5e2, so u_c = ẍ1d − 5e2 = sin t − 5e2.
#[derive(Clone, Copy, Debug)]
pub struct HandCase1Sat {
    /// Switching gain k.
    pub k: f32,
    /// Boundary layer α.
    pub alpha: f32,
}

impl HandCase1Sat {
    /// One sample.
    #[inline]
    pub fn step(&self, t: f32, x: &[f32; 2]) -> Out {
        let [x1, x2] = *x;
        if !finite(&[t, x1, x2]) {
            return Out {
                fault: true,
                ..Out::default()
            };
        }
        let (s, c) = (Real::sin(t), Real::cos(t));
        let e1 = x1 - (1.0 - s);
        let e2 = x2 + c;
        let sigma = e2 + 5.0 * e1;
        let u_c = s - 5.0 * e2;
        let u_s = -self.k * sat(sigma, self.alpha);
        let u = u_c + u_s;
        if !finite(&[u, sigma, u_c]) {
            return Out {
                fault: true,
                ..Out::default()
            };
        }
        Out {
            u,
            sigma,
            u_c,
            u_s,
            fault: false,
        }
    }
}

/// §3.5 Example 1 (3.41)/(3.42): S = [0 1]P/r1 constant, ζ(t) = −ẋ12d − 2x11d − 4x12d,
/// D_tσ1 = −S·ẋ1d + ζ̇, u_c = −[D_tσ1 + S(f1 + b1x2) + f2 + |SC1|²σ/(4ρm²)],
/// u_s = −ψ/(1 − ε_b2)·σ/(|σ| + ε e^{−νt}), ψ = ε_b2|u_c| + (1 + ε_b2)φ2 + δ.
#[derive(Clone, Copy, Debug)]
pub struct HandHinfEx1 {
    s: [f32; 2],
    inv_4rm2: f32,
    kb: f32,
    psi0: f32,
    gain: f32,
    eps: f32,
    nu: f32,
}

impl HandHinfEx1 {
    /// The design numbers from a generated Example-1 report, with r1, ε, ν of the description.
    pub fn from_report(r: &DesignReport, r1: f64, eps: f64, nu: f64) -> Self {
        let d = |n: &str| r.derived(n).unwrap_or(f64::NAN);
        let (rho_m, kb) = (d("rho_m"), d("eps_b2"));
        Self {
            s: [(d("P[2][1]") / r1) as f32, (d("P[2][2]") / r1) as f32],
            inv_4rm2: (1.0 / (4.0 * rho_m * rho_m)) as f32,
            kb: kb as f32,
            psi0: d("psi0") as f32,
            gain: (1.0 / (1.0 - kb)) as f32,
            eps: eps as f32,
            nu: nu as f32,
        }
    }

    /// One sample at time `t` for x = [x11, x12, x2].
    #[inline]
    pub fn step(&self, t: f32, x: &[f32; 3]) -> Out {
        use core::f32::consts::PI;
        let [x11, x12, x2] = *x;
        if !finite(&[t, x11, x12, x2]) {
            return Out {
                fault: true,
                ..Out::default()
            };
        }
        let [s1, s2] = self.s;
        let (sn, cs) = (Real::sin(PI * t), Real::cos(PI * t));
        let (x11d, x12d) = (0.2 * sn, 0.2 * PI * cs);
        let (dx11d, dx12d, ddx12d) = (x12d, -0.2 * PI * PI * sn, -0.2 * PI * PI * PI * cs);
        let zeta = -dx12d - 2.0 * x11d - 4.0 * x12d;
        let dzeta = -ddx12d - 2.0 * dx11d - 4.0 * dx12d;
        let sigma = x2 + s1 * (x11 - x11d) + s2 * (x12 - x12d) + zeta;
        let dt_sigma1 = dzeta - s1 * dx11d - s2 * dx12d;
        let s_f = s1 * x12 + s2 * (-2.0 * x11 - 4.0 * x12 + x2);
        let (s11, c11) = (Real::sin(x11), Real::cos(x11));
        let (s12, c12) = (Real::sin(x12), Real::cos(x12));
        let sc1 = s1 * c12 + s2 * s11;
        let sc2 = s1 * s12 + s2 * c11;
        let u_c = -(dt_sigma1
            + s_f
            + x11 * Real::sin(x2)
            + (sc1 * sc1 + sc2 * sc2) * sigma * self.inv_4rm2);
        let psi = self.kb * Real::abs(u_c) + self.psi0;
        let den = Real::max(Real::abs(sigma) + self.eps * Real::exp(-self.nu * t), 1e-30);
        let u_s = -self.gain * psi * sigma / den;
        let u = u_c + u_s;
        if !finite(&[u, sigma, u_c]) {
            return Out {
                fault: true,
                ..Out::default()
            };
        }
        Out {
            u,
            sigma,
            u_c,
            u_s,
            fault: false,
        }
    }
}

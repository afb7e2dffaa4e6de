//! §3.5 Example 2 at design level: the state-dependent P(x11) of the thesis' closed form against
//! the Riccati equation (3.25) solved on a grid of x11, and the suboptimal VSC baseline of
//! (Xu and Zhang, 2001) with P_s = LQR(Q = R = I), simulated by hand, which escapes in finite
//! time through the NGLC term 1 + x11² of C1.
//!
//! Not yet generated: the proposed two-input controller with the interpolated P(x11) table (the
//! `hinf` scheme designs multi-input laws but emits single-input code only, and takes a constant r1).

use nalgebra::{dmatrix, DMatrix};
use solvers::riccati::thesis::solve_thesis_riccati;
use solvers::riccati::{solve_care, CareStatus};

/// ρ1 of Example 2.
pub const RHO1: f64 = 0.3;

/// r1(x11) = 4ρ1²/(1 + x11²)².
pub fn r1(x11: f64) -> f64 {
    4.0 * RHO1 * RHO1 / (1.0 + x11 * x11).powi(2)
}

/// The thesis' closed form [p11, p0, p22] at x11.
pub fn thesis_p(x11: f64) -> [f64; 3] {
    let x2 = x11 * x11;
    let gamma = (0.75 + 2.0 * x2 + x2 * x2) / (2.0 * RHO1 * RHO1);
    let p0 = (-2.0 + (4.0 + 2.0 * gamma).sqrt()) / gamma;
    let p22 = (-4.0 + (16.0 + 2.0 * gamma * (1.0 + p0)).sqrt()) / gamma;
    let p11 = gamma * p0 * p22 + 4.0 * p0 + 2.0 * p22;
    [p11, p0, p22]
}

fn g1() -> DMatrix<f64> {
    dmatrix![0.0, 1.0; -2.0, -4.0]
}

/// The stabilising solution of (3.25) (with equality) at x11: G1, B1 = I, r1(x11),
/// C1C1ᵀ = diag((1 + x11²)², 0.25). `None` when the solver finds no stabilising solution.
pub fn solved_p(x11: f64) -> Option<[f64; 3]> {
    let c = 1.0 + x11 * x11;
    let w = dmatrix![c * c, 0.0; 0.0, 0.25];
    let s = solve_thesis_riccati(&g1(), &DMatrix::identity(2, 2), r1(x11), RHO1, &w).ok()?;
    (s.status == CareStatus::Stabilising).then(|| [s.x[(0, 0)], s.x[(0, 1)], s.x[(1, 1)]])
}

/// P_s of the suboptimal VSC: G1ᵀP + PG1 − PP + I = 0 (LQR with Q = R = I, B = I).
pub fn lqr_ps() -> Option<[f64; 3]> {
    let s = solve_care(&g1(), &DMatrix::identity(2, 2), &DMatrix::identity(2, 2)).ok()?;
    (s.status == CareStatus::Stabilising).then(|| [s.x[(0, 0)], s.x[(0, 1)], s.x[(1, 1)]])
}

/// A run of the suboptimal VSC: times and ‖e1‖, and the time the state left |x| < 1e6 (escape).
#[derive(Clone, Debug, Default)]
pub struct VscRun {
    /// Sample times.
    pub t: Vec<f64>,
    /// e11, e12.
    pub e: Vec<[f64; 2]>,
    /// ∫‖e1‖².
    pub int_e: Vec<f64>,
    /// When ‖x‖ exceeded 1e6 or became non-finite.
    pub escape: Option<f64>,
}

/// Simulate Example 2's plant (3.43) under the suboptimal VSC σ = P_s e1 + x2 + ζ with the same
/// reaching law as (3.16)/(3.34) but without the η1 term (its bound is unknown to that design):
/// u = −[P_s(G1x1 + x2 − ẋ1d) + ζ̇ + f2] − ψ/(1 − ε_b2)·σ/(‖σ‖ + e^{−0.1t}), ψ = 0.2‖u_c‖ + 1.2·1.5 + 0.5.
pub fn simulate_vsc(t_end: f64) -> VscRun {
    let ps = lqr_ps().unwrap_or([0.774, 0.098, 0.146]);
    let (ts, sub) = (1e-3, 4);
    let h = ts / sub as f64;
    let pi = std::f64::consts::PI;
    let xd = |t: f64| [0.2 * (pi * t).sin(), 0.2 * pi * (pi * t).cos()];
    let dxd = |t: f64| [0.2 * pi * (pi * t).cos(), -0.2 * pi * pi * (pi * t).sin()];
    let ddx12d = |t: f64| -0.2 * pi * pi * pi * (pi * t).cos();
    // ζ = [0, −ẋ12d − 2x11d − 4x12d], ζ̇ = [0, −ẍ12d − 2ẋ11d − 4ẋ12d]
    let zeta = |t: f64| {
        let (d, dd) = (xd(t), dxd(t));
        [0.0, -dd[1] - 2.0 * d[0] - 4.0 * d[1]]
    };
    let dzeta = |t: f64| {
        let dd = dxd(t);
        [0.0, -ddx12d(t) - 2.0 * dd[0] - 4.0 * dd[1]]
    };
    let plant = |t: f64, x: &[f64; 4], u: &[f64; 2]| -> [f64; 4] {
        let (x11, x12, x21, x22) = (x[0], x[1], x[2], x[3]);
        let eta1 = [(-0.1 * t).exp(), -(-0.5 * t).exp()];
        let c11 = 1.0 + x11 * x11;
        let db = [0.2 * x12.cos(), 0.2 * x21.sin()];
        let eta2 = [(pi * t).sin(), (pi * t).cos()];
        [
            x12 + x21 + c11 * eta1[0],
            -2.0 * x11 - 4.0 * x12 + x22 + 0.5 * eta1[1],
            x11 * x21.sin() + (1.0 + db[0]) * (u[0] + eta2[0]),
            x12 * x22.sin() + (1.0 + db[1]) * (u[1] + eta2[1]),
        ]
    };
    let mut x = [0.5, 0.5, 0.2, 0.2];
    let mut r = VscRun::default();
    let mut ie = 0.0;
    let steps = (t_end / ts).round() as u64;
    for k in 0..steps {
        let t = k as f64 * ts;
        let d = xd(t);
        let e = [x[0] - d[0], x[1] - d[1]];
        r.t.push(t);
        r.e.push(e);
        r.int_e.push(ie);
        let z = zeta(t);
        let sigma = [
            ps[0] * e[0] + ps[1] * e[1] + x[2] + z[0],
            ps[1] * e[0] + ps[2] * e[1] + x[3] + z[1],
        ];
        let dd = dxd(t);
        let f1 = [x[1] + x[2] - dd[0], -2.0 * x[0] - 4.0 * x[1] + x[3] - dd[1]];
        let dz = dzeta(t);
        let f2 = [x[0] * x[2].sin(), x[1] * x[3].sin()];
        let uc = [
            -(ps[0] * f1[0] + ps[1] * f1[1] + dz[0] + f2[0]),
            -(ps[1] * f1[0] + ps[2] * f1[1] + dz[1] + f2[1]),
        ];
        let ucn = (uc[0] * uc[0] + uc[1] * uc[1]).sqrt();
        let psi = 0.2 * ucn + 1.2 * 1.5 + 0.5;
        let sn = (sigma[0] * sigma[0] + sigma[1] * sigma[1]).sqrt() + (-0.1 * t).exp();
        let u = [
            uc[0] - psi / 0.8 * sigma[0] / sn,
            uc[1] - psi / 0.8 * sigma[1] / sn,
        ];
        for j in 0..sub {
            let tj = t + j as f64 * h;
            let add = |x: &[f64; 4], k: &[f64; 4], s: f64| {
                [
                    x[0] + s * k[0],
                    x[1] + s * k[1],
                    x[2] + s * k[2],
                    x[3] + s * k[3],
                ]
            };
            let k1 = plant(tj, &x, &u);
            let k2 = plant(tj + 0.5 * h, &add(&x, &k1, 0.5 * h), &u);
            let k3 = plant(tj + 0.5 * h, &add(&x, &k2, 0.5 * h), &u);
            let k4 = plant(tj + h, &add(&x, &k3, h), &u);
            for i in 0..4 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        ie += ts * (e[0] * e[0] + e[1] * e[1]);
        if !x.iter().all(|v| v.is_finite() && v.abs() < 1e6) {
            r.escape = Some(t + ts);
            break;
        }
    }
    r
}

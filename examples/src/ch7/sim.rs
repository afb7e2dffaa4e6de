//! Closed-loop simulation of the robot controllers on the declared model with the true
//! parameters: RK4 with `substeps` steps per sample, zero-order hold on the torque.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

/// What a robot controller exposes to the simulator (implemented for every generated one).
pub trait RobotController<const N: usize, const P: usize> {
    /// The controller's sample time.
    const TS: f64;
    /// Nominal physical parameters (order of the description).
    const NOMINAL: [f64; P];
    /// One controller sample.
    fn sample(&mut self, t: f64, q: &[f64; N], dq: &[f64; N]) -> Step<N>;
    /// The declared M(q) with parameters p.
    fn mass(p: &[f64; P], q: &[f64; N]) -> [[f64; N]; N];
    /// The declared C q̇ + g with parameters p.
    fn bias(p: &[f64; P], q: &[f64; N], dq: &[f64; N]) -> [f64; N];
    /// ψ(u).
    fn saturate(u: &[f64; N]) -> [f64; N];
}

/// One controller sample as the simulator records it.
#[derive(Clone, Copy, Debug)]
pub struct Step<const N: usize> {
    /// Torque applied over the sample.
    pub u: [f64; N],
    /// σ.
    pub sigma: [f64; N],
    /// K(t).
    pub k: [f64; N],
    /// u_v.
    pub uv: [f64; N],
    /// Γ1 of (7.20) this sample (zero for the baselines).
    pub gamma1: [f64; N],
    /// Sliding phase active.
    pub sliding: bool,
    /// Fault.
    pub fault: bool,
}

/// Implement [`RobotController`] for a generated robot controller.
#[macro_export]
#[doc(hidden)]
macro_rules! robot_controller {
    ($ty:ty, $n:literal, $p:literal) => {
        impl $crate::ch7::sim::RobotController<$n, $p> for $ty {
            const TS: f64 = <$ty>::TS;
            const NOMINAL: [f64; $p] = <$ty>::PARAMS_NOMINAL;
            fn sample(
                &mut self,
                t: f64,
                q: &[f64; $n],
                dq: &[f64; $n],
            ) -> $crate::ch7::sim::Step<$n> {
                let o = self.step(t, q, dq);
                $crate::ch7::sim::Step {
                    u: o.u,
                    sigma: o.sigma,
                    k: o.k,
                    uv: o.uv,
                    gamma1: o.gamma1,
                    sliding: o.sliding,
                    fault: o.fault,
                }
            }
            fn mass(p: &[f64; $p], q: &[f64; $n]) -> [[f64; $n]; $n] {
                <$ty>::mass_matrix(p, q)
            }
            fn bias(p: &[f64; $p], q: &[f64; $n], dq: &[f64; $n]) -> [f64; $n] {
                <$ty>::bias(p, q, dq)
            }
            fn saturate(u: &[f64; $n]) -> [f64; $n] {
                <$ty>::saturate(u)
            }
        }
    };
}

/// Solve A x = b by Gaussian elimination with partial pivoting (A is M(q) ≻ 0 here).
pub fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> [f64; N] {
    for c in 0..N {
        let p = (c..N)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..N {
            let f = a[r][c] / a[c][c];
            for k in c..N {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; N];
    for r in (0..N).rev() {
        let s: f64 = (r + 1..N).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

/// A recorded robot run.
#[derive(Clone, Debug, Default)]
pub struct RobotRun<const N: usize> {
    /// Sample times.
    pub t: Vec<f64>,
    /// Joint positions.
    pub q: Vec<[f64; N]>,
    /// Tracking error e = q − q_d.
    pub e: Vec<[f64; N]>,
    /// Controller samples.
    pub steps: Vec<Step<N>>,
    /// The reaching time the controller switched phase at.
    pub t_r: Option<f64>,
    /// K at the first sliding sample, K_l(t_r).
    pub k_at_tr: Option<[f64; N]>,
    /// (q, q̇) at the first sliding sample.
    pub x_at_tr: Option<([f64; N], [f64; N])>,
    /// ‖σ(0)‖.
    pub sigma0_norm: f64,
}

impl<const N: usize> RobotRun<N> {
    /// max_i max_t |e_i| over [from, to).
    pub fn max_abs_e(&self, from: f64, to: f64) -> [f64; N] {
        let mut m = [0.0; N];
        for (t, e) in self.t.iter().zip(&self.e) {
            if *t >= from && *t < to {
                for i in 0..N {
                    m[i] = f64::max(m[i], e[i].abs());
                }
            }
        }
        m
    }
    /// Chattering index TV(u_i)/s over [from, to).
    pub fn chattering(&self, from: f64, to: f64) -> [f64; N] {
        let mut tv = [0.0; N];
        let mut prev: Option<[f64; N]> = None;
        for (t, s) in self.t.iter().zip(&self.steps) {
            if *t >= from && *t < to {
                if let Some(p) = prev {
                    for i in 0..N {
                        tv[i] += (s.u[i] - p[i]).abs();
                    }
                }
                prev = Some(s.u);
            }
        }
        tv.map(|v| v / (to - from))
    }
    /// max |σ_i| over [from, to).
    pub fn max_abs_sigma(&self, from: f64, to: f64) -> f64 {
        self.t
            .iter()
            .zip(&self.steps)
            .filter(|(t, _)| **t >= from && **t < to)
            .fold(0.0, |m, (_, s)| {
                s.sigma.iter().fold(m, |m, x| f64::max(m, x.abs()))
            })
    }
    /// Time after `at` until max |σ_i| is back below `band` for good.
    pub fn recovery_after(&self, at: f64, band: f64) -> Option<f64> {
        let mut last = None;
        for (t, s) in self.t.iter().zip(&self.steps) {
            if *t >= at && s.sigma.iter().any(|x| x.abs() > band) {
                last = Some(*t);
            }
        }
        last.map(|t| t - at)
    }
    /// Mean of K_i over [from, to).
    pub fn mean_k(&self, from: f64, to: f64) -> [f64; N] {
        let mut s = [0.0; N];
        let mut n = 0usize;
        for (t, x) in self.t.iter().zip(&self.steps) {
            if *t >= from && *t < to {
                for i in 0..N {
                    s[i] += x.k[i];
                }
                n += 1;
            }
        }
        s.map(|v| v / n.max(1) as f64)
    }
    /// max |u_i| over the run.
    pub fn max_abs_u(&self) -> [f64; N] {
        let mut m = [0.0; N];
        for s in &self.steps {
            for i in 0..N {
                m[i] = f64::max(m[i], s.u[i].abs());
            }
        }
        m
    }
    /// The first sample time at which σ_j changed sign (reached its surface).
    pub fn first_crossing(&self, j: usize) -> Option<f64> {
        (1..self.steps.len())
            .find(|&k| self.steps[k - 1].sigma[j] * self.steps[k].sigma[j] <= 0.0)
            .map(|k| self.t[k])
    }
    /// Number of fault samples.
    pub fn faults(&self) -> usize {
        self.steps.iter().filter(|s| s.fault).count()
    }
}

/// Simulate `c` from (q0, 0) to `t_end`; `truth(t)` gives the true physical parameters and
/// `qd(t)` the desired positions (for the recorded error only).
pub fn simulate<C: RobotController<N, P>, const N: usize, const P: usize>(
    c: &mut C,
    q0: [f64; N],
    t_end: f64,
    substeps: usize,
    truth: &dyn Fn(f64) -> [f64; P],
    qd: &dyn Fn(f64) -> [f64; N],
) -> RobotRun<N> {
    let ts = C::TS;
    let h = ts / substeps as f64;
    let (mut q, mut dq) = (q0, [0.0; N]);
    let mut run = RobotRun::default();
    let steps = (t_end / ts).round() as usize;
    let f = |t: f64, q: &[f64; N], dq: &[f64; N], u: &[f64; N]| -> [f64; N] {
        let p = truth(t);
        let b = C::bias(&p, q, dq);
        let tau = C::saturate(u);
        let mut rhs = [0.0; N];
        for i in 0..N {
            rhs[i] = tau[i] - b[i];
        }
        solve(C::mass(&p, q), rhs)
    };
    for k in 0..steps {
        let t = k as f64 * ts;
        let s = c.sample(t, &q, &dq);
        if k == 0 {
            run.sigma0_norm = s.sigma.iter().map(|x| x * x).sum::<f64>().sqrt();
        }
        if s.sliding && run.t_r.is_none() {
            run.t_r = Some(t);
            run.k_at_tr = Some(s.k);
            run.x_at_tr = Some((q, dq));
        }
        let d = qd(t);
        let mut e = [0.0; N];
        for i in 0..N {
            e[i] = q[i] - d[i];
        }
        run.t.push(t);
        run.q.push(q);
        run.e.push(e);
        run.steps.push(s);
        for j in 0..substeps {
            let tt = t + j as f64 * h;
            let add = |a: &[f64; N], b: &[f64; N], w: f64| {
                let mut o = *a;
                for i in 0..N {
                    o[i] += w * b[i];
                }
                o
            };
            let k1v = f(tt, &q, &dq, &s.u);
            let k1q = dq;
            let (q2, d2) = (add(&q, &k1q, h / 2.0), add(&dq, &k1v, h / 2.0));
            let k2v = f(tt + h / 2.0, &q2, &d2, &s.u);
            let k2q = d2;
            let (q3, d3) = (add(&q, &k2q, h / 2.0), add(&dq, &k2v, h / 2.0));
            let k3v = f(tt + h / 2.0, &q3, &d3, &s.u);
            let k3q = d3;
            let (q4, d4) = (add(&q, &k3q, h), add(&dq, &k3v, h));
            let k4v = f(tt + h, &q4, &d4, &s.u);
            let k4q = d4;
            for i in 0..N {
                q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
                dq[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
    }
    run
}

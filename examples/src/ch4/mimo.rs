//! Not in the thesis: a two-input (m = 2) integral sliding-mode example, to exercise (4.4)–(4.5)
//! with an m×m HB and the unit vector u_s = −β(HB)ᵀσ/‖(HB)ᵀσ‖. §4.4 has one input only.
//!
//! ė = Fe + B[(1 + δ)u + η_m] + E(e)w with n = 3, m = 2,
//! F = [[0, 1, 0], [−1, 0, 1], [0, −2, −1]], B = [[0, 0], [1, 0], [½, 1]], E = [cos e3, ½ sin e1, 0]ᵀ,
//! H = [[1, 1, 0], [0, 0, 1]] (HB = [[1, 0], [½, 1]], not symmetric, so (HB)ᵀ matters),
//! |δ| ≤ 0.2 (ΔB = δI), ‖η_m‖ ≤ √(1² + 0.5²), |w| ≤ 0.1, r = 0.1, ρ = 1.5 (the smallest ρ the toolkit
//! certifies for r = 0.1 is ≈ 1.35), α = 0.5, boundary layer 0.02, T_s = 1 ms.
//! N = (I − B(HB)⁻¹H)E = [cos e3, −cos e3, 0]ᵀ, so σ_max(N) = √2 at e3 = 0.
//!
//! The truth is written out by hand below (not generated from the description), with
//! δ = 0.2 cos e2, η_m = [sin πt, 0.5 cos 2t], w = 0.1 sin 0.5t and e(0) = [0.5, −0.5, 0.3].

/// The two-input controllers (ISMC and the linear-surface baseline).
macro_rules! ch4_mimo {
    ($(#[$doc:meta])* $name:ident, scheme: { $($scheme:tt)* }) => {
        $crate::ch4!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: f64,
            sample_time: 1e-3,
            states: [x1, x2, x3],
            inputs: [u1, u2],
            plant: { dot(x1) = x2 + cos(x3)*w1,
                     dot(x2) = -x1 + x3 + (1 + db)*u1 + eta1 + 0.5*sin(x1)*w1,
                     dot(x3) = -2*x2 - x3 + (1 + db)*(0.5*u1 + u2) + 0.5*eta1 + eta2 },
            uncertainty: { |db| <= 0.2, |eta1| <= 1, |eta2| <= 0.5, |w1| <= 0.1 },
            domain: { x1 in [-2, 2], x2 in [-2, 2], x3 in [-2, 2] },
            scheme: integral { H: [[1, 1, 0], [0, 0, 1]], alpha: 0.5, matched: [eta1, eta2],
                               input_uncertainty: db, boundary_layer: 0.02, $($scheme)* },
        });
    };
}

ch4_mimo!(/// Two-input ISMC (not in the thesis).
    IsmcTwoInput,
    scheme: { surface: integral, r: 0.1, rho: 1.5 });

ch4_mimo!(/// Two-input baseline: linear surface σ = He, κ = −(HB)⁻¹Hf (not in the thesis).
    LinearTwoInput,
    scheme: { surface: linear });

/// The two-input controllers: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("IsmcTwoInput", IsmcTwoInput::SOURCE),
    ("LinearTwoInput", LinearTwoInput::SOURCE),
];

/// A two-input closed-loop run.
#[derive(Clone, Debug)]
pub struct MimoRun {
    /// Controller name.
    pub name: &'static str,
    /// Sample times.
    pub t: Vec<f64>,
    /// e per sample.
    pub e: Vec<[f64; 3]>,
    /// ‖σ‖ per sample.
    pub sigma_norm: Vec<f64>,
    /// u per sample.
    pub u: Vec<[f64; 2]>,
    /// Fault outputs.
    pub faults: u32,
}

fn norm3(e: &[f64; 3]) -> f64 {
    (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt()
}

impl MimoRun {
    /// max ‖e‖ over [from, to].
    pub fn max_norm(&self, from: f64, to: f64) -> f64 {
        self.t
            .iter()
            .zip(&self.e)
            .filter(|(t, _)| **t >= from && **t <= to)
            .fold(0.0f64, |m, (_, e)| m.max(norm3(e)))
    }
    /// First time ‖e‖ ≤ `eps` (None if never).
    pub fn first_below(&self, eps: f64) -> Option<f64> {
        self.t
            .iter()
            .zip(&self.e)
            .find(|(_, e)| norm3(e) <= eps)
            .map(|(t, _)| *t)
    }
    /// max ‖σ‖ over [from, to].
    pub fn max_sigma(&self, from: f64, to: f64) -> f64 {
        self.t
            .iter()
            .zip(&self.sigma_norm)
            .filter(|(t, _)| **t >= from && **t <= to)
            .fold(0.0f64, |m, (_, s)| m.max(*s))
    }
}

/// The true plant: ė for input `u` and unmatched amplitude `wamp` (w = wamp·sin 0.5t).
pub fn plant(t: f64, x: &[f64; 3], u: &[f64; 2], wamp: f64) -> [f64; 3] {
    let db = 0.2 * x[1].cos();
    let (eta1, eta2) = ((std::f64::consts::PI * t).sin(), 0.5 * (2.0 * t).cos());
    let w = wamp * (0.5 * t).sin();
    [
        x[1] + x[2].cos() * w,
        -x[0] + x[2] + (1.0 + db) * u[0] + eta1 + 0.5 * x[0].sin() * w,
        -2.0 * x[1] - x[2] + (1.0 + db) * (0.5 * u[0] + u[1]) + 0.5 * eta1 + eta2,
    ]
}

fn rk4(t: f64, x: [f64; 3], u: &[f64; 2], wamp: f64, ts: f64, n: u32) -> [f64; 3] {
    let h = ts / f64::from(n);
    let add =
        |a: [f64; 3], b: [f64; 3], s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
    let mut x = x;
    for k in 0..n {
        let tk = t + f64::from(k) * h;
        let k1 = plant(tk, &x, u, wamp);
        let k2 = plant(tk + h / 2.0, &add(x, k1, h / 2.0), u, wamp);
        let k3 = plant(tk + h / 2.0, &add(x, k2, h / 2.0), u, wamp);
        let k4 = plant(tk + h, &add(x, k3, h), u, wamp);
        for i in 0..3 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    x
}

macro_rules! run_mimo {
    ($ty:ty, $wamp:expr, $t_end:expr) => {{
        let mut c = <$ty>::new();
        let ts = <$ty>::SAMPLE_TIME;
        let steps = ($t_end / ts).round() as usize;
        let mut x = [0.5, -0.5, 0.3];
        let mut r = MimoRun {
            name: <$ty>::REPORT.name,
            t: Vec::with_capacity(steps + 1),
            e: Vec::with_capacity(steps + 1),
            sigma_norm: Vec::with_capacity(steps + 1),
            u: Vec::with_capacity(steps + 1),
            faults: 0,
        };
        for k in 0..=steps {
            let t = k as f64 * ts;
            let o = c.step(t, &x);
            r.t.push(t);
            r.e.push(x);
            r.sigma_norm.push(o.sigma[0].hypot(o.sigma[1]));
            r.u.push(o.u);
            x = rk4(t, x, &o.u, $wamp, ts, 4);
        }
        r.faults = c.faults();
        r
    }};
}

/// The two-input runs: ISMC and linear with w = 0.1 sin 0.5t, and ISMC with w = 0, 20 s each.
pub fn run_all() -> Vec<MimoRun> {
    vec![
        run_mimo!(IsmcTwoInput, 0.1, 20.0),
        run_mimo!(LinearTwoInput, 0.1, 20.0),
        run_mimo!(IsmcTwoInput, 0.0, 20.0),
    ]
}

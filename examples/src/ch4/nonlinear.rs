//! Not in the thesis: a closed-loop chapter-4 example with a nonlinear drift f(e), f(0) = 0
//! (§4.4 has a linear F only). An inverted pendulum with cubic friction, in error coordinates
//! about the upright equilibrium:
//!
//! ė1 = e2 + cos(e2)·w,  ė2 = 2 sin e1 − ½e2 − 0.2e2³ + (1 + Δb)u + η_m + sin(e1)·w,
//!
//! i.e. f(e) = [e2, 2 sin e1 − ½e2 − 0.2e2³]ᵀ (open-loop unstable: ∂f2/∂e1 = 2 at e = 0),
//! b = [0, 1]ᵀ, the matched η_m = sin πt with |η_m| ≤ 1, Δb = 0.2 cos e2, and the unmatched w with
//! |w| ≤ 1 entering through E(e) = [cos e2, sin e1]ᵀ, so N = (I − b(Hb)⁻¹H)E = [cos e2,
//! −½cos e2]ᵀ. H = [1, 2], r = 0.1, ρ = 1.5 (the smallest ρ the toolkit certifies for r = 0.1
//! is 1.2279: the upright pendulum needs more than §4.4's ρ = 1.2), α = 0.5, boundary layer
//! 0.02, T_s = 1 ms, domain |e1|, |e2| ≤ 2, e(0) = [0.8, 0.3].
//!
//! The design certifies (4.15) with one constant P at the vertices of the interval hull of
//! ∂f/∂e over the domain (`smc_dsl::design::integral::nonlinear`): ∂f2/∂e1 = 2 cos e1 ∈
//! [2 cos 2, 2] and ∂f2/∂e2 = −½ − 0.6e2² ∈ [−2.9, −½], two varying entries, four vertices.
//! κ = −(1/r)bᵀPe and the integrand H(f + bκ) keep the nonlinear f. The baseline is the same
//! scheme with `surface: linear`: σ = He, κ = −(Hb)⁻¹Hf (also with the nonlinear f).
//!
//! Case 1: w = 0.5 sin 0.5t (L∞); case 2: w = e^(−0.2t) (L2 ∩ L∞). Theorem 4.1 promises a bounded
//! e for case 1 and e → 0 for case 2, and (4.14) with γ3 = eᵀe, V = ½eᵀPe:
//! ∫₀ᵗ‖e‖² ≤ ½e(0)ᵀPe(0) + ρ²∫₀ᵗ‖w‖² on the sliding manifold σ = 0 (σ(0) = 0 here, so from t = 0;
//! the boundary layer leaves a residual the test measures).

/// One nonlinear-drift controller.
macro_rules! ch4_nonlinear {
    ($(#[$doc:meta])* $name:ident, scalar: $s:ident, scheme: { $($scheme:tt)* }, w: $w:expr) => {
        $crate::ch4!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: $s,
            sample_time: 1e-3,
            states: [x1, x2],
            input: u,
            plant: { dot(x1) = x2 + cos(x2)*w1,
                     dot(x2) = 2*sin(x1) - 0.5*x2 - 0.2*x2^3 + (1 + db)*u + eta + sin(x1)*w1 },
            uncertainty: { |db| <= 0.2, |eta| <= 1, |w1| <= 1 },
            domain: { x1 in [-2, 2], x2 in [-2, 2] },
            scheme: integral { H: [1, 2], alpha: 0.5, matched: eta, input_uncertainty: db,
                               boundary_layer: 0.02, $($scheme)* },
            simulate: { x0: [0.8, 0.3], substeps: 4, t_end: 30, db: 0.2*cos(x2), eta: sin(pi*t),
                        w1: $w },
        });
    };
}

ch4_nonlinear!(/// Nonlinear f(e), ISMC, w = 0.5 sin 0.5t ∈ L∞ (not in the thesis).
    NlIsmcCase1, scalar: f64, scheme: { surface: integral, r: 0.1, rho: 1.5 }, w: 0.5*sin(0.5*t));

ch4_nonlinear!(/// Nonlinear f(e), linear-surface baseline, w = 0.5 sin 0.5t (not in the thesis).
    NlLinearCase1, scalar: f64, scheme: { surface: linear }, w: 0.5*sin(0.5*t));

ch4_nonlinear!(/// Nonlinear f(e), ISMC, w = e^(−0.2t) ∈ L2 ∩ L∞ (not in the thesis).
    NlIsmcCase2, scalar: f64, scheme: { surface: integral, r: 0.1, rho: 1.5 }, w: exp(-0.2*t));

ch4_nonlinear!(/// Nonlinear f(e), linear-surface baseline, w = e^(−0.2t) (not in the thesis).
    NlLinearCase2, scalar: f64, scheme: { surface: linear }, w: exp(-0.2*t));

ch4_nonlinear!(/// [`NlIsmcCase1`] in single precision (for the embedded targets).
    NlIsmcCase1F32, scalar: f32, scheme: { surface: integral, r: 0.1, rho: 1.5 }, w: 0.5*sin(0.5*t));

/// The nonlinear-drift controllers: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("NlIsmcCase1", NlIsmcCase1::SOURCE),
    ("NlLinearCase1", NlLinearCase1::SOURCE),
    ("NlIsmcCase2", NlIsmcCase2::SOURCE),
    ("NlLinearCase2", NlLinearCase2::SOURCE),
];

/// A run with the unmatched w recorded (for the (4.14) integrals).
#[derive(Clone, Debug)]
pub struct NlRun {
    /// The closed loop (e, σ, u per sample).
    pub run: super::Ch4Run,
    /// w(t_k) per sample.
    pub w: Vec<f64>,
}

impl NlRun {
    /// ∫₀ᵗ‖e‖² and ∫₀ᵗ‖w‖² up to `t` (left rectangle rule at T_s).
    pub fn integrals(&self, t: f64) -> (f64, f64) {
        let ts = self.run.t.get(1).copied().unwrap_or(1e-3);
        self.run
            .t
            .iter()
            .zip(&self.run.e)
            .zip(&self.w)
            .filter(|((tk, _), _)| **tk < t)
            .fold((0.0, 0.0), |(ie, iw), ((_, e), w)| {
                (ie + ts * (e[0] * e[0] + e[1] * e[1]), iw + ts * w * w)
            })
    }
}

macro_rules! run_nl {
    ($ty:ty) => {{
        let mut c = <$ty>::new();
        let ts = <$ty>::SAMPLE_TIME;
        let steps = (<$ty>::SIM_T_END / ts).round() as usize;
        let mut x = <$ty>::SIM_X0;
        let mut r = super::Ch4Run {
            name: <$ty>::REPORT.name,
            report: &<$ty>::REPORT,
            t: Vec::with_capacity(steps + 1),
            e: Vec::with_capacity(steps + 1),
            sigma: Vec::with_capacity(steps + 1),
            u: Vec::with_capacity(steps + 1),
            faults: 0,
        };
        let mut w = Vec::with_capacity(steps + 1);
        for k in 0..=steps {
            let t = k as f64 * ts;
            let o = c.step(t, &x);
            r.t.push(t);
            r.e.push(x);
            r.sigma.push(o.sigma);
            r.u.push(o.u);
            // sim_disturbance: [db, eta, w1] in the order of `uncertainty:`
            w.push(<$ty>::sim_disturbance(t, &x)[2]);
            x = super::rk4(<$ty>::sim_plant, t, x, o.u, ts, <$ty>::SIM_SUBSTEPS);
        }
        r.faults = c.faults();
        NlRun { run: r, w }
    }};
}

/// The four runs (30 s each): ISMC and linear for case 1, then for case 2.
pub fn run_all() -> Vec<NlRun> {
    vec![
        run_nl!(NlIsmcCase1),
        run_nl!(NlLinearCase1),
        run_nl!(NlIsmcCase2),
        run_nl!(NlLinearCase2),
    ]
}

//! Random designs: a plain-Rust model of each description ([`Case`]) and its `.smc` text.
//!
//! The model is what the refuters evaluate (in f64, without the compiler); the text is what
//! the compiler reads. [`Case::smc`] writes one from the other, and the harness checks once per
//! design that the compiler's plant truth agrees with [`Case::plant`] (so a refutation is about
//! the compiler's bounds, not a disagreement between the text and the model).
//!
//! Shapes covered: chains of 1–3 integrators,
//! ẋ_n = Σ c_i·m_i(x, t) + b·(1 + g·x1²)·(u + c·η1) + d·η2, with monomials m_i ∈ {x_i, sin x1, x1²·x2, sin(ωt)}, coefficients that are constants or
//! parameters in every interval syntax (`a in [lo, hi]`, `a = n +- p %`, `a = n in [lo, hi]`,
//! `a = n +- d`), bounds |η| ≤ β0 (+ β1·x1²) and |η̇| ≤ βd, references C + A·sin(ωt) (+ a slow
//! drift D·t/(t + T0)), and domain boxes built from the reference's own range with a margin that
//! is wide, tiny (grazing) or negative (just outside).

use super::Rng;

/// A parameter of the description.
#[derive(Clone, Debug)]
pub struct Param {
    pub name: String,
    pub nominal: f64,
    pub lo: f64,
    pub hi: f64,
    /// How it is written in `params: { … }`.
    pub text: String,
}

/// A coefficient: a literal or a parameter (index into [`Case::params`]).
#[derive(Clone, Copy, Debug)]
pub enum Coef {
    Const(f64),
    Param(usize),
}

/// A monomial of the last plant row.
#[derive(Clone, Copy, Debug)]
pub enum Term {
    /// x_i (0-based).
    X(usize),
    /// sin(x1).
    SinX1,
    /// x1²·x2.
    X1SqX2,
    /// sin(ω·t).
    SinT(f64),
}

/// An uncertainty: |η| ≤ b0 + b1·x1², |η̇| ≤ rate (when declared).
#[derive(Clone, Debug)]
pub struct Eta {
    pub name: String,
    pub b0: f64,
    pub b1: f64,
    pub rate: Option<f64>,
    /// Inside the input gain, b·(u + coef·η) (`true`), or added as coef·η (`false`).
    pub inside_gain: bool,
    pub coef: Coef,
}

/// The switching function of `classic`.
#[derive(Clone, Copy, Debug)]
pub enum Switching {
    Sign,
    Sat { alpha: f64 },
    Zinober { delta: f64 },
    NewFractional { delta: f64, alpha: f64 },
}

/// The scheme and its constants.
#[derive(Clone, Debug)]
pub enum Scheme {
    Classic {
        k: f64,
        switching: Switching,
    },
    Filtering {
        tau1: f64,
        gamma1: Option<f64>,
        lpf2: Option<(f64, f64)>,
        beta_k: f64,
    },
    SuperTwisting {
        k1: f64,
        k2: f64,
    },
    Nussbaum {
        eps: f64,
    },
}

impl Scheme {
    pub fn name(&self) -> &'static str {
        match self {
            Scheme::Classic { switching, .. } => match switching {
                Switching::Sign => "classic/sign",
                Switching::Sat { .. } => "classic/sat",
                Switching::Zinober { .. } => "classic/zinober",
                Switching::NewFractional { .. } => "classic/new_fractional",
            },
            Scheme::Filtering { .. } => "closed_loop_filtering",
            Scheme::SuperTwisting { .. } => "super_twisting",
            Scheme::Nussbaum { .. } => "nussbaum",
        }
    }
}

/// A reference model (`reference: model { … } with { … }`): the damped oscillator
/// ẍ1d = −ω²(x1d − c) − 2ζω ẋ1d (ζ ∈ [0, 1), stable for ζ > 0, marginally for ζ = 0) written as
/// a chain ẋ_id = x_(i+1)d; for three states ẋ3d = −ω² x2d − 2ζω x3d (the derivative of the
/// second row), with the consistent x3d(0). x1d(0) = c + y0, ẋ1d(0) = v0.
#[derive(Clone, Copy, Debug)]
pub struct RefModel {
    pub zeta: f64,
    pub y0: f64,
    pub v0: f64,
}

/// The reference x1d(t) = c + a·sin(ω t) + drift·t/(t + t0), or (with `model`) the solution of
/// the [`RefModel`] with natural frequency ω.
#[derive(Clone, Copy, Debug)]
pub struct Reference {
    pub c: f64,
    pub a: f64,
    pub w: f64,
    pub drift: f64,
    pub t0: f64,
    pub model: Option<RefModel>,
}

impl Reference {
    /// The k-th derivative of x1d at t.
    pub fn d(&self, k: usize, t: f64) -> f64 {
        if let Some(m) = self.model {
            // y = x1d − c = Re(K e^{st}), s = ω(−ζ + i√(1 − ζ²)), K from y(0) = y0, ẏ(0) = v0;
            // y^(k) = Re(K s^k e^{st})
            let (sr, si) = (-m.zeta * self.w, self.w * (1.0 - m.zeta * m.zeta).sqrt());
            let (kr, ki) = (m.y0, (m.y0 * sr - m.v0) / si);
            let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
            let mut z = (kr, ki);
            for _ in 0..k {
                z = mul(z, (sr, si));
            }
            let mag = (sr * t).exp();
            let e = (mag * (si * t).cos(), mag * (si * t).sin());
            let c = if k == 0 { self.c } else { 0.0 };
            return c + mul(z, e).0;
        }
        let ph = k as f64 * std::f64::consts::FRAC_PI_2;
        let sinus = self.a * self.w.powi(k as i32) * (self.w * t + ph).sin();
        // D·t/(t + t0) = D − D·t0/(t + t0); d^k/dt^k (t + t0)^−1 = (−1)^k k! (t + t0)^−(k+1)
        let drift = if self.drift == 0.0 {
            0.0
        } else if k == 0 {
            self.drift * t / (t + self.t0)
        } else {
            let fact: f64 = (1..=k).map(|i| i as f64).product();
            let sgn = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
            -self.drift * self.t0 * sgn * fact / (t + self.t0).powi(k as i32 + 1)
        };
        let c = if k == 0 { self.c } else { 0.0 };
        c + sinus + drift
    }
}

/// One random design.
#[derive(Clone, Debug)]
pub struct Case {
    pub seed: u64,
    /// Which boundary the design was placed at, in words (for the printout).
    pub placement: String,
    pub n: usize,
    pub ts: f64,
    /// σ = Σ λ_i·e_i (λ_n ≠ 0 last).
    pub lambda: Vec<f64>,
    pub params: Vec<Param>,
    pub f: Vec<(Coef, Term)>,
    /// The input gain b·(1 + g·x1²).
    pub b: Coef,
    pub g: f64,
    pub etas: Vec<Eta>,
    pub reference: Reference,
    /// A box per state (`None`: no box).
    pub domain: Vec<Option<(f64, f64)>>,
    /// `t in [0, T]` of `domain`.
    pub t_box: Option<f64>,
    pub scheme: Scheme,
}

/// A number as description text (negative ones parenthesised).
pub fn num(v: f64) -> String {
    if v < 0.0 {
        format!("({v:?})")
    } else {
        format!("{v:?}")
    }
}

impl Case {
    /// The parameter values at the nominal point.
    pub fn nominal(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.nominal).collect()
    }

    pub fn coef(&self, c: Coef, p: &[f64]) -> f64 {
        match c {
            Coef::Const(v) => v,
            Coef::Param(i) => p[i],
        }
    }

    fn coef_text(&self, c: Coef) -> String {
        match c {
            Coef::Const(v) => num(v),
            Coef::Param(i) => self.params[i].name.clone(),
        }
    }

    fn term(&self, t: Term, x: &[f64], time: f64) -> f64 {
        match t {
            Term::X(i) => x[i],
            Term::SinX1 => x[0].sin(),
            Term::X1SqX2 => x[0] * x[0] * x[1],
            Term::SinT(w) => (w * time).sin(),
        }
    }

    /// d/dt of a monomial along ẋ_i = x_{i+1} with ẋ_n taken as 0 (the rate-bounded schemes
    /// give only x_n-free monomials an interval coefficient, so ẋ_n never matters there).
    pub fn term_rate(&self, m: Term, x: &[f64], t: f64) -> f64 {
        let dx = |i: usize| if i + 1 < self.n { x[i + 1] } else { 0.0 };
        match m {
            Term::X(i) => dx(i),
            Term::SinX1 => x[0].cos() * dx(0),
            Term::X1SqX2 => 2.0 * x[0] * dx(0) * x[1] + x[0] * x[0] * dx(1),
            Term::SinT(w) => w * (w * t).cos(),
        }
    }

    fn term_text(t: Term) -> String {
        match t {
            Term::X(i) => format!("x{}", i + 1),
            Term::SinX1 => "sin(x1)".into(),
            Term::X1SqX2 => "x1^2*x2".into(),
            Term::SinT(w) => format!("sin({}*t)", num(w)),
        }
    }

    /// The drift f(x, t, p) of the last row (u = 0, η = 0).
    pub fn drift(&self, x: &[f64], t: f64, p: &[f64]) -> f64 {
        self.f
            .iter()
            .map(|&(c, m)| self.coef(c, p) * self.term(m, x, t))
            .sum()
    }

    /// The input gain b(x, p).
    pub fn gain(&self, x: &[f64], p: &[f64]) -> f64 {
        self.coef(self.b, p) * (1.0 + self.g * x[0] * x[0])
    }

    /// |η_j| ≤ β_j(x).
    pub fn eta_bound(&self, j: usize, x: &[f64]) -> f64 {
        let e = &self.etas[j];
        e.b0 + e.b1 * x[0] * x[0]
    }

    /// ∂ẋ_n/∂η_j.
    pub fn eta_gain(&self, j: usize, x: &[f64], p: &[f64]) -> f64 {
        let e = &self.etas[j];
        if e.inside_gain {
            self.gain(x, p) * self.coef(e.coef, p)
        } else {
            self.coef(e.coef, p)
        }
    }

    /// The true plant ẋ = f(x, u, η, t) at parameters p.
    pub fn plant(&self, x: &[f64], t: f64, p: &[f64], u: f64, eta: &[f64]) -> Vec<f64> {
        let mut d: Vec<f64> = (1..self.n).map(|i| x[i]).collect();
        let mut last = self.drift(x, t, p) + self.gain(x, p) * u;
        for (j, &e) in eta.iter().enumerate() {
            last += self.eta_gain(j, x, p) * e;
        }
        d.push(last);
        d
    }

    /// σ(x, t) = Σ λ_i (x_i − x_id(t)).
    pub fn sigma(&self, x: &[f64], t: f64) -> f64 {
        (0..self.n)
            .map(|i| self.lambda[i] * (x[i] - self.reference.d(i, t)))
            .sum()
    }

    /// θ(x, t, p) = σ̇ at u = 0, η = 0.
    pub fn theta(&self, x: &[f64], t: f64, p: &[f64]) -> f64 {
        let n = self.n;
        let mut th = 0.0;
        for i in 0..n - 1 {
            th += self.lambda[i] * (x[i + 1] - self.reference.d(i + 1, t));
        }
        th + self.lambda[n - 1] * (self.drift(x, t, p) - self.reference.d(n, t))
    }

    /// ρ(x, p) = ∂σ̇/∂u.
    pub fn rho(&self, x: &[f64], p: &[f64]) -> f64 {
        self.lambda[self.n - 1] * self.gain(x, p)
    }

    /// The description's text.
    pub fn smc(&self) -> String {
        let n = self.n;
        let states: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
        let mut rows: Vec<String> = (1..n).map(|i| format!("dot(x{i}) = x{}", i + 1)).collect();
        let mut last = String::new();
        for &(c, m) in &self.f {
            last.push_str(&format!("{}*{} + ", self.coef_text(c), Self::term_text(m)));
        }
        let gain = if self.g == 0.0 {
            self.coef_text(self.b)
        } else {
            format!("{}*(1 + {}*x1^2)", self.coef_text(self.b), num(self.g))
        };
        let mut inside = String::from("u");
        let mut outside = String::new();
        for e in &self.etas {
            if e.inside_gain {
                inside.push_str(&format!(" + {}*{}", self.coef_text(e.coef), e.name));
            } else {
                outside.push_str(&format!(" + {}*{}", self.coef_text(e.coef), e.name));
            }
        }
        if matches!(self.scheme, Scheme::Nussbaum { .. }) {
            // b in front of u only (GRAMMAR.md, chapter 5)
            last.push_str(&format!("{gain}*u{outside}"));
        } else {
            last.push_str(&format!("{gain}*({inside}){outside}"));
        }
        rows.push(format!("dot(x{n}) = {last}"));
        let params: Vec<String> = self.params.iter().map(|p| p.text.clone()).collect();
        let r = self.reference;
        let mut reference = format!("{} + {}*sin({}*t)", num(r.c), num(r.a), num(r.w));
        if r.drift != 0.0 {
            reference.push_str(&format!(" + {}*t/(t + {})", num(r.drift), num(r.t0)));
        }
        let reference = match r.model {
            None => format!("{{ x1 = {reference} }}"),
            Some(m) => {
                // ω² is a `with` parameter (folded), 2ζω a literal
                let z2 = 2.0 * m.zeta * r.w;
                let mut rows = vec!["dot(x1d) = x2d".to_string()];
                let mut init = vec![
                    format!("wr = {}", num(r.w * r.w)),
                    format!("x1d(0) = {}", num(r.c + m.y0)),
                    format!("x2d(0) = {}", num(m.v0)),
                ];
                if n == 2 {
                    rows.push(format!(
                        "dot(x2d) = -wr*(x1d - {}) - {}*x2d",
                        num(r.c),
                        num(z2)
                    ));
                } else {
                    rows.push("dot(x2d) = x3d".into());
                    rows.push(format!("dot(x3d) = -wr*x2d - {}*x3d", num(z2)));
                    init.push(format!("x3d(0) = {}", num(r.d(2, 0.0))));
                }
                format!(
                    "model {{ {} }} with {{ {} }}",
                    rows.join(", "),
                    init.join(", ")
                )
            }
        };
        let unc: Vec<String> = self
            .etas
            .iter()
            .map(|e| {
                let mut s = format!("|{}| <= {}", e.name, num(e.b0));
                if e.b1 != 0.0 {
                    s = format!("|{}| <= {} + {}*x1^2", e.name, num(e.b0), num(e.b1));
                }
                if let Some(rate) = e.rate {
                    s.push_str(&format!(", |dot({})| <= {}", e.name, num(rate)));
                }
                s
            })
            .collect();
        let surface: Vec<String> = (0..n)
            .rev()
            .map(|i| format!("{}*e{}", num(self.lambda[i]), i + 1))
            .collect();
        let mut dom: Vec<String> = self
            .domain
            .iter()
            .enumerate()
            .filter_map(|(i, d)| {
                d.map(|(lo, hi)| format!("x{} in [{}, {}]", i + 1, num(lo), num(hi)))
            })
            .collect();
        if let Some(tb) = self.t_box {
            dom.push(format!("t in [0, {}]", num(tb)));
        }
        let scheme = match &self.scheme {
            Scheme::Classic { k, switching } => {
                let sw = match *switching {
                    Switching::Sign => "sign".to_string(),
                    Switching::Sat { alpha } => format!("sat {{ alpha: {} }}", num(alpha)),
                    Switching::Zinober { delta } => format!("zinober {{ delta: {} }}", num(delta)),
                    Switching::NewFractional { delta, alpha } => format!(
                        "new_fractional {{ delta: {}, alpha: {} }}",
                        num(delta),
                        num(alpha)
                    ),
                };
                format!("classic {{ k: {}, switching: {sw} }}", num(*k))
            }
            Scheme::Filtering {
                tau1,
                gamma1,
                lpf2,
                beta_k,
            } => {
                let l1 = match gamma1 {
                    Some(g) => format!("{{ tau: {}, gamma: {} }}", num(*tau1), num(*g)),
                    None => format!("{{ tau: {} }}", num(*tau1)),
                };
                let l2 = match lpf2 {
                    Some((tau, g)) => format!("{{ tau: {}, gamma: {} }}", num(*tau), num(*g)),
                    None => "none".into(),
                };
                format!(
                    "closed_loop_filtering {{ lpf1: {l1}, lpf2: {l2}, beta_k: {}, reaching: worst_case_bound }}",
                    num(*beta_k)
                )
            }
            Scheme::SuperTwisting { k1, k2 } => {
                format!("super_twisting {{ k1: {}, k2: {} }}", num(*k1), num(*k2))
            }
            Scheme::Nussbaum { eps } => format!("nussbaum {{ eps: {} }}", num(*eps)),
        };
        let mut s = format!(
            "/// soundness case {seed:#x}: {placement}\nname: Sound{seed:x}, scalar: f64, sample_time: {ts},\nstates: [{states}], input: u,\nplant: {{ {rows} }},\n",
            seed = self.seed,
            placement = self.placement,
            ts = num(self.ts),
            states = states.join(", "),
            rows = rows.join(", "),
        );
        if !params.is_empty() {
            s.push_str(&format!("params: {{ {} }},\n", params.join(", ")));
        }
        s.push_str(&format!("reference: {reference},\n"));
        if !unc.is_empty() {
            s.push_str(&format!("uncertainty: {{ {} }},\n", unc.join(", ")));
        }
        s.push_str(&format!("surface: sigma = {},\n", surface.join(" + ")));
        if !dom.is_empty() {
            s.push_str(&format!("domain: {{ {} }},\n", dom.join(", ")));
        }
        s.push_str(&format!("scheme: {scheme},\n"));
        s
    }

    /// The description with a `simulate:` entry whose truth is the parameters `p` and constant
    /// disturbances `eta` (for comparing the compiler's plant truth with [`Case::plant`]).
    pub fn smc_with_truth(&self, p: &[f64], eta: &[f64]) -> String {
        let mut s = self.smc();
        let x0: Vec<String> = (0..self.n).map(|_| "0".to_string()).collect();
        let mut entries = vec![format!("x0: [{}]", x0.join(", ")), "t_end: 1".into()];
        for (e, v) in self.etas.iter().zip(eta) {
            entries.push(format!("{}: {}", e.name, num(*v)));
        }
        for (q, v) in self.params.iter().zip(p) {
            if q.lo < q.hi {
                entries.push(format!("{}: {}", q.name, num(*v)));
            }
        }
        s.push_str(&format!("simulate: {{ {} }},\n", entries.join(", ")));
        s
    }

    /// The range of the k-th reference derivative over [0, horizon] (dense samples, with the
    /// analytic extremes of the sinusoid added).
    pub fn reference_range(&self, k: usize, horizon: f64) -> (f64, f64) {
        let r = self.reference;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let steps = 20_000;
        for i in 0..=steps {
            let t = horizon * i as f64 / steps as f64;
            let v = r.d(k, t);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if r.model.is_some() {
            // the extremes of a (damped) oscillation: dense on the first 60 s (step 3·10⁻⁴ s)
            let early = horizon.min(60.0);
            let steps = 200_000;
            for i in 0..=steps {
                let v = r.d(k, early * i as f64 / steps as f64);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        } else if r.drift == 0.0 {
            // the sinusoid reaches ±a·ω^k exactly
            let c = if k == 0 { r.c } else { 0.0 };
            let amp = r.a.abs() * r.w.powi(k as i32);
            lo = lo.min(c - amp);
            hi = hi.max(c + amp);
        }
        (lo, hi)
    }
}

/// A parameter written in one of the interval syntaxes (or a point), nominal near `v`.
fn param(rng: &mut Rng, name: &str, v: f64, point: bool) -> Param {
    let nice = |x: f64| (x * 1000.0).round() / 1000.0;
    let v = nice(v);
    if point {
        return Param {
            name: name.into(),
            nominal: v,
            lo: v,
            hi: v,
            text: format!("{name} = {}", num(v)),
        };
    }
    match rng.below(4) {
        0 => {
            // a in [lo, hi]: the midpoint is nominal
            let w = nice(v.abs() * rng.range(0.05, 0.5) + 0.01);
            let (lo, hi) = (nice(v - w), nice(v + w * rng.range(0.5, 1.5)));
            Param {
                name: name.into(),
                nominal: 0.5 * (lo + hi),
                lo,
                hi,
                text: format!("{name} in [{}, {}]", num(lo), num(hi)),
            }
        }
        1 => {
            // a = v +- p %
            let pct = [5.0, 10.0, 20.0, 50.0][rng.below(4)];
            let d = v.abs() * pct / 100.0;
            Param {
                name: name.into(),
                nominal: v,
                lo: v - d,
                hi: v + d,
                text: format!("{name} = {} +- {pct} %", num(v)),
            }
        }
        2 => {
            // a = v in [lo, hi], v off the midpoint
            let lo = nice(v - v.abs() * rng.range(0.05, 0.4) - 0.01);
            let hi = nice(v + v.abs() * rng.range(0.05, 0.4) + 0.01);
            Param {
                name: name.into(),
                nominal: v,
                lo,
                hi,
                text: format!("{name} = {} in [{}, {}]", num(v), num(lo), num(hi)),
            }
        }
        _ => {
            // a = v +- d
            let d = nice(v.abs() * rng.range(0.02, 0.3) + 0.005);
            Param {
                name: name.into(),
                nominal: v,
                lo: v - d,
                hi: v + d,
                text: format!("{name} = {} +- {}", num(v), num(d)),
            }
        }
    }
}

/// Which scheme a case index gets (every scheme in every run of ≥ 5 cases; classic, with its
/// four switching functions, twice as often).
pub fn scheme_of(i: usize) -> usize {
    [0, 1, 0, 2, 3][i % 5]
}

/// A random design of scheme family `family` (0 classic, 1 filtering, 2 super-twisting,
/// 3 Nussbaum) with provisional gains; [`super::run_case`] places them at the boundary.
pub fn generate(seed: u64, family: usize) -> Case {
    generate_with(seed, family, false)
}

/// [`generate`], with (`model_ref`) the reference written as a [`RefModel`] (classic and
/// closed-loop filtering: the chain schemes whose σ̇ takes ∂σ/∂x_d·ψ(x_d)); T_s = 1 ms then, so
/// the controller's one RK4 step per sample follows the exact solution to ~10⁻¹² (the closed
/// loop compares its σ with the exact one to 10⁻⁹).
pub fn generate_with(seed: u64, family: usize, model_ref: bool) -> Case {
    let mut rng = Rng::new(seed);
    let classic = family == 0;
    let nussbaum = family == 3;
    let n = if nussbaum {
        1 + rng.below(2)
    } else {
        2 + rng.below(2)
    };
    let ts = [1e-3, 2e-3, 5e-3][rng.below(3)];
    let ts = if model_ref { 1e-3 } else { ts };
    // a Hurwitz surface, scaled
    let scale = [1.0, 0.5, 2.0, -1.0][rng.below(if nussbaum { 4 } else { 3 })];
    let mut lambda = match n {
        1 => vec![1.0],
        2 => vec![rng.range(0.5, 6.0), 1.0],
        _ => {
            let l2 = rng.range(1.0, 6.0);
            let l1 = rng.range(0.2, 0.9) * l2 * l2 / 4.0 + 0.1;
            vec![l1, l2, 1.0]
        }
    };
    for l in &mut lambda {
        *l = ((*l * 100.0).round() / 100.0) * scale;
    }
    let mut params = Vec::new();
    let mut f = Vec::new();
    // the last row's monomials; the compensation error of an interval coefficient may not
    // depend on x_n for the rate-bounded schemes (its rate would contain u)
    let rate_bounded = matches!(family, 1 | 2);
    let mut terms = vec![Term::X(0)];
    if n >= 2 {
        terms.push(Term::X(n - 1));
        terms.push(Term::SinX1);
        if classic {
            terms.push(Term::X1SqX2);
        }
    }
    terms.push(Term::SinT(rng.range(0.5, 4.0)));
    for (k, &m) in terms.iter().enumerate() {
        if rng.below(3) == 0 {
            continue;
        }
        let v = rng.range(-3.0, 3.0);
        let touches_xn = matches!(m, Term::X(i) if i == n - 1) || matches!(m, Term::X1SqX2);
        let point = nussbaum || (rate_bounded && touches_xn) || rng.below(3) == 0;
        if point && rng.below(2) == 0 {
            f.push((Coef::Const((v * 100.0).round() / 100.0), m));
        } else {
            params.push(param(&mut rng, &format!("a{k}"), v, point));
            f.push((Coef::Param(params.len() - 1), m));
        }
    }
    // the input gain: one-signed (positive, sometimes negative with σ flipped) or, for
    // Nussbaum, an interval with both signs
    let b = if nussbaum {
        let lo = -rng.range(0.5, 3.0);
        let hi = rng.range(0.5, 3.0);
        let (lo, hi) = ((lo * 100.0).round() / 100.0, (hi * 100.0).round() / 100.0);
        params.push(Param {
            name: "b".into(),
            nominal: 0.5 * (lo + hi),
            lo,
            hi,
            text: format!("b in [{}, {}]", num(lo), num(hi)),
        });
        Coef::Param(params.len() - 1)
    } else {
        let v = rng.range(0.5, 4.0);
        let point = rate_bounded || rng.below(4) == 0;
        let mut p = param(&mut rng, "b", v, point);
        if p.lo <= 0.05 {
            p = param(&mut rng, "b", v, true);
        }
        params.push(p);
        Coef::Param(params.len() - 1)
    };
    let g = if classic && rng.below(3) == 0 {
        (rng.range(0.05, 0.5) * 100.0).round() / 100.0
    } else {
        0.0
    };
    // uncertainties
    let mut etas = Vec::new();
    let count = if nussbaum { 1 } else { 1 + rng.below(2) };
    for j in 0..count {
        let b0 = (rng.range(0.2, 3.0) * 100.0).round() / 100.0;
        let b1 = if classic && rng.below(3) == 0 {
            (rng.range(0.05, 0.5) * 100.0).round() / 100.0
        } else {
            0.0
        };
        let rate = if rate_bounded || rng.below(2) == 0 {
            Some((rng.range(0.5, 10.0) * 100.0).round() / 100.0)
        } else {
            None
        };
        // η1 inside the gain (b·(u + c·η1)); η2 added with its own coefficient, which may be an
        // interval parameter (only where the gain has no state factor: matched uncertainty)
        let inside_gain = j == 0 && !nussbaum;
        let coef = if inside_gain {
            Coef::Const([1.0, 0.5, 2.0, -1.0][rng.below(4)])
        } else if g == 0.0 && !rate_bounded && rng.below(if nussbaum { 8 } else { 2 }) == 0 {
            // (for Nussbaum an interval here is refused: a just-outside case, kept rare)
            let v = rng.range(0.3, 2.0);
            params.push(param(&mut rng, &format!("d{j}"), v, false));
            Coef::Param(params.len() - 1)
        } else if g == 0.0 {
            Coef::Const([1.0, 0.5, -0.7][rng.below(3)])
        } else {
            continue;
        };
        etas.push(Eta {
            name: format!("eta{}", j + 1),
            b0,
            b1,
            rate,
            inside_gain,
            coef,
        });
    }
    let reference = Reference {
        c: (rng.range(-1.0, 1.0) * 100.0).round() / 100.0,
        a: (rng.range(0.1, 1.0) * 100.0).round() / 100.0,
        w: (rng.range(0.5, 2.0) * 100.0).round() / 100.0,
        drift: if rng.below(8) == 0 {
            (rng.range(0.2, 1.0) * 100.0).round() / 100.0
        } else {
            0.0
        },
        t0: 300.0,
        model: None,
    };
    let reference = if model_ref && n >= 2 {
        // its own stream, so the rest of the case is the one `generate` gives
        let mut mr = Rng::new(seed ^ 0x4D0D_E100);
        let a = reference.a;
        Reference {
            drift: 0.0,
            model: Some(RefModel {
                zeta: [0.0, 0.05, 0.2, 0.5][mr.below(4)],
                y0: (mr.range(-0.5, 0.5) * a * 100.0).round() / 100.0,
                v0: (a * reference.w * 1000.0).round() / 1000.0,
            }),
            ..reference
        }
    } else {
        reference
    };
    let t_box = if rng.below(3) == 0 {
        Some([5.0, 20.0, 100.0][rng.below(3)])
    } else {
        None
    };
    let mut case = Case {
        seed,
        placement: String::new(),
        n,
        ts,
        lambda,
        params,
        f,
        b,
        g,
        etas,
        reference,
        domain: vec![None; n],
        t_box,
        scheme: match family {
            0 => Scheme::Classic {
                k: 1.0,
                switching: match rng.below(4) {
                    0 => Switching::Sign,
                    1 => Switching::Sat {
                        alpha: [0.01, 0.05, 0.2][rng.below(3)],
                    },
                    2 => Switching::Zinober {
                        delta: [0.01, 0.05][rng.below(2)],
                    },
                    _ => Switching::NewFractional {
                        delta: [0.01, 0.05][rng.below(2)],
                        alpha: [0.02, 0.1][rng.below(2)],
                    },
                },
            },
            1 => Scheme::Filtering {
                tau1: [0.05, 0.1][rng.below(2)],
                gamma1: None,
                lpf2: if rng.below(2) == 0 {
                    None
                } else {
                    Some((0.1, [5.0, 25.0][rng.below(2)]))
                },
                beta_k: 1.0,
            },
            2 => Scheme::SuperTwisting { k1: 1.0, k2: 1.0 },
            _ => Scheme::Nussbaum {
                eps: [0.1, 0.5][rng.below(2)],
            },
        },
    };
    // domain boxes from the reference's range: wide, grazing, or just outside for one state
    let horizon = t_box.unwrap_or(1000.0);
    let graze = rng.below(8);
    let victim = rng.below(n);
    let mut words = Vec::new();
    for i in 0..n {
        let (lo, hi) = case.reference_range(i, horizon);
        let width = (hi - lo).max(1e-3);
        let margin = if i == 0 && graze == 2 && reference.drift != 0.0 && t_box.is_none() {
            // the drift still climbs by 0.23·D after t = 1000: a box fitted to [0, 1000] with
            // 0.02·D to spare is left for good at some t > 1000
            words.push("x1's box fitted to t ∈ [0, 1000] + 0.02·drift".into());
            0.02 * reference.drift
        } else if i == victim && graze == 0 {
            words.push(format!("x{}'s box 1e-7 wider than its reference", i + 1));
            1e-7 * width
        } else if i == victim && graze == 1 {
            words.push(format!("x{}'s box 1% narrower than its reference", i + 1));
            -0.01 * width
        } else {
            rng.range(0.3, 2.0) * width + 0.5
        };
        let r = |v: f64| (v * 1e9).round() / 1e9;
        case.domain[i] = Some((r(lo - margin), r(hi + margin)));
    }
    if let Some(m) = reference.model {
        words.push(format!("reference model, ζ = {}", m.zeta));
    }
    if reference.drift != 0.0 && t_box.is_none() && graze != 2 {
        words.push("a drifting reference, boxes fitted to t ∈ [0, 1000]".into());
    }
    case.placement = words.join("; ");
    case
}

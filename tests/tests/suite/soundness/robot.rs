//! Robot-form designs (thesis ch. 7) refuted on what they certify: random two-link planar arms in
//! the vertical plane (masses, lengths, centres of mass, inertias with random intervals of
//! ± 5–50 %), written as the explicit `robot: { M, C, g }` of the §7.5 example or as
//! `planar_revolute`, random smooth references, schemes `gain_shaped` and `robot_classic` (sign or
//! sat). The model below is plain f64, independent of the compiler's symbolic M, C, g (the
//! harness checks once per design that the interpreter's declared M, C q̇ + g agree with it).
//!
//! Boundaries: an explicit model may get an unphysical inertia interval I2 ∈ [I2*·(1 ∓ δ), …]
//! with I2* the exact value where min over q and the box of λ_min(M) is 0
//! (det M = b(A − b) − c²cos²q2, b = I2 + m2 lc2², A − b = I1 + m1 lc1² + m2 l1², c = m2 l1 lc2),
//! so `robot.M.posdef` is attacked just inside and just outside; α = 1 + δ and T2 = T1·(1 + δ)
//! (δ ∈ {−10⁻³, 10⁻⁹, 10⁻³, 0.1}) place the Theorem 7.2 checks at theirs.
//!
//! For every PASS: `robot.M.posdef` (λ_min(M) > 0 at dense (q, box) samples with q2 ∈ {0, π} and
//! the box vertices), `robot.M.symmetric`, `robot.skew` (Ṁ − 2C by central differences), the
//! option checks (`eq7.9.eps*`, `eq7.3.lambda*`, `thm7.2.*`, `lpf.*`) recomputed from the
//! options; always the derived numbers: `lambda_max_bound` ≥ the sampled λ_max(M), `r0_j` =
//! r_j(nominal) and `rbar_j` ≥ the sampled |r_j(p) − r0_j| (r_j read from the report's text and
//! evaluated here), and, in closed loop at random true parameters in the box (vertices half the
//! time, I2 ≥ 0), the reaching bound (7.19): the time t_r at which every σ_i has changed sign
//! (the gain-shaped controller's own phase switch, for sign switching measured here) is at most
//! `reaching_factor`·‖σ(0)‖ + 3 T_s (one sample to see the crossing, two for the hold); σ and ψ(u)
//! finite, the controller's σ = ė + Λe; and at every reaching-phase sample the bound the gains
//! rest on, |u_c − τ*|_i ≤ [|E| r̄]_i = k_i − ε_i, with u_c = u − k·s − u_v read back from the
//! controller's outputs and τ* = M(q)q̈_r + C(q, q̇)q̇_r + g(q) at the true parameters (this attacks
//! `regressor.identity`, `rbar_j` and the per-sample [|E| r̄] together). Half the arms carry
//! disturbance torques τ_d,i = c_i d_i (`disturbance:` with `|d_i| <= β`, `|dot(d_i)| <= β̇`), the
//! truth d_i = β sin(ωt + φ) at its bound with ωβ ≤ β̇: then τ* is M q̈_r + C q̇_r + g − τ_d and
//! the bound is [|E| r̄]_i + β_d,i = k_i − ε_i.
//!
//! Band after reaching (sign law): with V = ½σᵀMσ, Ṁ − 2C skew and the bound above,
//! V̇ = σᵀ(τ − τ*) ≤ −(ε_min − H)‖σ‖₁ + 2T_s Σ_i K_i D_i, where H bounds |τ*(t) − τ*(t_k)| within
//! a sample and D_i |σ̇_i| (a σ_i that changes sign within a sample is at most T_s D_i from 0; both
//! measured on the RK4 stages of the run, × 1.05). So {V ≤ V̄}, V̄ = ½λ_max(M)·S²,
//! S = 2T_s Σ K_i D_i/(ε_min − H), is invariant: once a sample has V ≤ V̄, no later one may exceed
//! it (‖σ‖ ≤ √(2V̄/λ_min) for good). Not judged when ε_min ≤ H; `sat` and the gain-shaped sliding
//! phase (LPF1/LPF2) are only tested for finiteness after reaching.

use super::generator::num;
use super::linalg::{self as la, Mat};
use super::Rng;
use smc_dsl::interp::Interpreter;
use smc_dsl::{compile_str, partial_report, CodegenOptions, Compiled, DesignReport};

#[derive(Clone, Debug)]
struct Param {
    name: &'static str,
    nominal: f64,
    lo: f64,
    hi: f64,
    text: String,
}

const NAMES: [&str; 9] = ["m1", "m2", "l1", "l2", "lc1", "lc2", "I1", "I2", "g0"];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Law {
    GainShaped,
    Sign,
    Sat(f64),
}

/// A random arm, reference and scheme.
#[derive(Clone, Debug)]
pub struct Arm {
    params: Vec<Param>,
    planar: bool,
    law: Law,
    lambda: [f64; 2],
    eps: [f64; 2],
    t1: f64,
    t2: f64,
    alpha: f64,
    rho: f64,
    /// q_id = c_i + a_i·sin(ω_i t + φ_i).
    reference: [(f64, f64, f64, f64); 2],
    ts: f64,
    placement: String,
    /// A disturbance torque per joint (M q̈ + C q̇ + g = ψ(u) + τ_d), or none.
    dist: [Option<Dist>; 2],
}

/// τ_d,i = c·d_i with |d_i| ≤ β, |ḋ_i| ≤ β̇, and the truth d_i = β sin(ω t + φ), ωβ ≤ β̇ (the
/// disturbance at its bound, as fast as its rate bound allows).
#[derive(Clone, Copy, Debug)]
struct Dist {
    c: f64,
    beta: f64,
    rate: f64,
    w: f64,
    ph: f64,
}

fn nice(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

impl Arm {
    fn random(rng: &mut Rng) -> Arm {
        let nominal = [
            rng.range(2.0, 6.0),
            rng.range(1.0, 4.0),
            rng.range(0.3, 0.7),
            rng.range(0.3, 0.7),
            0.0,
            0.0,
            rng.range(0.1, 0.5),
            rng.range(0.05, 0.4),
            9.8,
        ];
        let mut params = Vec::new();
        for (k, name) in NAMES.iter().enumerate() {
            let mut v = nice(nominal[k]);
            if *name == "lc1" {
                v = nice(params_value(&params, "l1") * rng.range(0.3, 0.7));
            }
            if *name == "lc2" {
                v = nice(params_value(&params, "l2") * rng.range(0.3, 0.7));
            }
            let uncertain = matches!(*name, "m1" | "m2" | "I1" | "I2" | "lc2") && rng.below(3) > 0;
            let p = if !uncertain {
                Param {
                    name,
                    nominal: v,
                    lo: v,
                    hi: v,
                    text: format!("{name} = {}", num(v)),
                }
            } else if rng.below(2) == 0 {
                let pct = [5.0, 20.0, 30.0, 50.0][rng.below(4)];
                let d = v * pct / 100.0;
                Param {
                    name,
                    nominal: v,
                    lo: v - d,
                    hi: v + d,
                    text: format!("{name} = {} +- {pct} %", num(v)),
                }
            } else {
                let (lo, hi) = (
                    nice(v * rng.range(0.6, 0.95)),
                    nice(v * rng.range(1.05, 1.5)),
                );
                Param {
                    name,
                    nominal: v,
                    lo,
                    hi,
                    text: format!("{name} = {} in [{}, {}]", num(v), num(lo), num(hi)),
                }
            };
            params.push(p);
        }
        let planar = rng.below(2) == 0;
        let law = match rng.below(3) {
            0 => Law::GainShaped,
            1 => Law::Sign,
            _ => Law::Sat([0.01, 0.05][rng.below(2)]),
        };
        let d = [-1e-3, 1e-9, 1e-3, 0.1][rng.below(4)];
        let t1 = [0.05, 0.1][rng.below(2)];
        let mut placement = Vec::new();
        let (alpha, t2) = match rng.below(3) {
            0 => {
                placement.push(format!("α = 1 {d:+e}"));
                (1.0 + d, t1 * 1.5)
            }
            1 => {
                placement.push(format!("T2 = T1·(1 {d:+e})"));
                (1.2, t1 * (1.0 + d))
            }
            _ => (1.1, t1),
        };
        let mut arm = Arm {
            params,
            planar,
            law,
            lambda: [nice(rng.range(2.0, 8.0)), nice(rng.range(2.0, 8.0))],
            eps: [nice(rng.range(2.0, 10.0)), nice(rng.range(2.0, 10.0))],
            t1,
            t2,
            alpha,
            rho: [0.5, 1.0][rng.below(2)],
            reference: [0, 1].map(|_| {
                (
                    nice(rng.range(-0.5, 0.5)),
                    nice(rng.range(0.1, 0.8)),
                    nice(rng.range(0.5, 4.0)),
                    nice(rng.range(0.0, 6.0)),
                )
            }),
            ts: [1e-3, 5e-4][rng.below(2)],
            placement: String::new(),
            dist: [None, None],
        };
        if !arm.planar && rng.below(2) == 0 {
            // I2's lower end at the exact positive-definiteness boundary over the box
            let p = |n: &str| arm.param(n);
            let (m1lo, m2, l1, lc1, lc2) = (
                p("m1").lo,
                p("m2"),
                p("l1").nominal,
                p("lc1").nominal,
                p("lc2"),
            );
            let i1lo = p("I1").lo;
            // worst case over the box of b(A − b) > c²: with I2 at its lower end, the smallest
            // I2 with min λ_min = 0, by bisection over m2, lc2 ∈ their vertices
            let mut star = f64::NEG_INFINITY;
            for &mm in &[m2.lo, m2.hi] {
                for &lc in &[lc2.lo, lc2.hi] {
                    let rest = i1lo + m1lo * lc1 * lc1 + mm * l1 * l1;
                    let c = mm * l1 * lc;
                    // b·rest = c² ⇒ b = c²/rest, I2 = b − m2 lc2²
                    star = star.max(c * c / rest - mm * lc * lc);
                }
            }
            let dd = [-1e-3, 1e-6, 1e-3, 0.05][rng.below(4)];
            // dd < 0: the lower end below I2* (M singular somewhere in the box)
            let lo = star + dd * star.abs().max(1e-3);
            let i2 = arm.params.iter_mut().find(|q| q.name == "I2").expect("I2");
            let hi = i2.hi.max(i2.nominal).max(lo + 0.05);
            let nominal = i2.nominal.max(0.5 * (lo + hi)).min(hi);
            *i2 = Param {
                name: "I2",
                nominal,
                lo,
                hi,
                text: format!("I2 = {} in [{}, {}]", num(nominal), num(lo), num(hi)),
            };
            placement.push(format!(
                "I2's lower end = I2* {:+e}·|I2*| ({}, I2* = {star})",
                dd,
                if dd < 0.0 { "outside" } else { "inside" }
            ));
        }
        if rng.below(2) == 0 {
            // disturbance torques on one or both joints (a drawn zero keeps the joint free)
            arm.dist = [0, 1].map(|_| {
                (rng.below(3) > 0).then(|| {
                    let beta = nice(rng.range(0.5, 8.0));
                    let rate = nice(beta * rng.range(1.0, 20.0));
                    Dist {
                        c: nice(rng.range(0.3, 2.0)),
                        beta,
                        rate,
                        w: rate / beta * rng.range(0.3, 1.0),
                        ph: rng.range(0.0, 6.0),
                    }
                })
            });
        }
        arm.placement = placement.join("; ");
        arm
    }

    /// The true disturbance torque τ_d(t).
    fn tau_d(&self, t: f64) -> [f64; 2] {
        self.dist
            .map(|d| d.map_or(0.0, |d| d.c * d.beta * (d.w * t + d.ph).sin()))
    }

    /// `disturbance: […]` (inside `robot:`) and the `uncertainty:` entry, or nothing.
    fn dist_source(&self) -> (String, String) {
        if self.dist.iter().all(Option::is_none) {
            return (String::new(), String::new());
        }
        let mut torques = Vec::new();
        let mut bounds = Vec::new();
        for (i, d) in self.dist.iter().enumerate() {
            match d {
                Some(d) => {
                    torques.push(format!("{}*d{}", num(d.c), i + 1));
                    bounds.push(format!(
                        "|d{}| <= {}, |dot(d{})| <= {}",
                        i + 1,
                        num(d.beta),
                        i + 1,
                        num(d.rate)
                    ));
                }
                None => torques.push("0".into()),
            }
        }
        (
            format!(", disturbance: [{}]", torques.join(", ")),
            format!("uncertainty: {{ {} }},\n", bounds.join(", ")),
        )
    }

    fn param(&self, n: &str) -> &Param {
        self.params
            .iter()
            .find(|p| p.name == n)
            .expect("a parameter")
    }

    fn value(&self, p: &[f64], n: &str) -> f64 {
        p[NAMES.iter().position(|x| *x == n).expect("a name")]
    }

    fn nominal(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.nominal).collect()
    }

    /// M(q), C(q, q̇) and g(q) of the planar two-link arm at parameters p.
    fn model(&self, p: &[f64], q: &[f64], dq: &[f64]) -> (Mat, Mat, Vec<f64>) {
        let v = |n: &str| self.value(p, n);
        let (m1, m2, l1, lc1, lc2, i1, i2, g0) = (
            v("m1"),
            v("m2"),
            v("l1"),
            v("lc1"),
            v("lc2"),
            v("I1"),
            v("I2"),
            v("g0"),
        );
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let b = i2 + m2 * lc2 * lc2;
        let m = vec![
            vec![
                i1 + m1 * lc1 * lc1 + b + m2 * l1 * l1 + 2.0 * m2 * l1 * lc2 * c2,
                b + m2 * l1 * lc2 * c2,
            ],
            vec![b + m2 * l1 * lc2 * c2, b],
        ];
        let h = m2 * l1 * lc2 * s2;
        let c = vec![vec![-h * dq[1], -h * (dq[0] + dq[1])], vec![h * dq[0], 0.0]];
        let g = vec![
            m1 * lc1 * g0 * q[0].cos() + m2 * g0 * (lc2 * (q[0] + q[1]).cos() + l1 * q[0].cos()),
            m2 * lc2 * g0 * (q[0] + q[1]).cos(),
        ];
        (m, c, g)
    }

    fn qd(&self, i: usize, k: usize, t: f64) -> f64 {
        let (c, a, w, ph) = self.reference[i];
        let v = a * w.powi(k as i32) * (w * t + ph + k as f64 * std::f64::consts::FRAC_PI_2).sin();
        if k == 0 {
            c + v
        } else {
            v
        }
    }

    fn source(&self) -> String {
        let params: Vec<String> = self.params.iter().map(|p| p.text.clone()).collect();
        let (torques, uncertainty) = self.dist_source();
        let robot = if self.planar {
            format!("robot: planar_revolute {{ links: 2, m: [m1, m2], l: [l1, l2], lc: [lc1, lc2], I: [I1, I2], gravity: g0{torques} }},")
        } else {
            "robot: {
    q: [q1, q2], dq: [dq1, dq2], inputs: [u1, u2],
    M: [[I1 + m1*lc1^2 + I2 + m2*lc2^2 + m2*l1^2 + 2*m2*l1*lc2*cos(q2), I2 + m2*lc2^2 + m2*l1*lc2*cos(q2)],
        [I2 + m2*lc2^2 + m2*l1*lc2*cos(q2), I2 + m2*lc2^2]],
    C: [[-m2*l1*lc2*sin(q2)*dq2, -m2*l1*lc2*sin(q2)*(dq1 + dq2)], [m2*l1*lc2*sin(q2)*dq1, 0]],
    g: [m1*lc1*g0*cos(q1) + m2*g0*(lc2*cos(q1 + q2) + l1*cos(q1)), m2*lc2*g0*cos(q1 + q2)]TORQUES
},"
            .replace("TORQUES", &torques)
        };
        let r: Vec<String> = (0..2)
            .map(|i| {
                let (c, a, w, ph) = self.reference[i];
                format!(
                    "q{} = {} + {}*sin({}*t + {})",
                    i + 1,
                    num(c),
                    num(a),
                    num(w),
                    num(ph)
                )
            })
            .collect();
        let list = |v: [f64; 2]| format!("[{}, {}]", num(v[0]), num(v[1]));
        let scheme = match self.law {
            Law::GainShaped => format!(
                "gain_shaped {{ lambda: {}, eps: {}, T1: {}, T2: {}, alpha: {}, rho: {} }}",
                list(self.lambda),
                list(self.eps),
                num(self.t1),
                num(self.t2),
                num(self.alpha),
                num(self.rho)
            ),
            Law::Sign => format!(
                "robot_classic {{ lambda: {}, eps: {}, switching: sign }}",
                list(self.lambda),
                list(self.eps)
            ),
            Law::Sat(phi) => format!(
                "robot_classic {{ lambda: {}, eps: {}, switching: sat {{ phi: {} }} }}",
                list(self.lambda),
                list(self.eps),
                num(phi)
            ),
        };
        format!(
            "/// robot soundness case: {}\nname: ArmSound, scalar: f64, sample_time: {},\nparams: {{ {} }},\n{robot}\n{uncertainty}reference: {{ {} }},\nscheme: {scheme},\n",
            self.placement,
            num(self.ts),
            params.join(", "),
            r.join(", ")
        )
    }

    fn random_params(&self, rng: &mut Rng, vertex: bool) -> Vec<f64> {
        self.params
            .iter()
            .map(|p| {
                if vertex || rng.below(4) == 0 {
                    if rng.below(2) == 0 {
                        p.lo
                    } else {
                        p.hi
                    }
                } else {
                    rng.range(p.lo, p.hi)
                }
            })
            .collect()
    }
}

fn params_value(ps: &[Param], n: &str) -> f64 {
    ps.iter()
        .find(|p| p.name == n)
        .map_or(f64::NAN, |p| p.nominal)
}

/// A sum of products of numbers and names (`2*m2*l1*lc2 + I2 + m2*lc2^2`, the lumped r_j of the
/// report), evaluated with `value`; `None` when the text is anything else.
pub fn eval_monomials(text: &str, value: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
    struct P<'a> {
        s: &'a [u8],
        i: usize,
    }
    impl P<'_> {
        fn ws(&mut self) {
            while self.i < self.s.len() && self.s[self.i] == b' ' {
                self.i += 1;
            }
        }
        fn peek(&mut self) -> Option<u8> {
            self.ws();
            self.s.get(self.i).copied()
        }
        fn sum(&mut self, v: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
            let mut acc = self.product(v)?;
            while let Some(c) = self.peek() {
                if c == b'+' || c == b'-' {
                    self.i += 1;
                    let r = self.product(v)?;
                    acc += if c == b'+' { r } else { -r };
                } else {
                    break;
                }
            }
            Some(acc)
        }
        fn product(&mut self, v: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
            let mut acc = self.power(v)?;
            while let Some(c) = self.peek() {
                if c == b'*' || c == b'/' {
                    self.i += 1;
                    let r = self.power(v)?;
                    acc = if c == b'*' { acc * r } else { acc / r };
                } else {
                    break;
                }
            }
            Some(acc)
        }
        fn power(&mut self, v: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
            let b = self.atom(v)?;
            if self.peek() == Some(b'^') {
                self.i += 1;
                let e = self.power(v)?;
                return Some(b.powf(e));
            }
            Some(b)
        }
        fn atom(&mut self, v: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
            match self.peek()? {
                b'(' => {
                    self.i += 1;
                    let x = self.sum(v)?;
                    (self.peek() == Some(b')')).then(|| self.i += 1)?;
                    Some(x)
                }
                b'-' => {
                    self.i += 1;
                    Some(-self.power(v)?)
                }
                c if c.is_ascii_digit() || c == b'.' => {
                    let st = self.i;
                    while self.i < self.s.len()
                        && (self.s[self.i].is_ascii_digit()
                            || self.s[self.i] == b'.'
                            || self.s[self.i] == b'e'
                            || (self.s[self.i] == b'-' && self.s[self.i - 1] == b'e'))
                    {
                        self.i += 1;
                    }
                    std::str::from_utf8(&self.s[st..self.i]).ok()?.parse().ok()
                }
                c if c.is_ascii_alphabetic() => {
                    let st = self.i;
                    while self.i < self.s.len()
                        && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_')
                    {
                        self.i += 1;
                    }
                    v(std::str::from_utf8(&self.s[st..self.i]).ok()?)
                }
                _ => None,
            }
        }
    }
    let mut p = P {
        s: text.as_bytes(),
        i: 0,
    };
    let x = p.sum(value)?;
    (p.peek().is_none()).then_some(x)
}

fn derived(r: &DesignReport, name: &str) -> Option<f64> {
    r.derived.iter().find(|d| d.name == name).map(|d| d.value)
}

/// What a run did.
#[derive(Debug, Default)]
pub struct RobotStats {
    pub tried: usize,
    pub designed: usize,
    pub compiled: usize,
    /// Compiled designs with a disturbance torque.
    pub disturbed: usize,
    pub pass_checks: usize,
    pub attacked: usize,
    pub derived_attacked: usize,
    pub untested: Vec<String>,
    pub runs: usize,
    pub reached: usize,
    /// Largest measured t_r / ((7.19) bound + 3 T_s).
    pub reach_use: f64,
    /// Largest |u_c − τ*|_i / [|E| r̄]_i seen.
    pub rbar_use: f64,
    /// Sign-law runs whose V entered the invariant level V̄, and the largest V/V̄ after entry.
    pub banded: usize,
    pub band_use: f64,
    pub failures: Vec<String>,
    pub seconds: f64,
}

impl RobotStats {
    pub fn print_and_assert(&self) {
        println!(
            "soundness robot: {} designs tried, {} designed, {} compiled ({} with disturbance torques); {} checks PASS, {} attacked (+ {} derived numbers), {} refuted; {} closed-loop runs, {} with a measured t_r, max t_r/bound {:.3}, max |u_c − τ*|/(|E|r̄ + β_d) {:.3}; {} sign runs judged against the band V̄, max V/V̄ after entry {:.3}; {:.1} s",
            self.tried,
            self.designed,
            self.compiled,
            self.disturbed,
            self.pass_checks,
            self.attacked,
            self.derived_attacked,
            self.failures.len(),
            self.runs,
            self.reached,
            self.reach_use,
            self.rbar_use,
            self.banded,
            self.band_use,
            self.seconds
        );
        println!(
            "soundness robot:   PASS ids without a refuter here: {}",
            self.untested.join(", ")
        );
        assert!(
            self.compiled > 0 && self.attacked > 0,
            "no robot design compiled: the generator is broken"
        );
        assert!(
            self.failures.is_empty(),
            "{} refuted:\n{}",
            self.failures.len(),
            self.failures.join("\n\n")
        );
    }
}

/// The sampled extremes of λ(M) over q ∈ [−π, π]² and the box.
fn mass_extremes(a: &Arm, rng: &mut Rng, count: usize) -> (f64, f64, String) {
    let (mut lo, mut hi, mut at) = (f64::INFINITY, f64::NEG_INFINITY, String::new());
    let pi = std::f64::consts::PI;
    for k in 0..count {
        let p = a.random_params(rng, k % 2 == 0);
        let q2 = match k % 4 {
            0 => 0.0,
            1 => pi,
            _ => rng.range(-pi, pi),
        };
        let q = [rng.range(-pi, pi), q2];
        let (m, _, _) = a.model(&p, &q, &[0.0, 0.0]);
        let ev = la::sym_eig(&m);
        if ev[0] < lo {
            lo = ev[0];
            at = format!("q = {q:?}, p = {p:?}");
        }
        hi = hi.max(ev[1]);
    }
    (lo, hi, at)
}

fn refute_checks(
    a: &Arm,
    report: &DesignReport,
    interp: Option<&Interpreter>,
    rng: &mut Rng,
    s: &mut RobotStats,
) -> Vec<String> {
    let mut out = Vec::new();
    let (lmin, lmax, at) = mass_extremes(a, rng, 4000);
    for ch in report.checks.iter().filter(|c| c.pass) {
        s.pass_checks += 1;
        let id = ch.id.as_str();
        let opt_ok = |ok: bool, what: &str| (!ok).then(|| format!("{id} refuted: {what}"));
        let verdict = match id {
            "robot.M.posdef" => opt_ok(lmin > 0.0, &format!("λ_min(M) = {lmin:e} at {at}")),
            "robot.M.symmetric" => {
                // the declared M is the model's (checked in closed loop by `truth_agrees`)
                let p = a.random_params(rng, false);
                let (m, _, _) =
                    a.model(&p, &[rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)], &[0.0; 2]);
                opt_ok(m[0][1] == m[1][0], &format!("M = {m:?}"))
            }
            "robot.skew" => {
                // Ṁ − 2C + (Ṁ − 2C)ᵀ = 0 by central differences of M along q̇
                let mut worst = 0.0f64;
                for _ in 0..200 {
                    let p = a.random_params(rng, false);
                    let q = [rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)];
                    let dq = [rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)];
                    let hh = 1e-6;
                    let qp = [q[0] + hh * dq[0], q[1] + hh * dq[1]];
                    let qm = [q[0] - hh * dq[0], q[1] - hh * dq[1]];
                    let (mp, _, _) = a.model(&p, &qp, &dq);
                    let (mm, _, _) = a.model(&p, &qm, &dq);
                    let (_, c, _) = a.model(&p, &q, &dq);
                    let md = la::scale(&la::add(&mp, &mm, -1.0), 0.5 / hh);
                    let nn = la::add(&md, &c, -2.0);
                    let sym = la::add(&nn, &la::t(&nn), 1.0);
                    worst = worst.max(la::frobenius(&sym) / (1.0 + la::frobenius(&nn)));
                }
                opt_ok(worst < 1e-6, &format!("‖(Ṁ − 2C) + (Ṁ − 2C)ᵀ‖ = {worst:e}"))
            }
            "eq7.9.eps1" | "eq7.9.eps2" => opt_ok(a.eps.iter().all(|e| *e > 0.0), "ε ≤ 0"),
            "eq7.3.lambda1" | "eq7.3.lambda2" => opt_ok(a.lambda.iter().all(|e| *e > 0.0), "λ ≤ 0"),
            "thm7.2.T1" | "thm7.2.T2" => {
                opt_ok(a.t2 >= a.t1, &format!("T2 = {} < T1 = {}", a.t2, a.t1))
            }
            "thm7.2.alpha" => opt_ok(a.alpha > 1.0, &format!("α = {}", a.alpha)),
            "thm7.2.rho1" | "thm7.2.rho2" => opt_ok(a.rho > 0.0, "ρ ≤ 0"),
            "lpf.T1_1" | "lpf.T1_2" => opt_ok(a.t1 > 0.0, "T1 ≤ 0"),
            "remark7.3.T1_1" | "remark7.3.T1_2" => opt_ok(a.t1 >= 10.0 * a.ts, "T1 < 10 T_s"),
            "program.defined" if interp.is_some() => {
                // fresh controllers at random (t, q, q̇): a subset of what the claim covers
                let ip = interp.expect("an interpreter");
                let mut bad = None;
                for _ in 0..200 {
                    let x: Vec<f64> = (0..4).map(|_| rng.range(-3.2, 3.2)).collect();
                    let t = rng.range(0.0, 100.0);
                    match ip.control_vec(t, &x) {
                        Ok(o) if !o.fault && o.u.iter().all(|u| u.is_finite()) => {}
                        other => {
                            bad = Some(format!("u at t = {t}, (q, q̇) = {x:?}: {other:?}"));
                            break;
                        }
                    }
                }
                bad.map(|b| format!("{id} refuted: {b}"))
            }
            _ => {
                if !s.untested.iter().any(|u| u == id) {
                    s.untested.push(id.to_string());
                }
                continue;
            }
        };
        s.attacked += 1;
        out.extend(verdict);
    }
    // the derived numbers
    if let Some(b) = derived(report, "lambda_max_bound") {
        s.derived_attacked += 1;
        if lmax > b * (1.0 + 1e-9) {
            out.push(format!(
                "lambda_max_bound = {b} but a sample gives λ_max(M) = {lmax}"
            ));
        }
    }
    let nominal = a.nominal();
    for j in 1.. {
        let (Some(r0), Some(rbar)) = (
            derived(report, &format!("r0_{j}")),
            derived(report, &format!("rbar_{j}")),
        ) else {
            break;
        };
        let text = report
            .derived
            .iter()
            .find(|d| d.name == format!("r0_{j}"))
            .and_then(|d| d.reference.split_once(" = ").map(|x| x.1.to_string()))
            .unwrap_or_default();
        let eval = |p: &[f64]| {
            eval_monomials(&text, &|n: &str| {
                NAMES.iter().position(|x| *x == n).map(|i| p[i])
            })
        };
        let Some(at_nominal) = eval(&nominal) else {
            out.push(format!(
                "r_{j} = `{text}`: not a sum of parameter monomials the harness reads"
            ));
            continue;
        };
        s.derived_attacked += 1;
        if (at_nominal - r0).abs() > 1e-9 * (1.0 + r0.abs()) {
            out.push(format!(
                "r0_{j} = {r0} but r_{j} = {text} at the nominal parameters is {at_nominal}"
            ));
        }
        let mut worst = (0.0f64, Vec::new());
        for k in 0..2000 {
            let p = a.random_params(rng, k % 2 == 0);
            let d = (eval(&p).unwrap_or(f64::NAN) - r0).abs();
            if d.is_nan() || d > worst.0 {
                worst = (d, p);
            }
        }
        if worst.0.is_nan() || worst.0 > rbar * (1.0 + 1e-9) + 1e-12 {
            out.push(format!(
                "rbar_{j} = {rbar} but |r_{j} − r0_{j}| = {} at p = {:?} (r_{j} = {text})",
                worst.0, worst.1
            ));
        }
    }
    out
}

/// The interpreter's declared M, C q̇ + g against [`Arm::model`].
fn truth_agrees(a: &Arm, ip: &Interpreter, rng: &mut Rng) -> Option<String> {
    for _ in 0..20 {
        let p = a.random_params(rng, false);
        let q = [rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)];
        let dq = [rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)];
        let (m, c, g) = a.model(&p, &q, &dq);
        let Ok((mi, bi)) = ip.mass_and_bias(&p, &q, &dq) else {
            return Some("mass_and_bias failed".into());
        };
        let bias: Vec<f64> = la::mat_vec(&c, &dq)
            .iter()
            .zip(&g)
            .map(|(x, y)| x + y)
            .collect();
        for i in 0..2 {
            for j in 0..2 {
                if (mi[i][j] - m[i][j]).abs() > 1e-9 * (1.0 + m[i][j].abs()) {
                    return Some(format!(
                        "interpreter M = {mi:?}, model M = {m:?} at q = {q:?}, p = {p:?}"
                    ));
                }
            }
            if (bi[i] - bias[i]).abs() > 1e-9 * (1.0 + bias[i].abs()) {
                return Some(format!(
                    "interpreter Cq̇ + g = {bi:?}, model {bias:?} at q = {q:?}, p = {p:?}"
                ));
            }
        }
    }
    None
}

fn simulate(
    a: &Arm,
    compiled: &Compiled,
    report: &DesignReport,
    truth: Option<&[f64]>,
    rng: &mut Rng,
    s: &mut RobotStats,
) -> Vec<String> {
    let mut out = Vec::new();
    let Ok(mut ip) = Interpreter::new(compiled) else {
        return vec!["no interpreter for a compiled robot design".into()];
    };
    if let Some(e) = truth_agrees(a, &ip, rng) {
        return vec![format!("harness.truth: {e}")];
    }
    s.runs += 1;
    let vertex = rng.below(2) == 0;
    let mut p = a.random_params(rng, vertex);
    // a physical truth: I2 ≥ 0 (the box may reach below for the positive-definiteness boundary)
    let i2 = NAMES.iter().position(|x| *x == "I2").expect("I2");
    if p[i2] < 0.0 {
        p[i2] = a.params[i2].hi.max(0.0);
    }
    if let Some(tp) = truth {
        p = tp.to_vec();
    }
    let factor = derived(report, "reaching_factor").unwrap_or(f64::NAN);
    let ts = a.ts;
    let sub = 4;
    let h = ts / sub as f64;
    let mut q = [
        a.qd(0, 0, 0.0) + rng.range(-0.4, 0.4),
        a.qd(1, 0, 0.0) + rng.range(-0.4, 0.4),
    ];
    let mut dq = [
        a.qd(0, 1, 0.0) + rng.range(-0.5, 0.5),
        a.qd(1, 1, 0.0) + rng.range(-0.5, 0.5),
    ];
    let (mut sigma0, mut bound, mut t_end) = (f64::NAN, f64::NAN, 3.0);
    let mut sign0 = [0.0; 2];
    let mut crossed = [false; 2];
    let mut t_r: Option<f64> = None;
    let mut vs: Vec<(f64, f64)> = Vec::new();
    let (mut k_max, mut d_max, mut h_max) = ([0.0f64; 2], [0.0f64; 2], 0.0f64);
    let mut lam = (f64::INFINITY, 0.0f64);
    let mut k = 0usize;
    while (k as f64) * ts < t_end {
        let t = k as f64 * ts;
        // the torque that holds σ̇ = 0 against the true plant and disturbance: M q̈_r + C q̇_r + g − τ_d
        let tau_star = |tt: f64, x: &[f64; 4]| -> Vec<f64> {
            let (qq, dd) = ([x[0], x[1]], [x[2], x[3]]);
            let de = [dd[0] - a.qd(0, 1, tt), dd[1] - a.qd(1, 1, tt)];
            let e = [qq[0] - a.qd(0, 0, tt), qq[1] - a.qd(1, 0, tt)];
            let dqr = [
                a.qd(0, 1, tt) - a.lambda[0] * e[0],
                a.qd(1, 1, tt) - a.lambda[1] * e[1],
            ];
            let ddqr = [
                a.qd(0, 2, tt) - a.lambda[0] * de[0],
                a.qd(1, 2, tt) - a.lambda[1] * de[1],
            ];
            let (mm, cc, gg) = a.model(&p, &qq, &dd);
            let mq = la::mat_vec(&mm, &ddqr);
            let cq = la::mat_vec(&cc, &dqr);
            let td = a.tau_d(tt);
            (0..2).map(|i| mq[i] + cq[i] + gg[i] - td[i]).collect()
        };
        let o = match ip.step_robot(t, &q, &dq) {
            Ok(o) => o,
            Err(e) => {
                out.push(format!("evaluation failed at t = {t}, q = {q:?}: {e}"));
                break;
            }
        };
        if o.fault || o.u.len() != 2 || o.u.iter().chain(&o.sigma).any(|v| !v.is_finite()) {
            out.push(format!(
                "ψ(u) = {:?}, σ = {:?} (fault {}) at t = {t}, q = {q:?}",
                o.u, o.sigma, o.fault
            ));
            break;
        }
        let mine: Vec<f64> = (0..2)
            .map(|i| (dq[i] - a.qd(i, 1, t)) + a.lambda[i] * (q[i] - a.qd(i, 0, t)))
            .collect();
        if mine
            .iter()
            .zip(&o.sigma)
            .any(|(x, y)| (x - y).abs() > 1e-9 * (1.0 + x.abs()))
        {
            out.push(format!(
                "controller σ = {:?}, ė + Λe = {mine:?} at t = {t}",
                o.sigma
            ));
            break;
        }
        // (7.6)–(7.9): u = u_c + k·s + u_v, and the true τ* = M q̈_r + C q̇_r + g − τ_d (true p) is
        // within [|E| r̄]_i = k_i − ε_i of u_c = E r0 in the reaching phase (conventional law:
        // always)
        let reaching = !matches!(a.law, Law::GainShaped) || !o.sliding;
        if reaching && o.k.len() == 2 && o.uv.len() == 2 {
            let tau_now = tau_star(t, &[q[0], q[1], dq[0], dq[1]]);
            for (i, &tau) in tau_now.iter().enumerate() {
                let sw = match a.law {
                    Law::Sat(phi) => -(o.sigma[i] / phi).clamp(-1.0, 1.0),
                    _ => -o.sigma[i].signum(),
                };
                let uc = o.u[i] - o.k[i] * sw - o.uv[i];
                let slack = o.k[i] - a.eps[i];
                if slack > 1e-6 {
                    // (a joint without uncertain terms has slack 0 and only rounding to compare)
                    s.rbar_use = s.rbar_use.max((uc - tau).abs() / slack);
                }
                if (uc - tau).abs() > slack + 1e-9 * (1.0 + tau.abs() + o.k[i]) {
                    out.push(format!(
                        "rbar: |u_c − τ*|_{} = {} > [|E| r̄]_{} = k − ε = {slack} at t = {t}, q = {q:?}, q̇ = {dq:?}, true p = {p:?} (u_c = {uc}, τ* = {tau})",
                        i + 1,
                        (uc - tau).abs(),
                        i + 1
                    ));
                }
            }
            if !out.is_empty() {
                break;
            }
        }
        if k == 0 {
            sigma0 = la::norm(&o.sigma);
            bound = factor * sigma0 * (1.0 + 1e-6) + 3.0 * ts;
            t_end = (bound + 0.3).min(3.0);
            sign0 = [o.sigma[0].signum(), o.sigma[1].signum()];
        } else if t_r.is_none() {
            for i in 0..2 {
                crossed[i] |= o.sigma[i].signum() != sign0[i] || o.sigma[i] == 0.0;
            }
            let measured = match a.law {
                Law::GainShaped => ip
                    .reaching_time()
                    .or(if o.sliding { Some(t) } else { None }),
                Law::Sign => (crossed[0] && crossed[1]).then_some(t),
                Law::Sat(_) => None,
            };
            if let Some(tr) = measured {
                t_r = Some(tr);
                s.reached += 1;
                s.reach_use = s.reach_use.max(tr / bound);
            }
        }
        let u = [o.u[0], o.u[1]];
        let f = |tt: f64, q: &[f64; 2], dq: &[f64; 2]| -> [f64; 4] {
            let (m, c, g) = a.model(&p, q, dq);
            let cd = la::mat_vec(&c, dq);
            let td = a.tau_d(tt);
            let rhs = [u[0] + td[0] - cd[0] - g[0], u[1] + td[1] - cd[1] - g[1]];
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let acc = [
                (m[1][1] * rhs[0] - m[0][1] * rhs[1]) / det,
                (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det,
            ];
            [dq[0], dq[1], acc[0], acc[1]]
        };
        // for the band: V_k = ½σᵀMσ, and the sup of |σ̇_i|, of |τ*(t) − τ*(t_k)| and of λ(M)
        let (mk, _, _) = a.model(&p, &q, &dq);
        let sv = [mine[0], mine[1]];
        let mv = la::mat_vec(&mk, &sv);
        vs.push((t, 0.5 * (sv[0] * mv[0] + sv[1] * mv[1])));
        for (km, kv) in k_max.iter_mut().zip(&o.k) {
            *km = km.max(*kv);
        }
        let tau_k = tau_star(t, &[q[0], q[1], dq[0], dq[1]]);
        for j in 0..sub {
            let tj = t + j as f64 * h;
            let st = [q[0], q[1], dq[0], dq[1]];
            let ev = |tt: f64, x: &[f64; 4]| f(tt, &[x[0], x[1]], &[x[2], x[3]]);
            let ax = |x: &[f64; 4], c: f64, d: &[f64; 4]| {
                [
                    x[0] + c * d[0],
                    x[1] + c * d[1],
                    x[2] + c * d[2],
                    x[3] + c * d[3],
                ]
            };
            let k1 = ev(tj, &st);
            let k2 = ev(tj + 0.5 * h, &ax(&st, 0.5 * h, &k1));
            let k3 = ev(tj + 0.5 * h, &ax(&st, 0.5 * h, &k2));
            let k4 = ev(tj + h, &ax(&st, h, &k3));
            let n: Vec<f64> = (0..4)
                .map(|i| st[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
                .collect();
            for (tt, x, d) in [
                (tj, st, k1),
                (tj + 0.5 * h, ax(&st, 0.5 * h, &k1), k2),
                (tj + 0.5 * h, ax(&st, 0.5 * h, &k2), k3),
                (tj + h, ax(&st, h, &k3), k4),
            ] {
                for i in 0..2 {
                    let sd = d[2 + i] - a.qd(i, 2, tt) + a.lambda[i] * (x[2 + i] - a.qd(i, 1, tt));
                    d_max[i] = d_max[i].max(sd.abs());
                }
                let ts_now = tau_star(tt, &x);
                for i in 0..2 {
                    h_max = h_max.max((ts_now[i] - tau_k[i]).abs());
                }
                let ev_m = la::sym_eig(&a.model(&p, &[x[0], x[1]], &[0.0, 0.0]).0);
                lam = (lam.0.min(ev_m[0]), lam.1.max(ev_m[1]));
            }
            q = [n[0], n[1]];
            dq = [n[2], n[3]];
        }
        k += 1;
    }
    if out.is_empty() && a.law == Law::Sign {
        // {V ≤ V̄} is invariant: V̇ = σᵀ(τ − τ*) ≤ −(ε_min − H)‖σ‖₁ + 2T_s Σ K_i D_i (a joint
        // whose σ_i changed sign within the sample has |σ_i| ≤ T_s D_i), so V̇ ≤ 0 where
        // ‖σ‖₁ ≥ S = G/(ε_min − H), i.e. wherever V ≥ V̄ = ½λ_max S²
        let eps_min = a.eps[0].min(a.eps[1]);
        let (hh, dd) = (1.05 * h_max, [1.05 * d_max[0], 1.05 * d_max[1]]);
        if eps_min > hh {
            let g = 2.0 * ts * (k_max[0] * dd[0] + k_max[1] * dd[1]);
            let sb = g / (eps_min - hh);
            let vbar = 0.5 * lam.1 * sb * sb;
            if let Some(first) = vs.iter().position(|v| v.1 <= vbar) {
                s.banded += 1;
                let settled = vs[first].0 + 0.2;
                for &(_, v) in vs[first..].iter().filter(|v| v.0 >= settled) {
                    s.band_use = s.band_use.max(v / vbar);
                }
                if let Some((tt, v)) = leaves_level(&vs[first..], vbar) {
                    out.push(format!(
                        "band: V = ½σᵀMσ = {v:e} at t = {tt} above the invariant level V̄ = {vbar:e} entered at t = {} (‖σ‖ ≤ {:e}; ε_min = {eps_min}, hold H = {hh}, max|σ̇| = {dd:?}, K ≤ {k_max:?}, true p = {p:?})",
                        vs[first].0,
                        (2.0 * vbar / lam.0).sqrt()
                    ));
                }
            }
        }
    }
    if out.is_empty() && !matches!(a.law, Law::Sat(_)) {
        match t_r {
            Some(tr) if tr > bound => out.push(format!(
                "reaching_factor: t_r = {tr} > (7.19) bound {bound} (factor {factor}, ‖σ(0)‖ = {sigma0}, true p = {p:?})"
            )),
            None if bound < t_end - ts => out.push(format!(
                "reaching_factor: no phase switch by t = {t_end} although (7.19) bounds t_r by {bound} (factor {factor}, ‖σ(0)‖ = {sigma0}, true p = {p:?})"
            )),
            _ => {}
        }
    }
    out
}

/// The first (t, V) above the level (with rounding slack) in a run that entered it.
fn leaves_level(vs: &[(f64, f64)], vbar: f64) -> Option<(f64, f64)> {
    vs.iter()
        .copied()
        .find(|&(_, v)| v.is_nan() || v > vbar * (1.0 + 1e-6) + 1e-15)
}

/// Generate, compile and refute.
pub fn run(cases: usize, seed: u64) -> RobotStats {
    let started = std::time::Instant::now();
    let mut s = RobotStats::default();
    for k in 0..cases {
        let mut rng = Rng::new(seed ^ (0x7_0B07 + k as u64));
        let a = Arm::random(&mut rng);
        s.tried += 1;
        let src = a.source();
        let compiled = compile_str(&src, CodegenOptions::default());
        let report = match &compiled {
            Ok(x) => {
                s.compiled += 1;
                s.disturbed += usize::from(a.dist.iter().any(Option::is_some));
                x.design.report.clone()
            }
            Err(e) => {
                if super::verbose() {
                    eprintln!("soundness robot: does not compile: {e}\n{src}");
                }
                match partial_report(&src) {
                    Some(r) => r,
                    None => continue,
                }
            }
        };
        s.designed += 1;
        let interp = compiled
            .as_ref()
            .ok()
            .and_then(|x| Interpreter::new(x).ok());
        let mut found = refute_checks(&a, &report, interp.as_ref(), &mut rng, &mut s);
        if let Ok(x) = &compiled {
            for _ in 0..2 {
                found.extend(simulate(&a, x, &report, None, &mut rng, &mut s));
            }
        }
        if !found.is_empty() {
            s.failures.push(format!(
                "soundness robot case {k} (seed {seed:#x}):\n  {}\nreport:\n{}description:\n{src}",
                found.join("\n  "),
                report.table()
            ));
        }
    }
    s.seconds = started.elapsed().as_secs_f64();
    s
}

#[test]
fn robot_designs_hold_what_they_certify() {
    let cases = super::env_usize("SMC_SOUNDNESS_ROBOT_CASES").unwrap_or(4);
    run(cases, 0x5EED_0007).print_and_assert();
}

/// The refuters catch what they must: a box whose I2 reaches below the boundary has a singular
/// M at a sample, a too small r̄ is beaten, and the monomial reader reads the report's forms.
#[test]
fn the_robot_refuters_catch_wrong_claims() {
    let v = |n: &str| match n {
        "m2" => Some(2.0),
        "lc2" => Some(0.5),
        "I2" => Some(0.1),
        _ => None,
    };
    assert_eq!(eval_monomials("I2 + m2*lc2^2", &v), Some(0.6));
    assert_eq!(eval_monomials("2*m2*lc2 - I2", &v), Some(1.9));
    assert_eq!(eval_monomials("sin(m2)", &v), None);
    // a V that leaves its invariant level is refuted, one that stays is not
    let vs = [(0.0, 0.5), (0.1, 0.9), (0.2, 1.2), (0.3, 0.4)];
    assert_eq!(leaves_level(&vs, 1.0), Some((0.2, 1.2)));
    assert_eq!(leaves_level(&vs[..2], 1.0), None);
    let mut rng = Rng::new(3);
    let mut a = Arm::random(&mut rng);
    a.planar = false;
    let i2 = a.params.iter_mut().find(|q| q.name == "I2").expect("I2");
    // far below any boundary: b = I2 + m2 lc2² < 0 at the lower vertex
    i2.lo = -10.0;
    i2.text = format!("I2 = {} in [-10, {}]", num(i2.nominal), num(i2.hi));
    let (lmin, _, _) = mass_extremes(&a, &mut rng, 4000);
    assert!(lmin < 0.0, "{lmin}");
    let src = a.source();
    let r = partial_report(&src).expect("a report");
    let posdef = r
        .checks
        .iter()
        .find(|c| c.id == "robot.M.posdef")
        .expect("the check");
    assert!(!posdef.pass, "{posdef:?}");
    // a report whose r̄ is 10 × too small is refuted
    let mut a = Arm::random(&mut Rng::new(5));
    for p in &mut a.params {
        if p.name == "m2" {
            p.lo = p.nominal * 0.5;
            p.hi = p.nominal * 1.5;
            p.text = format!("m2 = {} +- 50 %", num(p.nominal));
        }
    }
    let mut r = compile_str(&a.source(), CodegenOptions::default())
        .expect("compiles")
        .design
        .report;
    for d in &mut r.derived {
        if d.name.starts_with("rbar_") {
            d.value *= 0.1;
        }
    }
    let mut s = RobotStats::default();
    let found = refute_checks(&a, &r, None, &mut rng, &mut s);
    assert!(found.iter().any(|f| f.starts_with("rbar_")), "{found:?}");
    // a true m2 three times its upper end breaks |u_c − τ*| ≤ [|E| r̄] in closed loop
    let c = compile_str(&a.source(), CodegenOptions::default()).expect("compiles");
    let mut truth = a.nominal();
    truth[1] = a.params[1].hi * 3.0;
    let found = simulate(&a, &c, &c.design.report, Some(&truth), &mut rng, &mut s);
    assert!(found.iter().any(|f| f.starts_with("rbar:")), "{found:?}");
}

//! `integral` designs (thesis ch. 4, ISMC (4.1)–(4.15)) refuted on what they certify: random
//! plants ė = Ae + c·sin(e1)·e_n + B[(1 + δ)u + η_m] + E(e)w with n = 2..3 states, 1 or 2
//! inputs (B constant, 2 columns for two inputs), matched η_m, a scalar input uncertainty δ (or,
//! one input, the list form ΔB(e, d) = c·cos(e2)·d with max β_b = |c|β_d placed at 1 − 0.5,
//! 1 − 0.2, 1 − 10⁻³ and 1 + 10⁻⁶; `assumption4.1.beta_b` is then attacked by sampling β_b(e)) and
//! 1–2 unmatched w with a constant or state-dependent E(e), sometimes a time-varying entry
//! A_ij + a1·sin(ωt) (f = F(e, t)e over t ∈ [0, ∞)) or a state-dependent B(e) = B·(1 + b·sin e1)
//! (one input: the Loewner bound of the design), symmetric domain boxes; ρ placed at the smallest
//! ρ the design's own bisection certifies (the `rho` error's number, or, where the error gives
//! none, a bisection on the compiler's verdict): 10⁻³ below, just above, 1 % and 30 % above.
//!
//! For every PASS:
//! - `eq4.15`: ½(PF + FᵀP) − P(BBᵀ/r − N(e)N(e)ᵀ/(4ρ²))P + γ3·I ≺ 0 with the reported P at
//!   dense samples of the domain, F = the secant matrix F(e) (f = F(e)e) and the Jacobian ∂f/∂e
//!   (both lie in the hull the design certified) and N(e) = (I − B(HB)⁻¹H)E(e) itself — not the
//!   bound W̄; also `sigma_max_N_bound` ≥ the sampled σ_max(N(e)).
//! - `p.positive_definite`: λ_min of the reported P; `hb.invertible`: σ_min(HB) > 0 and ≥ the
//!   reported `hb_min`; `assumption4.1.beta_b`: β_b < 1; `remark4.4.f_zero`: f(0) = 0.
//! - Closed loop (compiled designs): the interpreted controller at T_s with zero-order hold, the
//!   plant by RK4 sub-steps, from random e(0) in the domain, with admissible disturbances
//!   (adversarial: each η_k, w_l at its bound with the sign that pushes σ outward; or random
//!   sinusoids) and δ constant or oscillating in [−β_b, β_b]. The controller's σ must equal
//!   He − He(0) − T_s Σ H(f + Bκ) with κ = −(1/r)BᵀPe from the reported P, its κ that κ, its β at
//!   least (β_b‖κ‖ + ‖β_m‖ + ‖(HB)⁻¹H‖·‖E(e)‖_F‖w̄‖ + α)/(1 − β_b), and σ (0 at t = 0: no
//!   reaching phase) must stay in the sampled-data band this implies: with Δ_k the largest
//!   one-sample change, Δ_k ≤ T_s‖HB‖(2β_k − α) + h_k (h_k: the drift's change within the sample
//!   plus the growth of ‖E‖_F, measured on the sub-steps), ‖σ‖ cannot grow while ‖σ‖ ≥
//!   max(φ, Δ_k²/(2(T_s α σ_min(HB) − h_k))), so ‖σ_k‖ ≤ max_j [max(φ, R0_j) + Δ_j] for good.
//!   (A run with T_s α σ_min(HB) ≤ h_k is counted as hold-dominated, not judged.)

use super::generator::num;
use super::linalg::{self as la, Mat};
use super::{Entry, Rng};
use smc_dsl::interp::Interpreter;
use smc_dsl::{compile_str, partial_report, CodegenOptions, Compiled, DesignReport};

fn round2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// A random ISMC design.
#[derive(Clone, Debug)]
pub struct IntCase {
    n: usize,
    m: usize,
    a: Mat,
    /// + c·sin(x1) in row `.0`.
    nl: Option<(usize, f64)>,
    /// A_ij(t) = A_ij + a1·sin(ω t) for (i, j, a1, ω).
    tvar: Option<(usize, usize, f64, f64)>,
    b: Mat,
    /// B(e) = B·(1 + bv·sin(e1)) (one input).
    bvar: Option<f64>,
    /// n × l.
    e: Vec<Vec<Entry>>,
    wbar: Vec<f64>,
    beta_m: Vec<f64>,
    /// The bound of the input uncertainty: of δ (ΔB = δ·I), or of d in the list form.
    beta_b: f64,
    /// The list form `input_uncertainty: [d]` with ΔB(e, d) = c·cos(e2)·d (one input, B
    /// constant): β_b(e) = |c cos e2|·β_d.
    dlist: Option<f64>,
    h: Mat,
    r: f64,
    alpha: f64,
    gamma3: Option<f64>,
    phi: Option<f64>,
    dom: f64,
    ts: f64,
}

impl IntCase {
    fn random(rng: &mut Rng) -> IntCase {
        let n = 2 + rng.below(2);
        let m = if n == 3 && rng.below(2) == 0 { 2 } else { 1 };
        let mut a = la::zeros(n, n);
        for (i, row) in a.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = if j == i + 1 {
                    round2(rng.range(0.5, 1.5))
                } else if i + m >= n || rng.below(3) == 0 {
                    round2(rng.range(-3.0, 1.0))
                } else {
                    0.0
                };
            }
        }
        let mut b = la::zeros(n, m);
        if m == 1 {
            b[n - 1][0] = round2(rng.range(0.5, 3.0));
            if n == 3 && rng.below(2) == 0 {
                b[1][0] = round2(rng.range(-1.0, 1.0));
            }
        } else {
            b[1][0] = round2(rng.range(0.5, 2.0));
            b[2][0] = round2(rng.range(-1.0, 1.0));
            b[2][1] = round2(rng.range(0.5, 2.0));
        }
        // H with HB well away from singular
        let h = loop {
            let mut h = la::zeros(m, n);
            for row in h.iter_mut() {
                for v in row.iter_mut() {
                    *v = if rng.below(4) == 0 {
                        0.0
                    } else {
                        round2(rng.range(0.3, 3.0))
                    };
                }
            }
            let (_, smin) = la::singular_extremes(&la::mul(&h, &b));
            if smin > 0.3 {
                break h;
            }
        };
        let l = 1 + rng.below(2);
        let mut e = vec![
            vec![
                Entry {
                    c: 0.0,
                    a: 0.0,
                    f: 0
                };
                l
            ];
            n
        ];
        for col in 0..l {
            let forced = rng.below(n);
            for (i, row) in e.iter_mut().enumerate() {
                if i == forced || rng.below(2) == 0 {
                    row[col] = Entry {
                        c: {
                            let v = round2(rng.range(-1.0, 1.0));
                            if v.abs() < 0.05 {
                                0.05
                            } else {
                                v
                            }
                        },
                        a: round2(rng.range(0.05, 0.5)),
                        f: rng.below(3),
                    };
                }
            }
        }
        let mut c = IntCase {
            n,
            m,
            a,
            nl: (rng.below(2) == 0).then(|| (n - 1, round2(rng.range(-1.0, 1.0)))),
            tvar: (rng.below(3) == 0).then(|| {
                (
                    n - 1,
                    rng.below(n),
                    round2(rng.range(0.2, 1.5)),
                    round2(rng.range(0.5, 3.0)),
                )
            }),
            b,
            bvar: (m == 1 && rng.below(3) == 0).then(|| round2(rng.range(0.05, 0.3))),
            e,
            wbar: (0..l).map(|_| round2(rng.range(0.05, 0.5))).collect(),
            beta_m: (0..m).map(|_| round2(rng.range(0.2, 2.0))).collect(),
            beta_b: [0.05, 0.2, 0.4][rng.below(3)],
            dlist: None,
            h,
            r: [0.1, 0.5, 1.0][rng.below(3)],
            alpha: [0.2, 0.5, 1.0][rng.below(3)],
            gamma3: [None, Some(0.5), Some(2.0)][rng.below(3)],
            phi: [None, None, Some(0.01), Some(0.05)][rng.below(4)],
            dom: [1.0, 2.0, 3.0][rng.below(3)],
            ts: [1e-3, 2e-3][rng.below(2)],
        };
        if m == 1 && c.bvar.is_none() && rng.below(3) == 0 {
            // ΔB(e, d) = cc·cos(e2)·d with max β_b = |cc|·β_d placed at Assumption 4.1's 1
            let cc = round2(rng.range(0.2, 1.0)) * if rng.below(2) == 0 { 1.0 } else { -1.0 };
            let d = [-0.5, -0.2, -1e-3, 1e-6][rng.below(4)];
            c.dlist = Some(cc);
            c.beta_b = (1.0 + d) / cc.abs();
        }
        c
    }

    /// β_b(e) ≥ ‖ΔB(e)‖.
    fn beta_b_at(&self, x: &[f64]) -> f64 {
        match self.dlist {
            Some(cc) => (cc * x[1].cos()).abs() * self.beta_b,
            None => self.beta_b,
        }
    }

    /// ΔB(e) at the uncertainty value v (|v| ≤ β_b).
    fn delta_b_at(&self, x: &[f64], v: f64) -> f64 {
        match self.dlist {
            Some(cc) => cc * x[1].cos() * v,
            None => v,
        }
    }

    fn q(&self) -> f64 {
        self.gamma3.unwrap_or(1.0)
    }

    fn eta(&self, k: usize) -> String {
        if self.m == 1 {
            "eta".into()
        } else {
            format!("eta{}", k + 1)
        }
    }

    fn u(&self, k: usize) -> String {
        if self.m == 1 {
            "u".into()
        } else {
            format!("u{}", k + 1)
        }
    }

    fn source(&self, rho: f64) -> String {
        let n = self.n;
        let mut rows = Vec::new();
        for i in 0..n {
            let mut t: Vec<String> = Vec::new();
            for j in 0..n {
                match self.tvar {
                    Some((ti, tj, a1, w)) if (ti, tj) == (i, j) => t.push(format!(
                        "({} + {}*sin({}*t))*x{}",
                        num(self.a[i][j]),
                        num(a1),
                        num(w),
                        j + 1
                    )),
                    _ if self.a[i][j] != 0.0 => t.push(format!("{}*x{}", num(self.a[i][j]), j + 1)),
                    _ => {}
                }
            }
            if let Some((row, c)) = self.nl {
                if row == i {
                    t.push(format!("{}*sin(x1)", num(c)));
                }
            }
            for k in 0..self.m {
                if self.b[i][k] != 0.0 {
                    let gain = match self.bvar {
                        Some(bv) => format!("{}*(1 + {}*sin(x1))", num(self.b[i][k]), num(bv)),
                        None => num(self.b[i][k]),
                    };
                    let one_plus = match self.dlist {
                        Some(cc) => format!("(1 + {}*cos(x2)*d)", num(cc)),
                        None => "(1 + db)".into(),
                    };
                    t.push(format!(
                        "{gain}*({one_plus}*{} + {})",
                        self.u(k),
                        self.eta(k)
                    ));
                }
            }
            for (l, en) in self.e[i].iter().enumerate() {
                if en.c != 0.0 {
                    t.push(format!("{}*w{}", en.text(["x1", "x2"]), l + 1));
                }
            }
            if t.is_empty() {
                t.push("0".into());
            }
            rows.push(format!("dot(x{}) = {}", i + 1, t.join(" + ")));
        }
        let states: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
        let inputs = if self.m == 1 {
            "input: u".to_string()
        } else {
            "inputs: [u1, u2]".to_string()
        };
        let mut unc = vec![format!(
            "|{}| <= {}",
            if self.dlist.is_some() { "d" } else { "db" },
            num(self.beta_b)
        )];
        for k in 0..self.m {
            unc.push(format!("|{}| <= {}", self.eta(k), num(self.beta_m[k])));
        }
        for (l, w) in self.wbar.iter().enumerate() {
            unc.push(format!("|w{}| <= {}", l + 1, num(*w)));
        }
        let dom: Vec<String> = (1..=n)
            .map(|i| format!("x{i} in [{}, {}]", num(-self.dom), num(self.dom)))
            .collect();
        let row = |r: &[f64]| {
            format!(
                "[{}]",
                r.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", ")
            )
        };
        let h = if self.m == 1 {
            row(&self.h[0])
        } else {
            format!(
                "[{}]",
                self.h.iter().map(|r| row(r)).collect::<Vec<_>>().join(", ")
            )
        };
        let matched = if self.m == 1 {
            "eta".to_string()
        } else {
            "[eta1, eta2]".to_string()
        };
        let mut opts = format!(
            "H: {h}, r: {}, rho: {}, alpha: {}, matched: {matched}, input_uncertainty: {}",
            num(self.r),
            num(rho),
            num(self.alpha),
            if self.dlist.is_some() { "[d]" } else { "db" }
        );
        if let Some(g) = self.gamma3 {
            opts.push_str(&format!(", gamma3: {}", num(g)));
        }
        if let Some(p) = self.phi {
            opts.push_str(&format!(", boundary_layer: {}", num(p)));
        }
        format!(
            "name: Isound, scalar: f64, sample_time: {},\nstates: [{}], {inputs},\nplant: {{ {} }},\nuncertainty: {{ {} }},\ndomain: {{ {} }},\nscheme: integral {{ {opts} }},\n",
            num(self.ts),
            states.join(", "),
            rows.join(",\n         "),
            unc.join(", "),
            dom.join(", ")
        )
    }

    fn a_at(&self, t: f64) -> Mat {
        let mut a = self.a.clone();
        if let Some((i, j, a1, w)) = self.tvar {
            a[i][j] += a1 * (w * t).sin();
        }
        a
    }

    /// f(e, t) = A(t)e + c·sin(e1)·e_row.
    fn f(&self, x: &[f64], t: f64) -> Vec<f64> {
        let mut out = la::mat_vec(&self.a_at(t), x);
        if let Some((row, c)) = self.nl {
            out[row] += c * x[0].sin();
        }
        out
    }

    /// The secant matrix F(e, t) (f = F(e, t)e) and the Jacobian ∂f/∂e at (e, t).
    fn f_matrices(&self, x: &[f64], t: f64) -> (Mat, Mat) {
        let (mut sec, mut jac) = (self.a_at(t), self.a_at(t));
        if let Some((row, c)) = self.nl {
            let sinc = if x[0] == 0.0 { 1.0 } else { x[0].sin() / x[0] };
            sec[row][0] += c * sinc;
            jac[row][0] += c * x[0].cos();
        }
        (sec, jac)
    }

    fn e_at(&self, x: &[f64]) -> Mat {
        self.e
            .iter()
            .map(|row| row.iter().map(|en| en.at(x[0], x[1])).collect())
            .collect()
    }

    fn b_at(&self, x: &[f64]) -> Mat {
        match self.bvar {
            Some(bv) => la::scale(&self.b, 1.0 + bv * x[0].sin()),
            None => self.b.clone(),
        }
    }

    fn hb(&self, x: &[f64]) -> Mat {
        la::mul(&self.h, &self.b_at(x))
    }

    /// N(e) = (I − B(e)(HB(e))⁻¹H)E(e).
    fn n_at(&self, x: &[f64]) -> Mat {
        let inv = la::inv(&self.hb(x)).unwrap_or_else(|| la::zeros(self.m, self.m));
        let mm = la::add(
            &la::eye(self.n),
            &la::mul(&la::mul(&self.b_at(x), &inv), &self.h),
            -1.0,
        );
        la::mul(&mm, &self.e_at(x))
    }

    /// λ_max of the (4.15) residual at F for P, with N(e)N(e)ᵀ at e.
    fn residual(&self, p: &Mat, f: &Mat, x: &[f64], r: f64, rho: f64) -> f64 {
        let nm = self.n_at(x);
        let w = la::mul(&nm, &la::t(&nm));
        let bx = self.b_at(x);
        let bb = la::mul(&bx, &la::t(&bx));
        let mid = la::add(&la::scale(&bb, 1.0 / r), &w, -1.0 / (4.0 * rho * rho));
        let pf = la::mul(p, f);
        let sym = la::scale(&la::add(&pf, &la::t(&pf), 1.0), 0.5);
        let res = la::add(
            &la::add(&sym, &la::mul(&la::mul(p, &mid), p), -1.0),
            &la::eye(self.n),
            self.q(),
        );
        la::lambda_max(&res)
    }

    /// A random time of [0, ∞) (the design's range without a `t` box): sin(ωt) anywhere.
    fn random_t(&self, rng: &mut Rng) -> f64 {
        match self.tvar {
            Some((_, _, _, w)) => match rng.below(4) {
                0 => std::f64::consts::FRAC_PI_2 / w,
                1 => 3.0 * std::f64::consts::FRAC_PI_2 / w,
                _ => rng.range(0.0, 1e4),
            },
            None => 0.0,
        }
    }

    fn random_x(&self, rng: &mut Rng, k: usize) -> Vec<f64> {
        let d = self.dom;
        (0..self.n)
            .map(|i| {
                if k < 1 << self.n {
                    // the corners first
                    if k >> i & 1 == 1 {
                        d
                    } else {
                        -d
                    }
                } else {
                    match rng.below(8) {
                        0 => -d,
                        1 => d,
                        2 => 0.0,
                        _ => rng.range(-d, d),
                    }
                }
            })
            .collect()
    }
}

fn derived(r: &DesignReport, name: &str) -> Option<f64> {
    r.derived.iter().find(|d| d.name == name).map(|d| d.value)
}

fn reported_p(r: &DesignReport, n: usize) -> Option<Mat> {
    let mut p = la::zeros(n, n);
    for (i, row) in p.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = derived(r, &format!("P[{}][{}]", i + 1, j + 1))?;
        }
    }
    Some(p)
}

/// The smallest ρ the design's bisection certifies, read from the `rho` error.
fn rho_min_of(err: &str) -> Option<f64> {
    let at = err.find("certifies for r = ")?;
    let rest = &err[at..];
    let is = rest.find(" is ")?;
    let tail = &rest[is + 4..];
    let end = tail
        .find(|ch: char| !(ch.is_ascii_digit() || ch == '.' || ch == 'e' || ch == '-'))
        .unwrap_or(tail.len());
    tail[..end].trim_end_matches('.').parse().ok()
}

/// The smallest ρ that compiles, by bisection on the compiler's verdict (for the errors that
/// give no number, e.g. B(e) with no θ certified): ρ = 0.01 fails, then 1, 4, 16, 64 until one
/// compiles, then 8 halvings of the log-interval (to ~2 % of ρ).
fn bisect_rho(c: &IntCase) -> Option<f64> {
    let ok = |rho: f64| compile_str(&c.source(rho), CodegenOptions::default()).is_ok();
    let (mut lo, mut hi) = (0.01f64, None);
    for r in [1.0, 4.0, 16.0, 64.0] {
        if ok(r) {
            hi = Some(r);
            break;
        }
        lo = r;
    }
    let mut hi = hi?;
    for _ in 0..8 {
        let mid = (lo * hi).sqrt();
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// What a run of `cases` designs did.
#[derive(Debug, Default)]
pub struct IntStats {
    pub tried: usize,
    pub designed: usize,
    pub compiled: usize,
    pub pass_checks: usize,
    pub attacked: usize,
    pub untested: Vec<String>,
    pub runs: usize,
    pub left_domain: usize,
    pub hold_dominated: usize,
    /// Largest ‖σ‖/band seen over the judged runs (tightness of the band).
    pub band_use: f64,
    pub failures: Vec<String>,
    pub seconds: f64,
    /// Compiled designs with two inputs, B(e), a time-varying F, the list-form ΔB(e).
    pub shapes: [usize; 4],
}

impl IntStats {
    pub fn print_and_assert(&self) {
        println!(
            "soundness integral: {} designs tried, {} designed, {} compiled; {} checks PASS, {} attacked, {} refuted; {} closed-loop runs ({} left the domain, {} hold-dominated), max ‖σ‖/band {:.3}; {:.1} s",
            self.tried,
            self.designed,
            self.compiled,
            self.pass_checks,
            self.attacked,
            self.failures.len(),
            self.runs,
            self.left_domain,
            self.hold_dominated,
            self.band_use,
            self.seconds
        );
        println!(
            "soundness integral:   compiled: {} with two inputs, {} with B(e), {} with F(e, t), {} with ΔB(e, d)",
            self.shapes[0], self.shapes[1], self.shapes[2], self.shapes[3]
        );
        println!(
            "soundness integral:   PASS ids without a refuter here: {}",
            self.untested.join(", ")
        );
        assert!(
            self.compiled > 0 && self.attacked > 0,
            "no integral design compiled: the generator is broken"
        );
        assert!(
            self.failures.is_empty(),
            "{} refuted:\n{}",
            self.failures.len(),
            self.failures.join("\n\n")
        );
    }
}

/// Refute the PASS checks of `report` by sampling; the refutations in words.
fn refute_checks(
    c: &IntCase,
    report: &DesignReport,
    interp: Option<&Interpreter>,
    rho: f64,
    rng: &mut Rng,
    s: &mut IntStats,
) -> Vec<String> {
    let mut out = Vec::new();
    let p = reported_p(report, c.n);
    // σ_min(HB(e)) over dense samples of the domain (exact for a constant B)
    let smin = (0..2000)
        .map(|k| la::singular_extremes(&c.hb(&c.random_x(rng, k))).1)
        .fold(f64::INFINITY, f64::min);
    for ch in report.checks.iter().filter(|ch| ch.pass) {
        s.pass_checks += 1;
        match ch.id.as_str() {
            "eq4.15" => {
                s.attacked += 1;
                let Some(p) = &p else {
                    out.push("eq4.15 PASS but no P[i][j] in the report".into());
                    continue;
                };
                let scale = la::frobenius(p).powi(2).max(1.0) * 1e-9;
                let (mut worst, mut at) = (f64::NEG_INFINITY, Vec::new());
                let mut n_max = 0.0f64;
                for k in 0..1500 {
                    let x = c.random_x(rng, k);
                    let t = c.random_t(rng);
                    let (sec, jac) = c.f_matrices(&x, t);
                    for fm in [&sec, &jac] {
                        let l = c.residual(p, fm, &x, c.r, rho);
                        if l.is_nan() || l > worst {
                            worst = l;
                            at = x.clone();
                        }
                    }
                    n_max = n_max.max(la::singular_extremes(&c.n_at(&x)).0);
                }
                if worst.is_nan() || worst > scale {
                    out.push(format!(
                        "eq4.15 refuted: λ_max of (4.15) with N(e)N(e)ᵀ = {worst:.3e} at e = {at:?} (ρ = {rho}, P = {p:?})"
                    ));
                }
                if let Some(bound) = derived(report, "sigma_max_N_bound") {
                    if n_max > bound * (1.0 + 1e-9) + 1e-12 {
                        out.push(format!(
                            "eq4.15 refuted: sigma_max_N_bound = {bound} but σ_max(N(e)) = {n_max} at a sample"
                        ));
                    }
                }
            }
            "p.positive_definite" => {
                s.attacked += 1;
                match &p {
                    Some(p) if la::lambda_min(p) > 0.0 => {}
                    _ => out.push(format!("p.positive_definite refuted: P = {p:?}")),
                }
            }
            "hb.invertible" => {
                s.attacked += 1;
                let hb_min = derived(report, "hb_min").unwrap_or(f64::NAN);
                if smin <= 0.0 || hb_min.is_nan() || hb_min > smin * (1.0 + 1e-9) {
                    out.push(format!(
                        "hb.invertible refuted: σ_min(HB) = {smin}, reported hb_min = {hb_min}"
                    ));
                }
            }
            "assumption4.1.beta_b" => {
                s.attacked += 1;
                let (worst, at) = (0..2000)
                    .map(|k| {
                        let x = c.random_x(rng, k);
                        (c.beta_b_at(&x), x)
                    })
                    .fold((0.0, Vec::new()), |a, b| if b.0 > a.0 { b } else { a });
                if worst >= 1.0 || worst.is_nan() {
                    out.push(format!(
                        "assumption4.1.beta_b refuted: β_b(e) = {worst} at e = {at:?}"
                    ));
                }
            }
            "program.defined" if interp.is_some() => {
                // the claim covers every register value; fresh controllers are a subset of it
                s.attacked += 1;
                let ip = interp.expect("an interpreter");
                for k in 0..200 {
                    let x = c.random_x(rng, k + 64);
                    let t = rng.range(0.0, 100.0);
                    match ip.control_vec(t, &x) {
                        Ok(o) if !o.fault && o.u.iter().all(|u| u.is_finite()) => {}
                        other => {
                            out.push(format!(
                                "program.defined refuted: u at t = {t}, e = {x:?}: {other:?}"
                            ));
                            break;
                        }
                    }
                }
            }
            "remark4.4.f_zero" => {
                s.attacked += 1;
                if (0..100).any(|_| {
                    let t = c.random_t(rng);
                    c.f(&vec![0.0; c.n], t).iter().any(|v| *v != 0.0)
                }) {
                    out.push("remark4.4.f_zero refuted: f(0) ≠ 0".into());
                }
            }
            id => {
                if !s.untested.iter().any(|u| u == id) {
                    s.untested.push(id.to_string());
                }
            }
        }
    }
    out
}

/// One closed-loop run; refutations in words.
fn simulate(
    c: &IntCase,
    compiled: &Compiled,
    p: &Mat,
    rng: &mut Rng,
    t_end: f64,
    s: &mut IntStats,
) -> Vec<String> {
    let mut out = Vec::new();
    let Ok(mut ip) = Interpreter::new(compiled) else {
        return vec!["no interpreter for a compiled integral design".into()];
    };
    s.runs += 1;
    let (n, m) = (c.n, c.m);
    let wnorm = la::norm(&c.wbar);
    let bm_norm = la::norm(&c.beta_m);
    let phi = c.phi.unwrap_or(0.0);
    let ts = c.ts;
    let sub = 4;
    let hstep = ts / sub as f64;
    let d = c.dom;
    let near = rng.below(2) == 0;
    let mut x: Vec<f64> = (0..n)
        .map(|_| {
            if near {
                rng.range(-0.1, 0.1) * d
            } else {
                rng.range(-0.9, 0.9) * d
            }
        })
        .collect();
    let x0 = x.clone();
    let adversarial = rng.below(2) == 0;
    let db_const = rng.below(2) == 0;
    let db_v = rng.range(-1.0, 1.0) * c.beta_b;
    let waves: Vec<(f64, f64)> = (0..m + c.wbar.len() + 1)
        .map(|_| (rng.range(0.5, 30.0), rng.range(0.0, 6.3)))
        .collect();
    let hx = |x: &[f64]| la::mat_vec(&c.h, x);
    let mut z = vec![0.0; m];
    let (mut band, mut held) = (0.0f64, false);
    let steps = (t_end / ts).round() as usize;
    for k in 0..steps {
        let t = k as f64 * ts;
        if x.iter().any(|v| v.abs() > d) {
            s.left_domain += 1;
            break;
        }
        let o = match ip.step_fields(t, &x) {
            Ok(o) => o,
            Err(e) => {
                out.push(format!("evaluation failed at t = {t}, e = {x:?}: {e}"));
                break;
            }
        };
        let u = o.reals("u");
        let sigma = o.reals("sigma");
        let uc = o.reals("u_c");
        let beta = o.reals("beta").first().copied().unwrap_or(f64::NAN);
        if o.fault || u.len() != m || u.iter().any(|v| !v.is_finite()) || !beta.is_finite() {
            out.push(format!(
                "u = {u:?}, β = {beta} (fault {}) at t = {t}, e = {x:?} in the domain",
                o.fault
            ));
            break;
        }
        // HB(e_k) and ‖(HB)⁻¹H‖ at the sample
        let b_k = c.b_at(&x);
        let hb = la::mul(&c.h, &b_k);
        let (hb_norm, smin) = la::singular_extremes(&hb);
        let hb_inv = la::inv(&hb).unwrap_or_else(|| la::zeros(m, m));
        let g = la::singular_extremes(&la::mul(&hb_inv, &c.h)).0;
        // σ and κ from the description and the reported P
        let kappa: Vec<f64> = la::mat_vec(&la::t(&b_k), &la::mat_vec(p, &x))
            .iter()
            .map(|v| -v / c.r)
            .collect();
        let hxv = hx(&x);
        let h0 = hx(&x0);
        let mine: Vec<f64> = (0..m).map(|i| hxv[i] - h0[i] - z[i]).collect();
        let sc = 1.0 + la::norm(&hxv) + la::norm(&z);
        if sigma.len() != m
            || mine
                .iter()
                .zip(&sigma)
                .any(|(a, b)| (a - b).abs() > 1e-8 * sc)
        {
            out.push(format!(
                "controller σ = {sigma:?}, He − He(0) − ∫H(f + Bκ) = {mine:?} at t = {t}, e = {x:?}"
            ));
            break;
        }
        let ks = 1.0 + la::norm(&kappa);
        if uc.len() != m
            || uc
                .iter()
                .zip(&kappa)
                .any(|(a, b)| (a - b).abs() > 1e-8 * ks)
        {
            out.push(format!(
                "controller κ = {uc:?}, −(1/r)BᵀPe with the reported P = {kappa:?} at t = {t}, e = {x:?}"
            ));
            break;
        }
        let sn = la::norm(&sigma);
        if k > 0 && sn > band * (1.0 + 1e-6) + 1e-12 && !held {
            out.push(format!(
                "‖σ({t})‖ = {sn:e} above the sampled-data band {band:e} of (4.5) (σ(0) = 0, β = {beta}, σ_min(HB) = {smin}, {} disturbance, δ {})",
                if adversarial { "adversarial" } else { "sinusoidal" },
                if db_const { format!("= {db_v}") } else { "oscillating".into() }
            ));
            break;
        }
        let e_k = c.e_at(&x);
        let ef_k = la::frobenius(&e_k);
        let bb_k = c.beta_b_at(&x);
        let need = (bb_k * la::norm(&kappa) + bm_norm + g * ef_k * wnorm + c.alpha) / (1.0 - bb_k);
        if beta < need * (1.0 - 1e-9) - 1e-12 {
            out.push(format!(
                "controller β = {beta} below (β_b‖κ‖ + ‖β_m‖ + ‖(HB)⁻¹H‖‖E‖_F‖w̄‖ + α)/(1 − β_b) = {need} at t = {t}, e = {x:?}"
            ));
            break;
        }
        // the adversary pushes σ outward: η along (HB)ᵀσ, w along (HE)ᵀσ, componentwise
        let hbs = la::mat_vec(&la::t(&hb), &sigma);
        let hes = la::mat_vec(&la::t(&la::mul(&c.h, &e_k)), &sigma);
        let f0 = c.f(&x, t);
        let hf0 = hx(&f0);
        let act_bound = (1.0 + c.beta_b_at(&x).max(c.beta_b)) * la::norm(&u) + bm_norm;
        let dist = |tt: f64, xx: &[f64]| -> (f64, Vec<f64>, Vec<f64>) {
            let dbv = if db_const {
                db_v
            } else {
                c.beta_b * (waves[0].0 * tt + waves[0].1).sin()
            };
            let eta: Vec<f64> = (0..m)
                .map(|i| {
                    if adversarial {
                        c.beta_m[i] * hbs[i].signum()
                    } else {
                        c.beta_m[i] * (waves[1 + i].0 * tt + waves[1 + i].1).sin()
                    }
                })
                .collect();
            let w: Vec<f64> = (0..c.wbar.len())
                .map(|l| {
                    if adversarial {
                        c.wbar[l] * hes[l].signum()
                    } else {
                        let (om, ph) = waves[1 + m + l];
                        c.wbar[l] * (om * tt + ph + xx[0]).sin()
                    }
                })
                .collect();
            (dbv, eta, w)
        };
        let plant = |tt: f64, xx: &[f64]| -> Vec<f64> {
            let (dbv, eta, w) = dist(tt, xx);
            let mut dx = c.f(xx, tt);
            let dbx = c.delta_b_at(xx, dbv);
            let act: Vec<f64> = (0..m).map(|i| (1.0 + dbx) * u[i] + eta[i]).collect();
            let bu = la::mat_vec(&c.b_at(xx), &act);
            let ew = la::mat_vec(&c.e_at(xx), &w);
            for i in 0..n {
                dx[i] += bu[i] + ew[i];
            }
            dx
        };
        let (mut hold, mut e_grow, mut bb_grow) = (0.0f64, 0.0f64, 0.0f64);
        for j in 0..sub {
            let tj = t + j as f64 * hstep;
            let k1 = plant(tj, &x);
            let x2: Vec<f64> = x
                .iter()
                .zip(&k1)
                .map(|(a, b)| a + 0.5 * hstep * b)
                .collect();
            let k2 = plant(tj + 0.5 * hstep, &x2);
            let x3: Vec<f64> = x
                .iter()
                .zip(&k2)
                .map(|(a, b)| a + 0.5 * hstep * b)
                .collect();
            let k3 = plant(tj + 0.5 * hstep, &x3);
            let x4: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + hstep * b).collect();
            let k4 = plant(tj + hstep, &x4);
            for i in 0..n {
                x[i] += hstep / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            let h2 = 0.5 * hstep;
            for (xx, tt) in [
                (&x2, tj + h2),
                (&x3, tj + h2),
                (&x4, tj + hstep),
                (&x, tj + hstep),
            ] {
                // the drift's change and, for B(e), H(B(e) − B(e_k)) times the actuation
                let hf = hx(&c.f(xx, tt));
                let dv: Vec<f64> = hf.iter().zip(&hf0).map(|(a, b)| a - b).collect();
                let db_h = la::mul(&c.h, &la::add(&c.b_at(xx), &b_k, -1.0));
                hold = hold.max(la::norm(&dv) + la::frobenius(&db_h) * act_bound);
                e_grow = e_grow.max(la::frobenius(&c.e_at(xx)) - ef_k);
                bb_grow = bb_grow.max(c.beta_b_at(xx) - bb_k);
            }
        }
        // σ's next sample and its band
        let bk = la::mat_vec(&b_k, &kappa);
        let drift: Vec<f64> = f0.iter().zip(&bk).map(|(a, b)| a + b).collect();
        let hfb = hx(&drift);
        for i in 0..m {
            z[i] += ts * hfb[i];
        }
        // the within-sample growth of ‖E‖_F and of β_b(e) over what β_k covers
        let h_k = 1.01 * ts * hold
            + 1.01 * ts * hb_norm * (g * wnorm * e_grow.max(0.0) + bb_grow.max(0.0) * la::norm(&u));
        let delta = ts * hb_norm * (2.0 * beta - c.alpha) + h_k;
        let margin = ts * c.alpha * smin - h_k;
        if margin <= 0.0 && !held {
            s.hold_dominated += 1;
            held = true;
        }
        let r0 = delta * delta / (2.0 * margin);
        band = band.max(phi.max(r0) + delta);
        if !held && band > 0.0 {
            s.band_use = s.band_use.max(sn / band);
        }
    }
    out
}

/// Generate, place ρ at the design's boundary, compile and refute.
pub fn run(cases: usize, seed: u64) -> IntStats {
    let started = std::time::Instant::now();
    let mut s = IntStats::default();
    for k in 0..cases {
        let mut rng = Rng::new(seed ^ (0x1_5EED + k as u64));
        let c = IntCase::random(&mut rng);
        s.tried += 1;
        let rho = match compile_str(&c.source(0.01), CodegenOptions::default()) {
            Ok(_) => rng.range(0.01, 1.0),
            Err(e) => match rho_min_of(&e.to_string()).or_else(|| bisect_rho(&c)) {
                Some(r) => r * (1.0 + [-1e-3, 1e-4, 1e-2, 0.3][rng.below(4)]),
                None => {
                    if super::verbose() {
                        eprintln!("soundness integral: no ρ boundary: {e}\n{}", c.source(0.01));
                    }
                    continue;
                }
            },
        };
        let src = c.source(rho);
        let compiled = compile_str(&src, CodegenOptions::default());
        let report = match &compiled {
            Ok(x) => {
                s.compiled += 1;
                for (slot, on) in [
                    c.m == 2,
                    c.bvar.is_some(),
                    c.tvar.is_some(),
                    c.dlist.is_some(),
                ]
                .into_iter()
                .enumerate()
                {
                    s.shapes[slot] += usize::from(on);
                }
                x.design.report.clone()
            }
            Err(e) => {
                if super::verbose() {
                    eprintln!("soundness integral: does not compile: {e}\n{src}");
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
        let mut found = refute_checks(&c, &report, interp.as_ref(), rho, &mut rng, &mut s);
        if let (Ok(x), Some(p)) = (&compiled, reported_p(&report, c.n)) {
            for _ in 0..2 {
                found.extend(simulate(&c, x, &p, &mut rng, 1.0, &mut s));
            }
        }
        if !found.is_empty() {
            s.failures.push(format!(
                "soundness integral case {k} (seed {seed:#x}):\n  {}\nreport:\n{}description:\n{src}",
                found.join("\n  "),
                report.table()
            ));
        }
    }
    s.seconds = started.elapsed().as_secs_f64();
    s
}

#[test]
fn integral_designs_at_their_rho_boundary_hold() {
    let cases = super::env_usize("SMC_SOUNDNESS_INTEGRAL_CASES").unwrap_or(6);
    run(cases, 0x5EED_0004).print_and_assert();
}

/// The refuters catch what they must: the design's P used at a ρ far below its own violates
/// (4.15) somewhere, and a P 1 % off makes the closed loop's κ disagree with the controller.
#[test]
fn the_integral_refuters_catch_wrong_claims() {
    let mut rng = Rng::new(0x1D);
    for _ in 0..40 {
        let c = IntCase::random(&mut rng);
        let Ok(x) = compile_str(&c.source(5.0), CodegenOptions::default()) else {
            continue;
        };
        let p = reported_p(&x.design.report, c.n).expect("P in the report");
        let (sec, _) = c.f_matrices(&vec![0.0; c.n], 0.0);
        let at0 = c.residual(&p, &sec, &vec![0.0; c.n], c.r, 5.0);
        assert!(at0 < 0.0, "{at0}");
        let worst = (0..200)
            .map(|k| {
                let x = c.random_x(&mut rng, k);
                c.residual(&p, &c.f_matrices(&x, 0.0).0, &x, c.r, 5e-3)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst > 0.0, "(4.15) at ρ/1000 not refuted: {worst}");
        let wrong = la::scale(&p, 1.01);
        let mut s = IntStats::default();
        let found = simulate(&c, &x, &wrong, &mut rng, 0.2, &mut s);
        assert!(
            found.iter().any(|f| f.contains("controller κ")),
            "{found:?}"
        );
        return;
    }
    panic!("no random ISMC compiled");
}

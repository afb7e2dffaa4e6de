//! The linear part of the switching loop, as a transfer-function family over the parameter box.
//!
//! The loop (Fig. 9.1, generalised): the controller outputs u = K·x̂ + v, v = −k·s(σ̂) the
//! switching term and K the linear feedback its compensation adds (∂u_c/∂x at the set point;
//! zero for a pure switching law such as (9.10)); the actuator gives τ = D1(s)·u; the design
//! plant, a chain of integrators ẋ_n = f(x, τ), is linearised at the set point x_d(0) with the
//! holding input u_eq: δx_1 = ρ/den(s)·δτ with den(s) = sⁿ − Σ a_i s^{i−1}, a_i = ∂f/∂x_i,
//! ρ = ∂f/∂τ — exactly (9.9) for the servo; the sensors give x̂_i = S_i(s)·x_i; σ̂ = Σ c_i x̂_i.
//! Then, with D1 = N_a/D_a, S_i = N_i/D_i, ΠD = Π D_i,
//! Ĉ = Σ c_i s^{i−1} N_i Π_{j≠i} D_j and K̂ the same with the gains K_i,
//!
//! G_d(s) = σ̂/v = ρ N_a Ĉ / (den·D_a·ΠD − ρ N_a K̂),
//!
//! which for K = 0 is the thesis' D1·G·D2 of (9.7)/(9.16), kept as separate factors (tighter
//! interval enclosures). The true plant's parameters carry their intervals; σ's coefficients and
//! K are the controller's (nominal) numbers.

use super::tape::Tape;
use crate::ir::unmodelled::Block;
use crate::ir::Model;
use crate::sym::{Arena, Id};
use solvers::freq::{Factor, ParamFamily, Poly, Scalar, Tf};
use solvers::interval::Interval;

/// The controller side of the loop, as the scheme designed it.
#[derive(Clone, Debug)]
pub struct SwitchingLoop {
    /// σ = Σ c_i e_i.
    pub sigma: Vec<f64>,
    /// The compensation u_c(x, t) the law adds to the switching term (0 for a pure switching
    /// law); its gains K_i = ∂u_c/∂x_i at the set point enter the loop.
    pub compensation: Id,
    /// The switching gain k.
    pub k: f64,
    /// The switching function.
    pub switching: crate::design::smoothing::Switching,
    /// Where the switching function was written (for the checks).
    pub span: crate::diag::SpanRange,
    /// γ when a step before the analysis already searched for it (`alpha: auto`): the loop's
    /// linear part does not depend on the switching function, so the search is not repeated.
    pub worst: Option<solvers::freq::WorstCase>,
}

/// Slots of one block's coefficients in the tape, ascending powers.
#[derive(Clone, Debug)]
struct BlockSlots {
    num: Vec<usize>,
    den: Vec<usize>,
}

/// G_d(s; p) for p in the box of the interval parameters it depends on.
#[derive(Clone, Debug)]
pub struct LoopFamily {
    tape: Tape,
    /// The parameters that vary, by name, with their intervals (the search box).
    pub params: Vec<(String, Interval)>,
    /// Their nominal values.
    pub nominal: Vec<f64>,
    rho: usize,
    a: Vec<usize>,
    c: Vec<f64>,
    k: Vec<f64>,
    actuator: Option<BlockSlots>,
    sensors: Vec<Option<BlockSlots>>,
    /// The pure delay in the loop (seconds).
    pub delay: f64,
    /// The set point the plant was linearised at.
    pub set_point: Vec<f64>,
    /// Whether the linearisation is exact (f affine in x and τ with constant coefficients).
    pub exact: bool,
}

fn simp(a: &mut Arena, e: Id) -> Id {
    a.simplify(e).map(|r| r.0).unwrap_or(e)
}

/// The point the loop is linearised at.
struct SetPoint {
    /// x_d(0).
    x: Vec<f64>,
    /// ẋ_nd(0).
    rate: f64,
    /// The values that evaluate the controller there (t = 0, parameters, reference states).
    env: Vec<(Id, f64)>,
}

/// The reference at t = 0 (nominal parameters; a reference model's initial state).
fn set_point(m: &mut Model) -> Result<SetPoint, String> {
    let n = m.states.len();
    let r = m
        .reference
        .clone()
        .ok_or("the limit-cycle analysis linearises at the reference; declare `reference:`")?;
    let nominal: Vec<(Id, f64)> = m.params.iter().map(|p| (p.sym.id, p.nominal)).collect();
    let init: Vec<(Id, f64)> = match &r.model {
        Some(rm) => r
            .syms
            .iter()
            .map(|s| s.id)
            .zip(rm.init.iter().copied())
            .collect(),
        None => Vec::new(),
    };
    let t = m.t;
    let env = |id: Id| -> Option<f64> {
        if id == t {
            return Some(0.0);
        }
        nominal
            .iter()
            .chain(&init)
            .find(|(p, _)| *p == id)
            .map(|(_, v)| *v)
    };
    let a = &mut m.arena;
    let mut xd = Vec::with_capacity(n);
    for &s in r.signals.iter().take(n) {
        xd.push(a.eval(s, &env).map_err(|e| e.to_string())?);
    }
    let last = r
        .signals
        .get(n - 1)
        .copied()
        .ok_or("no reference of the last state")?;
    let rate = match &r.model {
        Some(rm) => a.eval(rm.rhs[n - 1], &env).map_err(|e| e.to_string())?,
        None => {
            let d = a.diff(last, t).map_err(|e| e.to_string())?;
            a.eval(d, &env).map_err(|e| e.to_string())?
        }
    };
    let mut env_vals: Vec<(Id, f64)> = nominal.clone();
    env_vals.extend(init.iter().copied());
    env_vals.push((t, 0.0));
    Ok(SetPoint {
        x: xd,
        rate,
        env: env_vals,
    })
}

impl LoopFamily {
    /// The loop of `m` (a chain-of-integrators plant with one input) with the controller `lp`.
    pub fn new(m: &mut Model, lp: &SwitchingLoop) -> Result<LoopFamily, String> {
        let n = m.states.len();
        let um = m.unmodelled.clone().ok_or("no `unmodelled:` entry")?;
        let SetPoint {
            x: xd,
            rate,
            env: mut env_vals,
        } = set_point(m)?;
        let f = *m.rhs().last().ok_or("the plant has no equation")?;
        let u = m
            .inputs
            .first()
            .map(|s| s.id)
            .ok_or("the plant has no input")?;
        let states: Vec<Id> = m.states.iter().map(|s| s.id).collect();
        let t = m.t;
        let a = &mut m.arena;
        // the controller's gains: K_i = ∂u_c/∂x_i at the set point
        env_vals.extend(states.iter().copied().zip(xd.iter().copied()));
        let env = |id: Id| env_vals.iter().find(|(s, _)| *s == id).map(|(_, v)| *v);
        let mut feedback = Vec::with_capacity(n);
        for &s in &states {
            let d = a.diff(lp.compensation, s).map_err(|e| e.to_string())?;
            let v = a
                .eval(d, &env)
                .map_err(|e| format!("the compensation's gain ∂u_c/∂x at the set point: {e}"))?;
            if !v.is_finite() {
                return Err(format!(
                    "the compensation's gain ∂u_c/∂x at the set point is {v}"
                ));
            }
            feedback.push(v);
        }
        let zero = a.num(0.0);
        let mut at: Vec<(Id, Id)> = m.uncertainties.iter().map(|w| (w.sym.id, zero)).collect();
        for (&s, &v) in states.iter().zip(&xd) {
            let c = a.num(v);
            at.push((s, c));
        }
        at.push((t, zero));
        let sub = |a: &mut Arena, e: Id, map: &[(Id, Id)]| -> Result<Id, String> {
            a.substitute(e, map).map_err(|e| e.to_string())
        };
        // ρ and the holding input u_eq at the set point, the parameters still symbolic
        let rho_x = a.diff(f, u).map_err(|e| e.to_string())?;
        let rho = sub(a, rho_x, &at)?;
        let f0 = sub(a, f, &[(u, zero)])?;
        let f0 = sub(a, f0, &at)?;
        let target = a.num(rate);
        let gap = a.sub(target, f0);
        let u_eq = a.div(gap, rho);
        let u_eq = simp(a, u_eq);
        let mut lin = at.clone();
        lin.push((u, u_eq));
        let mut coef = Vec::with_capacity(n);
        let mut exact = !a.depends_on(rho_x, u);
        for &s in &states {
            let d = a.diff(f, s).map_err(|e| e.to_string())?;
            exact &= states.iter().all(|&x| !a.depends_on(d, x)) && !a.depends_on(d, u);
            let v = sub(a, d, &lin)?;
            coef.push(simp(a, v));
        }
        exact &= states.iter().all(|&x| !a.depends_on(rho_x, x));
        let rho = simp(a, rho);
        // parameters with a point interval are the nominal numbers
        let point = crate::design::common::params::point_substitution(&m.params, a);
        let mut roots = vec![rho];
        roots.extend(&coef);
        let block_roots = |b: &Block| -> Vec<Id> {
            b.num
                .iter()
                .rev()
                .chain(b.den.iter().rev())
                .copied()
                .collect()
        };
        if let Some(b) = &um.actuator {
            roots.extend(block_roots(b));
        }
        for s in &um.sensors {
            roots.extend(block_roots(&s.block));
        }
        let mut folded = Vec::with_capacity(roots.len());
        for r in roots {
            let e = sub(a, r, &point)?;
            folded.push(simp(a, e));
        }
        let varying: Vec<&crate::ir::Param> = m
            .params
            .iter()
            .filter(|p| p.varies())
            .filter(|p| folded.iter().any(|&e| a.depends_on(e, p.sym.id)))
            .collect();
        let ids: Vec<Id> = varying.iter().map(|p| p.sym.id).collect();
        let (tape, slots) = Tape::compile(a, &folded, &ids)?;
        let mut next = 1 + n;
        let mut take = |b: &Block| -> BlockSlots {
            let (nn, nd) = (b.num.len(), b.den.len());
            let num = slots[next..next + nn].to_vec();
            let den = slots[next + nn..next + nn + nd].to_vec();
            next += nn + nd;
            BlockSlots { num, den }
        };
        let actuator = um.actuator.as_ref().map(&mut take);
        let mut sensors = vec![None; n];
        for s in &um.sensors {
            sensors[s.state] = Some(take(&s.block));
        }
        Ok(LoopFamily {
            tape,
            params: varying
                .iter()
                .map(|p| (p.sym.name.clone(), p.interval))
                .collect(),
            nominal: varying.iter().map(|p| p.nominal).collect(),
            rho: slots[0],
            a: slots[1..1 + n].to_vec(),
            c: lp.sigma.clone(),
            k: feedback,
            actuator,
            sensors,
            delay: um.delay,
            set_point: xd,
            exact,
        })
    }

    /// The search box.
    pub fn domain(&self) -> Vec<Interval> {
        self.params.iter().map(|p| p.1).collect()
    }

    /// The same loop without its delay (the helper's second answer).
    pub fn without_delay(&self) -> LoopFamily {
        LoopFamily {
            delay: 0.0,
            ..self.clone()
        }
    }

    /// Every block's denominator coefficients (ascending) enclosed over the box, with the block's
    /// index (0 = actuator when declared, then the sensors by state).
    pub fn block_denominators(&self) -> Vec<Vec<Interval>> {
        let v = self.tape.eval(&self.domain());
        self.actuator
            .iter()
            .chain(self.sensors.iter().flatten())
            .map(|b| b.den.iter().map(|&i| v[i]).collect())
            .collect()
    }

    /// The design plant's G(s) = σ(s)/τ(s) = ρ·Σ c_i s^{i−1}/den(s) (9.9) and the actuator's and
    /// sensors' blocks at a point, as (name, numerator, denominator), descending coefficients.
    pub fn printed_parts(&self, p: &[f64]) -> Vec<(String, Vec<f64>, Vec<f64>)> {
        let v = self.tape.eval(p);
        // monic denominators, as the thesis prints (9.16)
        let monic = |num: Vec<f64>, den: Vec<f64>| {
            let lead = den.first().copied().unwrap_or(1.0);
            let f = |c: Vec<f64>| c.into_iter().map(|x| x / lead).collect::<Vec<f64>>();
            (f(num), f(den))
        };
        let desc = |s: &[usize]| s.iter().rev().map(|&i| v[i]).collect::<Vec<f64>>();
        let mut den: Vec<f64> = vec![1.0];
        den.extend(self.a.iter().rev().map(|&i| -v[i]));
        let num: Vec<f64> = self.c.iter().rev().map(|c| c * v[self.rho]).collect();
        let mut out = vec![("G(s)".to_string(), num, den)];
        if let Some(b) = &self.actuator {
            let (n, d) = monic(desc(&b.num), desc(&b.den));
            out.push(("D1(s)".into(), n, d));
        }
        if self.sensors.iter().any(Option::is_some) {
            // D2 = σ̂/σ = Ĉ/(ΠD·Σ c_i s^{i−1}) of (9.7), the factors multiplied out
            let tf = self.build::<f64>(p);
            let Some(f) = tf.factors.last() else {
                return out;
            };
            if self.k.iter().all(|&k| k == 0.0) {
                let c = Poly::new(self.c.clone());
                let d = f.den.mul(&c);
                let rev = |q: &Poly<f64>| q.c.iter().rev().copied().collect::<Vec<f64>>();
                let (n, d) = monic(rev(&f.num), rev(&d));
                out.push(("D2(s)".into(), n, d));
            }
        }
        out
    }
}

fn shifted<T: Scalar>(p: &Poly<T>, k: usize) -> Poly<T> {
    let mut c = vec![T::cst(0.0); k];
    c.extend(p.c.iter().copied());
    Poly::new(c)
}

impl ParamFamily for LoopFamily {
    fn dim(&self) -> usize {
        self.params.len()
    }

    fn build<T: Scalar>(&self, p: &[T]) -> Tf<T> {
        let v = self.tape.eval(p);
        let poly = |s: &[usize]| Poly::new(s.iter().map(|&i| v[i]).collect::<Vec<T>>());
        let one = Poly::constant(T::cst(1.0));
        let n = self.a.len();
        let mut dg: Vec<T> = self.a.iter().map(|&i| -v[i]).collect();
        dg.push(T::cst(1.0));
        let den_g = Poly::new(dg);
        let rho = v[self.rho];
        let (na, da) = self
            .actuator
            .as_ref()
            .map_or((one.clone(), one.clone()), |b| (poly(&b.num), poly(&b.den)));
        let sens: Vec<(Poly<T>, Poly<T>)> = self
            .sensors
            .iter()
            .map(|s| {
                s.as_ref()
                    .map_or((one.clone(), one.clone()), |b| (poly(&b.num), poly(&b.den)))
            })
            .collect();
        // Σ w_i s^{i−1} N_i Π_{j≠i} D_j
        let combine = |w: &[f64]| -> Poly<T> {
            let mut acc = Poly::new(Vec::new());
            for i in 0..n {
                let wi = w.get(i).copied().unwrap_or(0.0);
                if wi == 0.0 {
                    continue;
                }
                let mut term = shifted(&sens[i].0, i).scale(T::cst(wi));
                for (j, s) in sens.iter().enumerate() {
                    if j != i && self.sensors[j].is_some() {
                        term = term.mul(&s.1);
                    }
                }
                acc = acc.add(&term);
            }
            acc
        };
        let c_hat = combine(&self.c);
        let mut prod_d = one.clone();
        for (s, slot) in sens.iter().zip(&self.sensors) {
            if slot.is_some() {
                prod_d = prod_d.mul(&s.1);
            }
        }
        let delay = T::cst(self.delay);
        if self.k.iter().all(|&k| k == 0.0) {
            // separate factors enclose tighter, but every factor must be proper (the search's
            // tail bound works factor by factor): Ĉ/ΠD is improper without sensor lags
            let factors = if c_hat.degree() <= prod_d.degree() {
                vec![
                    Factor { num: na, den: da },
                    Factor {
                        num: Poly::constant(rho),
                        den: den_g,
                    },
                    Factor {
                        num: c_hat,
                        den: prod_d,
                    },
                ]
            } else {
                vec![
                    Factor { num: na, den: da },
                    Factor {
                        num: c_hat.scale(rho),
                        den: den_g.mul(&prod_d),
                    },
                ]
            };
            return Tf { factors, delay };
        }
        let k_hat = combine(&self.k);
        let den = den_g.mul(&da).mul(&prod_d);
        let fb = na.mul(&k_hat).scale(rho);
        Tf {
            factors: vec![Factor {
                num: na.mul(&c_hat).scale(rho),
                den: den.sub(&fb),
            }],
            delay,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use solvers::freq::Complex;

    const SERVO: &str = "name: S, sample_time: 0.001, states: [x1, x2], input: u,
        params: { J = 0.06, ks = 0.255, bs = 0.075, L = 0.0116 +- 20%, R = 2.215 +- 20%,
                  kt = 1 +- 20%, t1 = 0.01 +- 20%, t2 = 0.008 +- 20%, k1 = 1, k2 = 1 },
        plant: { dot(x1) = x2, dot(x2) = (-ks*x1 - bs*x2 + u + eta)/J },
        uncertainty: { |eta| <= 0.5 }, reference: { x1 = 2 }, surface: sigma = e2 + 6*e1,
        domain: { x1 in [0, 4], x2 in [-10, 10] },
        unmodelled: { actuator: tf([kt], [L, R]),
                      sensors: { x1: lag { tau: t1, gain: k1 }, x2: lag { tau: t2, gain: k2 } },
                      limit_cycles: report },";

    fn family(scheme: &str) -> LoopFamily {
        let src = format!(
            "{SERVO} scheme: classic {{ k: 5.3, {scheme} switching: sat {{ alpha: 1 }} }},"
        );
        let mut c = crate::compile_str(&src, Default::default()).expect("compiles");
        let lp = match &c.design.detail {
            crate::Design::Classic(d) => d.switching_loop.clone().expect("linear surface"),
            _ => panic!("classic"),
        };
        LoopFamily::new(&mut c.model, &lp).expect("family")
    }

    /// Solve (A − jωI)... by Gaussian elimination over the complex numbers.
    fn solve(mut a: Vec<Vec<Complex<f64>>>, mut b: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
        let n = b.len();
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
                .unwrap();
            a.swap(c, p);
            b.swap(c, p);
            let pivot = a[c].clone();
            for r in c + 1..n {
                let f = a[r][c] / pivot[c];
                for (x, &p) in a[r].iter_mut().zip(&pivot).skip(c) {
                    *x = *x - f * p;
                }
                let v = b[c];
                b[r] = b[r] - f * v;
            }
        }
        let mut x = vec![Complex::new(0.0, 0.0); n];
        for r in (0..n).rev() {
            let mut s = b[r];
            for k in r + 1..n {
                s = s - a[r][k] * x[k];
            }
            x[r] = s / a[r][r];
        }
        x
    }

    /// σ̂(jω)/v(jω) of the servo's full linear loop written out by hand as a state space
    /// [x1, x2, current, x̂1, x̂2] with u = K·x̂ + v, K the compensation's gains derived by hand
    /// (u_c = −θ/ρ = k_s x1 + b_s x2 − c1·J·x2): independent of the family's polynomial formula.
    fn by_hand(p: &[f64], w: f64, compensated: bool) -> Complex<f64> {
        let (l, r, kt, t1, t2) = (p[0], p[1], p[2], p[3], p[4]);
        let (j, ks, bs, c1) = (0.06, 0.255, 0.075, 6.0);
        let (g1, g2) = if compensated {
            (ks, bs - c1 * j)
        } else {
            (0.0, 0.0)
        };
        let mut a = vec![vec![0.0; 5]; 5];
        a[0][1] = 1.0;
        a[1][0] = -ks / j;
        a[1][1] = -bs / j;
        a[1][2] = kt / j;
        a[2][2] = -r / l;
        a[2][3] = g1 / l;
        a[2][4] = g2 / l;
        a[3][0] = 1.0 / t1;
        a[3][3] = -1.0 / t1;
        a[4][1] = 1.0 / t2;
        a[4][4] = -1.0 / t2;
        let b = [0.0, 0.0, 1.0 / l, 0.0, 0.0];
        // (jωI − A) x = B
        let m: Vec<Vec<Complex<f64>>> = (0..5)
            .map(|i| {
                (0..5)
                    .map(|k| Complex::new(-a[i][k], if i == k { w } else { 0.0 }))
                    .collect()
            })
            .collect();
        let x = solve(m, b.iter().map(|&v| Complex::new(v, 0.0)).collect());
        x[3].scale_by(c1) + x[4]
    }

    trait Scale {
        fn scale_by(self, k: f64) -> Self;
    }
    impl Scale for Complex<f64> {
        fn scale_by(self, k: f64) -> Self {
            Complex::new(self.re * k, self.im * k)
        }
    }

    /// A nonlinear plant is linearised at the reference at t = 0 with the holding input, and the
    /// family says it is a linearisation: pendulum ẍ = −g·sin x1 − b·x2 + u at x1 = 1 gives
    /// den(s) = s² + b s + g·cos 1, and u_eq = g·sin 1 does not enter (f is affine in u).
    #[test]
    fn a_nonlinear_plant_is_linearised_at_the_set_point() {
        let src = "name: P, sample_time: 0.001, states: [x1, x2], input: u,
            params: { g = 9.8 +- 10%, b = 0.5, L = 0.01 +- 10% },
            plant: { dot(x1) = x2, dot(x2) = -g*sin(x1) - b*x2 + u + eta },
            uncertainty: { |eta| <= 0.5 }, reference: { x1 = 1 }, surface: sigma = e2 + 4*e1,
            domain: { x1 in [0, 2], x2 in [-10, 10] },
            unmodelled: { actuator: tf([1], [L, 1]), limit_cycles: report },
            scheme: classic { k: 30, switching: sat { alpha: 0.5 } },";
        let mut c = crate::compile_str(src, Default::default()).expect("compiles");
        let lp = match &c.design.detail {
            crate::Design::Classic(d) => d.switching_loop.clone().expect("linear surface"),
            _ => panic!("classic"),
        };
        let fam = LoopFamily::new(&mut c.model, &lp).expect("family");
        assert!(!fam.exact);
        assert_eq!(fam.set_point, vec![1.0, 0.0]);
        for p in [
            fam.nominal.clone(),
            fam.domain().iter().map(|i| i.hi).collect::<Vec<_>>(),
        ] {
            let parts = fam.printed_parts(&p);
            let g = &parts[0];
            let gv = p[fam.params.iter().position(|q| q.0 == "g").unwrap()];
            assert!(
                (g.2[2] - gv * 1f64.cos()).abs() < 1e-12 && (g.2[1] - 0.5).abs() < 1e-15,
                "{g:?}"
            );
        }
        let laws = &c.design.report.laws;
        assert!(
            laws.iter()
                .any(|l| l.0 == "linearisation" && l.1.contains("nonlinear")),
            "{laws:?}"
        );
    }

    #[test]
    fn the_declared_delay_enters_the_loop() {
        for (delay, want) in [
            ("sampling", 1e-3),
            ("zoh", 5e-4),
            ("none", 0.0),
            ("0.0025", 2.5e-3),
        ] {
            let src = format!(
                "{} scheme: classic {{ k: 5.3, compensation: none, switching: sign }},",
                SERVO.replace(
                    "limit_cycles: report",
                    &format!("limit_cycles: report, delay: {delay}")
                )
            );
            let c = crate::compile_str(&src, Default::default()).expect("compiles");
            let d = c
                .design
                .report
                .derived
                .iter()
                .find(|d| d.name == "limit_cycle.delay");
            assert_eq!(d.map(|d| d.value), Some(want), "{delay}");
        }
    }

    #[test]
    fn the_loop_formula_matches_the_loop_written_by_hand() {
        for (scheme, compensated) in [("compensation: none,", false), ("", true)] {
            let fam = family(scheme);
            assert_eq!(fam.params.len(), 5);
            let names: Vec<&str> = fam.params.iter().map(|p| p.0.as_str()).collect();
            assert_eq!(names, ["L", "R", "kt", "t1", "t2"]);
            let corners = [
                fam.nominal.clone(),
                fam.domain().iter().map(|i| i.lo).collect(),
                fam.domain().iter().map(|i| i.hi).collect(),
            ];
            for p in &corners {
                let tf = fam.build::<f64>(p);
                for w in [0.3, 7.0, 110.0, 2500.0] {
                    let g = tf.eval_jw(w);
                    let h = by_hand(p, w, compensated);
                    let err = (g - h).abs() / h.abs();
                    assert!(err < 1e-10, "{scheme} p={p:?} ω={w}: {g:?} vs {h:?}");
                }
            }
        }
    }
}

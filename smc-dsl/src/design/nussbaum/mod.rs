//! Nussbaum-gain adaptive VSC for an unknown control direction (thesis chapter 5, (5.1)–(5.3) and
//! the n-th order form of Remark 5.1).
//!
//! Plant: a chain of integrators whose last equation is ẋ_n = f(x, t) + c_η·η + c·b·u with b a
//! parameter of **unknown sign** (declared by an interval that contains both signs, `b in [-2, 2]`:
//! the scheme never uses b's value, only b ≠ 0). σ is any surface with a = ∂σ̇/∂(b·u) a nonzero
//! constant (a = c·∂σ/∂e_n; Remark 5.1's α when c = 1).
//!
//! # The law, derived here rather than copied
//!
//! σ̇ = θ(x, t) + a·b·u + c_η·η, with θ = σ̇ at u = 0, η = 0 (derived symbolically; for the chain
//! θ = Σ_{i<n} (∂σ/∂e_i)·e_{i+1} + a·(f − ẋ_nd)). With V = σ²/2,
//!
//! ```text
//! u = v(k)·z,   k̇ = a·σ·z,   z = (σ + θ)/a + (β_η|c_η/a| + ε)·sign(a·σ)
//! V̇ = σθ + σc_η η + b·v(k)·k̇ = [b·v(k) + 1]·k̇ − a·σ·z + σθ + σc_η η
//!   ≤ [b·v(k) + 1]·k̇ − σ² − ε|a·σ|,
//! ```
//!
//! which is (5.4), so Property 5.1 and Barbalat give σ → 0 for either sign of b. For the thesis'
//! first-order example σ = x_d − x = −e (a = −1, θ = ẋ_d) this is exactly (5.2)–(5.3):
//! k̇ = −zσ, z = −σ − ẋ_d − (β_η + ε)·sign(σ).
//!
//! Remark 5.1 as printed differs, and we believe it is in error twice. (i) Its
//! g = (∂σ/∂e_n)⁻¹ Σ (∂σ/∂e_n)·e_{i+1} must read (∂σ/∂e_n)⁻¹ Σ (∂σ/∂e_i)·e_{i+1} (the chain
//! rule). (ii) With the errors it defines, e_1 = x_1 − x_1d, its k̇ = −αzσ,
//! z = −σ − g − ẋ_nd − (β_η + ε)sign(ασ) does not reduce to (5.2)–(5.3) at n = 1 (σ = x_d − x
//! gives α = −1, hence k̇ = +zσ and +(β_η + ε)sign σ). It is right with the chapter's own sign
//! convention e_i = x_id − x_i (then σ = x_d − x is σ = e_1, α = 1) and α > 0, where it gives
//! V̇ ≤ [bv + 1]k̇ − ασ² − ε|ασ|; for α < 0 its −σ term would have to be −σ/α. The law above
//! holds for either convention and either sign of α.
//!
//! # Why k²cos k is a Nussbaum function (Definition 5.1)
//!
//! ∫₀ˢ k²cos k dk = s²sin s + 2s cos s − 2 sin s (differentiate: 2s sin s + s²cos s + 2cos s
//! − 2s sin s − 2cos s = s²cos s). At s_m = π/2 + 2πm the mean (1/s)∫₀ˢ is s_m − 2/s_m → +∞, at
//! s_m = 3π/2 + 2πm it is −s_m + 2/s_m → −∞: lim sup = +∞ and lim inf = −∞. It is even
//! ((−k)²cos(−k) = k²cos k) and smooth. For another `v` the toolkit can only sample the mean over
//! growing s, and says so.
//!
//! # Sampling
//!
//! The theorem is continuous-time. The generated controller holds u = v(k)z over a sample and
//! integrates k̇ = aσz by forward Euler, k ← k + T_s·a·σ·z with the sample's σ and z: the causal
//! rule (k for the next sample uses only what was measured), and the one the applied u was
//! computed with, so k and u stay consistent sample by sample.

pub mod options;

use super::checks::{Check, CheckKind, Derived, DesignReport};
use super::classic::surface_dynamics;
use crate::design::scheme::{Design, Designed, PlantForm, Scheme};
use crate::diag::Diagnostics;
use crate::ir::Model;
use crate::program::{Expr, Program, Stmt};
use crate::sym::{Func, Id};
pub use options::NussbaumOptions;

/// The remedy of a Nussbaum function that is not even.
const EVEN_REMEDY: &str =
    "choose an even Nussbaum function, v(−k) = v(k), e.g. `v: k^2*cos(k)` (Definition 5.1)";
/// The remedy of a Nussbaum function whose running mean does not swing to ±∞.
const LIMIT_REMEDY: &str = "choose a Nussbaum function whose running mean (1/s)∫₀ˢv swings to ±∞, e.g. `v: k^2*cos(k)` or `v: exp(k^2)*cos(pi*k/2)` (Definition 5.1)";

/// The name of the adaptive gain inside the `v` option.
pub const GAIN: &str = "k";

/// The designed Nussbaum controller.
#[derive(Clone, Debug)]
pub struct NussbaumDesign {
    /// σ(x, t).
    pub sigma: Id,
    /// (σ + θ)/a: the continuous part of z.
    pub z_c: Id,
    /// β_η(x, t)·|c_η/a| + ε: the gain of sign(aσ) in z.
    pub z_gain: Id,
    /// a = ∂σ̇/∂(b·u) (Remark 5.1's α for ẋ_n = … + b·u).
    pub a: f64,
    /// v(k) in the gain symbol [`NussbaumDesign::k`].
    pub v: Id,
    /// The gain symbol `k`.
    pub k: Id,
    /// k(0).
    pub k0: f64,
}

/// Nussbaum-gain adaptive VSC for an unknown control direction (chapter 5).
pub struct Nussbaum;

impl Scheme for Nussbaum {
    type Options = NussbaumOptions;
    fn name(&self) -> &'static str {
        "nussbaum"
    }
    fn form(&self) -> PlantForm {
        PlantForm::StateSpace
    }
    fn parse(
        &self,
        o: &super::options::Options<'_>,
        m: &Model,
        diags: &mut Diagnostics,
    ) -> Option<NussbaumOptions> {
        options::parse(o, m, diags)
    }
    fn design(
        &self,
        m: &mut Model,
        opts: NussbaumOptions,
        diags: &mut Diagnostics,
    ) -> Option<Designed> {
        design_nussbaum(m, opts, diags)
    }
}

/// (1/s)∫₀ˢ k²cos k dk in closed form.
fn mean_k2cos(s: f64) -> f64 {
    (s * s * s.sin() + 2.0 * s * s.cos() - 2.0 * s.sin()) / s
}

/// The largest and smallest (1/s)∫₀ˢ v over s ∈ (0, s_max] (composite Simpson on a fine grid),
/// stopping where v stops being finite. Sampled: not a proof of Definition 5.1.
fn sampled_means(v: &dyn Fn(f64) -> Option<f64>, s_max: f64) -> (f64, f64, f64) {
    let h = 1e-3;
    let (mut integral, mut hi, mut lo, mut reached) = (0.0, f64::NEG_INFINITY, f64::INFINITY, 0.0);
    let mut s = 0.0;
    while s < s_max {
        let (Some(a), Some(m), Some(b)) = (v(s), v(s + 0.5 * h), v(s + h)) else {
            break;
        };
        let next = integral + h / 6.0 * (a + 4.0 * m + b);
        if !next.is_finite() {
            break;
        }
        integral = next;
        s += h;
        let mean = integral / s;
        hi = hi.max(mean);
        lo = lo.min(mean);
        reached = s;
        if hi > 1e5 && lo < -1e5 {
            break; // both swings established far beyond the test level
        }
    }
    (hi, lo, reached)
}

/// Find the parameter b of ẋ_n = … + c·b·u: the only free symbol of ∂ẋ_n/∂u, entering linearly.
fn input_gain(m: &mut Model, diags: &mut Diagnostics) -> Option<(usize, f64)> {
    let n = m.states.len();
    let u = m.inputs.first()?.id;
    let last = *m.rhs().get(n.checked_sub(1)?)?;
    let rhs = m.rhs().to_vec();
    let a = &mut m.arena;
    let gain = a.diff(last, u).ok()?;
    let gain = a.simplify(gain).map(|r| r.0).unwrap_or(gain);
    let free = a.free_syms(gain);
    let found = m
        .params
        .iter()
        .position(|p| free.len() == 1 && free[0] == p.sym.id);
    let Some(i) = found else {
        diags.error(
            m.plant_span,
            format!(
                "scheme `nussbaum` needs the input to enter as `b*u` with `b` a parameter of unknown sign (thesis (5.1)); here ∂ẋ{n}/∂u = {} — declare `params: {{ b in [-2, 2] }}` and write `dot(x{n}) = … + b*u`",
                a.display(gain)
            ),
        );
        return None;
    };
    let b = m.params[i].sym.id;
    let ratio = a.div(gain, b);
    let ratio = a.simplify(ratio).map(|r| r.0).unwrap_or(ratio);
    let c = match a.as_const(ratio) {
        Some(c) if c != 0.0 && c.is_finite() => c,
        _ => {
            diags.error(
                m.plant_span,
                format!(
                    "scheme `nussbaum`: the input gain must be a constant times `{}` (b·u, b an unknown constant); found ∂ẋ{n}/∂u = {}",
                    m.params[i].sym.name,
                    a.display(gain)
                ),
            );
            return None;
        }
    };
    // b must appear nowhere but in front of u
    let zero = a.num(0.0);
    for (j, &r) in rhs.iter().enumerate() {
        let Ok(rest) = a.substitute(r, &[(u, zero)]) else {
            return None;
        };
        if a.depends_on(rest, b) {
            diags.error(
                m.plant_span,
                format!(
                    "scheme `nussbaum`: `{b}` (the input gain of unknown sign) must appear only in front of u, ẋ_n = f + η + {b}·u (5.1); `dot({})` also uses it without u — write e.g. `eta + {b}*u` rather than `{b}*(u + eta)`, with the bound of η covering the lumped disturbance",
                    m.states[j].name,
                    b = m.params[i].sym.name
                ),
            );
            return None;
        }
    }
    Some((i, c))
}

/// Design `scheme: nussbaum { eps: ε, v?: expression in k, k0?: k(0) }`.
pub fn design_nussbaum(
    m: &mut Model,
    opts: NussbaumOptions,
    diags: &mut Diagnostics,
) -> Option<Designed> {
    let scheme_span = m.scheme.span;
    let NussbaumOptions {
        eps,
        eps_span,
        k0,
        v: v_opt,
    } = opts;
    // the Nussbaum function v(k). `k` is the scheme's name for the gain; a description that
    // declares its own `k` gets the reserved `__k` for the default v (so the gain can never be
    // confused with the user's k); with a `k` declared, `v` was refused by the parser
    let k = if v_opt.is_none() && options::declares_gain(m) {
        m.arena.sym("__k")
    } else {
        m.arena.sym(GAIN)
    };
    let (v, v_span, v_default) = match v_opt {
        None => {
            let a = &mut m.arena;
            let k2 = a.powi(k, 2);
            let c = a.call(Func::Cos, &[k]).ok()?;
            (a.mul(k2, c), scheme_span, true)
        }
        Some((id, v_span)) => {
            let others: Vec<String> = m
                .arena
                .free_syms(id)
                .into_iter()
                .filter(|&s| s != k)
                .map(|s| m.arena.display(s))
                .collect();
            if !others.is_empty() {
                diags.error(
                    v_span,
                    format!(
                        "`v` may only use the adaptive gain `k`; it also uses {}",
                        others.join(", ")
                    ),
                );
                return None;
            }
            let a = &mut m.arena;
            let k2 = a.powi(k, 2);
            let c = a.call(Func::Cos, &[k]).ok()?;
            let reference = a.mul(k2, c);
            let d = a.sub(id, reference);
            let is_default = a
                .simplify(d)
                .ok()
                .and_then(|r| a.as_const(r.0))
                .is_some_and(|c| c == 0.0);
            (id, v_span, is_default)
        }
    };
    // the unknown-sign input gain b
    let (bi, c_u) = input_gain(m, diags)?;
    let b = m.params[bi].clone();
    let saved = b.nominal;
    // derive σ̇ with b = 1 (so ρ = a): b is never in θ (checked above), and the true b only
    // scales the a·b·u term of the proof
    m.params[bi].nominal = 1.0;
    let dynamics = surface_dynamics(m, diags);
    m.params[bi].nominal = saved;
    let dynamics = dynamics?;
    // The law uses every other parameter at its nominal value (θ, c_η and β_η are folded), and
    // (5.4) needs them exact: σθ(p) − σθ(p̂) has no term to absorb it.
    let b_id = b.sym.id;
    super::common::params::refuse_intervals(
        m,
        diags,
        "nussbaum",
        &[b_id],
        &format!("move the uncertain part into a bounded uncertainty `|eta| <= β(x, t)` ((5.4) needs θ, the uncertainty gains and their bounds exact; only `{}` may be unknown)", b.sym.name),
    )?;
    let Some(a_const) = m.arena.as_const(dynamics.rho) else {
        diags.error(
            m.plant_span,
            format!(
                "scheme `nussbaum` needs ∂σ̇/∂(b·u) constant; found {}",
                m.arena.display(dynamics.rho)
            ),
        );
        return None;
    };
    let surface_span = m.surface.as_ref().map_or(m.span, |s| s.span);
    let alpha = a_const / c_u;
    // β_η(x, t)|c_η/a| summed over the uncertainties (Assumption 5.1), an expression used online
    let mut bound = m.arena.num(0.0);
    for (w, &g) in m.uncertainties.clone().iter().zip(&dynamics.eta_gain) {
        let Some(g) = g else {
            diags.error(
                w.sym.span,
                format!(
                    "scheme `nussbaum`: `{}` must enter σ̇ with a constant coefficient relative to the input (ẋ_n = … + η + b·u, (5.1)); a state-dependent input gain on it is not covered by Assumption 5.1",
                    w.sym.name
                ),
            );
            return None;
        };
        let Some((bnd, span)) = w.bound else {
            diags.error(
                w.sym.span,
                format!(
                    "uncertainty `{}` needs a bounding function `|{}| <= β(x, t)` (Assumption 5.1)",
                    w.sym.name, w.sym.name
                ),
            );
            return None;
        };
        let deriv = m.arena.diff(m.rhs()[m.states.len() - 1], w.sym.id).ok()?;
        if m.arena.depends_on(deriv, b.sym.id) {
            diags.error(
                span,
                format!(
                    "scheme `nussbaum`: `{}` must enter without the unknown gain `{}` (ẋ_n = … + η + b·u, (5.1)): its bound in σ̇ would need |{}|",
                    w.sym.name, b.sym.name, b.sym.name
                ),
            );
            return None;
        }
        let psub: Vec<(Id, Id)> = m
            .params
            .iter()
            .map(|p| (p.sym.id, m.arena.num(p.nominal)))
            .collect();
        let a = &mut m.arena;
        let bnd = a.substitute(bnd, &psub).ok()?;
        let gain = a.num(g.abs());
        let term = a.mul(gain, bnd);
        bound = a.add(bound, term);
    }
    let a = &mut m.arena;
    let eps_id = a.num(eps);
    let z_gain = a.add(bound, eps_id);
    let z_gain = a.simplify(z_gain).map(|r| r.0).unwrap_or(z_gain);
    let s_plus = a.add(dynamics.sigma, dynamics.theta);
    let inv_a = a.num(1.0 / a_const);
    let z_c = a.mul(s_plus, inv_a);
    let z_c = a.simplify(z_c).map(|r| r.0).unwrap_or(z_c);

    let mut checks = Vec::new();
    if let Some(c) = super::common::reference::scheme_check(m) {
        checks.push(c);
    }
    checks.push(super::classic::surface_check(m, &dynamics));
    let mut derived = Vec::new();
    checks.push(
        Check::greater(eps, 0.0)
            .id("thm5.1.eps")
            .remedy("give `eps` a positive value (ε > 0 in (5.3); any small ε works, the thesis uses 0.5)")
            .reference("(5.3), Theorem 5.1")
            .statement("ε > 0")
            .kind(CheckKind::Exact)
            .hard()
            .span(eps_span),
    );
    checks.push(
        Check::greater(alpha.abs(), 0.0)
            .id("remark5.1.alpha")
            .remedy("make the surface contain the highest error e_n with a nonzero constant coefficient ((5.8): ∂σ/∂e_n ≠ 0)")
            .reference("(5.8), Remark 5.1")
            .statement("|α| = |∂σ/∂e_n| > 0 (a constant; a = c·α multiplies b·u in σ̇)")
            .kind(CheckKind::Exact)
            .hard()
            .span(surface_span),
    );
    // unknown sign: the interval must contain both signs (b = 0 itself is excluded by (5.1))
    // the smaller extent of the interval on either side of 0: positive iff it has both signs
    let extent = (-b.interval.lo).min(b.interval.hi);
    checks.push(Check::greater(extent, 0.0)
        .id("ass5.b.unknown_sign")
        .remedy("the `nussbaum` scheme is for an input gain of unknown sign: declare it by an interval containing both signs (`b in [-2, 2]`); for a known sign use `classic`")
        .reference("(5.1): b ≠ 0, sign unknown")
        .statement(&format!(
            "`{}` ∈ [{}, {}] contains both signs: min(−lo, hi) > 0 (b = 0 is excluded by (5.1); the controller never uses b's value)",
            b.sym.name, b.interval.lo, b.interval.hi
        ))
            .kind(CheckKind::Exact)
            .hard()
            .span(b.sym.span));
    if let Some(sim) = &m.simulate {
        if let Some(&bt) = sim.params.get(bi) {
            checks.push(
                Check::greater(bt.abs(), 0.0)
                    .id("sim.b_nonzero")
                    .remedy("simulate with a nonzero true `b` ((5.1) needs b ≠ 0)")
                    .reference("(5.1): b ≠ 0")
                    .statement("the simulated true |b| > 0 (no control authority otherwise)")
                    .kind(CheckKind::Exact)
                    .hard()
                    .span(b.sym.span),
            );
        }
    }
    // v even: v(−k) − v(k) ≡ 0, symbolically; else sampled
    let a = &mut m.arena;
    let minus_k = a.neg(k);
    let v_neg = a.substitute(v, &[(k, minus_k)]).ok()?;
    let diff = a.sub(v_neg, v);
    let sym_zero = a
        .simplify(diff)
        .ok()
        .and_then(|r| a.as_const(r.0))
        .is_some_and(|c| c == 0.0);
    let eval_v = |a: &crate::sym::Arena, e: Id, x: f64| {
        a.eval(e, &|s| (s == k).then_some(x))
            .ok()
            .filter(|y| y.is_finite())
    };
    let even_check = if sym_zero {
        Check::equal(0.0, 0.0, 0.0)
            .id("def5.1.even")
            .remedy(EVEN_REMEDY)
            .reference("Definition 5.1")
            .statement("v(−k) − v(k) ≡ 0 (symbolically)")
            .kind(CheckKind::Exact)
            .hard()
            .span(v_span)
    } else {
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for i in 1..=2000 {
            let x = i as f64 * 0.01;
            if let (Some(p), Some(q)) = (eval_v(a, v, x), eval_v(a, v_neg, x)) {
                worst = worst.max((p - q).abs());
                scale = scale.max(p.abs());
            }
        }
        let mut c = Check::at_least(1e-9 * scale.max(1.0), worst)
            .id("def5.1.even")
            .remedy(EVEN_REMEDY)
            .reference("Definition 5.1")
            .statement(
                "v(−k) = v(k): max |v(−k) − v(k)| over k ∈ (0, 20] (step 0.01) ≤ 1e-9·max|v|",
            )
            .kind(CheckKind::Sampled)
            .hard()
            .span(v_span);
        c.statement = format!(
            "v(−k) = v(k) (not proven symbolically): max |v(−k) − v(k)| over k ∈ (0, 20] (step 0.01) is {worst:e}"
        );
        c
    };
    checks.push(even_check);
    let text = a.display(v);
    let rough: Vec<&str> = ["abs", "sign", "min", "max", "sqrt", "sat", "|"]
        .into_iter()
        .filter(|f| text.contains(f))
        .collect();
    checks.push(
        Check::decided(
            rough.len() as f64,
            0.0,
            -(rough.len() as f64),
            rough.is_empty(),
        )
        .id("def5.1.smooth")
        .remedy("build `v` from smooth functions only (Definition 5.1), e.g. `v: k^2*cos(k)`")
        .reference("Definition 5.1")
        .statement(&if rough.is_empty() {
            "v is built from smooth functions only (no abs, sign, min, max, sqrt)".into()
        } else {
            format!("v uses non-smooth {}", rough.join(", "))
        })
        .kind(CheckKind::Exact)
        .hard()
        .span(v_span),
    );
    // Definition 5.1: lim sup (1/s)∫₀ˢ v = +∞, lim inf = −∞
    if v_default {
        let s_hi = std::f64::consts::PI * (0.5 + 2.0 * 10.0);
        let s_lo = std::f64::consts::PI * (1.5 + 2.0 * 10.0);
        let (hi, lo) = (mean_k2cos(s_hi), mean_k2cos(s_lo));
        let mut up = Check::greater(hi, 0.0)
            .id("def5.1.limsup")
            .remedy(LIMIT_REMEDY)
            .reference("Definition 5.1 (proof in the design's doc comment)")
            .statement("v = k²cos k: (1/s)∫₀ˢ v = s − 2/s at s = π/2 + 2πm → +∞ (shown at m = 10)")
            .kind(CheckKind::Exact)
            .hard()
            .span(v_span);
        up.rhs = s_hi - 2.0 / s_hi;
        up.margin = hi - up.rhs;
        up.pass = (hi - up.rhs).abs() < 1e-9 * hi.abs();
        let mut down = Check::greater(lo, 0.0)
            .id("def5.1.liminf")
            .remedy(LIMIT_REMEDY)
            .reference("Definition 5.1 (proof in the design's doc comment)")
            .statement(
                "v = k²cos k: (1/s)∫₀ˢ v = −s + 2/s at s = 3π/2 + 2πm → −∞ (shown at m = 10)",
            )
            .kind(CheckKind::Exact)
            .hard()
            .span(v_span);
        down.rhs = -s_lo + 2.0 / s_lo;
        down.margin = down.rhs - lo;
        down.pass = (lo - down.rhs).abs() < 1e-9 * lo.abs();
        checks.push(up);
        checks.push(down);
    } else {
        let level = 100.0;
        let f = |x: f64| eval_v(a, v, x);
        let (hi, lo, reached) = sampled_means(&f, 200.0);
        checks.push(Check::greater(hi, level)
            .id("def5.1.limsup")
            .remedy(LIMIT_REMEDY)
            .reference("Definition 5.1")
            .statement(&format!("Sampled: max over s ∈ (0, {reached:.1}] of (1/s)∫₀ˢ v exceeds +{level} (a proxy for lim sup = +∞, not a proof)"))
            .kind(CheckKind::Sampled)
            .hard()
            .span(v_span));
        checks.push(Check::greater(-lo, level)
            .id("def5.1.liminf")
            .remedy(LIMIT_REMEDY)
            .reference("Definition 5.1")
            .statement(&format!("Sampled: −min over s ∈ (0, {reached:.1}] of (1/s)∫₀ˢ v exceeds {level} (a proxy for lim inf = −∞, not a proof)"))
            .kind(CheckKind::Sampled)
            .hard()
            .span(v_span));
    }
    derived.push(Derived {
        name: "alpha".into(),
        value: alpha,
        reference: "Remark 5.1: α = ∂σ/∂e_n".into(),
    });
    derived.push(Derived {
        name: "a".into(),
        value: a_const,
        reference: "σ̇ = θ + a·b·u + c_η·η".into(),
    });
    derived.push(Derived {
        name: "eps".into(),
        value: eps,
        reference: "(5.3)".into(),
    });
    derived.push(Derived {
        name: "k0".into(),
        value: k0,
        reference: "k(0) (the thesis does not state it; 0 unless given)".into(),
    });
    let a = &m.arena;
    let laws = vec![
        ("sigma".to_string(), a.display(dynamics.sigma)),
        ("theta".to_string(), a.display(dynamics.theta)),
        ("v".to_string(), a.display(v)),
        (
            "z".to_string(),
            format!(
                "{} + ({})*sign({a_const}*sigma)",
                a.display(z_c),
                a.display(z_gain)
            ),
        ),
        ("u".to_string(), "v(k)*z".to_string()),
        ("dk/dt".to_string(), format!("{a_const}*sigma*z")),
    ];
    let report = DesignReport {
        name: m.name.clone(),
        chapter: 5,
        scheme: "nussbaum".into(),
        checks,
        derived,
        laws,
    };
    let program = match nussbaum_program(
        m,
        dynamics.sigma,
        z_c,
        z_gain,
        v,
        k,
        a_const,
        k0,
        &report.laws,
    ) {
        Ok(p) => p,
        Err(e) => {
            diags.error(m.scheme.span, e);
            return None;
        }
    };
    Some(Designed {
        report,
        program,
        detail: Design::Nussbaum(NussbaumDesign {
            sigma: dynamics.sigma,
            z_c,
            z_gain,
            a: a_const,
            v,
            k,
            k0,
        }),
    })
}

/// u = v(k)·z with z = z_c + z_gain·sign(aσ), k ← k + T_s·a·σ·z (forward Euler of k̇ = aσz); a
/// step that overflows (hostile measurements) keeps the last finite k instead of poisoning every
/// later sample. Nothing depends on the sign of b.
#[allow(clippy::too_many_arguments)]
fn nussbaum_program(
    m: &Model,
    sigma_e: Id,
    z_c_e: Id,
    z_gain_e: Id,
    v_e: Id,
    k_sym: Id,
    a: f64,
    k0: f64,
    laws: &[(String, String)],
) -> Result<Program, String> {
    use super::common::program::{all_finite, standard_outputs, ModelProgram};
    use crate::program::{Binding, Call, Ty, Var};
    let mut mp = ModelProgram::new(
        m,
        "Nussbaum-gain adaptive VSC for an unknown control direction, thesis (5.2)–(5.3), Remark 5.1",
        laws,
    );
    let (prologue, epilogue) = (mp.prologue(), mp.epilogue());
    let b = &mut mp.b;
    let k = b.real_reg("k", k0);
    let k_now = b.real("__k");
    b.bind(k_sym, Binding::Var(Var::Local(k_now)));
    let (sigma, z_c, z_gain, v) = (
        b.real("sigma"),
        b.real("__z_c"),
        b.real("__z_gain"),
        b.real("__v"),
    );
    let (sw, z, u_c, u_s, u, k_next) = (
        b.real("__sw"),
        b.real("__z"),
        b.real("u_c"),
        b.real("u_s"),
        b.real("__u"),
        b.real("__k_next"),
    );
    let mut body = prologue;
    body.push(Stmt::Let(k_now, Expr::reg(k)));
    body.push(Stmt::Eval(vec![
        (sigma, sigma_e),
        (z_c, z_c_e),
        (z_gain, z_gain_e),
        (v, v_e),
    ]));
    // sign(a·σ); a = ±1 (σ = ±e for n = 1) without the multiplication
    let a_sigma = if a == 1.0 {
        Expr::local(sigma)
    } else if a == -1.0 {
        Expr::local(sigma).neg()
    } else {
        Expr::Real(a).mul(Expr::local(sigma))
    };
    body.push(Stmt::Let(sw, Expr::call(Call::Sign, vec![a_sigma])));
    body.push(Stmt::Let(
        z,
        Expr::local(z_c).add(Expr::local(z_gain).mul(Expr::local(sw))),
    ));
    body.push(Stmt::Let(u_c, Expr::local(v).mul(Expr::local(z_c))));
    body.push(Stmt::Let(
        u_s,
        Expr::local(v).mul(Expr::local(z_gain)).mul(Expr::local(sw)),
    ));
    body.push(Stmt::Let(u, Expr::local(v).mul(Expr::local(z))));
    body.push(Stmt::FaultUnless(all_finite(&[u, sigma, u_c])));
    body.push(Stmt::Let(
        k_next,
        Expr::local(k_now).add(
            Expr::Real(m.sample_time * a)
                .mul(Expr::local(sigma))
                .mul(Expr::local(z)),
        ),
    ));
    body.push(Stmt::If(
        Expr::local(k_next).is_finite(),
        vec![Stmt::Set(k, Expr::local(k_next))],
        Vec::new(),
    ));
    body.extend(epilogue);
    b.task("control", 1, body);
    standard_outputs(
        b,
        u,
        sigma,
        u_c,
        u_s,
        "The part v(k)·z_c of u that does not switch (z = z_c + z_gain·sign(aσ), u = v(k)·z).",
    );
    b.output(
        "k",
        "The adaptive gain k used in this sample.",
        Ty::Real,
        Expr::local(k_now),
    )
    .output(
        "v",
        "The Nussbaum function value v(k).",
        Ty::Real,
        Expr::local(v),
    )
    .output("z", "z of (5.3): u = v(k)·z.", Ty::Real, Expr::local(z));
    b.accessor(
        "gain",
        "The adaptive gain k the next sample will use.",
        Ty::Real,
        Expr::reg(k),
    );
    mp.b.finish().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form of the doc comment against the quadrature the sampled check uses.
    #[test]
    fn closed_form_mean_of_k2cos_matches_quadrature() {
        let v = |k: f64| Some(k * k * k.cos());
        for s_max in [1.0, 10.0, 64.4, 120.0] {
            let (_, _, reached) = sampled_means(&v, s_max);
            let mut integral = 0.0;
            let h = 1e-3;
            let mut s = 0.0;
            while s < reached - 0.5 * h {
                integral +=
                    h / 6.0 * (v(s).unwrap() + 4.0 * v(s + 0.5 * h).unwrap() + v(s + h).unwrap());
                s += h;
            }
            let exact = mean_k2cos(s);
            assert!(
                (integral / s - exact).abs() < 1e-6 * (1.0 + exact.abs()),
                "s = {s}"
            );
        }
        // the swings of Definition 5.1 grow like s
        let (hi, lo, _) = sampled_means(&v, 200.0);
        assert!(hi > 190.0 && lo < -190.0, "{hi} {lo}");
    }

    /// A function that is not Nussbaum: the mean of k² only grows, never swings below 0.
    #[test]
    fn k_squared_has_no_negative_swing() {
        let (hi, lo, _) = sampled_means(&|k: f64| Some(k * k), 200.0);
        assert!(hi > 100.0 && lo > -1e-6, "{hi} {lo}");
    }
}

//! Properties of the declared robot model the chapter-7 proofs rest on: M symmetric, M ≻ 0 over
//! the joint domain and the parameter box (leading principal minors by interval arithmetic with
//! bisection), Ṁ − 2C skew-symmetric (symbolic zero, else sampled), and λ̄_max(M) for (7.19).
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use crate::design::checks::{Check, CheckKind};
use crate::ir::Model;
use crate::sym::{Arena, Id};
use solvers::interval::Interval;

/// The remedy of an inertia matrix that is not positive definite.
const POSDEF_REMEDY: &str = "check M: an inertia matrix is positive definite for every configuration; a sign or a missing inertia term makes a leading minor non-positive";

/// Joint-angle domain of the sound checks.
pub const Q_DOMAIN: (f64, f64) = (-std::f64::consts::PI, std::f64::consts::PI);
/// Velocity box for the sampled skew check.
const DQ_SAMPLE: f64 = 10.0;
/// Boxes the bisection of one minor may visit.
const MAX_BOXES: usize = 20_000;

/// A deterministic generator for the sampled checks (no dependency, reproducible reports).
pub struct Lcg(u64);
impl Lcg {
    /// Seeded generator.
    pub fn new(seed: u64) -> Lcg {
        Lcg(seed)
    }
    /// Uniform in [lo, hi].
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (self.0 >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// Symbols that vary in the sound checks: q over [−π, π], parameters over their intervals.
fn boxes(m: &Model) -> Vec<(Id, Interval)> {
    let mut v: Vec<(Id, Interval)> = m
        .q()
        .iter()
        .map(|s| (s.id, Interval::new(Q_DOMAIN.0, Q_DOMAIN.1)))
        .collect();
    v.extend(m.params.iter().map(|p| (p.sym.id, p.interval)));
    v
}

/// Interval Cholesky of M over each box of a bisection of `dom`: (proved, smallest pivot² lower
/// bound over the proved boxes, or a refuting value ≤ 0).
pub fn prove_posdef(a: &Arena, mass: &[Vec<Id>], dom: &[(Id, Interval)]) -> (bool, f64) {
    let n = mass.len();
    let vars: Vec<(Id, Interval)> = dom
        .iter()
        .copied()
        .filter(|(s, i)| mass.iter().flatten().any(|&e| a.depends_on(e, *s)) && i.width() > 0.0)
        .collect();
    let mut stack = vec![vars.iter().map(|v| v.1).collect::<Vec<_>>()];
    let mut visited = 0;
    let mut lowest = f64::INFINITY;
    while let Some(b) = stack.pop() {
        visited += 1;
        if visited > MAX_BOXES {
            return (false, f64::NEG_INFINITY);
        }
        let env = |s: Id| {
            vars.iter()
                .position(|v| v.0 == s)
                .map(|k| b[k])
                .or_else(|| dom.iter().find(|f| f.0 == s).map(|f| f.1))
        };
        let mut ok = true;
        let mut mm = vec![vec![Interval::point(0.0); n]; n];
        for i in 0..n {
            for j in 0..n {
                match a.eval_interval(mass[i][j], &env) {
                    Ok(v) if v.is_finite() => mm[i][j] = v,
                    _ => return (false, f64::NAN),
                }
            }
        }
        // Cholesky: L_jj² = M_jj − Σ L_jk², L_ij = (M_ij − Σ L_ik L_jk)/L_jj
        let mut l = vec![vec![Interval::point(0.0); n]; n];
        let mut box_low = f64::INFINITY;
        for j in 0..n {
            let mut d = mm[j][j];
            for k in 0..j {
                d = d - l[j][k].sqr();
            }
            if d.lo <= 0.0 {
                ok = false;
                break;
            }
            box_low = box_low.min(d.lo);
            let ljj = d.sqrt();
            l[j][j] = ljj;
            for i in j + 1..n {
                let mut x = mm[i][j];
                for k in 0..j {
                    x = x - l[i][k] * l[j][k];
                }
                l[i][j] = x / ljj;
            }
        }
        if ok {
            lowest = lowest.min(box_low);
            continue;
        }
        // refute at the box centre (plain Cholesky)
        let mid = |s: Id| env(s).map(|i| i.mid());
        let mut c = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                c[i][j] = a.eval(mass[i][j], &mid).unwrap_or(f64::NAN);
            }
        }
        if let Some(p) = plain_cholesky_min_pivot(&c) {
            if p.is_nan() || p <= 0.0 {
                return (false, p);
            }
        }
        let Some((k, _)) = b
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.width().total_cmp(&y.1.width()))
        else {
            return (false, 0.0);
        };
        let (lo, hi) = b[k].split();
        let mut bl = b.clone();
        bl[k] = lo;
        let mut br = b;
        br[k] = hi;
        stack.push(bl);
        stack.push(br);
    }
    (true, lowest)
}

/// Vertices of the box of the parameters every entry of M is affine in (at most this many).
const MAX_VERTICES: usize = 64;

/// The interval parameters in which every entry of M is affine (∂²M_ij/∂p² simplifies to 0).
fn affine_params(a: &mut Arena, mass: &[Vec<Id>], dom: &[(Id, Interval)], nq: usize) -> Vec<usize> {
    let mut out = Vec::new();
    for (k, &(p, iv)) in dom.iter().enumerate().skip(nq) {
        // a declared constant is a point up to outward rounding
        if iv.width() <= 1e-9 * iv.lo.abs().max(iv.hi.abs()).max(1.0) {
            continue;
        }
        let affine = mass.iter().flatten().all(|&e| {
            let d2 = a.diff(e, p).and_then(|d| a.diff(d, p));
            d2.is_ok_and(|d| {
                let d = simplified(a, d);
                a.as_const(d) == Some(0.0)
            })
        });
        if affine {
            out.push(k);
        }
    }
    out
}

/// M ≻ 0 by the vertex argument: M is multi-affine in the parameters `affine`, so on their box
/// M is a convex combination (weights Π t_i or 1 − t_i, all ≥ 0) of its values at the vertices,
/// and a convex combination of positive definite matrices is positive definite. Each vertex is
/// then proved over the remaining variables (q and any other parameter) by [`prove_posdef`].
/// Returns None when there are too many vertices, else (proved, smallest pivot bound).
fn prove_posdef_vertices(
    a: &Arena,
    mass: &[Vec<Id>],
    dom: &[(Id, Interval)],
    affine: &[usize],
) -> Option<(bool, f64)> {
    let count = 1usize.checked_shl(u32::try_from(affine.len()).ok()?)?;
    if affine.is_empty() || count > MAX_VERTICES {
        return None;
    }
    let mut lowest = f64::INFINITY;
    for v in 0..count {
        let mut d = dom.to_vec();
        for (bit, &k) in affine.iter().enumerate() {
            let iv = d[k].1;
            let x = if v >> bit & 1 == 1 { iv.hi } else { iv.lo };
            d[k].1 = Interval::point(x);
        }
        let (ok, low) = prove_posdef(a, mass, &d);
        if !ok {
            return Some((false, low));
        }
        lowest = lowest.min(low);
    }
    Some((true, lowest))
}

/// Smallest pivot of a plain Cholesky (None if it is not square).
fn plain_cholesky_min_pivot(m: &[Vec<f64>]) -> Option<f64> {
    let n = m.len();
    let mut l = vec![vec![0.0; n]; n];
    let mut low = f64::INFINITY;
    for j in 0..n {
        let d = m[j][j] - (0..j).map(|k| l[j][k] * l[j][k]).sum::<f64>();
        low = low.min(d);
        if d.is_nan() || d <= 0.0 {
            return Some(d);
        }
        l[j][j] = d.sqrt();
        for i in j + 1..n {
            l[i][j] = (m[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>()) / l[j][j];
        }
    }
    Some(low)
}

fn simplified(a: &mut Arena, e: Id) -> Id {
    a.simplify(e).map(|r| r.0).unwrap_or(e)
}

/// Evaluate at random points of q ∈ [−π, π], q̇ ∈ [−10, 10], parameters in their intervals;
/// the largest |e| relative to `scale`.
fn sampled_max(a: &Arena, m: &Model, es: &[Id], scale: &[Id], n: usize) -> f64 {
    let mut rng = Lcg::new(0x5eed_0007);
    let mut worst: f64 = 0.0;
    for _ in 0..n {
        let mut vals: Vec<(Id, f64)> = Vec::new();
        for s in m.q() {
            vals.push((s.id, rng.uniform(Q_DOMAIN.0, Q_DOMAIN.1)));
        }
        for s in m.dq() {
            vals.push((s.id, rng.uniform(-DQ_SAMPLE, DQ_SAMPLE)));
        }
        for p in &m.params {
            vals.push((p.sym.id, rng.uniform(p.interval.lo, p.interval.hi)));
        }
        let env = |s: Id| vals.iter().find(|v| v.0 == s).map(|v| v.1);
        let sc: f64 = scale
            .iter()
            .map(|&x| a.eval(x, &env).map(f64::abs).unwrap_or(f64::NAN))
            .fold(1e-300, f64::max);
        for &e in es {
            let v = a.eval(e, &env).map(f64::abs).unwrap_or(f64::NAN);
            worst = worst.max(if v.is_nan() { f64::INFINITY } else { v / sc });
        }
    }
    worst
}

/// The model checks, and λ̄_max (an upper bound of the largest eigenvalue of M over the box).
pub fn model_checks(m: &mut Model) -> (Vec<Check>, f64) {
    let rp = m.robot_plant();
    let (q_syms, dq_syms) = (m.q().to_vec(), m.dq().to_vec());
    let n = m.joints();
    let span = m.plant_span;
    let mut checks = Vec::new();
    let mass: Vec<Vec<Id>> = {
        let a = &mut m.arena;
        rp.mass
            .iter()
            .map(|r| r.iter().map(|&e| simplified(a, e)).collect())
            .collect()
    };
    // symmetry
    let mut asym = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            if mass[i][j] != mass[j][i] {
                let d = m.arena.sub(mass[i][j], mass[j][i]);
                asym.push(simplified(&mut m.arena, d));
            }
        }
    }
    let asym: Vec<Id> = asym
        .into_iter()
        .filter(|&d| m.arena.as_const(d) != Some(0.0))
        .collect();
    let all_m: Vec<Id> = mass.iter().flatten().copied().collect();
    let (kind, worst) = if asym.is_empty() {
        (CheckKind::Exact, 0.0)
    } else {
        (
            CheckKind::Sampled,
            sampled_max(&m.arena, m, &asym, &all_m, 400),
        )
    };
    checks.push(
        Check::at_least(1e-9, worst)
            .id("robot.M.symmetric")
            .remedy(
                "write M with M_ij = M_ji (the inertia matrix of a mechanical system is symmetric)",
            )
            .reference("(7.1)")
            .statement("M(q) = M(q)ᵀ (max |M_ij − M_ji| relative to max |M_kl|)")
            .kind(kind)
            .hard()
            .span(span),
    );
    // positive definiteness: interval Cholesky over boxes of (q, parameters)
    let dom = boxes(m);
    let (mut all, mut min_pivot) = prove_posdef(&m.arena, &mass, &dom);
    let mut by_vertices = false;
    if !all && min_pivot == f64::NEG_INFINITY {
        // the plain bisection ran out: retry with the multi-affine parameters at their vertices
        let affine = affine_params(&mut m.arena, &mass, &dom, n);
        if let Some((ok, low)) = prove_posdef_vertices(&m.arena, &mass, &dom, &affine) {
            (all, min_pivot, by_vertices) = (ok, low, true);
        }
    }
    if !all && min_pivot == f64::NEG_INFINITY {
        // the bisection budget ran out without a counterexample: say so and sample instead
        let mut rng = Lcg::new(0x09d7);
        let mut low = f64::INFINITY;
        for _ in 0..4000 {
            let vals: Vec<(Id, f64)> = dom
                .iter()
                .map(|(s, i)| (*s, rng.uniform(i.lo, i.hi)))
                .collect();
            let env = |s: Id| vals.iter().find(|v| v.0 == s).map(|v| v.1);
            let c: Vec<Vec<f64>> = mass
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|&e| m.arena.eval(e, &env).unwrap_or(f64::NAN))
                        .collect()
                })
                .collect();
            low = low.min(plain_cholesky_min_pivot(&c).unwrap_or(f64::NAN));
        }
        checks.push(Check::greater(low, 0.0)
            .id("robot.M.posdef")
            .remedy(POSDEF_REMEDY)
            .reference("(7.1), (7.15)")
            .statement("M(q) ≻ 0 for q ∈ [−π, π]ⁿ and every parameter in its interval: the interval-Cholesky bisection ran out of its box budget, so this is SAMPLED: smallest Cholesky pivot over 4000 random (q, parameter) points")
            .kind(CheckKind::Sampled)
            .hard()
            .span(span));
    } else if by_vertices {
        checks.push(Check::greater(if all { min_pivot } else { min_pivot.min(0.0) }, 0.0)
            .id("robot.M.posdef")
            .remedy(POSDEF_REMEDY)
            .reference("(7.1), (7.15)")
            .statement("M(q) ≻ 0 for q ∈ [−π, π]ⁿ and every parameter in its interval: M is multi-affine in the uncertain parameters, so positive definiteness at the vertices of their box implies it on the box (convex combination); each vertex by interval Cholesky (Alefeld–Mayer) on a bisection of q; lhs = smallest pivot lower bound")
            .kind(CheckKind::Interval)
            .hard()
            .span(span));
    } else {
        checks.push(Check::greater(if all { min_pivot } else { min_pivot.min(0.0) }, 0.0)
            .id("robot.M.posdef")
            .remedy(POSDEF_REMEDY)
            .reference("(7.1), (7.15)")
            .statement("M(q) ≻ 0 for q ∈ [−π, π]ⁿ and every parameter in its interval: interval Cholesky (feasible ⇒ every symmetric matrix of the interval matrix is positive definite, Alefeld–Mayer) on a bisection of the box; lhs = smallest pivot lower bound")
            .kind(CheckKind::Interval)
            .hard()
            .span(span));
    }
    // Ṁ − 2C skew: N + Nᵀ = 0 with N = Σ_k ∂M/∂q_k q̇_k − 2C
    let mut nmat = vec![vec![m.arena.num(0.0); n]; n];
    for i in 0..n {
        for j in 0..n {
            let mut md = m.arena.num(0.0);
            for k in 0..n {
                let d = m.arena.diff(rp.mass[i][j], q_syms[k].id).unwrap_or(md);
                let t = m.arena.mul(d, dq_syms[k].id);
                md = m.arena.add(md, t);
            }
            let two = m.arena.num(2.0);
            let two_c = m.arena.mul(two, rp.coriolis[i][j]);
            nmat[i][j] = m.arena.sub(md, two_c);
        }
    }
    let mut sym_parts = Vec::new();
    for i in 0..n {
        for j in i..n {
            let s = m.arena.add(nmat[i][j], nmat[j][i]);
            let s = simplified(&mut m.arena, s);
            if m.arena.as_const(s) != Some(0.0) {
                sym_parts.push(s);
            }
        }
    }
    let scale: Vec<Id> = nmat.iter().flatten().copied().collect();
    let (kind, worst) = if sym_parts.is_empty() {
        (CheckKind::Exact, 0.0)
    } else {
        (
            CheckKind::Sampled,
            sampled_max(&m.arena, m, &sym_parts, &scale, 400),
        )
    };
    checks.push(Check::at_least(1e-9, worst)
        .id("robot.skew")
        .remedy("derive C from the Christoffel symbols of M (C_kj = Σ_i ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i), or use `planar_revolute`; the proofs (7.15)–(7.16) need Ṁ − 2C skew")
        .reference("(7.15)–(7.16)")
        .statement("Ṁ − 2C is skew-symmetric: (Ṁ − 2C) + (Ṁ − 2C)ᵀ = 0 (symbolic zero when Exact; otherwise max relative |entry| over 400 random (q, q̇, parameter) points)")
        .kind(kind)
        .hard()
        .span(span));
    // λ_max(M) ≤ max_i Σ_j |M_ij| (Gershgorin), bounded over the box by interval arithmetic
    let mut lam = 0.0_f64;
    for row in &mass {
        let mut s = m.arena.num(0.0);
        for &e in row {
            let ab = m.arena.abs(e);
            s = m.arena.add(s, ab);
        }
        let env = |x: Id| dom.iter().find(|d| d.0 == x).map(|d| d.1);
        let v = m
            .arena
            .eval_interval(s, &env)
            .map(|i| i.hi)
            .unwrap_or(f64::INFINITY);
        lam = lam.max(v);
    }
    (checks, lam)
}

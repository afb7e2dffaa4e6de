//! A state-dependent P(x_s) for the Riccati inequality (3.25) (thesis §3.5 Example 2, where
//! r1(x11) and C1(x11) depend on one null-space state, the *scheduling* variable x_s).
//!
//! At design time (3.25) is solved on a uniform grid of x_s over the declared domain; the
//! generated controller interpolates the nodes linearly (a const table, clamped at the ends).
//! Between grid points the inequality is *certified* for the piecewise-linear P̂ actually used:
//! on each cell P̂(θ) = P_a + θ(P_b − P_a), x_s = x_a + θh, θ ∈ [0, 1], the residual
//!
//! ```text
//! R(θ) = ½(P̂G1 + G1ᵀP̂) − P̂·M(x_s)·P̂ + I,   M = B1B1ᵀ/r1(x_s) − C1C1ᵀ(x_s)/(4ρ1²)
//! ```
//!
//! is enclosed in an interval matrix (outward-rounded interval arithmetic, sub-cells bisected
//! up to [`MAX_DEPTH`] times) whose λmax upper bound (closed form for 2×2, Gershgorin above)
//! must be negative. Where a cell fails at the deepest level the whole grid is refined (doubled).
//!
//! Why the nodes are not the exact solutions of the *equation*: R is concave in P (−P̂MP̂ with
//! M ⪰ 0), so interpolating solutions with R = 0 gives R ⪰ 0 between nodes. The nodes are
//! therefore the stabilising solutions with I replaced by (1 + κ)I, i.e. R(P_i) = −κI, and κ
//! (the `margin` option) is what the interpolation error is allowed to eat. Node entries are
//! rounded to f32 before certifying, so the f32 and the f64 controllers carry the certified table.
//!
//! What this does *not* certify: (3.25) contains ½Ṗ, and for P(x_s) along a trajectory
//! Ṗ = (∂P/∂x_s)·ẋ_s. The thesis sets Ṗ = 0 for its closed form. Here the certified margin and
//! the largest slope ‖∂P̂/∂x_s‖ are reported, which give the rate |ẋ_s| up to which (3.25)
//! including ½Ṗ holds; the caller checks that against an enclosure of ẋ_s over the domain.

// The residual is written with the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::bound::eig_upper;
use crate::design::common::riccati::care::solve_thesis_riccati;
use crate::sym::{Arena, Id};
use nalgebra::DMatrix;
use solvers::interval::Interval;

/// Bisection depth of a cell during certification (2^6 = 64 sub-cells at most).
pub const MAX_DEPTH: u32 = 6;

/// Grid sizes tried in turn (nodes, including both ends).
pub const GRIDS: [usize; 6] = [17, 33, 65, 129, 257, 513];

/// The certified table.
#[derive(Clone, Debug)]
pub struct PTable {
    /// The scheduling state's symbol.
    pub var: Id,
    /// Its name.
    pub var_name: String,
    /// First node.
    pub lo: f64,
    /// Last node.
    pub hi: f64,
    /// P at each node (entries f32-representable), `nodes.len()` ≥ 2.
    pub nodes: Vec<DMatrix<f64>>,
    /// κ: R(P_i) = −κI at the nodes.
    pub kappa: f64,
    /// Certified: λmax(R(P̂(x), x)) ≤ −margin over [lo, hi] (margin > 0).
    pub margin: f64,
    /// Sound upper bound of ‖∂P̂/∂x_s‖₂ over the cells (Frobenius norm of the slopes).
    pub slope: f64,
    /// Smallest eigenvalue over the nodes (P̂ ≻ 0 between them by convexity).
    pub min_eig: f64,
    /// Interval boxes evaluated by the accepted certification.
    pub boxes: usize,
    /// Grids that were tried and failed before the accepted one.
    pub refinements: usize,
}

impl PTable {
    /// Grid spacing.
    pub fn h(&self) -> f64 {
        (self.hi - self.lo) / (self.nodes.len() - 1) as f64
    }

    /// P̂(x): the linear interpolation the generated code computes, clamped at the ends.
    pub fn at(&self, x: f64) -> DMatrix<f64> {
        let cells = self.nodes.len() - 1;
        let u = ((x - self.lo) / self.h()).clamp(0.0, cells as f64);
        let c = (u.floor() as usize).min(cells - 1);
        let f = u - c as f64;
        &self.nodes[c] * (1.0 - f) + &self.nodes[c + 1] * f
    }
}

/// Why no certified table exists.
#[derive(Clone, Debug)]
pub enum ScheduleError {
    /// r1, C1C1ᵀ could not be evaluated.
    Eval(String),
    /// (3.25) has no stabilising solution at a node.
    NoSolution {
        /// The node.
        at: f64,
        /// The solver's status.
        status: String,
    },
    /// The finest grid still has a cell with a non-negative residual bound.
    NotCertified {
        /// Nodes of the finest grid.
        nodes: usize,
        /// The worst cell.
        cell: (f64, f64),
        /// Its λmax upper bound.
        bound: f64,
    },
}

/// The data of (3.25) with a scheduled P.
pub struct Problem<'a> {
    /// G1.
    pub g: &'a DMatrix<f64>,
    /// B1.
    pub b: &'a DMatrix<f64>,
    /// ρ1.
    pub rho: f64,
    /// r1(x_s).
    pub r1: Id,
    /// C1C1ᵀ(x_s), symmetric.
    pub w: &'a [Vec<Id>],
    /// x_s.
    pub var: Id,
    /// Its name.
    pub var_name: &'a str,
    /// The domain of x_s.
    pub range: Interval,
    /// κ.
    pub kappa: f64,
}

fn round_f32(v: f64) -> f64 {
    v as f32 as f64
}

/// M = B1B1ᵀ/r1 − C1C1ᵀ/(4ρ1²) as expressions.
fn m_exprs(a: &mut Arena, p: &Problem) -> Vec<Vec<Id>> {
    let n = p.g.nrows();
    let bbt = p.b * p.b.transpose();
    let mut m = vec![vec![Id::NONE; n]; n];
    let c = a.num(1.0 / (4.0 * p.rho * p.rho));
    for i in 0..n {
        for j in 0..n {
            let k = a.num(bbt[(i, j)]);
            let t1 = a.div(k, p.r1);
            let t2 = a.mul(c, p.w[i][j]);
            let e = a.sub(t1, t2);
            m[i][j] = a.simplify(e).map(|r| r.0).unwrap_or(e);
        }
    }
    m
}

fn node(a: &Arena, p: &Problem, x: f64) -> Result<DMatrix<f64>, ScheduleError> {
    let n = p.g.nrows();
    let env = |s: Id| (s == p.var).then_some(x);
    let ev = |e: Id| {
        a.eval(e, &env)
            .map_err(|e| ScheduleError::Eval(e.to_string()))
    };
    let r1 = ev(p.r1)?;
    let mut w = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            w[(i, j)] = ev(p.w[i][j])?;
        }
    }
    // (1+κ)·M in the thesis form: r1/(1+κ), ρ1/√(1+κ); then P = (1+κ)P̃ has R(P) = −κI.
    let s = 1.0 + p.kappa;
    let sol = solve_thesis_riccati(p.g, p.b, r1 / s, p.rho / s.sqrt(), &w).map_err(|e| {
        ScheduleError::NoSolution {
            at: x,
            status: e.to_string(),
        }
    })?;
    if !sol.status.is_stabilising() {
        return Err(ScheduleError::NoSolution {
            at: x,
            status: format!("{:?} (residual {:.2e})", sol.status, sol.residual),
        });
    }
    let mut pm = sol.x * s;
    for i in 0..n {
        for j in i..n {
            let v = round_f32(0.5 * (pm[(i, j)] + pm[(j, i)]));
            pm[(i, j)] = v;
            pm[(j, i)] = v;
        }
    }
    Ok(pm)
}

/// Upper bound of λmax(R) over θ ∈ [t0, t1] of the cell (P_a, P_b) on [x_a, x_a + h].
#[allow(clippy::too_many_arguments)]
fn cell_bound(
    a: &Arena,
    p: &Problem,
    m: &[Vec<Id>],
    xa: f64,
    h: f64,
    pa: &DMatrix<f64>,
    pb: &DMatrix<f64>,
    (t0, t1): (f64, f64),
) -> Result<f64, ScheduleError> {
    let n = p.g.nrows();
    let th = Interval::new(t0, t1);
    let x = Interval::point(xa) + th * h;
    let env = |s: Id| (s == p.var).then_some(x);
    let mut mi = vec![vec![Interval::point(0.0); n]; n];
    for i in 0..n {
        for j in 0..n {
            mi[i][j] = a
                .eval_interval(m[i][j], &env)
                .map_err(|e| ScheduleError::Eval(e.to_string()))?;
        }
    }
    let pi: Vec<Vec<Interval>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| Interval::point(pa[(i, j)]) + th * (pb[(i, j)] - pa[(i, j)]))
                .collect()
        })
        .collect();
    // MP first, then R = ½(PG + GᵀP) − P(MP) + I
    let mut mp = vec![vec![Interval::point(0.0); n]; n];
    for i in 0..n {
        for j in 0..n {
            let mut s = Interval::point(0.0);
            for k in 0..n {
                s = s + mi[i][k] * pi[k][j];
            }
            mp[i][j] = s;
        }
    }
    let mut r = vec![vec![Interval::point(0.0); n]; n];
    for i in 0..n {
        for j in 0..n {
            let mut s = Interval::point(if i == j { 1.0 } else { 0.0 });
            for k in 0..n {
                s = s + 0.5 * (pi[i][k] * p.g[(k, j)] + p.g[(k, i)] * pi[k][j]);
                s = s - pi[i][k] * mp[k][j];
            }
            r[i][j] = s;
        }
    }
    // symmetric by construction up to the interval over-approximation: take the hull
    for i in 0..n {
        for j in i + 1..n {
            let hull = r[i][j].hull(r[j][i]);
            r[i][j] = hull;
            r[j][i] = hull;
        }
    }
    Ok(eig_upper(&r))
}

/// Certify one cell by bisection; returns (λmax bound, boxes) or the failing bound.
#[allow(clippy::too_many_arguments)]
fn certify_cell(
    a: &Arena,
    p: &Problem,
    m: &[Vec<Id>],
    xa: f64,
    h: f64,
    pa: &DMatrix<f64>,
    pb: &DMatrix<f64>,
) -> Result<Result<(f64, usize), f64>, ScheduleError> {
    // (θ-span, depth, bound inherited from the parent box: it covers the child too)
    let mut stack = vec![((0.0, 1.0), 0u32, f64::INFINITY)];
    let (mut worst, mut boxes) = (f64::NEG_INFINITY, 0usize);
    while let Some((span, depth, parent)) = stack.pop() {
        let ub = cell_bound(a, p, m, xa, h, pa, pb, span)?.min(parent);
        boxes += 1;
        // keep bisecting a box that is negative but not by κ/2, so that the reported margin
        // says how much room is proven, not merely that the sign is
        if ub < -0.5 * p.kappa || (ub < 0.0 && depth == MAX_DEPTH) {
            worst = worst.max(ub);
        } else if depth < MAX_DEPTH {
            let mid = 0.5 * (span.0 + span.1);
            stack.push(((span.0, mid), depth + 1, ub));
            stack.push(((mid, span.1), depth + 1, ub));
        } else {
            return Ok(Err(ub));
        }
    }
    Ok(Ok((worst, boxes)))
}

/// Solve on successively finer grids until every cell is certified.
pub fn build(a: &mut Arena, p: &Problem) -> Result<PTable, ScheduleError> {
    let m = m_exprs(a, p);
    let a: &Arena = a;
    let (lo, hi) = (p.range.lo, p.range.hi);
    let mut last = None;
    for (tried, &count) in GRIDS.iter().enumerate() {
        let h = (hi - lo) / (count - 1) as f64;
        let xs: Vec<f64> = (0..count)
            .map(|i| {
                if i + 1 == count {
                    hi
                } else {
                    lo + h * i as f64
                }
            })
            .collect();
        let nodes = xs
            .iter()
            .map(|&x| node(a, p, x))
            .collect::<Result<Vec<_>, _>>()?;
        let (mut worst, mut boxes, mut failed) = (f64::NEG_INFINITY, 0usize, None);
        for c in 0..count - 1 {
            match certify_cell(a, p, &m, xs[c], xs[c + 1] - xs[c], &nodes[c], &nodes[c + 1])? {
                Ok((ub, b)) => {
                    worst = worst.max(ub);
                    boxes += b;
                }
                Err(ub) => {
                    failed = Some(((xs[c], xs[c + 1]), ub));
                    break;
                }
            }
        }
        if let Some((cell, bound)) = failed {
            last = Some(ScheduleError::NotCertified {
                nodes: count,
                cell,
                bound,
            });
            continue;
        }
        let mut slope: f64 = 0.0;
        for c in 0..count - 1 {
            let d = (&nodes[c + 1] - &nodes[c]).norm() / (xs[c + 1] - xs[c]);
            slope = slope.max(d * (1.0 + 1e-12));
        }
        let min_eig = nodes
            .iter()
            .map(|pn| pn.clone().symmetric_eigenvalues().min())
            .fold(f64::INFINITY, f64::min);
        return Ok(PTable {
            var: p.var,
            var_name: p.var_name.to_string(),
            lo,
            hi,
            nodes,
            kappa: p.kappa,
            margin: -worst,
            slope,
            min_eig,
            boxes,
            refinements: tried,
        });
    }
    Err(last.unwrap_or(ScheduleError::Eval("no grid".into())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    /// Example 2: r1 = 4ρ1²/(1 + x²)², C1C1ᵀ = diag((1 + x²)², 0.25), ρ1 = 0.3.
    fn ex2(a: &mut Arena, kappa: f64) -> Result<PTable, ScheduleError> {
        let x = a.sym("x11");
        let one = a.num(1.0);
        let x2 = a.powi(x, 2);
        let c = a.add(one, x2);
        let c2 = a.powi(c, 2);
        let k = a.num(4.0 * 0.09);
        let r1 = a.div(k, c2);
        let z = a.num(0.0);
        let q = a.num(0.25);
        let w = vec![vec![c2, z], vec![z, q]];
        let g = dmatrix![0.0, 1.0; -2.0, -4.0];
        let b = DMatrix::identity(2, 2);
        build(
            a,
            &Problem {
                g: &g,
                b: &b,
                rho: 0.3,
                r1,
                w: &w,
                var: x,
                var_name: "x11",
                range: Interval::new(-2.0, 2.0),
                kappa,
            },
        )
    }

    #[test]
    fn example2_table_is_certified_and_positive() {
        let mut a = Arena::new();
        let t = ex2(&mut a, 0.01).expect("certified");
        assert!(t.margin > 0.0 && t.margin <= 0.01, "{}", t.margin);
        assert!(t.min_eig > 0.0);
        assert!(t.nodes.len() >= 17);
    }

    #[test]
    fn no_margin_cannot_be_certified() {
        // κ = 0: R(P_i) = 0 at the nodes and R ⪰ 0 in between (concavity): must not certify.
        let mut a = Arena::new();
        assert!(matches!(
            ex2(&mut a, 0.0),
            Err(ScheduleError::NotCertified { .. })
        ));
    }
}

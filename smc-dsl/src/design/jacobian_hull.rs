//! The interval hull of a Jacobian over the declared domain, and its vertices.
//!
//! Shared by the two designs that certify a Riccati inequality for a nonlinear drift with a
//! constant P: chapter 4 (Remark 4.4, f = F(e)e) and chapter 3 (Assumption 3.4,
//! g1 = f1(x1) − f1(x1d) = Ḡe1). Both rest on the same argument: by the mean-value theorem in
//! integral form, f(b) − f(a) = Ḡ(b − a) with Ḡ = ∫₀¹ ∂f/∂x(a + s(b − a)) ds, and when the segment
//! [a, b] lies in the domain box every entry of Ḡ lies in the interval enclosure of the same
//! entry of ∂f/∂x over that box. The Riccati residual is affine in Ḡ for a fixed P and λmax is
//! convex, so the worst case over the interval matrix sits at one of its vertices: a P that
//! certifies the inequality at every vertex certifies it along every such segment.

use super::common::bounds::eval_over_domain;
use crate::ir::Model;
use crate::sym::Id;
use nalgebra::DMatrix;
use solvers::interval::Interval;

/// The largest number of state-dependent Jacobian entries (2^MAX_VARYING LMI points).
pub const MAX_VARYING: usize = 8;

/// A state-dependent entry of the Jacobian with its enclosure over the domain.
#[derive(Clone, Debug)]
pub struct Varying {
    /// Row (equation).
    pub row: usize,
    /// Column (variable).
    pub col: usize,
    /// The symbolic entry.
    pub expr: Id,
    /// Lower end of its enclosure.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

/// The interval hull of ∂f/∂x over the domain.
#[derive(Clone, Debug)]
pub struct Hull {
    /// The midpoint matrix (∂f/∂x itself when f is linear).
    pub centre: DMatrix<f64>,
    /// The state-dependent entries.
    pub varying: Vec<Varying>,
    /// Every vertex (one matrix when f is linear).
    pub vertices: Vec<DMatrix<f64>>,
}

/// Why the hull could not be formed.
#[derive(Clone, Debug)]
pub enum HullError {
    /// Differentiation or interval evaluation failed (the message says what to declare).
    Eval(String),
    /// More than [`MAX_VARYING`] state-dependent entries: the number found.
    TooMany(usize),
}

/// The interval hull of ∂f/∂x (rows `f`, columns `vars`) over the declared domain.
///
/// An entry whose enclosure is a single point is taken as constant.
pub fn hull(m: &mut Model, f: &[Id], vars: &[Id]) -> Result<Hull, HullError> {
    hull_with(m, f, vars, &|m: &Model, d: Id, _, _| eval_over_domain(m, d))
}

/// The enclosure of a Jacobian entry `d` at (row, column) over the caller's box.
pub type Enclose = dyn Fn(&Model, Id, usize, usize) -> Result<Interval, String>;

/// [`hull`] with the enclosure of each non-constant entry `d` (at row `i`, column `j`) given by
/// the caller: chapter 4 encloses over the state domain × a time range.
pub fn hull_with(
    m: &mut Model,
    f: &[Id],
    vars: &[Id],
    enclose: &Enclose,
) -> Result<Hull, HullError> {
    let mut centre = DMatrix::zeros(f.len(), vars.len());
    let mut varying = Vec::new();
    for (i, &fi) in f.iter().enumerate() {
        for (j, &x) in vars.iter().enumerate() {
            let d = m
                .arena
                .diff(fi, x)
                .map_err(|e| HullError::Eval(e.to_string()))?;
            match m.arena.as_const(d) {
                Some(c) => centre[(i, j)] = c,
                None => {
                    let iv = enclose(m, d, i, j).map_err(HullError::Eval)?;
                    centre[(i, j)] = iv.mid();
                    if iv.lo < iv.hi {
                        varying.push(Varying {
                            row: i,
                            col: j,
                            expr: d,
                            lo: iv.lo,
                            hi: iv.hi,
                        });
                    }
                }
            }
        }
    }
    if varying.len() > MAX_VARYING {
        return Err(HullError::TooMany(varying.len()));
    }
    let mut vertices = Vec::with_capacity(1 << varying.len());
    for mask in 0u32..(1u32 << varying.len()) {
        let mut g = centre.clone();
        for (k, v) in varying.iter().enumerate() {
            g[(v.row, v.col)] = if mask & (1 << k) == 0 { v.lo } else { v.hi };
        }
        vertices.push(g);
    }
    Ok(Hull {
        centre,
        varying,
        vertices,
    })
}

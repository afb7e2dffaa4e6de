//! Decision variables and affine expressions in them.
//!
//! An affine matrix expression is stored as `F(x) = F₀ + Σᵢ xᵢ Fᵢ` over the
//! scalar decision vector `x`, with one dense coefficient matrix per scalar
//! that occurs. A symmetric `n × n` variable `X` owns `n(n+1)/2` scalars — its
//! upper-triangle entries, column-major — and contributes `Eᵢⱼ = eᵢeⱼᵀ + eⱼeᵢᵀ`
//! (`eᵢeᵢᵀ` on the diagonal). Every operation (products with constants,
//! transposes, sums, block assembly) acts on `F₀` and each `Fᵢ` alike, so
//! `AᵀX + XA`, `LXR`, `s·M` and block matrices of such terms are all exact.
//! Dense coefficients are the simple choice for the small LMIs of control
//! design (state dimension ≲ 20).

use super::LmiError;
use nalgebra::DMatrix;
use std::collections::BTreeMap;

/// A symmetric matrix decision variable (a handle into its [`super::LmiProblem`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SymVar {
    pub(crate) offset: usize,
    pub(crate) n: usize,
}

impl SymVar {
    /// Side length `n` of the variable.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Index of scalar entry `(i, j)` (either order) in the decision vector.
    pub(crate) fn index(&self, i: usize, j: usize) -> usize {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        self.offset + j * (j + 1) / 2 + i
    }

    /// The variable's value read from a decision vector.
    pub fn value(&self, x: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| x[self.index(i, j)])
    }
}

/// A scalar decision variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ScalarVar {
    pub(crate) index: usize,
}

impl ScalarVar {
    /// The variable's value read from a decision vector.
    pub fn value(&self, x: &[f64]) -> f64 {
        x[self.index]
    }
}

/// An affine matrix expression `F₀ + Σ xᵢFᵢ` (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct MatExpr {
    pub(crate) constant: DMatrix<f64>,
    pub(crate) coeffs: BTreeMap<usize, DMatrix<f64>>,
}

fn dim_err(what: &'static str, expected: (usize, usize), got: (usize, usize)) -> LmiError {
    LmiError::Dimension {
        what,
        expected,
        got,
    }
}

impl MatExpr {
    /// A constant matrix.
    pub fn constant(m: DMatrix<f64>) -> Self {
        Self {
            constant: m,
            coeffs: BTreeMap::new(),
        }
    }

    /// The zero `rows × cols` matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self::constant(DMatrix::zeros(rows, cols))
    }

    /// `c·I` of size `n`.
    pub fn identity(n: usize, c: f64) -> Self {
        Self::constant(DMatrix::identity(n, n) * c)
    }

    /// The symmetric variable `X` itself.
    pub fn var(x: SymVar) -> Self {
        let n = x.n;
        let mut coeffs = BTreeMap::new();
        for j in 0..n {
            for i in 0..=j {
                let mut e = DMatrix::zeros(n, n);
                e[(i, j)] = 1.0;
                e[(j, i)] = 1.0;
                coeffs.insert(x.index(i, j), e);
            }
        }
        Self {
            constant: DMatrix::zeros(n, n),
            coeffs,
        }
    }

    /// `s·M` for a scalar variable `s` and a constant matrix `M`.
    pub fn scalar(s: ScalarVar, m: DMatrix<f64>) -> Self {
        let (r, c) = m.shape();
        let mut coeffs = BTreeMap::new();
        coeffs.insert(s.index, m);
        Self {
            constant: DMatrix::zeros(r, c),
            coeffs,
        }
    }

    /// `L·X·R` (a congruence-free product with a symmetric variable).
    pub fn sandwich(l: &DMatrix<f64>, x: SymVar, r: &DMatrix<f64>) -> Result<Self, LmiError> {
        Self::var(x).lmul(l)?.rmul(r)
    }

    /// The Lyapunov form `AᵀX + XA` (symmetric by construction).
    pub fn lyapunov(a: &DMatrix<f64>, x: SymVar) -> Result<Self, LmiError> {
        let xe = Self::var(x);
        xe.lmul(&a.transpose())?.add(&xe.rmul(a)?)
    }

    /// `(rows, cols)` of the expression.
    pub fn shape(&self) -> (usize, usize) {
        self.constant.shape()
    }

    fn map(&self, f: impl Fn(&DMatrix<f64>) -> DMatrix<f64>) -> Self {
        Self {
            constant: f(&self.constant),
            coeffs: self.coeffs.iter().map(|(k, m)| (*k, f(m))).collect(),
        }
    }

    /// `A·F(x)`.
    pub fn lmul(&self, a: &DMatrix<f64>) -> Result<Self, LmiError> {
        if a.ncols() != self.shape().0 {
            return Err(dim_err(
                "left factor columns vs expression rows",
                (self.shape().0, 0),
                (a.ncols(), 0),
            ));
        }
        Ok(self.map(|m| a * m))
    }

    /// `F(x)·B`.
    pub fn rmul(&self, b: &DMatrix<f64>) -> Result<Self, LmiError> {
        if b.nrows() != self.shape().1 {
            return Err(dim_err(
                "right factor rows vs expression columns",
                (self.shape().1, 0),
                (b.nrows(), 0),
            ));
        }
        Ok(self.map(|m| m * b))
    }

    /// `F(x)ᵀ`.
    pub fn transpose(&self) -> Self {
        self.map(|m| m.transpose())
    }

    /// `c·F(x)`.
    pub fn scale(&self, c: f64) -> Self {
        self.map(|m| m * c)
    }

    /// `F(x) + G(x)`.
    pub fn add(&self, other: &MatExpr) -> Result<Self, LmiError> {
        if self.shape() != other.shape() {
            return Err(dim_err("sum of expressions", self.shape(), other.shape()));
        }
        let mut out = self.clone();
        out.constant += &other.constant;
        for (k, m) in &other.coeffs {
            match out.coeffs.get_mut(k) {
                Some(e) => *e += m,
                None => {
                    out.coeffs.insert(*k, m.clone());
                }
            }
        }
        Ok(out)
    }

    /// `F(x) − G(x)`.
    pub fn sub(&self, other: &MatExpr) -> Result<Self, LmiError> {
        self.add(&other.scale(-1.0))
    }

    /// `F(x) + M` for a constant `M`.
    pub fn add_const(&self, m: &DMatrix<f64>) -> Result<Self, LmiError> {
        self.add(&Self::constant(m.clone()))
    }

    /// A block matrix; every block row must share a row count and every block
    /// column a column count.
    pub fn blocks(rows: &[Vec<MatExpr>]) -> Result<Self, LmiError> {
        let ncols_blocks = rows.first().map_or(0, Vec::len);
        let heights: Vec<usize> = rows
            .iter()
            .map(|r| r.first().map_or(0, |b| b.shape().0))
            .collect();
        let widths: Vec<usize> = rows
            .first()
            .map_or(Vec::new(), |r| r.iter().map(|b| b.shape().1).collect());
        let (h, w) = (heights.iter().sum(), widths.iter().sum());
        let mut out = Self::zeros(h, w);
        let mut r0 = 0;
        for (bi, row) in rows.iter().enumerate() {
            if row.len() != ncols_blocks {
                return Err(dim_err(
                    "blocks per block row",
                    (ncols_blocks, 0),
                    (row.len(), 0),
                ));
            }
            let mut c0 = 0;
            for (bj, blk) in row.iter().enumerate() {
                if blk.shape() != (heights[bi], widths[bj]) {
                    return Err(dim_err(
                        "block shape",
                        (heights[bi], widths[bj]),
                        blk.shape(),
                    ));
                }
                let embed = |m: &DMatrix<f64>| {
                    let mut big = DMatrix::zeros(h, w);
                    big.view_mut((r0, c0), m.shape()).copy_from(m);
                    big
                };
                out = out.add(&blk.map(embed))?;
                c0 += widths[bj];
            }
            r0 += heights[bi];
        }
        Ok(out)
    }

    /// The value at a decision vector `x`.
    pub fn eval(&self, x: &[f64]) -> DMatrix<f64> {
        let mut v = self.constant.clone();
        for (k, m) in &self.coeffs {
            v += m * x[*k];
        }
        v
    }

    /// Largest asymmetry `max |F − Fᵀ|` over `F₀` and all `Fᵢ`, relative to their largest entry.
    pub(crate) fn relative_asymmetry(&self) -> f64 {
        let mats = std::iter::once(&self.constant).chain(self.coeffs.values());
        let (mut asym, mut scale) = (0.0_f64, 0.0_f64);
        for m in mats {
            asym = asym.max((m - m.transpose()).amax());
            scale = scale.max(m.amax());
        }
        if scale == 0.0 {
            0.0
        } else {
            asym / scale
        }
    }
}

/// A scalar affine expression `c₀ + Σ cᵢxᵢ` (objectives).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinExpr {
    pub(crate) constant: f64,
    pub(crate) coeffs: BTreeMap<usize, f64>,
}

impl LinExpr {
    /// A constant.
    pub fn constant(c: f64) -> Self {
        Self {
            constant: c,
            coeffs: BTreeMap::new(),
        }
    }

    /// `c·s` for a scalar variable.
    pub fn scalar(s: ScalarVar, c: f64) -> Self {
        let mut coeffs = BTreeMap::new();
        coeffs.insert(s.index, c);
        Self {
            constant: 0.0,
            coeffs,
        }
    }

    /// `trace F(x)` of a square expression.
    pub fn trace(e: &MatExpr) -> Result<Self, LmiError> {
        let (r, c) = e.shape();
        if r != c {
            return Err(dim_err("trace of a non-square expression", (r, r), (r, c)));
        }
        Ok(Self {
            constant: e.constant.trace(),
            coeffs: e.coeffs.iter().map(|(k, m)| (*k, m.trace())).collect(),
        })
    }

    /// `self + other`.
    pub fn add(&self, other: &LinExpr) -> Self {
        let mut out = self.clone();
        out.constant += other.constant;
        for (k, c) in &other.coeffs {
            *out.coeffs.entry(*k).or_insert(0.0) += c;
        }
        out
    }

    /// `c·self`.
    pub fn scale(&self, c: f64) -> Self {
        Self {
            constant: self.constant * c,
            coeffs: self.coeffs.iter().map(|(k, v)| (*k, v * c)).collect(),
        }
    }

    /// The value at a decision vector `x`.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.constant + self.coeffs.iter().map(|(k, c)| c * x[*k]).sum::<f64>()
    }
}

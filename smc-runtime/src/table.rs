//! Uniform piecewise-linear tables: a design-time solution on a grid looked up per sample (the
//! state-dependent P̂(x) of thesis Example 3.2, certified between the nodes at design time).
//!
//! Cell c covers `[lo + c·h, lo + (c + 1)·h]` and stores the K values at its two ends, so the
//! lookup needs one cell and no neighbour. The position in cells is `u = x·(1/h) + (−lo/h)`;
//! outside the table the value is clamped to the end node and the slope is 0 (the value is
//! constant there). A non-finite `x` has no position: [`UniformTable::lookup`] returns `None`,
//! never a panic (the cell is taken with `get`, the float → index cast saturates).
//!
//! [`locate`], [`lerp`] and [`slope`] are the whole arithmetic, public so that an interpreter
//! with run-time sizes computes exactly what the generated code computes.

use crate::Real;

/// A table of `C` cells of `K` values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformTable<T, const K: usize, const C: usize> {
    cells: [([T; K], [T; K]); C],
    inv_h: T,
    offset: T,
}

impl<T: Real, const K: usize, const C: usize> UniformTable<T, K, C> {
    /// A table from its cells, `1/h` and `−lo/h`.
    pub const fn new(cells: [([T; K], [T; K]); C], inv_h: T, offset: T) -> Self {
        UniformTable {
            cells,
            inv_h,
            offset,
        }
    }

    /// The cells (values at the left and right node of each).
    pub fn cells(&self) -> &[([T; K], [T; K]); C] {
        &self.cells
    }

    /// The K values at `x` and their derivatives d/dx; `None` for a non-finite `x`.
    #[inline]
    pub fn lookup(&self, x: T) -> Option<([T; K], [T; K])> {
        let (cell, f, s) = locate(x, self.inv_h, self.offset, C)?;
        let (a, b) = self.cells.get(cell)?;
        let mut v = [T::ZERO; K];
        let mut d = [T::ZERO; K];
        for (((vi, di), ai), bi) in v.iter_mut().zip(d.iter_mut()).zip(a).zip(b) {
            *vi = lerp(*ai, *bi, f);
            *di = slope(*ai, *bi, s);
        }
        Some((v, d))
    }
}

/// The cell of `x`, the fraction within it and the slope factor (`1/h` inside, 0 when clamped);
/// `None` when `x` is not finite or there is no cell.
#[inline]
pub fn locate<T: Real>(x: T, inv_h: T, offset: T, cells: usize) -> Option<(usize, T, T)> {
    let u = x * inv_h + offset;
    if !u.is_finite() || cells == 0 {
        return None;
    }
    Some(if u <= T::ZERO {
        (0, T::ZERO, T::ZERO)
    } else if u >= T::from_index(cells) {
        (cells - 1, T::ONE, T::ZERO)
    } else {
        let c = u.to_index();
        (c, u - T::from_index(c), inv_h)
    })
}

/// `a + f·(b − a)`.
#[inline]
pub fn lerp<T: Real>(a: T, b: T, f: T) -> T {
    a + f * (b - a)
}

/// `(b − a)·s`.
#[inline]
pub fn slope<T: Real>(a: T, b: T, s: T) -> T {
    (b - a) * s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two cells over [−1, 1] of one value: x² sampled at −1, 0, 1.
    const T2: UniformTable<f64, 1, 2> =
        UniformTable::new([([1.0], [0.0]), ([0.0], [1.0])], 1.0, 1.0);

    #[test]
    fn interpolates_inside_and_clamps_outside() {
        let (v, d) = T2.lookup(-0.5).unwrap();
        assert_eq!((v[0], d[0]), (0.5, -1.0));
        let (v, d) = T2.lookup(0.25).unwrap();
        assert_eq!((v[0], d[0]), (0.25, 1.0));
        assert_eq!(T2.lookup(-3.0), Some(([1.0], [0.0])));
        assert_eq!(T2.lookup(7.0), Some(([1.0], [0.0])));
        assert_eq!(
            T2.lookup(1.0),
            Some(([1.0], [0.0])),
            "the right end is clamped"
        );
        assert_eq!(T2.lookup(f64::NAN), None);
        assert_eq!(T2.lookup(f64::INFINITY), None);
    }

    #[test]
    fn an_empty_table_has_no_value() {
        let t: UniformTable<f32, 2, 0> = UniformTable::new([], 1.0, 0.0);
        assert_eq!(t.lookup(0.5), None);
        assert_eq!(locate(0.5f32, 1.0, 0.0, 0), None);
    }
}

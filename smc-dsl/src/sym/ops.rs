//! The operator table: for every operator, its value, its interval enclosure, its partial
//! derivatives and its cost, side by side (CasADi's `calculus.hpp`), so that a new operator is
//! added in one place and the three semantics cannot drift apart.
//!
//! # Conventions at the kinks
//! Generated controllers evaluate switching laws exactly at their kinks (σ = 0 happens), so every
//! operator is total and the derivatives are fixed by convention, not left undefined:
//!
//! | operator | value | ∂/∂(first arg) | ∂/∂(second arg) |
//! |---|---|---|---|
//! | `abs(x)` | `|x|` | `sign(x)` (so `0` at `x = 0`) | |
//! | `sign(x)` | `1`, `-1`, `0` at `0` (and NaN → `0`, like `Real::signum`) | `0` (the jump at `0` is ignored) | |
//! | `step(x)` | `1` if `x > 0` else `0` | `0` | |
//! | `sat(x, a)` | `x/a` if `|x| < a`, else `sign(x)` | `step(a - |x|)/a`: `1/a` strictly inside, `0` on and outside the boundary | `-step(a - |x|) x/a²` |
//! | `min(a, b)` | `a` if `a <= b` else `b` (NaN → the other) | `1 - step(a - b)` (the first argument wins a tie) | `step(a - b)` |
//! | `max(a, b)` | `a` if `a >= b` else `b` | `1 - step(b - a)` | `step(b - a)` |
//! | `x^p` (real `p`) | `powf` (`sqrt` for `p = ±1/2`) | `p x^(p-1)` | `x^p ln x` |
//! | `x^n` (integer `n`) | `powi`; `x^0 = 1` | `n x^(n-1)` | |
//!
//! The fractional interpolation of thesis (6.3)/(6.7) is built from these (`|σ|`, `+`, `/`), so
//! its derivative follows: it is smooth away from `σ = 0` and at `0` takes `sign(0) = 0`.

use super::arena::Arena;
use super::node::{Id, Op};
use solvers::interval::Interval;

/// `sign` with `sign(0) = sign(NaN) = 0`, matching the runtime's `Real::signum`.
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `step(x) = 1` if `x > 0`, else `0` (also for NaN).
pub fn step(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else {
        0.0
    }
}

/// `sat(x, a) = x/a` if `|x| < a`, else `sign(x)`; never NaN for finite `x` (also `a <= 0`).
pub fn sat(x: f64, a: f64) -> f64 {
    if x.abs() < a {
        x / a
    } else {
        sign(x)
    }
}

/// `x^p` as the generated code computes it (`sqrt` for `p = ±0.5`).
pub fn powf(x: f64, p: f64) -> f64 {
    if p == 0.5 {
        x.sqrt()
    } else if p == -0.5 {
        1.0 / x.sqrt()
    } else {
        x.powf(p)
    }
}

/// `min` returning the other operand when one is NaN (IEEE `minNum`, like `Real::min`).
fn min(a: f64, b: f64) -> f64 {
    if a <= b || b.is_nan() {
        a
    } else {
        b
    }
}

fn max(a: f64, b: f64) -> f64 {
    if a >= b || b.is_nan() {
        a
    } else {
        b
    }
}

/// The value of `op` at `a` (and `b` for binary operators). Leaves return NaN (the evaluator
/// handles them before calling this).
pub fn eval(op: Op, a: f64, b: f64) -> f64 {
    match op {
        Op::Num(bits) => f64::from_bits(bits),
        Op::Sym(_) | Op::Poison => f64::NAN,
        Op::Add => a + b,
        Op::Mul => a * b,
        Op::Neg => -a,
        Op::PowI(n) => a.powi(n),
        Op::Pow => powf(a, b),
        Op::Abs => a.abs(),
        Op::Sign => sign(a),
        Op::Step => step(a),
        Op::Sin => a.sin(),
        Op::Cos => a.cos(),
        Op::Tan => a.tan(),
        Op::Exp => a.exp(),
        Op::Ln => a.ln(),
        Op::Min => min(a, b),
        Op::Max => max(a, b),
        Op::Sat => sat(a, b),
    }
}

/// An interval enclosing `op` over the boxes `a` (and `b`): every value of the operator at points
/// of the boxes lies inside. Leaves return [`Interval::ENTIRE`].
pub fn eval_interval(op: Op, a: Interval, b: Interval) -> Interval {
    match op {
        Op::Num(bits) => Interval::point(f64::from_bits(bits)),
        Op::Sym(_) | Op::Poison => Interval::ENTIRE,
        Op::Add => a + b,
        // (`x*x` with one child twice is evaluated as `x^2` by the evaluator: the tight square.)
        Op::Mul => a * b,
        Op::Neg => -a,
        Op::PowI(2) => a.sqr(),
        Op::PowI(n) => a.powi(n),
        Op::Pow => match (b.lo == b.hi, b.lo) {
            (true, 0.5) => a.sqrt(),
            (true, -0.5) => a.sqrt().recip(),
            (true, p) => a.powf(p),
            // x^y = exp(y ln x) on x > 0.
            _ => (b * a.ln()).exp(),
        },
        Op::Abs => a.abs(),
        Op::Sign => a.sign(),
        Op::Step => Interval::new(step(a.lo), step(a.hi)),
        Op::Sin => a.sin(),
        Op::Cos => a.cos(),
        Op::Tan => a.tan(),
        Op::Exp => a.exp(),
        Op::Ln => a.ln(),
        Op::Min => a.min(b),
        Op::Max => a.max(b),
        Op::Sat => sat_interval(a, b),
    }
}

/// `sat` is nondecreasing in `x` for every fixed `a`, and for `a > 0` equals `clamp(x/a, -1, 1)`.
fn sat_interval(x: Interval, a: Interval) -> Interval {
    if a.lo > 0.0 {
        let q = x / a;
        Interval::new(q.lo.clamp(-1.0, 1.0), q.hi.clamp(-1.0, 1.0))
    } else {
        // Some `a <= 0`: `sat = sign(x)` there; `sat` stays in `[-1, 1]` with the sign of `x`.
        let lo = if x.lo > 0.0 { 0.0 } else { -1.0 };
        let hi = if x.hi < 0.0 { 0.0 } else { 1.0 };
        Interval::new(lo, hi)
    }
}

/// The partial derivative of node `id` with respect to its `k`-th child, as an expression.
pub(crate) fn partial(ar: &mut Arena, id: Id, k: usize) -> Id {
    let node = *ar.node(id);
    let [a, b] = node.args;
    match node.op {
        Op::Num(_) | Op::Sym(_) | Op::Poison => ar.num(0.0),
        Op::Add => ar.num(1.0),
        Op::Mul => {
            if k == 0 {
                b
            } else {
                a
            }
        }
        Op::Neg => ar.num(-1.0),
        Op::PowI(n) => {
            // n x^(n-1)
            let p = ar.powi(a, n.saturating_sub(1));
            let c = ar.num(f64::from(n));
            ar.mul(c, p)
        }
        Op::Pow => {
            if k == 0 {
                // b x^(b-1)
                let one = ar.num(1.0);
                let e = ar.sub(b, one);
                let p = ar.pow(a, e);
                ar.mul(b, p)
            } else {
                // x^b ln x
                let l = ar.ln(a);
                ar.mul(id, l)
            }
        }
        Op::Abs => ar.sign(a),
        Op::Sign | Op::Step => ar.num(0.0),
        Op::Sin => ar.cos(a),
        Op::Cos => {
            let s = ar.sin(a);
            ar.neg(s)
        }
        Op::Tan => {
            // 1 + tan² reuses the tan node.
            let t2 = ar.powi(id, 2);
            let one = ar.num(1.0);
            ar.add(one, t2)
        }
        Op::Exp => id,
        Op::Ln => ar.powi(a, -1),
        Op::Min | Op::Max => {
            // min: the second argument is active iff a > b; max: iff b > a.
            let d = if node.op == Op::Min {
                ar.sub(a, b)
            } else {
                ar.sub(b, a)
            };
            let second = ar.step(d);
            if k == 0 {
                let one = ar.num(1.0);
                ar.sub(one, second)
            } else {
                second
            }
        }
        Op::Sat => {
            // inside = step(a - |x|); ∂/∂x = inside/a, ∂/∂a = -inside x/a².
            let ax = ar.abs(a);
            let gap = ar.sub(b, ax);
            let inside = ar.step(gap);
            if k == 0 {
                ar.div(inside, b)
            } else {
                let a2 = ar.powi(b, -2);
                let m = ar.mul(inside, a);
                let m = ar.mul(m, a2);
                ar.neg(m)
            }
        }
    }
}

/// Cost of one operator in generated code, in rough flop units; simplification minimises it.
pub fn cost(op: Op) -> u64 {
    match op {
        Op::Num(_) | Op::Sym(_) | Op::Poison => 0,
        Op::Add | Op::Mul | Op::Neg | Op::Abs => 1,
        Op::PowI(n) => {
            let m = u64::from(n.unsigned_abs());
            let muls = if m <= 3 { m.saturating_sub(1) } else { 6 };
            muls + if n < 0 { 4 } else { 0 }
        }
        Op::Sign | Op::Step | Op::Min | Op::Max => 2,
        Op::Sat => 6,
        Op::Pow => 25,
        Op::Sin | Op::Cos | Op::Tan | Op::Exp | Op::Ln => 20,
    }
}

/// The name printers use for a function-like operator (`None` for arithmetic and leaves).
pub fn func_name(op: Op) -> Option<&'static str> {
    Some(match op {
        Op::Abs => "abs",
        Op::Sign => "sign",
        Op::Step => "step",
        Op::Sin => "sin",
        Op::Cos => "cos",
        Op::Tan => "tan",
        Op::Exp => "exp",
        Op::Ln => "ln",
        Op::Min => "min",
        Op::Max => "max",
        Op::Sat => "sat",
        _ => return None,
    })
}

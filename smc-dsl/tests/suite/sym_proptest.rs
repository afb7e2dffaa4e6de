//! Random expression programs: simplification keeps values, display reads back to the same
//! node, intervals enclose point values, and nothing panics.
use crate::sym_common;
use proptest::prelude::*;
use smc_dsl::sym::{Arena, Func, Id};
use solvers::interval::Interval;
use sym_common::parse;

/// Builds an expression from a small stack program over `x`, `y` and constants; returns every
/// intermediate expression, the result last.
fn build(ar: &mut Arena, prog: &[(u8, u8, u8)]) -> Vec<Id> {
    let x = ar.sym("x");
    let y = ar.sym("y");
    let mut vals = vec![x, y];
    for &(op, i, j) in prog {
        let a = vals[i as usize % vals.len()];
        let b = vals[j as usize % vals.len()];
        let v = match op % 16 {
            0 => ar.add(a, b),
            1 => ar.sub(a, b),
            2 => ar.mul(a, b),
            3 => ar.div(a, b),
            4 => ar.neg(a),
            5 => ar.powi(a, i32::from(j % 5) - 2),
            6 => ar.sin(a),
            7 => ar.cos(a),
            8 => ar.call(Func::Abs, &[a]).unwrap(),
            9 => ar.exp(a),
            10 => ar.min(a, b),
            11 => ar.max(a, b),
            12 => {
                let c = ar.num(f64::from(j) / 8.0 - 1.0);
                ar.add(a, c)
            }
            13 => {
                let c = ar.num(f64::from(j % 7) - 3.0);
                ar.mul(a, c)
            }
            14 => ar.sign(a),
            _ => {
                let h = ar.num(0.5);
                ar.sat(a, h)
            }
        };
        vals.push(v);
    }
    vals
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_programs(prog in prop::collection::vec((any::<u8>(), any::<u8>(), any::<u8>()), 1..24),
                       px in -2.0f64..2.0, py in -2.0f64..2.0, w in 0.0f64..0.5) {
        let mut ar = Arena::new();
        let parts = build(&mut ar, &prog);
        let e = parts[parts.len() - 1];
        let (x, y) = (ar.sym("x"), ar.sym("y"));
        let env = |id: Id| if id == x { Some(px) } else if id == y { Some(py) } else { None };
        let v = ar.eval(e, &env).unwrap();
        let (s, _) = ar.simplify(e).unwrap();
        let vs = ar.eval(s, &env).unwrap();
        // Simplification may remove a singularity (x/x → 1) but never changes a finite value.
        if v.is_finite() && vs.is_finite() {
            prop_assert!((v - vs).abs() <= 1e-9 * (1.0 + v.abs()), "{} = {v} vs {} = {vs}", ar.display(e), ar.display(s));
        }
        let text = ar.display(e);
        let back = parse(&mut ar, &text);
        // Unfoldable constants such as 1/0^2 read back folded differently (1/0); the claim is
        // for expressions defined (finite all the way) at the sample point.
        let finite_consts = parts.iter().all(|&p| ar.eval(p, &env).unwrap().is_finite());
        if finite_consts {
            prop_assert_eq!(back, e, "{} read back as {}", text, ar.display(back));
        }
        let bx = Interval::new(px, px + w);
        let by = Interval::new(py, py + w);
        let iv = ar.eval_interval(e, &|id| if id == x { Some(bx) } else if id == y { Some(by) } else { None }).unwrap();
        for k in 0..5 {
            let t = f64::from(k) / 4.0;
            let (qx, qy) = (px + t * w, py + (1.0 - t) * w);
            let at = |id: Id| if id == x { Some(qx) } else if id == y { Some(qy) } else { None };
            let q = ar.eval(e, &at).unwrap();
            // The enclosure is claimed where the expression is defined: no NaN or infinity on
            // the way (sign(NaN) = 0 would hide one).
            let defined = parts.iter().all(|&p| ar.eval(p, &at).unwrap().is_finite());
            if defined {
                prop_assert!(iv.contains(q), "{}: {q} at ({qx}, {qy}) outside {iv:?}", text);
            }
        }
        let _ = ar.diff(e, x).unwrap();
    }
}

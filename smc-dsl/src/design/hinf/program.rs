//! The controller program of the chapter-3 `hinf` scheme: σ, u_c (3.16) and the smoothed unit
//! vector u_s (3.34) are expressions derived at design time; the law is u = u_c + u_s (3.15),
//! one per input (`[T; m]` outputs when x2 ∈ Rᵐ, m > 1).
//!
//! A scheduled P̂(x_s) (Example 2) becomes a uniform table constant (`smc_runtime::table`): per
//! cell the upper triangles of P at its two end nodes; the lookup clamps x_s to the table range
//! (∂P̂ = 0 outside, where P̂ is constant), and a non-finite x_s is a fault.

use super::HinfDesign;
use crate::design::common::program::{all_finite, standard_outputs, ModelProgram};
use crate::ir::Model;
use crate::program::{
    Binding, ConstValue, Elem, Expr, Len, LocalId, Program, Stmt, Table, Ty, Var,
};

/// The program of a designed `hinf` controller.
pub fn hinf_program(
    m: &Model,
    d: &HinfDesign,
    laws: &[(String, String)],
) -> Result<Program, String> {
    let mi = d.sigma.len();
    if mi == 0 || d.u_c.len() != mi || d.u_s.len() != mi {
        return Err("the `hinf` design has no input".into());
    }
    let mut mp = ModelProgram::new(
        m,
        "nonlinear H∞ sliding surface for a cascaded system, thesis chapter 3",
        laws,
    );
    let (prologue, epilogue) = (mp.prologue(), mp.epilogue());
    let b = &mut mp.b;
    let mut body = prologue;
    if let Some(sch) = &d.scheduled {
        let t = &sch.table;
        let cells = t
            .nodes
            .windows(2)
            .map(|w| {
                (
                    sch.p.iter().map(|&(i, j, _)| w[0][(i, j)]).collect(),
                    sch.p.iter().map(|&(i, j, _)| w[1][(i, j)]).collect(),
                )
            })
            .collect();
        let doc = format!(
            "P̂({}) of (3.25) on {} uniform nodes over [{}, {}], certified between the nodes (interval arithmetic): per cell the upper triangles of P at its two ends.",
            t.var_name,
            t.nodes.len(),
            t.lo,
            t.hi
        );
        let table = b.constant(
            "P_TABLE",
            &doc,
            ConstValue::Table(Table {
                cells,
                lo: t.lo,
                h: t.h(),
            }),
        );
        let Some(Binding::Var(x)) = b.program().binding(t.var) else {
            return Err(format!(
                "P̂ is scheduled on `{}`, which is not a state",
                t.var_name
            ));
        };
        let values: Vec<LocalId> = sch
            .p
            .iter()
            .map(|&(i, j, _)| b.real(&format!("__p_{}_{}", i + 1, j + 1)))
            .collect();
        let slopes: Vec<LocalId> = sch
            .dp
            .iter()
            .map(|&(i, j, _)| b.real(&format!("__dp_{}_{}", i + 1, j + 1)))
            .collect();
        for (&(_, _, s), l) in sch.p.iter().zip(&values).chain(sch.dp.iter().zip(&slopes)) {
            b.bind(s, Binding::Var(Var::Local(*l)));
        }
        body.push(Stmt::Lookup {
            table,
            x: Expr::Var(x),
            values,
            slopes,
        });
    }
    if mi == 1 {
        let (sigma, u_c, u_s, u) = (b.real("sigma"), b.real("u_c"), b.real("u_s"), b.real("__u"));
        body.push(Stmt::Eval(vec![
            (sigma, d.sigma[0]),
            (u_c, d.u_c[0]),
            (u_s, d.u_s[0]),
        ]));
        body.push(Stmt::Let(u, Expr::local(u_c).add(Expr::local(u_s))));
        body.push(Stmt::FaultUnless(all_finite(&[u, sigma, u_c])));
        body.extend(epilogue);
        b.task("control", 1, body);
        standard_outputs(b, u, sigma, u_c, u_s, "Compensation control u_c of (3.16).");
    } else {
        let sigma = b.reals("__sigma", 1, mi);
        let u_c = b.reals("__u_c", 1, mi);
        let u_s = b.reals("__u_s", 1, mi);
        let u = b.reals("__u", 1, mi);
        let mut eval = Vec::new();
        for k in 0..mi {
            eval.extend([
                (sigma[k], d.sigma[k]),
                (u_c[k], d.u_c[k]),
                (u_s[k], d.u_s[k]),
            ]);
        }
        body.push(Stmt::Eval(eval));
        for k in 0..mi {
            body.push(Stmt::Let(
                u[k],
                Expr::local(u_c[k]).add(Expr::local(u_s[k])),
            ));
        }
        let mut finite = Vec::new();
        for k in 0..mi {
            finite.extend([u[k], sigma[k], u_c[k]]);
        }
        body.push(Stmt::FaultUnless(all_finite(&finite)));
        body.extend(epilogue);
        b.task("control", 1, body);
        let arr = Ty::Array(Elem::Real, Len::Fixed(mi));
        let a = |ls: &[LocalId]| Expr::Array(ls.iter().map(|l| Expr::local(*l)).collect());
        b.output("u", "Control input u.", arr, a(&u))
            .output("sigma", "Sliding variable σ.", arr, a(&sigma))
            .output("u_c", "Compensation control u_c of (3.16).", arr, a(&u_c))
            .output("u_s", "Switching control term.", arr, a(&u_s));
    }
    mp.b.finish().map_err(|e| e.to_string())
}

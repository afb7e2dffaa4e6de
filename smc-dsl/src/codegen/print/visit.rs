//! A walk over the program's statements and outputs.

use crate::program::{Expr, Program, Stmt};
use crate::sym::Id;

/// Visit every expression and every evaluated arena id of the program's statements and outputs.
///
/// The right-hand sides of [`Stmt::Ode`] are not visited: they are evaluated in a closure over
/// the ODE's own state, not over the sample's variables.
pub(super) fn visit_program(p: &Program, expr: &mut dyn FnMut(&Expr), ids: &mut dyn FnMut(&[Id])) {
    fn stmts(body: &[Stmt], expr: &mut dyn FnMut(&Expr), ids: &mut dyn FnMut(&[Id])) {
        for s in body {
            match s {
                Stmt::Eval(outs) => {
                    let v: Vec<Id> = outs.iter().map(|o| o.1).collect();
                    ids(&v);
                }
                Stmt::Let(_, e) | Stmt::Unpack(_, e) | Stmt::Set(_, e) | Stmt::FaultUnless(e) => {
                    expr(e)
                }
                Stmt::Store { index, value, .. } => {
                    expr(index);
                    expr(value);
                }
                Stmt::If(c, a, b) => {
                    expr(c);
                    stmts(a, expr, ids);
                    stmts(b, expr, ids);
                }
                Stmt::Ode { .. } => {}
                Stmt::Lookup { x, .. } => expr(x),
            }
        }
    }
    for t in &p.tasks {
        stmts(&t.body, expr, ids);
    }
    for o in &p.outputs {
        expr(&o.value);
    }
}

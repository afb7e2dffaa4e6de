//! The parts of a controller program every scheme over a state-space model shares: the measured
//! state argument, time, the reference (an explicit `reference(t)` function, or a reference
//! model integrated inside the controller), the input names, the standard outputs.

use crate::ir::Model;
use crate::program::{
    Binding, ConstValue, Elem, Expr, Init, Len, LocalId, ProgramBuilder, Stmt, Ty, Var,
};

/// A program under construction for a model, with the reference-model statements a scheme puts
/// around its law.
pub struct ModelProgram {
    /// The builder (arguments, bindings, reference already declared).
    pub b: ProgramBuilder,
    /// `let [x1d, …] = self.xd;` at the start of the sample (reference model only).
    prologue: Vec<Stmt>,
    /// The RK4 step of the reference model at the end of the sample.
    epilogue: Vec<Stmt>,
}

impl ModelProgram {
    /// Start the program of `m`: `step(t, x: &[T; n])`, the states and `t` bound, the reference
    /// declared. `scheme_doc` names the scheme; the law lines come from the report.
    pub fn new(m: &Model, scheme_doc: &str, laws: &[(String, String)]) -> ModelProgram {
        let mut b = ProgramBuilder::new(&m.name, m.sample_time);
        let law_doc = laws.iter().map(|(k, v)| format!("- `{k} = {v}`")).collect();
        b.docs(&m.docs, scheme_doc, law_doc);
        b.inputs(m.inputs.iter().map(|u| u.name.clone()).collect());
        let states: Vec<(String, crate::sym::Id)> =
            m.states.iter().map(|s| (s.name.clone(), s.id)).collect();
        b.arg(
            "x",
            &states,
            Some((
                "STATES",
                "Names of the measured states, in the order `step` takes them.",
            )),
        );
        b.bind_time(m.t);
        let mut prologue = Vec::new();
        let mut epilogue = Vec::new();
        if let Some(r) = &m.reference {
            match &r.model {
                Some(rm) => {
                    let n = r.syms.len();
                    let xd = b.reg(
                        "xd",
                        Ty::Array(Elem::Real, Len::Fixed(n)),
                        Init::Reals(rm.init.clone()),
                    );
                    let locals: Vec<LocalId> = r.syms.iter().map(|s| b.real(&s.name)).collect();
                    for (s, l) in r.syms.iter().zip(&locals) {
                        b.bind(s.id, Binding::Var(Var::Local(*l)));
                    }
                    prologue.push(Stmt::Unpack(
                        locals.iter().map(|l| Some(*l)).collect(),
                        Expr::reg(xd),
                    ));
                    let rk4 = b.constant("REFERENCE_RK4", "", ConstValue::Rk4 { h: m.sample_time });
                    epilogue.push(Stmt::Ode {
                        rk4,
                        state: xd,
                        syms: r.syms.iter().map(|s| s.id).collect(),
                        rhs: rm.rhs.clone(),
                    });
                    b.accessor(
                        "reference_state",
                        "The reference model's current state x_d (advanced one sample per `step`).",
                        Ty::Array(Elem::Real, Len::Fixed(n)),
                        Expr::reg(xd),
                    );
                }
                None => {
                    if !r.signals.is_empty() {
                        let values = r
                            .syms
                            .iter()
                            .zip(&r.signals)
                            .map(|(s, &e)| (s.name.clone(), e))
                            .collect();
                        b.function(
                            "reference",
                            "The reference trajectory x_d(t) (states in declaration order).",
                            values,
                        );
                    }
                }
            }
        }
        ModelProgram {
            b,
            prologue,
            epilogue,
        }
    }

    /// The statements that open the sample (bind the reference model's state).
    pub fn prologue(&self) -> Vec<Stmt> {
        self.prologue.clone()
    }

    /// The statements that close the sample (advance the reference model).
    pub fn epilogue(&self) -> Vec<Stmt> {
        self.epilogue.clone()
    }
}

/// The four outputs every single-input law reports: `u`, `sigma`, `u_c` (documented by the
/// scheme) and `u_s`.
pub fn standard_outputs(
    b: &mut ProgramBuilder,
    u: LocalId,
    sigma: LocalId,
    u_c: LocalId,
    u_s: LocalId,
    u_c_doc: &str,
) {
    b.output("u", "Control input u.", Ty::Real, Expr::local(u))
        .output("sigma", "Sliding variable σ.", Ty::Real, Expr::local(sigma))
        .output("u_c", u_c_doc, Ty::Real, Expr::local(u_c))
        .output("u_s", "Switching control term.", Ty::Real, Expr::local(u_s));
}

/// `is_finite(a) && is_finite(b) && …` over locals.
pub fn all_finite(locals: &[LocalId]) -> Expr {
    Expr::all(locals.iter().map(|l| Expr::local(*l).is_finite()))
}

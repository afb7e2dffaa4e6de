//! Building a [`Program`]: names allocated once, ids handed out, the result validated.

use super::{
    Accessor, AccessorTy, Arg, Binding, Const, ConstId, ConstValue, Expr, Function, Generic, Init,
    Local, LocalId, Output, Program, ProgramError, Reg, RegId, Stmt, Task, Ty, Var,
};
use crate::sym::Id;

/// Grows a program the way Cranelift's `FunctionBuilder` grows a function: a scheme declares
/// registers, locals and constants, writes its tasks, and [`finish`](Self::finish) checks that
/// every variable is declared before use and every name is unique.
#[derive(Clone, Debug)]
pub struct ProgramBuilder {
    p: Program,
}

impl ProgramBuilder {
    /// An empty program for the controller type `name` sampled every `sample_time` seconds.
    pub fn new(name: &str, sample_time: f64) -> Self {
        ProgramBuilder {
            p: Program {
                name: name.to_string(),
                docs: Vec::new(),
                scheme_doc: String::new(),
                law_doc: Vec::new(),
                sample_time,
                inputs: Vec::new(),
                args: Vec::new(),
                regs: Vec::new(),
                locals: Vec::new(),
                consts: Vec::new(),
                tasks: Vec::new(),
                outputs: Vec::new(),
                accessors: Vec::new(),
                functions: Vec::new(),
                bindings: Vec::new(),
                generics: Vec::new(),
            },
        }
    }

    /// The user's doc lines, the scheme line and the derived law lines.
    pub fn docs(&mut self, docs: &[String], scheme_doc: &str, law_doc: Vec<String>) -> &mut Self {
        self.p.docs = docs.to_vec();
        self.p.scheme_doc = scheme_doc.to_string();
        self.p.law_doc = law_doc;
        self
    }

    /// The names of the plant inputs (the `INPUTS` constant).
    pub fn inputs(&mut self, names: Vec<String>) -> &mut Self {
        self.p.inputs = names;
        self
    }

    /// A measured-signal argument `name: &[T; n]` whose elements are the arena symbols `syms`
    /// named `elems`; `names_const` names the constant listing them.
    pub fn arg(
        &mut self,
        name: &str,
        elems: &[(String, Id)],
        names_const: Option<(&str, &str)>,
    ) -> usize {
        let arg = self.p.args.len();
        for (elem, (_, sym)) in elems.iter().enumerate() {
            self.p
                .bindings
                .push((*sym, Binding::Var(Var::Arg { arg, elem })));
        }
        self.p.args.push(Arg {
            name: name.to_string(),
            elems: elems.iter().map(|e| e.0.clone()).collect(),
            names_const: names_const.map(|c| c.0.to_string()),
            names_doc: names_const.map_or(String::new(), |c| c.1.to_string()),
        });
        arg
    }

    /// Bind an arena symbol.
    pub fn bind(&mut self, sym: Id, to: Binding) -> &mut Self {
        self.p.bindings.retain(|(s, _)| *s != sym);
        self.p.bindings.push((sym, to));
        self
    }

    /// Bind time.
    pub fn bind_time(&mut self, t: Id) -> &mut Self {
        self.bind(t, Binding::Var(Var::Time))
    }

    /// A register.
    pub fn reg(&mut self, name: &str, ty: Ty, init: Init) -> RegId {
        let id = RegId(self.p.regs.len() as u32);
        self.p.regs.push(Reg {
            name: name.to_string(),
            ty,
            init,
        });
        id
    }

    /// A local.
    pub fn local(&mut self, name: &str, ty: Ty) -> LocalId {
        let id = LocalId(self.p.locals.len() as u32);
        self.p.locals.push(Local {
            name: name.to_string(),
            ty,
        });
        id
    }

    /// A scalar local.
    pub fn real(&mut self, name: &str) -> LocalId {
        self.local(name, Ty::Real)
    }

    /// `n` scalar locals `{prefix}{first}`, `{prefix}{first + 1}`, ….
    pub fn reals(&mut self, prefix: &str, first: usize, n: usize) -> Vec<LocalId> {
        (first..first + n)
            .map(|i| self.real(&format!("{prefix}{i}")))
            .collect()
    }

    /// A named constant.
    pub fn constant(&mut self, name: &str, doc: &str, value: ConstValue) -> ConstId {
        let id = ConstId(self.p.consts.len() as u32);
        self.p.consts.push(Const {
            name: name.to_string(),
            doc: doc.to_string(),
            value,
        });
        id
    }

    /// A const generic parameter of the controller type; returns its index for [`super::Len::Generic`].
    pub fn generic(&mut self, name: &str, default: usize) -> usize {
        self.p.generics.push(Generic {
            name: name.to_string(),
            default,
        });
        self.p.generics.len() - 1
    }

    /// A task running every `divisor`-th base sample.
    pub fn task(&mut self, name: &str, divisor: u32, body: Vec<Stmt>) -> &mut Self {
        self.p.tasks.push(Task {
            name: name.to_string(),
            divisor,
            body,
        });
        self
    }

    /// An output field.
    pub fn output(&mut self, name: &str, doc: &str, ty: Ty, value: Expr) -> &mut Self {
        self.p.outputs.push(Output {
            name: name.to_string(),
            doc: doc.to_string(),
            ty,
            value,
        });
        self
    }

    /// A read-only method.
    pub fn accessor(&mut self, name: &str, doc: &str, ty: Ty, value: Expr) -> &mut Self {
        self.p.accessors.push(Accessor {
            name: name.to_string(),
            doc: doc.to_string(),
            ty: AccessorTy::Plain(ty),
            value,
            when: None,
        });
        self
    }

    /// A read-only method returning `Some(value)` when `when` holds, else `None`.
    pub fn accessor_option(&mut self, name: &str, doc: &str, value: Expr, when: Expr) -> &mut Self {
        self.p.accessors.push(Accessor {
            name: name.to_string(),
            doc: doc.to_string(),
            ty: AccessorTy::OptionReal,
            value,
            when: Some(when),
        });
        self
    }

    /// An associated function of `t`.
    pub fn function(&mut self, name: &str, doc: &str, values: Vec<(String, Id)>) -> &mut Self {
        self.p.functions.push(Function {
            name: name.to_string(),
            doc: doc.to_string(),
            values,
        });
        self
    }

    /// The program so far (for schemes that inspect what they declared).
    pub fn program(&self) -> &Program {
        &self.p
    }

    /// The program, validated.
    pub fn finish(self) -> Result<Program, ProgramError> {
        self.p.validate()?;
        Ok(self.p)
    }

    /// A register initialised to 0.
    pub fn real_reg(&mut self, name: &str, init: f64) -> RegId {
        self.reg(name, Ty::Real, Init::Real(init))
    }

    /// A flag register.
    pub fn bool_reg(&mut self, name: &str, init: bool) -> RegId {
        self.reg(name, Ty::Bool, Init::Bool(init))
    }
}

//! Lowering: syntax tree → [`Model`]. Resolves names, evaluates constants, checks the simple
//! well-formedness rules (duplicates, positivity, parameters inside their intervals) and collects
//! every error it finds.

mod items;
mod planar;
mod robot;
mod unmodelled;
pub use robot::lower_robot;

use super::model::*;
use super::names::{NameEntry, NameKind, Names};
use crate::diag::{Diagnostics, SpanRange};
use crate::sym::{Arena, Id};
use crate::syntax::ast::{self, BinOp, ExprKind, Item, OptValue};
use solvers::interval::Interval;

/// Largest number of expression nodes one description may create.
pub const NODE_LIMIT: usize = 200_000;

/// Lower a parsed description. All errors are collected into one `syn::Error`.
pub fn lower(desc: &ast::Description) -> syn::Result<Model> {
    let mut cx = Cx {
        arena: Arena::with_limit(NODE_LIMIT),
        names: Names::default(),
        diags: Diagnostics::new(),
        param_values: Vec::new(),
        size_reported: false,
    };
    let model = cx.lower(desc);
    cx.diags.finish()?;
    model.ok_or_else(|| desc.span.error("the description could not be lowered"))
}

struct Cx {
    arena: Arena,
    names: Names,
    diags: Diagnostics,
    /// Nominal values of the parameters lowered so far (for constant expressions).
    param_values: Vec<(Id, f64)>,
    /// Whether the node-limit error was already reported (it is reported once).
    size_reported: bool,
}

/// The entries of a description, one slot per key.
#[derive(Default)]
struct Slots<'a> {
    name: Option<&'a proc_macro2::Ident>,
    scalar: Option<&'a proc_macro2::Ident>,
    sample_time: Option<&'a ast::Expr>,
    states: Option<(&'a Vec<proc_macro2::Ident>, SpanRange)>,
    inputs: Option<&'a Vec<proc_macro2::Ident>>,
    plant: Option<(&'a Vec<ast::Equation>, SpanRange)>,
    params: Option<&'a Vec<ast::ParamDecl>>,
    reference: Option<(&'a ast::ReferenceDecl, SpanRange)>,
    uncertainty: Option<&'a Vec<ast::BoundDecl>>,
    surface: Option<(&'a ast::SurfaceDecl, SpanRange)>,
    scheme: Option<(&'a proc_macro2::Ident, &'a Vec<ast::Opt>, SpanRange)>,
    simulate: Option<&'a Vec<ast::Opt>>,
    domain: Option<&'a Vec<ast::ParamDecl>>,
    unmodelled: Option<(&'a OptValue, SpanRange)>,
}

/// Names the generated code uses itself.
const RESERVED: &[&str] = &[
    "t", "pi", "x", "u_c", "u_s", "sigma", "deg", "dot", "self", "fault",
];

const ALL_KINDS: &[NameKind] = &[
    NameKind::State,
    NameKind::Input,
    NameKind::Param,
    NameKind::Uncertainty,
    NameKind::Time,
    NameKind::Error,
    NameKind::Reference,
    NameKind::Sigma,
];

impl Cx {
    fn lower(&mut self, desc: &ast::Description) -> Option<Model> {
        let slots = self.collect_slots(desc);
        let Some(name) = slots.name else {
            self.diags.error(
                desc.span,
                "missing `name: TypeName`; every controller needs a type name",
            );
            return None;
        };
        let scalar = match slots.scalar.map(|s| s.to_string()) {
            None => Scalar::F64,
            Some(s) if s == "f64" => Scalar::F64,
            Some(s) if s == "f32" => Scalar::F32,
            Some(s) => {
                let span = SpanRange::single(slots.scalar.map_or(name.span(), |i| i.span()));
                self.diags.error(
                    span,
                    format!("unknown scalar type `{s}`; use `f32` or `f64`"),
                );
                Scalar::F64
            }
        };
        let t = self.declare_one("t", NameKind::Time, SpanRange::single(name.span()));
        // declarations first, so that entries may refer to each other in any order
        let states = self.declare_list(slots.states.map(|s| s.0), NameKind::State);
        if let Some((_, span)) = slots.states.filter(|s| s.0.is_empty()) {
            self.diags.error(span, "`states: []` is empty; list the plant states in chain order, e.g. `states: [x1, x2]`");
        }
        if slots.states.is_none() {
            self.diags.error(
                SpanRange::single(name.span()),
                "missing `states: [x1, …]`: the plant states in chain order",
            );
        }
        let inputs = self.declare_list(slots.inputs, NameKind::Input);
        if slots.inputs.is_none() {
            self.diags.error(
                SpanRange::single(name.span()),
                "missing `input: u`: the control input",
            );
        }
        let errors: Vec<Symbol> = (1..=states.len())
            .map(|i| {
                let n = format!("e{i}");
                let id = self.arena.sym(&n);
                let span = states[i - 1].span;
                let _ = self.names.declare(
                    &n,
                    NameEntry {
                        kind: NameKind::Error,
                        id,
                    },
                );
                Symbol { name: n, id, span }
            })
            .collect();
        let sigma_span = slots
            .surface
            .map_or(SpanRange::single(name.span()), |s| s.1);
        self.declare_one("sigma", NameKind::Sigma, sigma_span);
        let uncertainties = self.declare_uncertainties(slots.uncertainty);
        let params = self.lower_params(slots.params);
        let ref_syms: Vec<Symbol> = states
            .iter()
            .map(|s| {
                let n = format!("{}d", s.name);
                let id = self.arena.sym(&n);
                let _ = self.names.declare(
                    &n,
                    NameEntry {
                        kind: NameKind::Reference,
                        id,
                    },
                );
                Symbol {
                    name: n,
                    id,
                    span: s.span,
                }
            })
            .collect();

        let (sample_time, sample_time_span) = match slots.sample_time {
            None => {
                self.diags.error(
                    SpanRange::single(name.span()),
                    "missing `sample_time: Ts` (seconds); the controller is discretised for it",
                );
                (1.0, SpanRange::single(name.span()))
            }
            Some(e) => {
                let v = self.constant(e, "the sample time").unwrap_or(1.0);
                if v.is_nan() || v <= 0.0 {
                    self.diags.error(e.span, format!("sample time must be positive, found {v}; give the controller period in seconds, e.g. `sample_time: 0.01`"));
                }
                (v, e.span)
            }
        };

        let uncertainties = self.lower_bounds(slots.uncertainty, uncertainties);
        let (plant, plant_span) = self.lower_plant(slots.plant, &states, desc.span);
        let reference = slots
            .reference
            .and_then(|(r, span)| self.lower_reference(r, span, &states, ref_syms));
        let surface = slots
            .surface
            .and_then(|(s, span)| self.lower_surface(s, span, &errors));
        let scheme = match slots.scheme {
            Some((n, opts, span)) => {
                // the Nussbaum function `v` of chapter 5 is written in the adaptive gain `k`,
                // a name of the scheme (a declared `k` is rejected by the design)
                if n == "nussbaum" && self.names.get(crate::design::nussbaum::GAIN).is_none() {
                    self.declare_one(crate::design::nussbaum::GAIN, NameKind::Reference, span);
                }
                SchemeDecl {
                    name: n.to_string(),
                    options: self.lower_opts(opts),
                    span,
                }
            }
            None => {
                self.diags.error(
                    desc.span,
                    "missing `scheme: name { … }`; e.g. `scheme: classic { switching: sign }`",
                );
                SchemeDecl {
                    name: String::new(),
                    options: Vec::new(),
                    span: desc.span,
                }
            }
        };
        let domain = self.lower_domain(slots.domain);
        let unmodelled = slots
            .unmodelled
            .and_then(|(v, span)| self.lower_unmodelled(v, span, &states, sample_time));
        let simulate = slots
            .simulate
            .map(|s| self.lower_simulate(s, &states, &params, &uncertainties));

        Some(Model {
            name: name.to_string(),
            name_span: SpanRange::single(name.span()),
            docs: desc.docs.clone(),
            scalar,
            sample_time,
            sample_time_span,
            arena: self.arena.clone(),
            t,
            states,
            inputs,
            params,
            uncertainties,
            plant: Plant::Ode(plant),
            plant_span,
            errors,
            reference,
            surface,
            scheme,
            domain,
            simulate,
            unmodelled,
            span: desc.span,
        })
    }

    fn collect_slots<'a>(&mut self, desc: &'a ast::Description) -> Slots<'a> {
        let mut s = Slots::default();
        let mut seen: Vec<(String, SpanRange)> = Vec::new();
        for e in &desc.entries {
            let key = e.key.to_string();
            if let Some((_, _prev)) = seen.iter().find(|(k, _)| *k == key) {
                self.diags.error(
                    e.span,
                    format!("duplicate entry `{key}`; give each entry once"),
                );
                continue;
            }
            seen.push((key, e.span));
            match &e.item {
                Item::Name(i) => s.name = Some(i),
                Item::Scalar(i) => s.scalar = Some(i),
                Item::SampleTime(x) => s.sample_time = Some(x),
                Item::States(v) => s.states = Some((v, e.span)),
                Item::Input(v) => s.inputs = Some(v),
                Item::Plant(v) => s.plant = Some((v, e.span)),
                Item::Params(v) => s.params = Some(v),
                Item::Reference(r) => s.reference = Some((r, e.span)),
                Item::Uncertainty(v) => s.uncertainty = Some(v),
                Item::Surface(x) => s.surface = Some((x, e.span)),
                Item::Scheme(n, o) => s.scheme = Some((n, o, e.span)),
                Item::Simulate(o) => s.simulate = Some(o),
                Item::Domain(v) => s.domain = Some(v),
                Item::Unmodelled(v) => s.unmodelled = Some((v, e.span)),
                // robot descriptions are lowered by `robot::lower_robot`, never here
                Item::Robot(_) => {}
            }
        }
        s
    }

    fn declare_one(&mut self, name: &str, kind: NameKind, span: SpanRange) -> Id {
        let id = self.arena.sym(name);
        let user = !matches!(
            kind,
            NameKind::Time | NameKind::Sigma | NameKind::Error | NameKind::Reference
        );
        if user
            && (RESERVED.contains(&name)
                || name.starts_with("__")
                || Arena::func_by_name(name).is_some())
        {
            self.diags.error(span, format!("`{name}` is reserved (generated code or a function uses it); choose another name"));
        }
        if let Err(prev) = self.names.declare(name, NameEntry { kind, id }) {
            let what = if prev.kind == NameKind::Time
                || prev.kind == NameKind::Sigma
                || prev.kind == NameKind::Error
            {
                format!(
                    "`{name}` is reserved for the {}; choose another name",
                    prev.kind.describe()
                )
            } else {
                format!(
                    "duplicate name `{name}`: it is already declared as a {}; names must be unique",
                    prev.kind.describe()
                )
            };
            self.diags.error(span, what);
        }
        id
    }

    fn declare_list(
        &mut self,
        list: Option<&Vec<proc_macro2::Ident>>,
        kind: NameKind,
    ) -> Vec<Symbol> {
        let mut out = Vec::new();
        for i in list.into_iter().flatten() {
            let n = i.to_string();
            let span = SpanRange::single(i.span());
            let id = self.declare_one(&n, kind, span);
            out.push(Symbol { name: n, id, span });
        }
        out
    }

    /// Lower an expression; names must be of the `allowed` kinds.
    fn expr(&mut self, e: &ast::Expr, allowed: &[NameKind], ctx: &str) -> Option<Id> {
        let id = self.expr_inner(e, allowed, ctx)?;
        if self.arena.is_poison(id) {
            if !self.size_reported {
                self.size_reported = true;
                let err = self
                    .arena
                    .check()
                    .err()
                    .map(|e| e.to_string())
                    .unwrap_or_default();
                self.diags.error(e.span, format!("in {ctx}: {err}"));
            }
            return None;
        }
        Some(id)
    }

    fn expr_inner(&mut self, e: &ast::Expr, allowed: &[NameKind], ctx: &str) -> Option<Id> {
        match &e.kind {
            ExprKind::Num(v) => Some(self.arena.num(*v)),
            ExprKind::Var(i) => {
                let n = i.to_string();
                if n == "pi" {
                    return Some(self.arena.num(std::f64::consts::PI));
                }
                match self.names.get(&n).copied() {
                    Some(entry) if allowed.contains(&entry.kind) => Some(entry.id),
                    Some(entry) => {
                        self.diags.error(
                            e.span,
                            format!(
                                "`{n}` is a {} and cannot appear in {ctx}; allowed here: {}",
                                entry.kind.describe(),
                                describe_kinds(allowed)
                            ),
                        );
                        None
                    }
                    None => {
                        let known = self.names.list(allowed);
                        self.diags.error(
                            e.span,
                            format!(
                                "unknown name `{n}` in {ctx}; declare it (in `states`, `params`, `uncertainty` …) or use one of: {}",
                                if known.is_empty() { "(none)".to_string() } else { known.join(", ") }
                            ),
                        );
                        None
                    }
                }
            }
            ExprKind::Neg(a) => {
                let a = self.expr(a, allowed, ctx)?;
                Some(self.arena.neg(a))
            }
            ExprKind::Abs(a) => {
                let a = self.expr(a, allowed, ctx)?;
                self.call_named("abs", &[a], e.span)
            }
            ExprKind::Binary(op, a, b) => {
                let a = self.expr(a, allowed, ctx);
                let b = self.expr(b, allowed, ctx);
                let (a, b) = (a?, b?);
                Some(match op {
                    BinOp::Add => self.arena.add(a, b),
                    BinOp::Sub => self.arena.sub(a, b),
                    BinOp::Mul => self.arena.mul(a, b),
                    BinOp::Div => self.arena.div(a, b),
                    BinOp::Pow => self.arena.pow(a, b),
                })
            }
            ExprKind::Call(f, args) => {
                let mut ids = Vec::new();
                let mut ok = true;
                for a in args {
                    match self.expr(a, allowed, ctx) {
                        Some(i) => ids.push(i),
                        None => ok = false,
                    }
                }
                if !ok {
                    return None;
                }
                let fname = f.to_string();
                if fname == "deg" {
                    if ids.len() != 1 {
                        self.diags.error(
                            e.span,
                            format!("`deg` takes 1 argument (degrees), found {}", ids.len()),
                        );
                        return None;
                    }
                    let k = self.arena.num(std::f64::consts::PI / 180.0);
                    return Some(self.arena.mul(k, ids[0]));
                }
                self.call_named(&fname, &ids, e.span)
            }
            ExprKind::List(_) => {
                self.diags.error(
                    e.span,
                    format!("a list `[…]` is not allowed in {ctx}; write a single expression"),
                );
                None
            }
            ExprKind::Percent(_) => {
                self.diags.error(
                    e.span,
                    format!(
                        "`%` is only allowed after `+-` in a parameter tolerance, not in {ctx}"
                    ),
                );
                None
            }
        }
    }

    fn call_named(&mut self, fname: &str, args: &[Id], span: SpanRange) -> Option<Id> {
        let Some((func, arity)) = Arena::func_by_name(fname) else {
            self.diags.error(
                span,
                format!("unknown function `{fname}`; available: sqrt, abs, sign, sin, cos, tan, exp, ln, min, max, sat, deg"),
            );
            return None;
        };
        if args.len() != arity {
            self.diags.error(
                span,
                format!(
                    "`{fname}` takes {arity} argument{}, found {}",
                    if arity == 1 { "" } else { "s" },
                    args.len()
                ),
            );
            return None;
        }
        match self.arena.call(func, args) {
            Ok(id) => Some(id),
            Err(e) => {
                self.diags.error(span, e.to_string());
                None
            }
        }
    }

    /// Evaluate a constant expression (numbers, `pi`, parameters' nominal values).
    fn constant(&mut self, e: &ast::Expr, ctx: &str) -> Option<f64> {
        let id = self.expr(e, &[NameKind::Param], ctx)?;
        let params = self.param_values.clone();
        match self.arena.eval(id, &|s| {
            params.iter().find(|(p, _)| *p == s).map(|(_, v)| *v)
        }) {
            Ok(v) if v.is_finite() => Some(v),
            Ok(v) => {
                self.diags.error(
                    e.span,
                    format!("{ctx} evaluates to {v}; it must be a finite number"),
                );
                None
            }
            Err(err) => {
                self.diags
                    .error(e.span, format!("{ctx} must be a constant: {err}"));
                None
            }
        }
    }
}

/// A true parameter value inside `iv`, or within a few ulps of it (the decimal `0.01392` of a
/// `0.0116 +- 20%` vertex lies one ulp above the computed 0.013919999999999998): clamped into
/// the interval, so the simulated truth is always one the design covers. `None` outside.
fn in_interval(iv: Interval, v: f64) -> Option<f64> {
    let slack = 4.0 * f64::EPSILON * v.abs();
    (v >= iv.lo - slack && v <= iv.hi + slack).then(|| v.clamp(iv.lo, iv.hi))
}

fn describe_kinds(kinds: &[NameKind]) -> String {
    let mut v: Vec<&str> = kinds.iter().map(|k| k.describe()).collect();
    v.push("numbers, `pi`");
    v.join(", ")
}

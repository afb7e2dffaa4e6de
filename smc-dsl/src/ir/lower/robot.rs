//! Lowering of a robot-form description (chapter 7): `robot: { q, dq, inputs, M, C, g }` or
//! `robot: planar_revolute { links: n, … }`, the parameters with their intervals, the reference
//! `q_d(t)` per joint and the scheme, into the one [`Model`] (plant [`Plant::Robot`], states q
//! then q̇).

use super::*;

/// Lower a description that has a `robot:` entry.
pub fn lower_robot(desc: &ast::Description) -> syn::Result<Model> {
    let mut cx = Cx {
        arena: Arena::with_limit(NODE_LIMIT),
        names: Names::default(),
        diags: Diagnostics::new(),
        param_values: Vec::new(),
        size_reported: false,
    };
    let model = cx.lower_robot_desc(desc);
    cx.diags.finish()?;
    model.ok_or_else(|| {
        desc.span
            .error("the robot description could not be lowered")
    })
}

/// The keys a robot description may use.
const ROBOT_KEYS: &[&str] = &[
    "name",
    "scalar",
    "sample_time",
    "params",
    "robot",
    "uncertainty",
    "reference",
    "scheme",
    "simulate",
];

impl Cx {
    fn lower_robot_desc(&mut self, desc: &ast::Description) -> Option<Model> {
        let mut name = None;
        let mut scalar = Scalar::F64;
        let mut sample = None;
        let mut params = None;
        let mut robot = None;
        let mut uncertainty = None;
        let mut reference = None;
        let mut scheme = None;
        let mut simulate = None;
        for e in &desc.entries {
            match &e.item {
                Item::Name(i) => name = Some(i),
                Item::Scalar(s) => match s.to_string().as_str() {
                    "f64" => scalar = Scalar::F64,
                    "f32" => scalar = Scalar::F32,
                    other => self.diags.error(
                        SpanRange::single(s.span()),
                        format!("unknown scalar type `{other}`; use `f32` or `f64`"),
                    ),
                },
                Item::SampleTime(x) => sample = Some(x),
                Item::Params(v) => params = Some(v),
                Item::Robot(v) => robot = Some((v, e.span)),
                Item::Uncertainty(v) => uncertainty = Some((v, e.span)),
                Item::Reference(r) => reference = Some((r, e.span)),
                Item::Scheme(n, o) => scheme = Some((n, o, e.span)),
                Item::Simulate(o) => simulate = Some(o),
                _ => self.diags.error(
                    e.span,
                    format!(
                        "`{}` is not used in a robot description; a robot description has: {}",
                        e.key,
                        ROBOT_KEYS.join(", ")
                    ),
                ),
            }
        }
        let Some(name) = name else {
            self.diags.error(
                desc.span,
                "missing `name: TypeName`; every controller needs a type name",
            );
            return None;
        };
        let here = SpanRange::single(name.span());
        let t = self.declare_one("t", NameKind::Time, here);
        let params = self.lower_params(params);
        let sample_time = match sample {
            Some(e) => {
                let v = self.constant(e, "the sample time").unwrap_or(1.0);
                if v.is_nan() || v <= 0.0 {
                    self.diags.error(
                        e.span,
                        format!(
                            "sample time must be positive, found {v}; e.g. `sample_time: 0.001`"
                        ),
                    );
                }
                v
            }
            None => {
                self.diags
                    .error(here, "missing `sample_time: Ts` (seconds)");
                1.0
            }
        };
        let Some((robot, robot_span)) = robot else {
            self.diags.error(
                here,
                "missing `robot: { q: […], dq: […], inputs: […], M: […], C: […], g: […] }`",
            );
            return None;
        };
        // the disturbance torques name the uncertainties (declared before the robot body), whose
        // bounds may name the joint states (lowered after it)
        let uncertainties = self.declare_uncertainties(uncertainty.map(|u| u.0));
        let body = self.lower_robot_body(robot, robot_span, &params)?;
        let uncertainties = self.lower_bounds(uncertainty.map(|u| u.0), uncertainties);
        self.uncertainties_act(&uncertainties, &body.disturbance);
        let reference = match reference {
            Some((ast::ReferenceDecl::Explicit(eqs), span)) => {
                self.lower_joint_reference(eqs, span, &body.q)?
            }
            Some((_, span)) => {
                self.diags.error(
                    span,
                    "a robot reference is explicit: `reference: { q1 = f(t), … }`, one per joint",
                );
                return None;
            }
            None => {
                self.diags.error(
                    here,
                    "missing `reference: { q1 = f(t), … }`: the desired joint trajectory",
                );
                return None;
            }
        };
        let scheme = match scheme {
            Some((n, opts, span)) => SchemeDecl {
                name: n.to_string(),
                options: self.lower_opts(opts),
                span,
            },
            None => {
                self.diags.error(
                    here,
                    "missing `scheme: gain_shaped { … }` (or `robot_classic { … }`)",
                );
                return None;
            }
        };
        let n = body.q.len();
        let simulate = simulate.map(|o| self.lower_robot_simulate(o, n, &params, &uncertainties));
        let reference = Reference {
            syms: Vec::new(),
            signals: reference,
            model: None,
            span: robot_span,
        };
        let mut states = body.q;
        states.extend(body.dq);
        Some(Model {
            name: name.to_string(),
            name_span: here,
            docs: desc.docs.clone(),
            scalar,
            sample_time,
            sample_time_span: here,
            arena: self.arena.clone(),
            t,
            states,
            inputs: body.inputs,
            params,
            uncertainties,
            plant: Plant::Robot(RobotPlant {
                joints: n,
                mass: body.mass,
                coriolis: body.coriolis,
                gravity: body.gravity,
                disturbance: body.disturbance.iter().map(|t| t.0).collect(),
                disturbance_spans: body.disturbance.iter().map(|t| t.1).collect(),
                saturation: body.saturation,
                span: robot_span,
            }),
            plant_span: robot_span,
            errors: Vec::new(),
            reference: Some(reference),
            surface: None,
            scheme,
            domain: Vec::new(),
            simulate,
            unmodelled: None,
            span: desc.span,
        })
    }

    /// `simulate: { q0: […], dq0: […], t_end, substeps, band, m2: 4.2, d1: 2*sin(10*t),
    /// surge: { at: 2.5, m2: 3.75 } }` of a robot description: the initial joint state (x0 = q0
    /// then q̇0), the true physical parameters (the nominal ones unless given), the true
    /// disturbance signals (0 unless given) and surges of either (thesis §7.5: the link-2
    /// deviation changes at 2.5 s).
    fn lower_robot_simulate(
        &mut self,
        opts: &[ast::Opt],
        n: usize,
        params: &[Param],
        us: &[Uncertainty],
    ) -> SimSpec {
        let zero = self.arena.num(0.0);
        let mut spec = SimSpec {
            x0: vec![0.0; 2 * n],
            t_end: 5.0,
            substeps: 4,
            band: None,
            params: params.iter().map(|p| p.nominal).collect(),
            disturbance: vec![zero; us.len()],
            surges: Vec::new(),
        };
        for o in opts {
            let key = o.key.to_string();
            let expr = match &o.value {
                OptValue::Expr(e) => Some(e),
                _ => None,
            };
            match (key.as_str(), expr) {
                ("q0" | "dq0", Some(e)) => match &e.kind {
                    ExprKind::List(items) if items.len() == n => {
                        let v: Vec<f64> = items
                            .iter()
                            .map(|it| self.constant(it, "an initial joint state").unwrap_or(0.0))
                            .collect();
                        let off = if key == "q0" { 0 } else { n };
                        for (slot, v) in spec.x0.iter_mut().skip(off).zip(v) {
                            *slot = v;
                        }
                    }
                    _ => self.diags.error(
                        e.span,
                        format!("`{key}` is a list of {n} initial values `[…]`, one per joint"),
                    ),
                },
                ("t_end", Some(e)) => {
                    let v = self.constant(e, "`t_end`").unwrap_or(1.0);
                    if !(v > 0.0 && v <= 1e6) {
                        self.diags.error(
                            e.span,
                            format!("`t_end` must be in (0, 1e6] seconds, found {v}"),
                        );
                    } else {
                        spec.t_end = v;
                    }
                }
                ("substeps", Some(e)) => {
                    let v = self.constant(e, "`substeps`").unwrap_or(1.0);
                    if !(1.0..=1000.0).contains(&v) || v.fract() != 0.0 {
                        self.diags.error(
                            e.span,
                            format!("`substeps` must be an integer in 1..=1000, found {v}"),
                        );
                    } else {
                        spec.substeps = v as u32;
                    }
                }
                ("band", Some(e)) => spec.band = self.constant(e, "`band`"),
                (k, Some(e)) if us.iter().any(|u| u.sym.name == k) => {
                    if let Some((i, signal)) = self.true_disturbance(k, e, us) {
                        spec.disturbance[i] = signal;
                    }
                }
                ("surge", None) => {
                    if let OptValue::Bare(inner) = &o.value {
                        if let Some(s) = self.lower_robot_surge(inner, params, us) {
                            spec.surges.push(s);
                        }
                    } else {
                        self.diags
                            .error(o.span, "write `surge: { at: time, m2: value, … }`");
                    }
                }
                (k, Some(e)) => match self.true_param(k, e, params) {
                    Some((i, v)) => spec.params[i] = v,
                    None if params.iter().any(|p| p.sym.name == k) => {}
                    None => self.diags.error(
                        o.span,
                        format!("unknown simulation setting `{k}` of a robot description; expected q0, dq0, t_end, substeps, band, surge{}", named_settings(params, us)),
                    ),
                },
                (k, None) => self
                    .diags
                    .error(o.span, format!("`{k}` takes a value, not a block")),
            }
        }
        spec
    }

    /// `name: value` as the true value of parameter `name`, checked against its interval.
    fn true_param(&mut self, k: &str, e: &ast::Expr, params: &[Param]) -> Option<(usize, f64)> {
        let i = params.iter().position(|p| p.sym.name == k)?;
        let v = self.constant(e, "a true parameter value")?;
        let iv = params[i].interval;
        let Some(v) = super::in_interval(iv, v) else {
            self.diags.error(e.span, format!("true value {v} of `{k}` is outside its declared interval [{}, {}]; the design only covers the interval", iv.lo, iv.hi));
            return None;
        };
        Some((i, v))
    }

    /// `name: signal` as the true disturbance `name` (in `t`, the joint states and the
    /// parameters), by uncertainty index.
    fn true_disturbance(
        &mut self,
        k: &str,
        e: &ast::Expr,
        us: &[Uncertainty],
    ) -> Option<(usize, Id)> {
        let i = us.iter().position(|u| u.sym.name == k)?;
        let allowed = [NameKind::Time, NameKind::State, NameKind::Param];
        let signal = self.expr(e, &allowed, &format!("the true disturbance `{k}`"))?;
        Some((i, signal))
    }

    fn lower_robot_surge(
        &mut self,
        opts: &[ast::Opt],
        params: &[Param],
        us: &[Uncertainty],
    ) -> Option<Surge> {
        let mut at = None;
        let mut changes = Vec::new();
        let mut disturbance = Vec::new();
        for o in opts {
            let k = o.key.to_string();
            let OptValue::Expr(e) = &o.value else {
                self.diags.error(o.span, format!("`{k}` takes a value"));
                continue;
            };
            if k == "at" {
                at = self.constant(e, "the surge time");
            } else if us.iter().any(|u| u.sym.name == k) {
                disturbance.extend(self.true_disturbance(&k, e, us));
            } else if let Some(c) = self.true_param(&k, e, params) {
                changes.push(c);
            } else if !params.iter().any(|p| p.sym.name == k) {
                self.diags.error(
                    o.span,
                    format!("unknown surge setting `{k}`; expected `at`, a parameter name or an uncertainty name"),
                );
            }
        }
        match at {
            Some(at) => Some(Surge {
                at,
                disturbance,
                params: changes,
            }),
            None => {
                if let Some(o) = opts.first() {
                    self.diags.error(o.span, "a surge needs `at: time`");
                }
                None
            }
        }
    }

    fn lower_joint_reference(
        &mut self,
        eqs: &[ast::Equation],
        span: SpanRange,
        q: &[Symbol],
    ) -> Option<Vec<Id>> {
        let mut out = vec![None; q.len()];
        for eq in eqs {
            let n = eq.name.to_string();
            let Some(i) = q.iter().position(|s| s.name == n) else {
                self.diags.error(eq.span, format!("`{n}` is not a joint; the reference gives each joint position its desired value: {}", q.iter().map(|s| format!("`{}`", s.name)).collect::<Vec<_>>().join(", ")));
                continue;
            };
            if eq.is_derivative {
                self.diags.error(
                    eq.span,
                    "write the desired position `q1 = f(t)`; its derivatives are derived",
                );
                continue;
            }
            out[i] = self.expr(
                &eq.rhs,
                &[NameKind::Time, NameKind::Param],
                "a joint reference",
            );
        }
        let mut res = Vec::new();
        for (i, r) in out.into_iter().enumerate() {
            match r {
                Some(r) => res.push(r),
                None => {
                    self.diags.error(
                        span,
                        format!(
                            "joint `{}` has no desired trajectory; add `{} = f(t)`",
                            q[i].name, q[i].name
                        ),
                    );
                    return None;
                }
            }
        }
        Some(res)
    }
}

/// What the `robot:` entry resolves to.
pub(super) struct RobotBody {
    pub q: Vec<Symbol>,
    pub dq: Vec<Symbol>,
    pub inputs: Vec<Symbol>,
    pub mass: Vec<Vec<Id>>,
    pub coriolis: Vec<Vec<Id>>,
    pub gravity: Vec<Id>,
    pub disturbance: Vec<(Id, SpanRange)>,
    pub saturation: Vec<f64>,
}

impl Cx {
    fn lower_robot_body(
        &mut self,
        v: &OptValue,
        span: SpanRange,
        params: &[Param],
    ) -> Option<RobotBody> {
        match v {
            OptValue::Bare(opts) => self.lower_explicit_robot(opts, span),
            OptValue::Block(g, opts) if g == "planar_revolute" => {
                self.lower_planar_revolute(opts, span, params)
            }
            OptValue::Block(g, _) => {
                self.diags.error(
                    SpanRange::single(g.span()),
                    format!("unknown robot generator `{g}`; use `planar_revolute {{ links: n, … }}` or write `{{ q, dq, inputs, M, C, g }}`"),
                );
                None
            }
            OptValue::Expr(e) => {
                self.diags.error(e.span, "`robot:` takes `{ q: […], dq: […], inputs: […], M: […], C: […], g: […] }` or `planar_revolute { … }`");
                None
            }
        }
    }

    fn robot_opt<'a>(
        &mut self,
        opts: &'a [ast::Opt],
        key: &str,
        span: SpanRange,
    ) -> Option<&'a ast::Expr> {
        match opts.iter().find(|o| o.key == key) {
            Some(ast::Opt {
                value: OptValue::Expr(e),
                ..
            }) => Some(e),
            Some(o) => {
                self.diags
                    .error(o.span, format!("`{key}` takes a list `[…]`"));
                None
            }
            None => {
                self.diags
                    .error(span, format!("the robot is missing `{key}: […]`"));
                None
            }
        }
    }

    fn ident_list(&mut self, e: &ast::Expr, key: &str) -> Option<Vec<(String, SpanRange)>> {
        let ExprKind::List(items) = &e.kind else {
            self.diags
                .error(e.span, format!("`{key}` is a list of names `[a, b, …]`"));
            return None;
        };
        let mut out = Vec::new();
        for it in items {
            match &it.kind {
                ExprKind::Var(i) => out.push((i.to_string(), it.span)),
                _ => {
                    self.diags
                        .error(it.span, format!("`{key}` lists names, not expressions"));
                    return None;
                }
            }
        }
        Some(out)
    }

    /// A list of `n` expressions in the joint states and parameters.
    fn expr_list(&mut self, e: &ast::Expr, n: usize, what: &str) -> Option<Vec<Id>> {
        let ExprKind::List(items) = &e.kind else {
            self.diags
                .error(e.span, format!("{what} is a list `[…]` of {n} entries"));
            return None;
        };
        if items.len() != n {
            self.diags.error(
                e.span,
                format!(
                    "{what} has {} entries; the robot has {n} joints, so it needs {n}",
                    items.len()
                ),
            );
            return None;
        }
        let mut out = Vec::new();
        for it in items {
            out.push(self.expr(it, &[NameKind::State, NameKind::Param], what)?);
        }
        Some(out)
    }

    fn matrix(&mut self, e: &ast::Expr, n: usize, what: &str) -> Option<Vec<Vec<Id>>> {
        let ExprKind::List(rows) = &e.kind else {
            self.diags
                .error(e.span, format!("{what} is a matrix `[[…], …]` of {n} rows"));
            return None;
        };
        if rows.len() != n {
            self.diags.error(
                e.span,
                format!(
                    "{what} has {} rows; the robot has {n} joints, so it is {n}×{n}",
                    rows.len()
                ),
            );
            return None;
        }
        let mut out = Vec::new();
        for (i, r) in rows.iter().enumerate() {
            out.push(self.expr_list(r, n, &format!("row {} of {what}", i + 1))?);
        }
        Some(out)
    }

    fn joint_syms(&mut self, names: &[(String, SpanRange)], kind: NameKind) -> Vec<Symbol> {
        names
            .iter()
            .map(|(n, span)| {
                let id = self.declare_one(n, kind, *span);
                Symbol {
                    name: n.clone(),
                    id,
                    span: *span,
                }
            })
            .collect()
    }

    fn saturation(&mut self, opts: &[ast::Opt], n: usize) -> Vec<f64> {
        let Some(o) = opts.iter().find(|o| o.key == "saturation") else {
            return vec![f64::INFINITY; n];
        };
        let OptValue::Expr(e) = &o.value else {
            self.diags.error(
                o.span,
                "`saturation` is a list `[u1*, …]` of actuator limits",
            );
            return vec![f64::INFINITY; n];
        };
        let items: Vec<&ast::Expr> = match &e.kind {
            ExprKind::List(items) => items.iter().collect(),
            _ => vec![e],
        };
        if items.len() != n {
            self.diags.error(
                e.span,
                format!(
                    "`saturation` has {} entries; give one limit per joint ({n})",
                    items.len()
                ),
            );
            return vec![f64::INFINITY; n];
        }
        items
            .iter()
            .map(|it| match self.constant(it, "an actuator limit") {
                Some(v) if v > 0.0 => v,
                Some(v) => {
                    self.diags.error(
                        it.span,
                        format!("actuator limit must be positive, found {v}"),
                    );
                    f64::INFINITY
                }
                None => f64::INFINITY,
            })
            .collect()
    }

    /// `disturbance: [τ_d1, …]`: the disturbance torque on each joint, M q̈ + C q̇ + g = ψ(u) + τ_d,
    /// in the declared uncertainties (and parameters); zero torques when absent. Whether each
    /// entry is linear in the uncertainties is the design's check (it needs the coefficients).
    pub(super) fn disturbance(
        &mut self,
        opts: &[ast::Opt],
        n: usize,
        robot: SpanRange,
    ) -> Option<Vec<(Id, SpanRange)>> {
        let Some(o) = opts.iter().find(|o| o.key == "disturbance") else {
            let zero = self.arena.num(0.0);
            return Some(vec![(zero, robot); n]);
        };
        let OptValue::Expr(e) = &o.value else {
            self.diags.error(
                o.span,
                "`disturbance` is a list `[τ_d1, …]` of torques in the uncertainties, one per joint",
            );
            return None;
        };
        let ExprKind::List(items) = &e.kind else {
            self.diags.error(
                e.span,
                format!("`disturbance` is a list `[τ_d1, …]` of {n} torques, one per joint"),
            );
            return None;
        };
        if items.len() != n {
            self.diags.error(
                e.span,
                format!(
                    "`disturbance` lists {} torque(s); the robot has {n} joints, so it needs {n} (write 0 for a joint without one)",
                    items.len()
                ),
            );
            return None;
        }
        let allowed = [NameKind::Uncertainty, NameKind::Param];
        items
            .iter()
            .map(|it| {
                let id = self.expr(it, &allowed, "a disturbance torque")?;
                Some((id, it.span))
            })
            .collect()
    }

    /// Every declared uncertainty acts on some joint: a bound on a signal that enters nowhere is
    /// a mistake (the design would silently ignore it).
    fn uncertainties_act(&mut self, us: &[Uncertainty], torques: &[(Id, SpanRange)]) {
        for u in us {
            if !torques.iter().any(|t| self.arena.depends_on(t.0, u.sym.id)) {
                self.diags.error(
                    u.sym.span,
                    format!(
                        "the uncertainty `{}` acts on no joint; a robot's uncertainties are disturbance torques: add it to `robot: {{ …, disturbance: [{}, …] }}` (M q̈ + C q̇ + g = ψ(u) + τ_d), or remove its bound",
                        u.sym.name, u.sym.name
                    ),
                );
            }
        }
    }

    fn lower_explicit_robot(&mut self, opts: &[ast::Opt], span: SpanRange) -> Option<RobotBody> {
        for o in opts {
            if ![
                "q",
                "dq",
                "inputs",
                "M",
                "C",
                "g",
                "disturbance",
                "saturation",
            ]
            .contains(&o.key.to_string().as_str())
            {
                self.diags.error(
                    o.span,
                    format!(
                        "unknown robot key `{}`; expected q, dq, inputs, M, C, g, disturbance, saturation",
                        o.key
                    ),
                );
            }
        }
        let qn = self
            .robot_opt(opts, "q", span)
            .and_then(|e| self.ident_list(e, "q"));
        let dqn = self
            .robot_opt(opts, "dq", span)
            .and_then(|e| self.ident_list(e, "dq"));
        let un = self
            .robot_opt(opts, "inputs", span)
            .and_then(|e| self.ident_list(e, "inputs"));
        let (qn, dqn, un) = (qn?, dqn?, un?);
        let n = qn.len();
        if n == 0 || dqn.len() != n || un.len() != n {
            self.diags.error(span, format!("`q`, `dq` and `inputs` must list the same nonzero number of joints (found {}, {}, {})", n, dqn.len(), un.len()));
            return None;
        }
        let q = self.joint_syms(&qn, NameKind::State);
        let dq = self.joint_syms(&dqn, NameKind::State);
        let inputs = self.joint_syms(&un, NameKind::Input);
        let me = self.robot_opt(opts, "M", span);
        let ce = self.robot_opt(opts, "C", span);
        let ge = self.robot_opt(opts, "g", span);
        let mass = me.and_then(|e| self.matrix(e, n, "the inertia matrix `M`"));
        let coriolis = ce.and_then(|e| self.matrix(e, n, "the Coriolis matrix `C`"));
        let gravity = ge.and_then(|e| self.expr_list(e, n, "the gravity vector `g`"));
        let saturation = self.saturation(opts, n);
        let disturbance = self.disturbance(opts, n, span)?;
        Some(RobotBody {
            q,
            dq,
            inputs,
            mass: mass?,
            coriolis: coriolis?,
            gravity: gravity?,
            disturbance,
            saturation,
        })
    }
}

impl Cx {
    pub(super) fn robot_opt_pub<'a>(
        &mut self,
        opts: &'a [ast::Opt],
        key: &str,
        span: SpanRange,
    ) -> Option<&'a ast::Expr> {
        self.robot_opt(opts, key, span)
    }

    pub(super) fn joint_syms_pub(
        &mut self,
        names: &[(String, SpanRange)],
        kind: NameKind,
    ) -> Vec<Symbol> {
        self.joint_syms(names, kind)
    }

    pub(super) fn saturation_pub(&mut self, opts: &[ast::Opt], n: usize) -> Vec<f64> {
        self.saturation(opts, n)
    }
}

/// The named simulation settings, as the tail of a list: " or a parameter name (`m1`, …)" and
/// the same for the uncertainties, for those that exist.
fn named_settings(params: &[Param], us: &[Uncertainty]) -> String {
    let list = |v: Vec<&Symbol>| {
        v.iter()
            .map(|s| format!("`{}`", s.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut parts = Vec::new();
    if !params.is_empty() {
        parts.push(format!(
            "a parameter name ({})",
            list(params.iter().map(|p| &p.sym).collect())
        ));
    }
    if !us.is_empty() {
        parts.push(format!(
            "a disturbance name ({})",
            list(us.iter().map(|u| &u.sym).collect())
        ));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" or {}", parts.join(" or "))
    }
}

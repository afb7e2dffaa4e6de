//! Lowering of the individual entries.

use super::*;

impl Cx {
    pub(super) fn lower_params(&mut self, decls: Option<&Vec<ast::ParamDecl>>) -> Vec<Param> {
        let mut out = Vec::new();
        for d in decls.into_iter().flatten() {
            let n = d.name.to_string();
            let ctx = format!("parameter `{n}`");
            let nominal = d.nominal.as_ref().and_then(|e| self.constant(e, &ctx));
            let mut interval = match &d.interval {
                Some((lo, hi)) => {
                    let l = self.constant(lo, &ctx);
                    let h = self.constant(hi, &ctx);
                    match (l, h) {
                        (Some(l), Some(h)) if l <= h => Some(Interval::new(l, h)),
                        (Some(l), Some(h)) => {
                            self.diags.error(lo.span.to(hi.span), format!("interval of `{n}` is empty: [{l}, {h}]; write `[lo, hi]` with lo <= hi"));
                            None
                        }
                        _ => None,
                    }
                }
                None => None,
            };
            if let (Some(tol), Some(nom)) = (&d.tolerance, nominal) {
                let (expr, pct) = match &tol.kind {
                    ExprKind::Percent(inner) => (inner.as_ref(), true),
                    _ => (tol, false),
                };
                if let Some(v) = self.constant(expr, &ctx) {
                    let half = if pct { nom.abs() * v / 100.0 } else { v };
                    if half.is_nan() || half < 0.0 {
                        self.diags.error(
                            tol.span,
                            format!("tolerance of `{n}` must be non-negative, found {v}"),
                        );
                    } else if interval.is_some() {
                        self.diags.error(
                            tol.span,
                            format!("`{n}` has both `+-` and `in [..]`; give one of them"),
                        );
                    } else {
                        interval = Some(Interval::new(nom - half, nom + half));
                    }
                }
            } else if let (Some(tol), None) = (&d.tolerance, nominal) {
                self.diags.error(
                    tol.span,
                    format!("`+-` needs a nominal value: write `{n} = value +- tolerance`"),
                );
            }
            let nominal = match (nominal, interval) {
                (Some(v), _) => v,
                (None, Some(i)) => 0.5 * (i.lo + i.hi),
                (None, None) => 0.0,
            };
            let interval = interval.unwrap_or(Interval::point(nominal));
            if !(interval.lo <= nominal && nominal <= interval.hi) {
                let span = d.nominal.as_ref().map_or(d.span, |e| e.span);
                self.diags.error(
                    span,
                    format!(
                        "parameter `{n}` = {nominal} is outside its interval [{}, {}]; move the value into the interval or widen it",
                        interval.lo, interval.hi
                    ),
                );
            }
            let span = SpanRange::single(d.name.span());
            let id = self.declare_one(&n, NameKind::Param, span);
            self.param_values.push((id, nominal));
            out.push(Param {
                sym: Symbol { name: n, id, span },
                nominal,
                interval,
            });
        }
        out
    }

    /// Declare the names of `uncertainty: { |eta| <= …, … }` (each once, in order), so that the
    /// plant may use them before their bounds are lowered.
    pub(super) fn declare_uncertainties(
        &mut self,
        decls: Option<&Vec<ast::BoundDecl>>,
    ) -> Vec<Uncertainty> {
        let mut out: Vec<Uncertainty> = Vec::new();
        for b in decls.into_iter().flatten() {
            if out.iter().any(|u| b.name == u.sym.name) {
                continue;
            }
            let n = b.name.to_string();
            let span = SpanRange::single(b.name.span());
            let id = self.declare_one(&n, NameKind::Uncertainty, span);
            out.push(Uncertainty {
                sym: Symbol { name: n, id, span },
                bound: None,
                rate_bound: None,
            });
        }
        out
    }

    pub(super) fn lower_bounds(
        &mut self,
        decls: Option<&Vec<ast::BoundDecl>>,
        mut us: Vec<Uncertainty>,
    ) -> Vec<Uncertainty> {
        for b in decls.into_iter().flatten() {
            let n = b.name.to_string();
            let Some(idx) = us.iter().position(|u| u.sym.name == n) else {
                continue;
            };
            let allowed = [NameKind::State, NameKind::Time, NameKind::Param];
            let Some(id) = self.expr(&b.bound, &allowed, &format!("the bound on `{n}`")) else {
                continue;
            };
            let params = self.param_values.clone();
            if let Ok(v) = self.arena.eval(id, &|s| {
                params.iter().find(|(p, _)| *p == s).map(|(_, v)| *v)
            }) {
                if v.is_nan() || v <= 0.0 {
                    let what = if b.derivative {
                        format!("|dot({n})|")
                    } else {
                        format!("|{n}|")
                    };
                    self.diags.error(b.bound.span, format!("the bound on {what} must be positive, found {v}; a bound is a number > 0"));
                    continue;
                }
            }
            let slot = if b.derivative {
                &mut us[idx].rate_bound
            } else {
                &mut us[idx].bound
            };
            if slot.is_some() {
                self.diags.error(
                    b.span,
                    format!("`{n}` already has this bound; give each bound once"),
                );
            }
            *slot = Some((id, b.bound.span));
        }
        us
    }

    pub(super) fn lower_plant(
        &mut self,
        plant: Option<(&Vec<ast::Equation>, SpanRange)>,
        states: &[Symbol],
        whole: SpanRange,
    ) -> (Vec<Id>, SpanRange) {
        let zero = self.arena.num(0.0);
        let mut rhs: Vec<Option<Id>> = vec![None; states.len()];
        let Some((eqs, span)) = plant else {
            self.diags.error(
                whole,
                "missing `plant: { dot(x1) = …, … }`: one equation per state",
            );
            return (vec![zero; states.len()], whole);
        };
        let allowed = [
            NameKind::State,
            NameKind::Input,
            NameKind::Param,
            NameKind::Uncertainty,
            NameKind::Time,
        ];
        for eq in eqs {
            let n = eq.name.to_string();
            let Some(idx) = states.iter().position(|s| s.name == n) else {
                self.diags.error(
                    eq.span,
                    format!(
                        "`{n}` is not a state; the plant gives `dot(state) = …` for each of: {}",
                        names_of(states)
                    ),
                );
                continue;
            };
            if !eq.is_derivative {
                self.diags.error(
                    eq.span,
                    format!(
                        "write `dot({n}) = …`: plant equations give the time derivative of a state"
                    ),
                );
                continue;
            }
            if rhs[idx].is_some() {
                self.diags.error(
                    eq.span,
                    format!("duplicate equation for `dot({n})`; give each state one equation"),
                );
                continue;
            }
            rhs[idx] = Some(self.expr(&eq.rhs, &allowed, "the plant").unwrap_or(zero));
        }
        for (i, r) in rhs.iter().enumerate() {
            if r.is_none() {
                self.diags.error(
                    span,
                    format!(
                        "the plant has no equation for `dot({})`; add `dot({}) = …`",
                        states[i].name, states[i].name
                    ),
                );
            }
        }
        (rhs.into_iter().map(|r| r.unwrap_or(zero)).collect(), span)
    }

    pub(super) fn lower_reference(
        &mut self,
        r: &ast::ReferenceDecl,
        span: SpanRange,
        states: &[Symbol],
        syms: Vec<Symbol>,
    ) -> Option<Reference> {
        let eqs = match r {
            ast::ReferenceDecl::Explicit(eqs) => eqs,
            ast::ReferenceDecl::Model { equations, with } => {
                return self.lower_reference_model(equations, with, span, states, syms)
            }
        };
        let mut given: Vec<Option<Id>> = vec![None; states.len()];
        // written but failed to lower (already reported): no "missing" error on top
        let mut written = vec![false; states.len()];
        for eq in eqs {
            let n = eq.name.to_string();
            let idx = states
                .iter()
                .position(|s| s.name == n || format!("{}d", s.name) == n);
            let Some(idx) = idx else {
                self.diags.error(
                    eq.span,
                    format!(
                        "`{n}` is not a state; the reference gives `state = f(t)` for states {}",
                        names_of(states)
                    ),
                );
                continue;
            };
            if eq.is_derivative {
                self.diags.error(eq.span, "an explicit reference is written `x1 = f(t)`; `dot(…)` belongs in `reference: model { … }`");
                continue;
            }
            written[idx] = true;
            given[idx] = self.expr(&eq.rhs, &[NameKind::Time, NameKind::Param], "the reference");
        }
        let t = self.names.get("t").map(|e| e.id)?;
        let mut signals = Vec::new();
        for i in 0..states.len() {
            let s = match (given[i], i) {
                (Some(g), _) => g,
                (None, 0) => {
                    if !written[0] {
                        self.diags.error(span, format!("the reference needs `{} = f(t)`, e.g. `reference: {{ {} = sin(t) }}`", states[0].name, states[0].name));
                    }
                    return None;
                }
                (None, _) if written[i] => return None,
                (None, _) => match self.arena.diff(signals[i - 1], t) {
                    Ok(d) => d,
                    Err(e) => {
                        self.diags.error(
                            span,
                            format!(
                                "cannot differentiate the reference of `{}`: {e}",
                                states[i - 1].name
                            ),
                        );
                        return None;
                    }
                },
            };
            signals.push(s);
        }
        Some(Reference {
            syms,
            signals,
            model: None,
            span,
        })
    }

    /// `model { dot(x1d) = …, … } with { mud = 1, x1d(0) = 2, … }`: the parameters of `with` are
    /// local to the model and folded; every reference state needs an equation and an initial value.
    fn lower_reference_model(
        &mut self,
        equations: &[ast::Equation],
        with: &[ast::Equation],
        span: SpanRange,
        states: &[Symbol],
        syms: Vec<Symbol>,
    ) -> Option<Reference> {
        let mut init: Vec<Option<f64>> = vec![None; states.len()];
        let mut local: Vec<(Id, Id)> = Vec::new();
        for w in with {
            let n = w.name.to_string();
            if w.is_derivative {
                let Some(i) = syms.iter().position(|s| s.name == n) else {
                    self.diags.error(
                        w.span,
                        format!(
                            "`{n}(0)` is not a reference state; initial values are given for {}",
                            names_of(&syms)
                        ),
                    );
                    continue;
                };
                init[i] = self.constant(&w.rhs, "an initial reference value");
            } else {
                let Some(v) = self.constant(&w.rhs, "a reference-model parameter") else {
                    continue;
                };
                let id = self.declare_one(&n, NameKind::Param, w.span);
                self.param_values.push((id, v));
                let num = self.arena.num(v);
                local.push((id, num));
            }
        }
        let mut rhs: Vec<Option<Id>> = vec![None; states.len()];
        let allowed = [NameKind::Reference, NameKind::Param, NameKind::Time];
        for eq in equations {
            let n = eq.name.to_string();
            let Some(i) = syms.iter().position(|s| s.name == n) else {
                self.diags.error(
                    eq.span,
                    format!(
                        "`{n}` is not a reference state; the model gives `dot(x_d) = …` for {}",
                        names_of(&syms)
                    ),
                );
                continue;
            };
            if !eq.is_derivative {
                self.diags.error(
                    eq.span,
                    format!("a reference model equation is written `dot({n}) = …`"),
                );
                continue;
            }
            let Some(e) = self.expr(&eq.rhs, &allowed, "the reference model") else {
                continue;
            };
            rhs[i] = self.arena.substitute(e, &local).ok();
        }
        let mut ok = true;
        for (i, s) in syms.iter().enumerate() {
            if rhs[i].is_none() {
                self.diags.error(
                    span,
                    format!("the reference model has no equation for `dot({})`", s.name),
                );
                ok = false;
            }
            if init[i].is_none() {
                self.diags.error(
                    span,
                    format!(
                        "the reference model needs `{}(0) = value` in `with {{ … }}`",
                        s.name
                    ),
                );
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        let signals = syms.iter().map(|s| s.id).collect();
        let model = ReferenceModel {
            rhs: rhs.into_iter().flatten().collect(),
            init: init.into_iter().flatten().collect(),
        };
        Some(Reference {
            syms,
            signals,
            model: Some(model),
            span,
        })
    }

    pub(super) fn lower_surface(
        &mut self,
        s: &ast::SurfaceDecl,
        span: SpanRange,
        errors: &[Symbol],
    ) -> Option<Surface> {
        match s {
            ast::SurfaceDecl::Expr(e) => {
                let id = self.expr(
                    e,
                    &[NameKind::Error, NameKind::Time, NameKind::Param],
                    "the surface",
                )?;
                Some(Surface {
                    in_errors: id,
                    span: e.span,
                })
            }
            ast::SurfaceDecl::Hurwitz(cs, lspan) => {
                if cs.len() + 1 != errors.len() {
                    self.diags.error(
                        *lspan,
                        format!(
                            "`hurwitz` needs n-1 = {} coefficients [c1, …] for {} states, found {}",
                            errors.len().saturating_sub(1),
                            errors.len(),
                            cs.len()
                        ),
                    );
                    return None;
                }
                let mut sigma = errors.last().map(|e| e.id)?;
                for (c, e) in cs.iter().zip(errors) {
                    let v = self.constant(c, "a surface coefficient")?;
                    let k = self.arena.num(v);
                    let term = self.arena.mul(k, e.id);
                    sigma = self.arena.add(sigma, term);
                }
                Some(Surface {
                    in_errors: sigma,
                    span,
                })
            }
        }
    }

    pub(super) fn lower_opts(&mut self, opts: &[ast::Opt]) -> Vec<SchemeOption> {
        let mut out: Vec<SchemeOption> = Vec::new();
        for o in opts {
            let key = o.key.to_string();
            if out.iter().any(|p| p.key == key) {
                self.diags.error(
                    o.span,
                    format!("duplicate option `{key}`; give each option once"),
                );
                continue;
            }
            let value = match &o.value {
                OptValue::Block(n, inner) => {
                    OptionValue::Block(n.to_string(), self.lower_opts(inner))
                }
                OptValue::Bare(inner) => OptionValue::Block(String::new(), self.lower_opts(inner)),
                OptValue::Expr(e) => match self.option_expr(e) {
                    Some(v) => v,
                    None => continue,
                },
            };
            out.push(SchemeOption {
                key,
                value,
                span: o.span,
            });
        }
        out
    }

    fn option_expr(&mut self, e: &ast::Expr) -> Option<OptionValue> {
        if let ExprKind::Var(i) = &e.kind {
            let n = i.to_string();
            if n != "pi" && self.names.get(&n).is_none() {
                return Some(OptionValue::Name(n));
            }
        }
        if let ExprKind::List(items) = &e.kind {
            return self.option_list(items);
        }
        let id = self.expr(e, ALL_KINDS, "a scheme option")?;
        let params = self.param_values.clone();
        match self.arena.eval(id, &|s| {
            params.iter().find(|(p, _)| *p == s).map(|(_, v)| *v)
        }) {
            Ok(v) if v.is_finite() => Some(OptionValue::Num(v)),
            Ok(v) => {
                self.diags.error(
                    e.span,
                    format!("option evaluates to {v}; it must be finite"),
                );
                None
            }
            Err(_) => Some(OptionValue::Expr(id)),
        }
    }

    /// `[1, 2]`, `[[1, 2, 0], [0, 1, 1]]` (rows flattened, equal lengths) or `[eta1, eta2]`
    /// (declared uncertainties).
    fn option_list(&mut self, items: &[ast::Expr]) -> Option<OptionValue> {
        let unc = |me: &Self, it: &ast::Expr| match &it.kind {
            ExprKind::Var(i) => me
                .names
                .get(&i.to_string())
                .copied()
                .filter(|n| n.kind == NameKind::Uncertainty)
                .map(|n| (i.to_string(), n.id)),
            _ => None,
        };
        if !items.is_empty() && items.iter().all(|it| unc(self, it).is_some()) {
            return Some(OptionValue::Names(
                items.iter().filter_map(|it| unc(self, it)).collect(),
            ));
        }
        let mut v = Vec::new();
        let mut row_len: Option<usize> = None;
        for it in items {
            if let ExprKind::List(row) = &it.kind {
                if row_len.is_some_and(|l| l != row.len()) {
                    self.diags.error(
                        it.span,
                        format!(
                            "this row has {} entries, the first row {}; give every row of the matrix the same length",
                            row.len(),
                            row_len.unwrap_or(0)
                        ),
                    );
                    return None;
                }
                row_len = Some(row.len());
                for x in row {
                    v.push(self.constant(x, "a matrix entry")?);
                }
            } else if row_len.is_some() || items.iter().any(|x| matches!(x.kind, ExprKind::List(_)))
            {
                self.diags.error(
                    it.span,
                    "a matrix is a list of rows `[[1, 2], [3, 4]]`; write this entry as a row",
                );
                return None;
            } else {
                v.push(self.constant(it, "a list entry")?);
            }
        }
        Some(OptionValue::List(v))
    }

    pub(super) fn lower_domain(
        &mut self,
        decls: Option<&Vec<ast::ParamDecl>>,
    ) -> Vec<(Id, Interval)> {
        let mut out = Vec::new();
        for d in decls.into_iter().flatten() {
            let n = d.name.to_string();
            let Some(entry) = self
                .names
                .get(&n)
                .copied()
                .filter(|e| matches!(e.kind, NameKind::State | NameKind::Time))
            else {
                self.diags.error(
                    d.span,
                    format!(
                        "`{n}` is not a state or `t`; a domain bounds states: `x1 in [lo, hi]`"
                    ),
                );
                continue;
            };
            let Some((lo, hi)) = &d.interval else {
                self.diags.error(d.span, format!("write `{n} in [lo, hi]`"));
                continue;
            };
            let (Some(l), Some(h)) = (
                self.constant(lo, "a domain bound"),
                self.constant(hi, "a domain bound"),
            ) else {
                continue;
            };
            if l > h {
                self.diags.error(
                    lo.span.to(hi.span),
                    format!("domain of `{n}` is empty: [{l}, {h}]"),
                );
                continue;
            }
            out.push((entry.id, Interval::new(l, h)));
        }
        out
    }

    pub(super) fn lower_simulate(
        &mut self,
        opts: &[ast::Opt],
        states: &[Symbol],
        params: &[Param],
        us: &[Uncertainty],
    ) -> SimSpec {
        let mut spec = SimSpec {
            x0: vec![0.0; states.len()],
            t_end: 10.0,
            substeps: 10,
            params: params.iter().map(|p| p.nominal).collect(),
            disturbance: us.iter().map(|_| self.arena.num(0.0)).collect(),
            surges: Vec::new(),
            band: None,
        };
        let signal_kinds = [NameKind::State, NameKind::Time, NameKind::Param];
        for o in opts {
            let key = o.key.to_string();
            let expr = match &o.value {
                OptValue::Expr(e) => Some(e),
                _ => None,
            };
            match (key.as_str(), expr) {
                ("x0", Some(e)) => match &e.kind {
                    ExprKind::List(items) if items.len() == states.len() => {
                        for (i, it) in items.iter().enumerate() {
                            spec.x0[i] = self.constant(it, "an initial state").unwrap_or(0.0);
                        }
                    }
                    _ => self.diags.error(
                        e.span,
                        format!("`x0` is a list of {} initial values `[…]`", states.len()),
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
                ("surge", None) => {
                    if let OptValue::Bare(inner) = &o.value {
                        if let Some(s) = self.lower_surge(inner, us) {
                            spec.surges.push(s);
                        }
                    } else {
                        self.diags
                            .error(o.span, "write `surge: { at: time, eta: signal }`");
                    }
                }
                (k, Some(e)) => {
                    if let Some(i) = us.iter().position(|u| u.sym.name == k) {
                        if let Some(id) = self.expr(e, &signal_kinds, "a disturbance signal") {
                            spec.disturbance[i] = id;
                        }
                    } else if let Some(i) = params.iter().position(|p| p.sym.name == k) {
                        if let Some(v) = self.constant(e, "a true parameter value") {
                            let iv = params[i].interval;
                            match super::in_interval(iv, v) {
                                Some(v) => spec.params[i] = v,
                                None => self.diags.error(e.span, format!("true value {v} of `{k}` is outside its declared interval [{}, {}]; the design only covers the interval", iv.lo, iv.hi)),
                            }
                        }
                    } else {
                        self.diags.error(o.span, format!("unknown simulation setting `{k}`; expected x0, t_end, substeps, band, surge, an uncertainty or a parameter name"));
                    }
                }
                (k, None) => self
                    .diags
                    .error(o.span, format!("`{k}` takes a value, not a block")),
            }
        }
        spec
    }

    fn lower_surge(&mut self, opts: &[ast::Opt], us: &[Uncertainty]) -> Option<Surge> {
        let mut at = None;
        let mut disturbance = Vec::new();
        for o in opts {
            let k = o.key.to_string();
            let OptValue::Expr(e) = &o.value else {
                self.diags.error(o.span, format!("`{k}` takes a value"));
                continue;
            };
            if k == "at" {
                at = self.constant(e, "the surge time");
            } else if let Some(i) = us.iter().position(|u| u.sym.name == k) {
                if let Some(id) = self.expr(
                    e,
                    &[NameKind::State, NameKind::Time, NameKind::Param],
                    "a disturbance signal",
                ) {
                    disturbance.push((i, id));
                }
            } else {
                self.diags.error(
                    o.span,
                    format!("unknown surge setting `{k}`; expected `at` or an uncertainty name"),
                );
            }
        }
        match at {
            Some(at) => Some(Surge {
                at,
                disturbance,
                params: Vec::new(),
            }),
            None => {
                if let Some(o) = opts.first() {
                    self.diags.error(o.span, "a surge needs `at: time`");
                }
                None
            }
        }
    }
}

pub(super) fn names_of(s: &[Symbol]) -> String {
    s.iter()
        .map(|s| format!("`{}`", s.name))
        .collect::<Vec<_>>()
        .join(", ")
}
